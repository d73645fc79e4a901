"""The attack campaign against one live managed advisor node, over loopback DDS: three storms
that an independent campaign ran against the product, as a tool of ours.

    python tools/attack_advisor.py [--requests 60] [--garbage 300] [--transitions 60]
                                   [--seed 1] [--json]

1. **Service storm.** The node active, inputs fed at 20 Hz, ``--requests`` what-if requests,
   the first 40 at once, then 16 in flight: patrol plans at station altitudes no cache has
   seen, evaluations on days no cache has seen, and (one in nineteen) an evaluation with 10^6
   engine entries. Judged: every request answered, every oversized one refused at once
   (INVALID, the count in the reason), no gap over 0.5 s between two live advisories (their
   ``computed_at``), every live advisory VALID.
2. **Raw-bytes flood.** ``--garbage`` payloads on the two input topics, between valid rounds:
   cut samples, the big-endian header, noise, the other topic's bytes, empty and 64 KB
   payloads. Judged: the node lives; no VALID advisory carries a stamp that was not one of the
   valid rounds' (a VALID on garbage); valid input after the flood is VALID again.
3. **Lifecycle storm.** ``--transitions`` ChangeState requests by id (the eight of the
   lifecycle, and ids it does not have) and by label, from whatever state the node is in; the
   state is asked after each. Judged: the node lives, every answer (accepted or refused) is
   the one the lifecycle's state machine gives, and the state is the machine's.

Exit 0 when every verdict is PASS. ``make bench`` runs it at full size; the suite briefly.
"""

from __future__ import annotations

import argparse
import itertools
import json
import random
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from advisor_probe import AdvisorProbe, AdvisorProcess  # sets the loopback env for rclpy
from fuzz_advisor import valid_pair
from lifecycle_msgs.msg import State, Transition
from lifecycle_msgs.srv import ChangeState, GetState
from oei_advisor_msgs.msg import AdvisoryStatus, AirData, EngineState, SpeedAdvisory
from oei_advisor_msgs.srv import EvaluateCondition, PlanPatrol
from rclpy.serialization import serialize_message

from oei_advisor.ros.qos_profiles import SERVICE_QOS
from oei_advisor.timebase import stamp_to_s

MAX_GAP_S = 0.5
IN_FLIGHT = 16
BURST = 40          # beyond rclpy's default service queue of 10: requests past it were lost
INPUT_PERIOD_S = 0.05
NODE = "oei_advisor"
# the lifecycle's state machine (design.ros2.org/articles/node_lifecycle.html): from each
# primary state, the transitions it allows and where each leads
_S, _T = State, Transition
MACHINE = {
    _S.PRIMARY_STATE_UNCONFIGURED: {_T.TRANSITION_CONFIGURE: _S.PRIMARY_STATE_INACTIVE,
                                    _T.TRANSITION_UNCONFIGURED_SHUTDOWN:
                                    _S.PRIMARY_STATE_FINALIZED},
    _S.PRIMARY_STATE_INACTIVE: {_T.TRANSITION_CLEANUP: _S.PRIMARY_STATE_UNCONFIGURED,
                                _T.TRANSITION_ACTIVATE: _S.PRIMARY_STATE_ACTIVE,
                                _T.TRANSITION_INACTIVE_SHUTDOWN: _S.PRIMARY_STATE_FINALIZED},
    _S.PRIMARY_STATE_ACTIVE: {_T.TRANSITION_DEACTIVATE: _S.PRIMARY_STATE_INACTIVE,
                              _T.TRANSITION_ACTIVE_SHUTDOWN: _S.PRIMARY_STATE_FINALIZED},
    _S.PRIMARY_STATE_FINALIZED: {},
}
SHUTDOWNS = {_T.TRANSITION_UNCONFIGURED_SHUTDOWN, _T.TRANSITION_INACTIVE_SHUTDOWN,
             _T.TRANSITION_ACTIVE_SHUTDOWN}
LABELS = {"configure": _T.TRANSITION_CONFIGURE, "activate": _T.TRANSITION_ACTIVATE,
          "deactivate": _T.TRANSITION_DEACTIVATE, "cleanup": _T.TRANSITION_CLEANUP}


class Campaign(AdvisorProbe):
    """The probe with the four service clients; the stamps of every valid round it sent."""

    def __init__(self, seed: int) -> None:
        super().__init__("advisor_attack", spin_step_s=0.005)
        self.rng = random.Random(seed)
        self.patrol = self.node.create_client(PlanPatrol, "advisor/plan_patrol",
                                              qos_profile=SERVICE_QOS)
        self.evaluate = self.node.create_client(EvaluateCondition, "advisor/evaluate",
                                                qos_profile=SERVICE_QOS)
        self.change = self.node.create_client(ChangeState, f"/{NODE}/change_state")
        self.get = self.node.create_client(GetState, f"/{NODE}/get_state")
        self.valid_stamps: set[int] = set()
        self.last_feed = 0.0
        self.last_stamp = 0.0

    def call(self, client, request, timeout_s: float = 30.0):
        if not self.spin_until(client.service_is_ready, timeout_s):
            raise RuntimeError(f"{client.srv_name} never came up")
        future = client.call_async(request)
        if not self.spin_until(future.done, timeout_s):
            raise RuntimeError(f"{client.srv_name} did not answer in {timeout_s:.0f} s")
        return future.result()

    def _pair(self) -> tuple[AirData, EngineState]:
        t = max(time.time(), self.last_stamp + 0.001)
        self.last_stamp = t
        air, eng = valid_pair(self.rng, t)
        # one steady condition inside the envelope (the fuzzer's random ones reach past Vmax at
        # the heavy end, which is DEGRADED, rightly): 10,000 ft, M 0.45, 60 t, ISA
        air.pressure_altitude_m, air.mach = 3_048.0, 0.45
        air.static_temperature_k = 288.15 - 0.0065 * 3_048.0
        eng.gross_mass_kg, eng.fuel_mass_kg = 60_000.0, 9_000.0
        self.valid_stamps.add(round(stamp_to_s(eng.header.stamp) * 1e6))
        self.valid_stamps.add(round(stamp_to_s(air.header.stamp) * 1e6))
        return air, eng

    def feed(self) -> None:
        """One valid round, at most every INPUT_PERIOD_S."""
        if time.monotonic() - self.last_feed < INPUT_PERIOD_S:
            return
        self.last_feed = time.monotonic()
        air, eng = self._pair()
        self.pub_air.publish(air)
        self.pub_eng.publish(eng)

    def live_valid(self) -> bool:
        self.feed()
        return bool(self.speed) and self.speed[-1].status.validity == AdvisoryStatus.VALID

    def transition(self, tid: int = 0, label: str = "") -> bool:
        return self.call(self.change, ChangeState.Request(
            transition=Transition(id=tid, label=label))).success

    def state(self) -> int:
        return self.call(self.get, GetState.Request()).current_state.id


def _patrol(i: int) -> PlanPatrol.Request:
    # a station altitude and a day no cache has seen: every call solves anew (the slow case)
    return PlanPatrol.Request(gross_mass_kg=60_000.0 - 150.0 * (i % 40), fuel_mass_kg=12_000.0,
                              reserve_fuel_kg=1_441.0,
                              cruise_pressure_altitude_m=6_000.0 + 37.0 * (i % 60),
                              station_pressure_altitude_m=2_000.0 + 61.0 * (i % 50),
                              distance_to_station_m=300e3, distance_station_to_base_m=250e3,
                              delta_isa_k=-15.0 + 0.37 * (i % 100))


def _evaluate(i: int, huge: bool = False) -> EvaluateCondition.Request:
    # both engines running (the one-engine-out analysis besides) on a day no cache has seen
    operative = [True] * 1_000_000 if huge else [True, True]
    return EvaluateCondition.Request(pressure_altitude_m=1_500.0 + 53.0 * (i % 80), mach=0.0,
                                     gross_mass_kg=58_000.0 - 90.0 * (i % 60),
                                     fuel_mass_kg=9_000.0, engine_operative=operative,
                                     objective=SpeedAdvisory.OBJECTIVE_ENDURANCE,
                                     delta_isa_k=-14.0 + 0.29 * (i % 120))


def service_storm(c: Campaign, requests: int, hang_s: float) -> dict:
    huge = max(1, requests // 19)
    plain = requests - huge
    queue = [(c.patrol, _patrol(i)) for i in range(plain // 2)]
    queue += [(c.evaluate, _evaluate(i)) for i in range(plain - plain // 2)]
    queue += [(c.evaluate, _evaluate(i, huge=True)) for i in range(huge)]
    c.rng.shuffle(queue)
    if not c.spin_until(lambda: c.patrol.service_is_ready() and c.evaluate.service_is_ready()
                        and (c.feed() or True), 60.0):
        raise RuntimeError("the what-if services never came up")
    start = len(c.speed)
    pending, answers = [], []
    deadline = time.monotonic() + hang_s
    cap = BURST                     # the first requests all at once, then IN_FLIGHT at a time
    while (queue or pending) and time.monotonic() < deadline:
        while queue and len(pending) < cap:
            client, req = queue.pop()
            pending.append(client.call_async(req))
        cap = IN_FLIGHT
        c.feed()
        c.executor.spin_once(timeout_sec=0.01)
        answers += [f.result() for f in pending if f.done()]
        pending = [f for f in pending if not f.done()]
    storm = c.speed[start:]
    refused = sum(isinstance(a, EvaluateCondition.Response)
                  and "engine_operative lists 1000000" in a.speed.status.reason
                  for a in answers)
    plans = [a for a in answers if isinstance(a, PlanPatrol.Response)]
    stamps = [stamp_to_s(s.computed_at) for s in storm]
    gaps = [b - a for a, b in itertools.pairwise(stamps)]
    not_valid = [s.status.reason for s in storm if s.status.validity != AdvisoryStatus.VALID]
    out = {"requests": requests, "answered": len(answers), "unanswered": len(pending) +
           len(queue), "oversized": huge, "oversized_refused": refused,
           "plans_valid": sum(a.status.validity == AdvisoryStatus.VALID for a in plans),
           "plans": len(plans), "live_advisories": len(storm),
           "max_gap_s": max(gaps) if gaps else None, "live_not_valid": len(not_valid),
           "live_not_valid_examples": not_valid[:3]}
    out["verdict"] = storm_verdict(out)
    return out


def storm_verdict(f: dict) -> str:
    return "PASS" if (f["unanswered"] == 0 and f["answered"] == f["requests"]
                      and f["oversized_refused"] == f["oversized"]
                      and f["max_gap_s"] is not None and f["max_gap_s"] <= MAX_GAP_S
                      and f["live_not_valid"] == 0) else "FAIL"


def _garbage(c: Campaign) -> tuple[str, bytes]:
    """One payload that is not a sample of the topic it goes to."""
    air, eng = valid_pair(c.rng, time.time())
    good = {"air": serialize_message(air), "eng": serialize_message(eng)}
    topic = c.rng.choice(("air", "eng"))
    data = good[topic]
    kind = c.rng.randrange(6)
    if kind == 0:       # cut by 9 bytes or more (DDS pads to 4 bytes with zeros: see
        payload = data[:c.rng.randrange(4, len(data) - 9)]        # test_input_cdr)
    elif kind == 1:
        payload = b"\x00\x00" + data[2:]                            # big-endian header
    elif kind == 2:
        payload = bytes(c.rng.randrange(256) for _ in range(c.rng.randrange(1, 200)))
    elif kind == 3:
        payload = good["eng" if topic == "air" else "air"]          # the other topic's bytes
    elif kind == 4:
        payload = b""
    else:
        payload = bytes(c.rng.randrange(256) for _ in range(64 * 1024))
    return topic, payload


def raw_flood(c: Campaign, count: int, proc) -> dict:
    start = len(c.speed)
    sent = 0
    while sent < count and proc.poll() is None:
        for _ in range(c.rng.randint(1, 8)):
            topic, payload = _garbage(c)
            (c.pub_air if topic == "air" else c.pub_eng).publish(payload)
            sent += 1
        c.last_feed = 0.0
        c.feed()
        c.spin_until(lambda: False, 0.01)
    c.spin_until(lambda: False, 0.2)
    on_garbage = [s for s in c.speed[start:] if s.status.validity == AdvisoryStatus.VALID
                  and round(stamp_to_s(s.header.stamp) * 1e6) not in c.valid_stamps]
    recovered = c.spin_until(c.live_valid, 10.0)
    out = {"asked": count, "garbage": sent, "node_alive": proc.poll() is None,
           "valid_on_garbage": len(on_garbage), "valid_after_flood": recovered}
    out["verdict"] = flood_verdict(out)
    return out


def flood_verdict(f: dict) -> str:
    return "PASS" if (f["node_alive"] and f["valid_on_garbage"] == 0 and f["valid_after_flood"]
                      and f["garbage"] >= f["asked"]) else "FAIL"


def lifecycle_storm(c: Campaign, count: int, proc) -> dict:
    """Random transitions, never a shutdown (the node would be finalized for the rest), from
    whatever state the node is in; every answer held against MACHINE."""
    state = c.state()
    wrong: list[str] = []
    accepted = refused = 0
    ids = [t for t in range(1, 9) if t not in SHUTDOWNS] + [0, 9, 42, 99, 255]
    for _ in range(count):
        if c.rng.random() < 0.2:
            label = c.rng.choice([*LABELS, "nonsense", ""])
            tid, want_id = 0, LABELS.get(label, -1)
            ok = c.transition(label=label)
        else:
            label, tid = "", c.rng.choice(ids)
            want_id = tid
            ok = c.transition(tid)
        allowed = MACHINE[state]
        want_ok = want_id in allowed and (label != "" or tid != 0)
        if ok != want_ok:
            wrong.append(f"{'label ' + repr(label) if label else f'id {tid}'} from state "
                         f"{state}: {'accepted' if ok else 'refused'}")
        if ok:
            accepted += 1
            state = allowed[want_id]
        else:
            refused += 1
        if proc.poll() is not None:
            break
        now = c.state()
        if now != state:
            wrong.append(f"state {now} after the request, the machine says {state}")
            state = now
    out = {"asked": count, "transitions": accepted + refused, "accepted": accepted,
           "refused": refused, "node_alive": proc.poll() is None, "disagreements": len(wrong),
           "disagreement_examples": wrong[:3]}
    out["verdict"] = lifecycle_verdict(out)
    return out


def lifecycle_verdict(f: dict) -> str:
    return "PASS" if (f["node_alive"] and f["disagreements"] == 0 and f["accepted"] > 0
                      and f["transitions"] >= f["asked"]) else "FAIL"


def bring_to_active(c: Campaign) -> None:
    state = c.state()
    if state == State.PRIMARY_STATE_UNCONFIGURED:
        c.transition(Transition.TRANSITION_CONFIGURE)
        state = c.state()
    if state == State.PRIMARY_STATE_INACTIVE:
        c.transition(Transition.TRANSITION_ACTIVATE)
    if c.state() != State.PRIMARY_STATE_ACTIVE:
        raise RuntimeError("the node could not be brought to active")


def start_node() -> AdvisorProcess:
    return AdvisorProcess("--lifecycle", "--ros-args", "-p", "advisory_rate_hz:=10.0",
                          "-p", "publish_on_input:=false", "-p", "perf_factor_mode:=fixed",
                          "-p", "perf_factor_value:=1.0")


def run(requests: int, garbage: int, transitions: int, seed: int, hang_s: float) -> dict:
    proc = start_node()
    c = Campaign(seed)
    result: dict = {}
    try:
        bring_to_active(c)
        if not c.spin_until(c.live_valid, 60.0):
            raise RuntimeError("the advisor never gave a VALID advisory")
        result["service_storm"] = service_storm(c, requests, hang_s)
        result["raw_flood"] = raw_flood(c, garbage, proc)
        result["lifecycle_storm"] = lifecycle_storm(c, transitions, proc)
        bring_to_active(c)
        result["valid_at_the_end"] = c.spin_until(c.live_valid, 30.0)
    except RuntimeError as exc:         # a request unanswered, a node that never came up
        # the campaign's finding, not the tool's end: said in the figures, the verdict FAIL
        result["error"] = str(exc)
        result["node_alive_at_the_error"] = proc.poll() is None
    finally:
        c.close()
        proc.stop(15.0)
        result["node_exit_code"] = proc.returncode
        result["node_stderr_tail"] = proc.stderr_tail()
    phases = ("service_storm", "raw_flood", "lifecycle_storm")
    result["verdict"] = "PASS" if (all(result.get(p, {}).get("verdict") == "PASS"
                                       for p in phases) and result.get("valid_at_the_end")
                                   and result["node_exit_code"] == 0) else "FAIL"
    return result


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description="The attack campaign against a live managed "
                                "advisor node: a service storm, a raw-bytes flood and a "
                                "lifecycle storm, each with its verdict.")
    p.add_argument("--requests", type=int, default=60, help="what-if requests in the storm")
    p.add_argument("--garbage", type=int, default=300, help="raw payloads in the flood")
    p.add_argument("--transitions", type=int, default=60, help="lifecycle requests")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--hang-s", type=float, default=600.0,
                   help="give up on the storm's answers after this long (default: %(default)s)")
    p.add_argument("--json", action="store_true", help="print the figures as JSON")
    args = p.parse_args(argv)
    r = run(args.requests, args.garbage, args.transitions, args.seed, args.hang_s)
    if args.json:
        print(json.dumps(r, indent=1))
    else:
        for phase in ("service_storm", "raw_flood", "lifecycle_storm"):
            figures = {k: v for k, v in r.get(phase, {}).items() if k != "verdict"}
            print(f"{phase}: {r.get(phase, {}).get('verdict', 'not run')} {figures}")
    if "error" in r:
        alive = "alive" if r["node_alive_at_the_error"] else "gone"
        print(f"stopped: {r['error']} (the node {alive} then)")
    print("verdict: " + r["verdict"])
    return 0 if r["verdict"] == "PASS" else 1


if __name__ == "__main__":
    sys.exit(main())
