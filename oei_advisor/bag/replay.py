"""Offline replay: a bag's inputs through the advisor core, without DDS.

Inputs (``air_data``, ``engine_state``) are fed in log-time order. At the log time of every
recorded ``advisor/speed`` message the core computes, with the objective and schedule that
advisory states, and the result is compared with what was recorded, field by field, within
the tolerances below. The output (JSON lines) is deterministic: the same bag gives the same
bytes.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field

from oei_advisor_msgs.msg import AirData, EngineState, SpeedAdvisory, TrimAdvisory, TurnAdvisory
from rclpy.serialization import deserialize_message

from oei_advisor.advisor.core import Advisor, AdvisorConfig
from oei_advisor.bag.reader import Bag
from oei_advisor.nodes.conversions import (
    advisories_to_msgs,
    air_data_from_msg,
    engine_state_from_msg,
    stamp_to_s,
)
from oei_advisor.perf.cruise import Objective, Schedule

# (field, absolute tolerance, relative tolerance); NaN must match NaN
SPEED_TOLERANCES = (
    ("status.validity", 0, 0), ("objective", 0, 0), ("operative_engine_count", 0, 0),
    ("target_mach", 2e-3, 0), ("best_range_mach", 2e-3, 0), ("best_endurance_mach", 2e-3, 0),
    ("best_range_range_m", 0, 5e-3), ("best_endurance_endurance_s", 0, 5e-3),
    ("stall_tas_mps", 0.5, 0), ("vmca_tas_mps", 0.5, 0), ("ceiling_pressure_altitude_m", 30, 0),
    ("altitude_holdable", 0, 0),
)
PERF_FACTOR_TOLERANCE = 0.02
# the estimate is compared over the last advisories of the bag, once the recorded factor has
# settled: it integrates the input history, and in transients (after a failure, while the
# speed changes) the node, which drops input samples while it computes, and the replay, which
# sees them all, take different paths to the same value
PERF_FACTOR_STEADY_ADVISORIES = 10
PERF_FACTOR_STEADY_SPREAD = 0.01
TRIM_TOLERANCES = (("present.rudder_rad", 2e-3, 0), ("present.aileron_rad", 3e-3, 0),
                   ("advised.rudder_rad", 2e-3, 0), ("advised.bank_rad", 2e-3, 0))
TURN_TOLERANCES = (("preferred_side", 0, 0),)


def _get(msg: object, path: str) -> float:
    for part in path.split("."):
        msg = getattr(msg, part)
    return float(msg)  # type: ignore[arg-type]


def _close(a: float, b: float, abs_tol: float, rel_tol: float) -> bool:
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return math.isclose(a, b, abs_tol=abs_tol, rel_tol=rel_tol) or a == b


@dataclass
class Difference:
    log_time_s: float
    topic: str
    field: str
    recorded: float
    replayed: float

    def __str__(self) -> str:
        return (f"t={self.log_time_s:.2f} s {self.topic}.{self.field}: recorded "
                f"{self.recorded:.6g}, replayed {self.replayed:.6g}")


@dataclass
class ReplayResult:
    compared: int = 0
    skipped: int = 0          # advisories made from inputs the recording does not hold
    perf_factor_checked: bool = False
    differences: list[Difference] = field(default_factory=list)
    lines: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return self.compared > 0 and not self.differences


def _line(t_ns: int, speed: SpeedAdvisory, trim: TrimAdvisory, turn: TurnAdvisory,
          estimated_perf_factor: float) -> str:
    def r(x: float) -> float | None:
        return None if not math.isfinite(x) else float(f"{x:.9g}")
    return json.dumps({
        "log_time_ns": t_ns, "validity": speed.status.validity, "reason": speed.status.reason,
        "target_mach": r(speed.target_mach), "best_range_mach": r(speed.best_range_mach),
        "best_endurance_mach": r(speed.best_endurance_mach),
        "best_range_range_m": r(speed.best_range_range_m),
        "best_endurance_endurance_s": r(speed.best_endurance_endurance_s),
        "vmca_tas_mps": r(speed.vmca_tas_mps), "ceiling_m": r(speed.ceiling_pressure_altitude_m),
        "perf_factor_used": r(speed.perf_factor),
        "perf_factor_estimated": r(estimated_perf_factor), "rudder_rad": r(trim.present.rudder_rad),
        "aileron_rad": r(trim.present.aileron_rad), "preferred_side": turn.preferred_side,
    }, sort_keys=True)


def replay(bag: Bag, config: AdvisorConfig | None = None, variant: str = "corrected",
           namespace: str = "") -> ReplayResult:
    """Re-run the advisor core on the bag's inputs at the moments the node computed.

    Inputs are fed in the order of their header stamps, each advisory is recomputed after
    every input stamped at or before the advisory's own stamp (the inputs it used), at the
    node's ``computed_at`` time: the recorder's receive order and lag do not matter.
    """
    advisor = Advisor(config or AdvisorConfig(), variant=variant)
    ns = namespace.rstrip("/")
    speed_topic, trim_topic, turn_topic = (f"{ns}/advisor/speed", f"{ns}/advisor/trim",
                                           f"{ns}/advisor/turn")
    inputs = []
    for m in bag.messages:
        if m.topic == f"{ns}/air_data":
            a = air_data_from_msg(deserialize_message(m.data, AirData))
            inputs.append((a.stamp_s, 0, m.log_time_ns, a))
        elif m.topic == f"{ns}/engine_state":
            e = engine_state_from_msg(deserialize_message(m.data, EngineState))
            inputs.append((e.stamp_s, 1, m.log_time_ns, e))
    inputs.sort(key=lambda x: (x[0], x[1], x[2]))
    # trim and turn advisories are published with the speed one, with the same stamp; the
    # k-th of a stamp pairs with the k-th speed advisory of that stamp
    trims: dict[int, list[TrimAdvisory]] = {}
    for m in bag.topic_messages(trim_topic):
        t = deserialize_message(m.data, TrimAdvisory)
        trims.setdefault(round(stamp_to_s(t.header.stamp) * 1e6), []).append(t)
    turns: dict[int, list[TurnAdvisory]] = {}
    for m in bag.topic_messages(turn_topic):
        t = deserialize_message(m.data, TurnAdvisory)
        turns.setdefault(round(stamp_to_s(t.header.stamp) * 1e6), []).append(t)
    seen: dict[int, int] = {}
    speeds = [deserialize_message(m.data, SpeedAdvisory) for m in bag.topic_messages(speed_topic)]
    speeds.sort(key=lambda r: stamp_to_s(r.computed_at))
    result = ReplayResult()
    history: list[float] = []
    replayed_history: list[tuple[float, float, float]] = []
    fed = 0
    first_input_s = inputs[0][0] if inputs else float("inf")
    for rec in speeds:
        stamp = stamp_to_s(rec.header.stamp)
        now = stamp_to_s(rec.computed_at)
        while fed < len(inputs) and inputs[fed][0] <= stamp + 1e-9:
            # the node's clock at arrival is not recorded: the recorder's (its log time) stands
            # in for it where the stamp is ahead of it (a future stamp), and the stamp itself
            # otherwise (the recorder's own lag is not the node's)
            sample = inputs[fed][3]
            received_s = min(inputs[fed][2] * 1e-9, sample.stamp_s)
            if inputs[fed][1] == 0:
                advisor.update_air_data(sample, received_s=received_s)
            else:
                advisor.update_engine_state(sample, received_s=received_s)
            fed += 1
        history.append(rec.perf_factor)
        if (stamp < first_input_s - 1e-9 and rec.status.validity != 2) or \
                "waiting for" in rec.status.reason or "/clock" in rec.status.reason:
            result.skipped += 1          # made from inputs (or a clock) the recording lacks
            continue
        advisor.reconfigure(objective=Objective(rec.objective), schedule=Schedule(rec.schedule))
        # The perf factor integrates the whole input history, which the recorder and the node
        # see in slightly different orders; it is checked on its own (±0.02), and the physics
        # is checked with the factor the node used.
        estimated = advisor.perf.factor
        out = advisor.compute(now, perf_factor_override=rec.perf_factor)
        speed, trim, turn = advisories_to_msgs(out)
        t_ns = round(now * 1e9)
        result.lines.append(_line(t_ns, speed, trim, turn, estimated))
        result.compared += 1
        replayed_history.append((now, rec.perf_factor, estimated))
        key = round(stamp * 1e6)
        k = seen.get(key, 0)
        seen[key] = k + 1
        checks = [(speed_topic, rec, speed, SPEED_TOLERANCES)]
        rec_trim = trims.get(key, [])[k:k + 1]
        rec_turn = turns.get(key, [])[k:k + 1]
        # a latched snapshot taken as the recorder joined can hold the speed advisory of one
        # cycle and the trim/turn of the next: only pair advisories of the same validity
        valid = rec.status.validity != 2
        if rec_trim and valid and rec_trim[0].status.validity != 2:
            checks.append((trim_topic, rec_trim[0], trim, TRIM_TOLERANCES))
        if rec_turn and valid and rec_turn[0].status.validity != 2:
            checks.append((turn_topic, rec_turn[0], turn, TURN_TOLERANCES))
        for topic, a, b, tolerances in checks:
            for name, abs_tol, rel_tol in tolerances:
                va, vb = _get(a, name), _get(b, name)
                if not _close(va, vb, abs_tol, rel_tol):
                    result.differences.append(Difference(now, topic, name, va, vb))
    # the estimated perf factor: over the last advisories, when the recorded one had settled
    tail = replayed_history[-PERF_FACTOR_STEADY_ADVISORIES:]
    if len(tail) == PERF_FACTOR_STEADY_ADVISORIES:
        spread = max(t[1] for t in tail) - min(t[1] for t in tail)
        if spread < PERF_FACTOR_STEADY_SPREAD:
            result.perf_factor_checked = True
            for now, recorded_factor, estimated in tail:
                if not _close(recorded_factor, estimated, PERF_FACTOR_TOLERANCE, 0):
                    result.differences.append(Difference(
                        now, speed_topic, "perf_factor (estimated)", recorded_factor, estimated))
    return result
