"""Bounded DDS fuzz of a live advisor node: malformed inputs between valid ones.

    python tools/fuzz_advisor.py [--malformed 10000] [--seed 1] [--json] [--max-seconds 600]

Starts ``oei-advisor-node`` with its default parameters plus ``publish_on_input:=true`` (one
advisory per engine_state sample), and publishes over loopback DDS, in lock step:

- a valid round: one good (air_data, engine_state) pair, stamped now, in a random but valid
  one-engine-out cruise condition;
- a malformed round: the same, with one to three rules of ``advisor/input_checks.py`` broken in
  one or both messages (the mutators below). The malformed message is published first, so
  every state the node can hold during the round contains it.

Every advisory carries the (latest) stamp of the inputs it used; the tool maps stamps back to
rounds. The malformed message is stamped 1 ms after its good partner, so an advisory computed
from it carries its stamp, and one computed without it (the message dropped by the best-effort
subscription, or overtaken by its partner) carries the partner's. An advisory with a malformed
message's stamp that says VALID is a **VALID-on-invalid** (must be 0). A malformed stamp that
is not ahead (zero, NaN, backwards) cannot be told from the advisory's stamp: those rounds are
sent, but only the core's unit tests and test_advisor_node.py judge them. A node that exits
is a **crash** (must be 0). After each malformed burst, valid rounds are sent until a VALID
advisory comes back: the **recovery time** is measured from the first valid round's
publication (must be <= 1 s). Exit status: 0 when all three hold.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import random
import sys
import time
from collections.abc import Callable
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from advisor_probe import AdvisorProbe, AdvisorProcess  # sets the loopback env for rclpy
from oei_advisor_msgs.msg import (
    AdvisoryStatus,
    AirData,
    EngineState,
    EngineStatus,
)

RECOVERY_LIMIT_S = 1.0
ROUND_TIMEOUT_S = 2.0


def _set_stamp(msg, t: float) -> None:
    sec = int(t)
    msg.header.stamp.sec = sec
    msg.header.stamp.nanosec = min(round((t - sec) * 1e9), 999_999_999)


def valid_pair(rng: random.Random, t: float) -> tuple[AirData, EngineState]:
    a = AirData()
    _set_stamp(a, t)
    a.pressure_altitude_m = rng.uniform(2000.0, 4000.0)
    a.mach = rng.uniform(0.38, 0.55)
    a.roll_rad = rng.uniform(-0.05, 0.05)
    a.vertical_speed_mps = rng.uniform(-0.5, 0.5)
    for name in ("static_pressure_pa", "density_kgpm3",
                 "true_airspeed_mps", "calibrated_airspeed_mps", "angle_of_attack_rad",
                 "sideslip_rad", "pitch_rad", "heading_rad"):
        setattr(a, name, float("nan"))
    # the day: ISA-15 ... ISA+25 (rule T1: no temperature is DEGRADED, never VALID)
    a.static_temperature_k = 288.15 - 0.0065 * a.pressure_altitude_m + rng.uniform(-15.0, 25.0)
    e = EngineState()
    _set_stamp(e, t)
    e.gross_mass_kg = rng.uniform(50_000.0, 62_000.0)
    e.fuel_mass_kg = rng.uniform(5_000.0, 10_000.0)
    e.engines = [EngineStatus(index=0, side=EngineStatus.SIDE_LEFT, running=True,
                              n1_fraction=0.85, fuel_flow_kgps=0.6, thrust_n=float("nan")),
                 EngineStatus(index=1, side=EngineStatus.SIDE_RIGHT, running=False,
                              n1_fraction=0.12, fuel_flow_kgps=0.0, thrust_n=float("nan"),
                              windmilling=True)]
    return a, e


# -- mutators: each breaks one validity rule of one message; returns the topic it touched ----

def _air(fn: Callable[[AirData], None]) -> Callable[[AirData, EngineState], str]:
    def apply(a: AirData, _e: EngineState) -> str:
        fn(a)
        return "air_data"
    apply.topic = "air_data"
    return apply


def _eng(fn: Callable[[EngineState], None]) -> Callable[[AirData, EngineState], str]:
    def apply(_a: AirData, e: EngineState) -> str:
        with contextlib.suppress(IndexError):   # another mutator removed that engine
            fn(e)
        return "engine_state"
    apply.topic = "engine_state"
    return apply


def _field(name: str, value: float):
    return lambda m: setattr(m, name, value)


def _engine_field(i: int, name: str, value):
    return lambda e: setattr(e.engines[i], name, value)


def _shift(msg, seconds: float) -> None:
    _set_stamp(msg, max(msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9 + seconds, 0.0))


def _stamp_mutators(kind):
    return [
        kind(lambda m: _shift(m, 10.0)), kind(lambda m: _shift(m, 3600.0)),
        kind(lambda m: _shift(m, 1e6)), kind(lambda m: _shift(m, 2.0)),
        kind(lambda m: setattr(m.header.stamp, "nanosec", 4294967295)),
        kind(lambda m: (setattr(m.header.stamp, "sec", 0), setattr(m.header.stamp, "nanosec", 0))),
        kind(lambda m: _shift(m, -5.0)), kind(lambda m: _shift(m, -1e5)),
    ]


NAN, INF = float("nan"), float("inf")
MUTATORS: list[Callable[[AirData, EngineState], str]] = [
    *(_air(_field("mach", v)) for v in (NAN, INF, -INF, 0.0, -0.4, 1e-6, 0.05, 0.96, 5.0, 1e300)),
    *(_air(_field("pressure_altitude_m", v)) for v in (NAN, INF, -1e5, -400.0, 13_800.0, 1e300)),
    *(_air(_field("roll_rad", v)) for v in (NAN, INF, 1e300, -1e300, 2.0, -1.6)),
    *(_air(_field("vertical_speed_mps", v)) for v in (NAN, -INF, 1e300, -1e300, 150.0, -101.0)),
    *(_air(_field("static_temperature_k", v)) for v in (NAN, INF, -INF, 0.0, -5.0, 1e300,
                                                        400.0, 150.0)),          # T1, T2
    _air(lambda a: setattr(a, "true_airspeed_mps",                                # T3
                           1.1 * a.mach * (401.874 * a.static_temperature_k) ** 0.5)),
    *_stamp_mutators(_air),
    *(_eng(_field("gross_mass_kg", v)) for v in (NAN, INF, -1.0, 0.0, 10_000.0, 30_000.0,
                                                 63_000.0, 80_000.0, 1e300)),
    *(_eng(_field("fuel_mass_kg", v)) for v in (NAN, -1.0, -INF, 15_000.0, 1e300)),
    _eng(lambda e: (setattr(e, "gross_mass_kg", 40_000.0), setattr(e, "fuel_mass_kg", 14_000.0))),
    _eng(lambda e: setattr(e, "engines", [])),
    _eng(lambda e: setattr(e, "engines", e.engines[:1])),
    _eng(lambda e: setattr(e, "engines", [*e.engines, e.engines[0]])),
    _eng(lambda e: (setattr(e.engines[1], "index", 0))),
    _eng(lambda e: (setattr(e.engines[0], "index", 1))),
    _eng(lambda e: (setattr(e.engines[0], "index", 5), setattr(e.engines[1], "index", 9))),
    _eng(lambda e: (setattr(e.engines[0], "side", 1), setattr(e.engines[1], "side", 0))),
    _eng(_engine_field(0, "side", 7)),
    *(_eng(_engine_field(i, "n1_fraction", v)) for i in (0, 1)
      for v in (NAN, INF, -0.1, 1.2, 1e9, 1e300)),
    *(_eng(_engine_field(i, "fuel_flow_kgps", v)) for i in (0, 1)
      for v in (NAN, -0.1, 1.7, 1e9, 1e300)),
    *(_eng(_engine_field(i, "thrust_n", v)) for i in (0, 1) for v in (INF, 1e12, -1e6)),
    _eng(lambda e: (setattr(e.engines[1], "running", True))),            # dead engine "running"
    _eng(lambda e: (setattr(e.engines[0], "n1_fraction", 0.05),          # live engine: no N1
                    setattr(e.engines[0], "fuel_flow_kgps", 0.0))),
    _eng(lambda e: (setattr(e.engines[1], "fuel_flow_kgps", 0.6))),      # dead engine burning
    _eng(lambda e: (setattr(e.engines[0], "running", False))),           # both out
    *_stamp_mutators(_eng),
]


class Fuzzer(AdvisorProbe):
    def __init__(self, seed: int) -> None:
        super().__init__("advisor_fuzzer")
        self.rng = random.Random(seed)
        self.received = self.speed
        self.last_stamp = 0.0
        self.round_of: dict[int, tuple[int, bool]] = {}   # stamp (µs) -> (round, malformed)
        self.rounds = 0
        self.malformed_inputs = 0
        self.valid_on_invalid: list[str] = []
        self.recoveries_s: list[float] = []
        self.unrecovered = 0
        self.unanswered = 0
        self.mutations: dict[int, list[int]] = {}

    def now(self) -> float:
        """The wall clock, at least 2 ms after the previous stamp. It waits for the clock
        rather than run ahead of it: rounds answered in under 2 ms pushed the stamps ahead of
        the node's clock by 1.5 ms a round, until rule S2 (future stamp) refused every round
        and no burst recovered (a 900 s `make bench` fuzz: 1.4 million rounds, 1,910 malformed
        inputs)."""
        t = self.last_stamp + 0.002
        wait = t - time.time()
        if wait > 0:
            time.sleep(wait)
        t = max(time.time(), t)
        self.last_stamp = t
        return t

    @staticmethod
    def _key(msg) -> int | None:
        t = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
        return round(t * 1e6) if math.isfinite(t) else None

    def _register(self, msgs, k: int, malformed: bool) -> None:
        for m in msgs:
            key = self._key(m)
            if key is not None:
                self.round_of.setdefault(key, (k, malformed))

    def send_round(self, malformed: bool) -> bool:
        """Publish one round; True when the advisory it triggered came back."""
        k = self.rounds
        self.rounds += 1
        t = self.now()
        a, e = valid_pair(self.rng, t)
        first, second = self.pub_air, self.pub_eng
        first_msg, second_msg = a, e
        if malformed:
            # the malformed message is stamped 1 ms after its good partner: a state that holds
            # it carries its stamp, a state without it (dropped, or overtaken by the partner)
            # carries the partner's, which is not counted as malformed
            chosen = self.rng.sample(range(len(MUTATORS)), self.rng.choice((1, 1, 2, 3)))
            self.mutations[k] = chosen
            bad_air = any(MUTATORS[i].topic == "air_data" for i in chosen)
            bad_eng = any(MUTATORS[i].topic == "engine_state" for i in chosen)
            for msg, bad in ((a, bad_air), (e, bad_eng)):
                if bad and not (bad_air and bad_eng):
                    _set_stamp(msg, t + 0.001)
            self.last_stamp = t + 0.001
            for i in chosen:
                MUTATORS[i](a, e)
            self.malformed_inputs += int(bad_air) + int(bad_eng)
            self._register([m for m, bad in ((a, bad_air), (e, bad_eng)) if bad], k, True)
            self._register([m for m, bad in ((a, bad_air), (e, bad_eng)) if not bad], k, False)
            if bad_eng and not bad_air:
                first, second, first_msg, second_msg = self.pub_eng, self.pub_air, e, a
        else:
            self._register((a, e), k, False)
        n = len(self.received)
        first.publish(first_msg)
        self.executor.spin_once(timeout_sec=0.0005)
        second.publish(second_msg)
        return self.spin_until(lambda: len(self.received) > n, ROUND_TIMEOUT_S)

    def judge(self) -> bool:
        """Attribute the advisories received so far; return True if the newest is VALID."""
        for s in self.received:
            key = self._key(s)
            k, malformed = self.round_of.get(key, (-1, False)) if key is not None else (-1, False)
            if malformed and s.status.validity == AdvisoryStatus.VALID:
                self.valid_on_invalid.append(f"round {k}, mutators {self.mutations.get(k)}: "
                                             f"{s.status.reason or 'VALID'}")
        last = self.received[-1] if self.received else None
        self.received.clear()
        return last is not None and last.status.validity == AdvisoryStatus.VALID

    def recover(self, limit_s: float) -> None:
        t0 = time.monotonic()
        while time.monotonic() - t0 < 3 * limit_s:
            if not self.send_round(malformed=False):
                self.unanswered += 1
            if self.judge():
                self.recoveries_s.append(time.monotonic() - t0)
                return
        self.unrecovered += 1

def start_node() -> AdvisorProcess:
    return AdvisorProcess("--ros-args", "-p", "publish_on_input:=true")


def run(malformed_target: int, seed: int, max_seconds: float,
        recovery_limit_s: float = RECOVERY_LIMIT_S) -> dict:
    proc = start_node()
    fz = Fuzzer(seed)
    started = time.monotonic()
    try:
        warm = fz.spin_until(lambda: (fz.send_round(False) and fz.judge()), 60.0)
        if not warm:
            raise RuntimeError("the advisor node never gave a VALID advisory")
        while fz.malformed_inputs < malformed_target and time.monotonic() - started < max_seconds:
            for _ in range(fz.rng.randint(1, 5)):
                if not fz.send_round(malformed=True):
                    fz.unanswered += 1
                fz.judge()
            fz.recover(recovery_limit_s)
            if proc.poll() is not None:
                break
        crashed = proc.poll() is not None
    finally:
        fz.close()
        proc.stop(10.0)
    rec = sorted(fz.recoveries_s)
    return {
        "malformed_inputs": fz.malformed_inputs, "rounds": fz.rounds,
        "valid_on_invalid": len(fz.valid_on_invalid),
        "valid_on_invalid_examples": fz.valid_on_invalid[:5],
        "crashes": int(crashed), "node_exit_code": proc.returncode,
        "recovery_max_s": rec[-1] if rec else None,
        "recovery_p99_s": rec[min(len(rec) - 1, int(0.99 * len(rec)))] if rec else None,
        "recovery_median_s": rec[len(rec) // 2] if rec else None,
        "unrecovered_bursts": fz.unrecovered, "rounds_without_reply": fz.unanswered,
        "wall_s": time.monotonic() - started,
    }


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description="Fuzz a live advisor node over loopback DDS with "
                                "malformed inputs between valid ones, and count what it says.")
    p.add_argument("--malformed", type=int, default=10_000,
                   help="malformed input messages to send (default: %(default)s)")
    p.add_argument("--seed", type=int, default=1, help="random seed (default: %(default)s)")
    p.add_argument("--max-seconds", type=float, default=900.0,
                   help="stop sending after this long (default: %(default)s)")
    p.add_argument("--recovery-limit-s", type=float, default=RECOVERY_LIMIT_S,
                   help="the longest acceptable recovery (default: %(default)s)")
    p.add_argument("--json", action="store_true", help="print the figures as JSON")
    args = p.parse_args(argv)
    r = run(args.malformed, args.seed, args.max_seconds, args.recovery_limit_s)
    ok = (r["valid_on_invalid"] == 0 and r["crashes"] == 0 and r["unrecovered_bursts"] == 0
          and r["recovery_max_s"] is not None and r["recovery_max_s"] <= args.recovery_limit_s
          and r["malformed_inputs"] >= args.malformed)
    if args.json:
        print(json.dumps(r, indent=1))
    else:
        print(f"fuzz_advisor: {r['malformed_inputs']} malformed inputs in {r['rounds']} rounds "
              f"({r['wall_s']:.0f} s): VALID-on-invalid {r['valid_on_invalid']}, crashes "
              f"{r['crashes']}, recovery max {r['recovery_max_s']:.3f} s (median "
              f"{r['recovery_median_s']:.3f} s), unrecovered bursts {r['unrecovered_bursts']}, "
              f"rounds without a reply {r['rounds_without_reply']}")
        for ex in r["valid_on_invalid_examples"]:
            print(f"  VALID on invalid: {ex}")
    print("verdict: " + ("PASS" if ok else "FAIL"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
