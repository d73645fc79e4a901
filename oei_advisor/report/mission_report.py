"""What a flown mission shows, read back from its bag: advised vs flown speeds, predicted vs
achieved endurance and specific range, advised vs used rudder and aileron, the turn side, and
how fast the advisor saw the engine go. Plots (PNG) and one Markdown page embedding them."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from oei_advisor.aircraft.loader import load_aircraft
from oei_advisor.bag.completeness import completeness
from oei_advisor.enums import Objective, Validity
from oei_advisor.perf.turning import tighter_margin
from oei_advisor.report.diversion_leg import DiversionLeg, diversion_leg
from oei_advisor.report.steady_flight import (
    SETTLE_BAND_MPS,
    SETTLE_MIN_S,
    TURN_BANK_RAD,
    settled_from,
)
from oei_advisor.timebase import stamp_to_s
from oei_advisor.units import FT_TO_M, KT_TO_MPS, NM_TO_M

KT = KT_TO_MPS
SIDE_NAMES = {0: "LEFT", 1: "RIGHT", 2: "EITHER", 3: "NONE"}
INVALID = Validity.INVALID.value


ALTITUDE_TOLERANCE_M = 40.0 * FT_TO_M      # the README's claim: held within 40 ft when steady
# the steady part of a turn: |bank| within this of the turn's median |bank| (rolling in and
# out excluded: the peaks of rudder and aileron come from there)
STEADY_TURN_BANK_RAD = math.radians(1.5)


@dataclass
class Window:
    """One leg, compared over its settled part only."""

    name: str
    start_s: float
    end_s: float
    settled_from_s: float = float("nan")     # NaN: the speed never settled in the leg
    end_tas_mps: float = float("nan")        # the flown speed at the leg's end
    end_acceleration_mps2: float = float("nan")   # over the leg's last 30 s
    advised_tas_mps: float = float("nan")
    flown_tas_mps: float = float("nan")
    target_altitude_m: float = float("nan")
    mean_altitude_m: float = float("nan")
    max_altitude_error_m: float = float("nan")
    predicted_burn_kg: float = float("nan")      # the advisories' fuel flow (x perf factor)
    model_burn_kg: float = float("nan")          # the same without the perf factor
    measured_burn_kg: float = float("nan")       # fuel on board at the start less at the end
    predicted_sr_mpkg: float = float("nan")
    achieved_sr_mpkg: float = float("nan")
    advised_rudder_rad: float = float("nan")
    used_rudder_rad: float = float("nan")
    advised_aileron_rad: float = float("nan")
    used_aileron_rad: float = float("nan")

    @property
    def settled(self) -> bool:
        return math.isfinite(self.settled_from_s)

    @property
    def speed_error_kt(self) -> float:
        return (self.flown_tas_mps - self.advised_tas_mps) / KT


@dataclass
class TurnRecord:
    side: str
    start_s: float
    end_s: float
    steady_s: float                  # time spent at the steady bank
    bank_rad: float                  # mean |bank| in the steady part
    mean_rudder_rad: float           # steady part (the verdict's figures)
    mean_aileron_rad: float
    max_rudder_rad: float            # whole turn, rolling in and out included
    max_aileron_rad: float
    altitude_change_m: float


@dataclass
class MissionSummary:
    duration_s: float
    clock: str = "scenario"          # what the times are measured on
    failure_s: float = float("nan")
    detection_delay_s: float = float("nan")       # input time: failure sample -> advisory inputs
    detection_publish_lag_s: float = float("nan") # that advisory's computed_at - its inputs
    range_switch_s: float = float("nan")
    perf_factor_range_leg_change: float = float("nan")   # largest |change| after the switch
    advised_turn_side: str = ""
    advised_turn_reason: str = ""
    advised_turn_criteria: str = ""   # the turn per side, from that advisory
    advised_turn_rudder_rad: dict[str, float] = field(default_factory=dict)   # per side
    advised_turn_margin: dict[str, float] = field(default_factory=dict)   # fraction, per side
    windows: list[Window] = field(default_factory=list)
    turns: list[TurnRecord] = field(default_factory=list)
    turn_verdict: str = ""
    perf_factor_final: float = float("nan")
    invalid_advisories: int = 0       # speed advisories INVALID after the first usable one
    invalid_at_start: int = 0         # ... before it (the advisor waiting for its first inputs)
    invalid_at_start_reason: str = ""
    input_completeness: str = ""      # what the recording lost, in words
    diversion_last: Any = None        # the last diversion with options (None: none recorded)
    diversion_leg: DiversionLeg | None = None     # the leg flown after a divert (None: none)
    track_latlon: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    recorder_lost: int = -1           # input samples the recorder counted lost (-1: not known)
    # time series for the plots (seconds on the summary's clock)
    series: dict[str, np.ndarray] = field(default_factory=dict)


def _mean(values: list[float]) -> float:
    vals = [v for v in values if math.isfinite(v)]
    return float(np.mean(vals)) if vals else float("nan")


@dataclass(frozen=True)
class MissionData:
    """A mission's messages by topic (decoded, in log-time order): air_data, engine_state,
    sim/control_surfaces, the three advisories and, when the bag has it, the sim's scenario
    origin (a header stamped with the scenario's t = 0). Anything with the messages' fields
    will do: this module imports no ROS."""

    air: list[Any]
    eng: list[Any]
    ctl: list[Any]
    spd: list[Any]
    trim: list[Any]
    turn: list[Any]
    origin: list[Any] = field(default_factory=list)
    diversion: list[Any] = field(default_factory=list)
    position: list[Any] = field(default_factory=list)
    diversion_start: list[Any] = field(default_factory=list)    # headers: when, and to where


def analyse_mission(data: MissionData, bag_path: str | Path = "",
                    endurance_window_s: tuple[float, float] | None = None,
                    bag_damaged: bool = False) -> MissionSummary:
    """What the mission's bag says, in named steps. Times are on the scenario's clock when the
    bag holds its origin (``/sim/scenario_origin``), else from the first air_data sample.
    ``bag_damaged``: the data is a damaged bag's readable part (the inputs are not called
    complete)."""
    if not data.air or not data.eng:
        raise ValueError(f"{bag_path}: no air_data / engine_state to analyse")
    first = stamp_to_s(data.air[0].header.stamp)
    if data.origin:
        clock, name = _Clock(stamp_to_s(data.origin[-1].stamp)), "scenario"
    else:
        clock, name = _Clock(first), "first sample (the bag has no scenario origin)"
    t_air = np.array([clock(a) for a in data.air])
    summary = MissionSummary(duration_s=float(t_air[-1]), clock=name)
    inputs = completeness(bag_path, "/air_data", t_air + clock.t0, bag_damaged)
    summary.input_completeness = inputs.describe()
    summary.recorder_lost = inputs.recorder_lost
    _failure_and_detection(summary, data, clock)
    _range_switch(summary, data, clock)
    _advisory_figures(summary, data)
    roll = np.array([a.roll_rad for a in data.air])
    turning = np.abs(roll) > TURN_BANK_RAD
    first_turn = float(t_air[np.argmax(turning)]) if turning.any() else summary.duration_s
    summary.diversion_leg = diversion_leg(data.air, data.eng, data.position, data.diversion,
                                          data.diversion_start, clock.t0)
    divert_s = summary.diversion_leg.divert_s if summary.diversion_leg else math.inf
    summary.windows = [_window_figures(w, data, clock, t_air) for w in
                       _windows(summary, first_turn, endurance_window_s, divert_s)]
    # the turns of the mission; the divert's turn is the diversion leg's, not the turn advice's
    summary.turns = [t for t in _turns(data, clock, t_air, roll, turning) if t.start_s < divert_s]
    planned = [d for d in data.diversion if d.options]
    summary.diversion_last = planned[-1] if planned else None
    summary.track_latlon = np.array([[p.latitude, p.longitude] for p in data.position
                                     if math.isfinite(p.latitude)]).reshape(-1, 2)
    _turn_criteria(summary, data, clock)
    summary.turn_verdict = turn_verdict(summary, control_limits())
    summary.series = _series(data, clock, t_air, roll)
    return summary


class _Clock:
    """Seconds of a message's header stamp from the clock's origin."""

    def __init__(self, t0: float) -> None:
        self.t0 = t0

    def __call__(self, m: Any) -> float:
        return stamp_to_s(m.header.stamp) - self.t0


def _failure_and_detection(summary: MissionSummary, data: MissionData, ts: _Clock) -> None:
    """The first sample with an engine down, and the first usable (not INVALID) one-engine
    advisory made from inputs at or after it: timed on the inputs' clock, with the node's
    publication lag apart."""
    down = next((e for e in data.eng if any(not s.running for s in e.engines)), None)
    if down is None:
        return
    summary.failure_s = ts(down)
    seen = next((s for s in data.spd if s.operative_engine_count == 1 and
                 s.status.validity != INVALID and ts(s) >= summary.failure_s - 1e-6), None)
    if seen is not None:
        summary.detection_delay_s = ts(seen) - summary.failure_s
        summary.detection_publish_lag_s = stamp_to_s(seen.computed_at) - \
            stamp_to_s(seen.header.stamp)


def _range_switch(summary: MissionSummary, data: MissionData, ts: _Clock) -> None:
    """When the objective became range (one engine out), and how far the perf factor moved
    after it."""
    switch = next((s for s in data.spd if s.objective == Objective.RANGE.value and
                   s.operative_engine_count == 1 and s.status.validity != INVALID), None)
    if switch is None:
        return
    summary.range_switch_s = ts(switch)
    leg = [s.perf_factor for s in data.spd
           if ts(s) >= ts(switch) and s.objective == Objective.RANGE.value]
    summary.perf_factor_range_leg_change = max(abs(f - switch.perf_factor) for f in leg)


def _advisory_figures(summary: MissionSummary, data: MissionData) -> None:
    usable = [t for t in data.turn if t.status.validity != INVALID and t.preferred_side in (0, 1)]
    sides = [SIDE_NAMES[t.preferred_side] for t in usable]
    if sides:
        summary.advised_turn_side = max(set(sides), key=sides.count)
        summary.advised_turn_reason = next(
            t.reason for t in reversed(usable)
            if SIDE_NAMES[t.preferred_side] == summary.advised_turn_side)
    first = next((i for i, s in enumerate(data.spd) if s.status.validity != INVALID),
                 len(data.spd))
    summary.invalid_at_start = first
    summary.invalid_at_start_reason = data.spd[first - 1].status.reason if first else ""
    summary.invalid_advisories = sum(1 for s in data.spd[first:] if s.status.validity == INVALID)
    summary.perf_factor_final = data.spd[-1].perf_factor if data.spd else float("nan")


def _turn_criteria(summary: MissionSummary, data: MissionData, ts: _Clock) -> None:
    """Each side's steady turn from the turn advisory in force when the first turn began (the
    speed then is the turns' speed)."""
    usable = [t for t in data.turn if t.status.validity != INVALID and t.preferred_side in (0, 1)]
    if not usable:
        return
    start = summary.turns[0].start_s if summary.turns else math.inf
    before = [t for t in usable if ts(t) <= start]
    last = before[-1] if before else usable[-1]
    summary.advised_turn_criteria = "; ".join(
        f"{name}: {math.degrees(abs(m.bank_rad)):.0f}° turn rudder "
        f"{math.degrees(abs(m.rudder_rad)):.1f}°, aileron {math.degrees(abs(m.aileron_rad)):.1f}°,"
        f" margin {100 * m.margin_fraction:.0f} %, slowest {m.turn_min_tas_mps / KT:.0f} kt "
        f"({m.turn_limit or '—'}); banked straight-flight Vmca {m.banked_vmca_tas_mps / KT:.0f} kt"
        for name, m in (("left", last.left), ("right", last.right)))
    summary.advised_turn_rudder_rad = {"LEFT": abs(last.left.rudder_rad),
                                       "RIGHT": abs(last.right.rudder_rad)}
    summary.advised_turn_margin = {"LEFT": last.left.margin_fraction,
                                   "RIGHT": last.right.margin_fraction}


def _windows(summary: MissionSummary, first_turn: float,
             endurance_window_s: tuple[float, float] | None, divert_s: float = math.inf
             ) -> list[Window]:
    """The endurance leg (the failure to before the first turn or the switch to range) and
    the range leg (the switch to the end, or to a divert); each is compared over its settled
    part."""
    if endurance_window_s is None and math.isfinite(summary.failure_s):
        end = min(first_turn, summary.range_switch_s) if math.isfinite(
            summary.range_switch_s) else first_turn
        endurance_window_s = (summary.failure_s, end - 5.0)
    windows = []
    if endurance_window_s and endurance_window_s[1] > endurance_window_s[0]:
        windows.append(Window("endurance leg", *endurance_window_s))
    if math.isfinite(summary.range_switch_s):
        windows.append(Window("range leg", summary.range_switch_s,
                              min(summary.duration_s, divert_s)))
    return windows


def _held_altitude_m(data: MissionData, ts: _Clock) -> float:
    """The altitude the flight was holding: the median over the samples before the first
    engine went out (the scenario's cruise altitude as the autopilot holds it), or over all."""
    down = next((ts(e) for e in data.eng if any(not s.running for s in e.engines)), math.inf)
    before = [a.pressure_altitude_m for a in data.air if ts(a) < down] or \
        [a.pressure_altitude_m for a in data.air]
    return float(np.median(before))


def _window_figures(w: Window, data: MissionData, ts: _Clock, t_air: np.ndarray) -> Window:
    """Flown against advised over the leg's settled part: speed, altitude, fuel burnt,
    specific range, controls."""
    in_leg = (t_air >= w.start_s) & (t_air <= w.end_s)
    t_leg = t_air[in_leg]
    if t_leg.size < 2:
        return w
    tas_leg = np.array([a.true_airspeed_mps for a, k in zip(data.air, in_leg, strict=True)
                        if k])
    w.end_tas_mps = float(tas_leg[-1])
    last = t_leg >= t_leg[-1] - 30.0
    if last.sum() >= 2:
        w.end_acceleration_mps2 = float(np.polyfit(t_leg[last], tas_leg[last], 1)[0])
    alt_leg = np.array([a.pressure_altitude_m for a, k in zip(data.air, in_leg, strict=True)
                        if k])
    w.settled_from_s = settled_from(t_leg, tas_leg, alt_leg)
    w.target_altitude_m = _held_altitude_m(data, ts)
    if not w.settled:
        return w
    t0, t1 = w.settled_from_s, w.end_s
    inside = lambda m: t0 <= ts(m) <= t1  # noqa: E731
    a_w = [a for a in data.air if inside(a)]
    e_w = [e for e in data.eng if inside(e)]
    s_w = [s for s in data.spd if inside(s) and s.status.validity != INVALID]
    t_w = [t for t in data.trim if inside(t) and t.status.validity != INVALID]
    c_w = [c for c in data.ctl if inside(c)]
    w.flown_tas_mps = _mean([a.true_airspeed_mps for a in a_w])
    w.advised_tas_mps = _mean([s.target_tas_mps for s in s_w])
    alt = np.array([a.pressure_altitude_m for a in a_w])
    w.mean_altitude_m = float(alt.mean())
    w.max_altitude_error_m = float(np.max(np.abs(alt - w.target_altitude_m)))
    # like for like: the fuel the advisories said the leg would burn at their objective's
    # speed (their fuel flow integrated over the leg) against the fuel it did burn
    if e_w and s_w:
        w.measured_burn_kg = e_w[0].fuel_mass_kg - e_w[-1].fuel_mass_kg
        endurance = Objective.ENDURANCE.value
        flow = np.array([s.best_endurance_fuel_flow_kgps if s.objective == endurance
                         else s.best_range_fuel_flow_kgps for s in s_w])
        factor = np.array([s.perf_factor for s in s_w])
        t_s = np.array([ts(s) for s in s_w])
        edges = np.concatenate(([ts(e_w[0])], 0.5 * (t_s[1:] + t_s[:-1]), [ts(e_w[-1])]))
        dt = np.diff(edges)
        w.predicted_burn_kg = float(np.sum(flow * dt))
        w.model_burn_kg = float(np.sum(flow / factor * dt))
        w.predicted_sr_mpkg = _mean([s.best_endurance_specific_range_mpkg
                                     if s.objective == endurance
                                     else s.best_range_specific_range_mpkg for s in s_w])
        span = ts(e_w[-1]) - ts(e_w[0])
        if w.measured_burn_kg > 0:
            w.achieved_sr_mpkg = w.flown_tas_mps * span / w.measured_burn_kg
    w.advised_rudder_rad = _mean([t.present.rudder_rad for t in t_w])
    w.advised_aileron_rad = _mean([t.present.aileron_rad for t in t_w])
    w.used_rudder_rad = _mean([c.rudder_rad for c in c_w])
    w.used_aileron_rad = _mean([c.aileron_rad for c in c_w])
    return w


def _turns(data: MissionData, ts: _Clock, t_air: np.ndarray, roll: np.ndarray,
           turning: np.ndarray) -> list[TurnRecord]:
    """Each turn as flown (|bank| > 10°): its side, the steady part's mean controls (at the
    turn's own bank), the peaks over the whole turn, the altitude change."""
    edges = np.flatnonzero(np.diff(turning.astype(int)))
    records = []
    t_ctl = np.array([ts(c) for c in data.ctl])
    rudder = np.array([c.rudder_rad for c in data.ctl])
    aileron = np.array([c.aileron_rad for c in data.ctl])
    for i0 in [i + 1 for i in edges if turning[i + 1]]:
        i1 = i0 + int(np.argmax(~turning[i0:])) if (~turning[i0:]).any() else len(data.air) - 1
        seg = slice(i0, i1)
        bank = np.abs(roll[seg])
        steady = np.abs(bank - np.median(bank)) <= STEADY_TURN_BANK_RAD
        t_steady = t_air[seg][steady]
        in_turn = (t_ctl >= t_air[i0]) & (t_ctl <= t_air[i1])
        in_steady = np.zeros_like(in_turn)
        if t_steady.size:
            # the control samples nearest in time to a steady air-data sample
            near = np.searchsorted(t_steady, t_ctl).clip(0, t_steady.size - 1)
            in_steady = in_turn & (np.abs(t_steady[near] - t_ctl) <= 0.06)
        side = "LEFT" if roll[seg].mean() < 0 else "RIGHT"
        mean_or_nan = lambda x, k: float(np.mean(x[k])) if k.any() else float("nan")  # noqa
        records.append(TurnRecord(
            side, float(t_air[i0]), float(t_air[i1]),
            float(steady.sum() * np.median(np.diff(t_air))) if t_air.size > 1 else 0.0,
            float(bank[steady].mean()) if steady.any() else float("nan"),
            mean_or_nan(rudder, in_steady), mean_or_nan(aileron, in_steady),
            float(np.max(np.abs(rudder[in_turn]))) if in_turn.any() else float("nan"),
            float(np.max(np.abs(aileron[in_turn]))) if in_turn.any() else float("nan"),
            data.air[i1].pressure_altitude_m - data.air[i0].pressure_altitude_m))
    return records


def control_limits() -> tuple[float, float]:
    """(rudder, aileron) limits of the aircraft file, rad: what a flown margin is out of."""
    lim = load_aircraft().limits
    return lim.rudder_rad, lim.aileron_rad


def flown_margin(turn: TurnRecord, rudder_limit_rad: float, aileron_limit_rad: float) -> float:
    """The margin a flown turn left on its tighter control, as the advisory states its own:
    min(1 - |rudder|/limit, 1 - |aileron|/limit), steady-turn means."""
    return tighter_margin(turn.mean_rudder_rad, turn.mean_aileron_rad, rudder_limit_rad,
                          aileron_limit_rad)


def turn_verdict(summary: MissionSummary, limits: tuple[float, float]) -> str:
    """The advised side beside the side whose steady turn left the larger control margin (the
    criterion the advice is decided on), with the advisory's own figures."""
    by_side = {t.side: t for t in summary.turns}
    if "LEFT" not in by_side or "RIGHT" not in by_side:
        return ""
    left, right = by_side["LEFT"], by_side["RIGHT"]
    if not all(math.isfinite(x) for x in (left.mean_rudder_rad, right.mean_rudder_rad,
                                          left.mean_aileron_rad, right.mean_aileron_rad)):
        return f"advised {summary.advised_turn_side or '?'}; no steady part in the turns"
    flown = {side: flown_margin(t, *limits) for side, t in by_side.items()}
    wider = "LEFT" if flown["LEFT"] > flown["RIGHT"] else "RIGHT"
    other = "RIGHT" if wider == "LEFT" else "LEFT"
    advised = summary.advised_turn_side or "?"
    figures = (f"in the steady turns the {wider} turn left the larger margin "
               f"({100 * flown[wider]:.1f} % vs {100 * flown[other]:.1f} %; rudder "
               f"{math.degrees(abs(by_side[wider].mean_rudder_rad)):.2f}° vs "
               f"{math.degrees(abs(by_side[other].mean_rudder_rad)):.2f}°)")
    predicted = summary.advised_turn_margin
    if predicted:
        figures += (f"; the advisory's: {100 * predicted['LEFT']:.1f} % left, "
                    f"{100 * predicted['RIGHT']:.1f} % right")
    if wider == advised:
        return f"advised {advised} (the larger control margin); {figures}: AGREE"
    return f"advised {advised} (the larger control margin); {figures}: DISAGREE"


def _series(data: MissionData, ts: _Clock, t_air: np.ndarray, roll: np.ndarray
            ) -> dict[str, np.ndarray]:
    """The time series for the plots (seconds on the summary's clock)."""
    spd, trim, ctl = data.spd, data.trim, data.ctl
    return {
        "t_s": t_air,
        "altitude_m": np.array([a.pressure_altitude_m for a in data.air]),
        "tas_mps": np.array([a.true_airspeed_mps for a in data.air]),
        "roll_rad": roll,
        "adv_t_s": np.array([ts(s) for s in spd]),
        "target_tas_mps": np.array([s.target_tas_mps for s in spd]),
        "best_endurance_tas_mps": np.array([s.best_endurance_tas_mps for s in spd]),
        "best_range_tas_mps": np.array([s.best_range_tas_mps for s in spd]),
        "perf_factor": np.array([s.perf_factor for s in spd]),
        "trim_t_s": np.array([ts(t) for t in trim]),
        "advised_rudder_rad": np.array([t.present.rudder_rad for t in trim]),
        "advised_aileron_rad": np.array([t.present.aileron_rad for t in trim]),
        "ctl_t_s": np.array([ts(c) for c in ctl]),
        "used_rudder_rad": np.array([c.rudder_rad for c in ctl]),
        "used_aileron_rad": np.array([c.aileron_rad for c in ctl]),
    }


def _events(s: MissionSummary) -> list[tuple[float, str]]:
    """What the plots mark: the failure, each turn, the switch to range."""
    out = [(s.failure_s, "engine out")] if math.isfinite(s.failure_s) else []
    out += [(t.start_s, f"{t.side.lower()} turn") for t in s.turns]
    if math.isfinite(s.range_switch_s):
        out.append((s.range_switch_s, "objective: range"))
    if s.diversion_leg is not None:
        out.append((s.diversion_leg.divert_s, f"divert: {s.diversion_leg.icao}"))
    return out


def summary_rows(s: MissionSummary) -> list[tuple[str, str]]:
    rows = [("mission length", f"{s.duration_s:.0f} s sim time"),
            ("times measured on", f"the {s.clock} clock"),
            ("engine shut down at", f"{s.failure_s:.1f} s"),
            ("advisor saw it after", f"{s.detection_delay_s:.2f} s of input time (published "
                                     f"{s.detection_publish_lag_s:.2f} s later)"),
            ("objective switched to range at", f"{s.range_switch_s:.1f} s"
             if math.isfinite(s.range_switch_s) else "not in the recording"),
            ("inputs recorded", s.input_completeness),
            ("advised turn side", s.advised_turn_side or "—"),
            ("turn advice per side", s.advised_turn_criteria or "—"),
            ("perf factor at the end", f"{s.perf_factor_final:.3f}"),
            ("invalid advisories", _invalid_text(s))]
    for w in s.windows:
        p = w.name
        if not w.settled:
            rows.append((f"{p}: not compared",
                         f"the speed never settled ({SETTLE_BAND_MPS / KT * 2:.0f} kt band, "
                         f"{SETTLE_MIN_S:.0f} s): {w.end_tas_mps / KT:.0f} kt at its end, "
                         f"changing {w.end_acceleration_mps2:+.3f} m/s² "
                         f"(from {w.start_s:.0f} s to {w.end_s:.0f} s)"))
            continue
        rows += [
            (f"{p}: compared from", f"{w.settled_from_s:.0f} s (speed settled) to "
                                    f"{w.end_s:.0f} s"),
            (f"{p}: advised / flown TAS",
             f"{w.advised_tas_mps / KT:.0f} / {w.flown_tas_mps / KT:.0f} kt "
             f"({w.speed_error_kt:+.1f} kt)"),
            (f"{p}: altitude",
             f"{w.mean_altitude_m / FT_TO_M:,.0f} ft mean, within "
             f"{w.max_altitude_error_m / FT_TO_M:.0f} ft of {w.target_altitude_m / FT_TO_M:,.0f}"
             f" ft"),
            (f"{p}: predicted / measured burn",
             f"{w.predicted_burn_kg:.0f} / {w.measured_burn_kg:.0f} kg "
             f"({_pct(w.predicted_burn_kg, w.measured_burn_kg)}; model alone "
             f"{w.model_burn_kg:.0f} kg, {_pct(w.model_burn_kg, w.measured_burn_kg)})"),
            (f"{p}: predicted / achieved specific range",
             f"{w.predicted_sr_mpkg / NM_TO_M:.4f} / {w.achieved_sr_mpkg / NM_TO_M:.4f} nm/kg"),
            (f"{p}: rudder advised / used",
             f"{math.degrees(w.advised_rudder_rad):+.2f}° / "
             f"{math.degrees(w.used_rudder_rad):+.2f}°"),
            (f"{p}: aileron advised / used",
             f"{math.degrees(w.advised_aileron_rad):+.2f}° / "
             f"{math.degrees(w.used_aileron_rad):+.2f}°")]
    for t in s.turns:
        rows.append((f"{t.side.lower()} turn at {t.start_s:.0f} s",
                     f"steady {t.steady_s:.0f} s at {math.degrees(t.bank_rad):.1f}° bank: mean "
                     f"rudder {math.degrees(abs(t.mean_rudder_rad)):.2f}°, aileron "
                     f"{math.degrees(abs(t.mean_aileron_rad)):.2f}° (peaks rolling in/out "
                     f"{math.degrees(t.max_rudder_rad):.1f}° / "
                     f"{math.degrees(t.max_aileron_rad):.1f}°); altitude "
                     f"{t.altitude_change_m / FT_TO_M:+.0f} ft"))
    if s.turn_verdict:
        rows.append(("turn-side verdict", s.turn_verdict))
    if s.diversion_leg is not None:
        rows.append((f"diversion leg to {s.diversion_leg.icao}", s.diversion_leg.verdict()))
    return rows


def _invalid_text(s: MissionSummary) -> str:
    """The INVALID speed advisories once the advice had begun, and apart those before it."""
    text = f"{s.invalid_advisories} after the first usable one"
    if s.invalid_at_start:
        text += (f" ({s.invalid_at_start} before it, the last: "
                 f"{s.invalid_at_start_reason or 'no reason given'})")
    return text


def _pct(a: float, b: float) -> str:
    return f"{100 * (a / b - 1):+.1f} %" if b and math.isfinite(a / b) else "—"


def write_report(s: MissionSummary, out_dir: str | Path, title: str = "OEI demo mission"
                 ) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    d = s.series
    clock = f"time on the {s.clock} clock (s)"

    def mark(ax: Any, labels: bool) -> None:
        for t, what in _events(s):
            ax.axvline(t, color="grey", lw=0.8, ls="--")
            if labels:
                ax.annotate(what, (t, 1.0), xycoords=("data", "axes fraction"), rotation=90,
                            va="top", ha="right", fontsize=7, color="grey")

    figs = []
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    a1.plot(d["t_s"], d["altitude_m"] / FT_TO_M)
    a1.set(ylabel="pressure altitude (ft)", title="altitude")
    mark(a1, True)
    a2.plot(d["t_s"], d["tas_mps"] / KT, label="flown TAS")
    a2.plot(d["adv_t_s"], d["target_tas_mps"] / KT, label="advised target TAS")
    a2.plot(d["adv_t_s"], d["best_endurance_tas_mps"] / KT, ":", label="best-endurance TAS")
    a2.plot(d["adv_t_s"], d["best_range_tas_mps"] / KT, ":", label="best-range TAS")
    a2.set(xlabel=clock, ylabel="true airspeed (kt)", title="TAS: flown vs advised")
    mark(a2, False)
    a2.legend(fontsize=8)
    fig.tight_layout()
    figs.append(("speed.png", fig))
    fig, (a1, a2, a3) = plt.subplots(3, 1, figsize=(10, 8), sharex=True)
    a1.plot(d["ctl_t_s"], np.degrees(d["used_rudder_rad"]), label="rudder used (JSBSim)")
    a1.plot(d["trim_t_s"], np.degrees(d["advised_rudder_rad"]), label="rudder advised")
    a1.plot(d["ctl_t_s"], np.degrees(d["used_aileron_rad"]), label="aileron used")
    a1.plot(d["trim_t_s"], np.degrees(d["advised_aileron_rad"]), label="aileron advised")
    a1.set(ylabel="deflection (deg)", title="controls: advised (straight-flight trim) vs used")
    a1.legend(fontsize=8)
    mark(a1, True)
    a2.plot(d["t_s"], np.degrees(d["roll_rad"]))
    a2.set(ylabel="bank (deg, + right)", title="bank")
    mark(a2, False)
    a3.plot(d["adv_t_s"], d["perf_factor"])
    a3.set(xlabel=clock, ylabel="perf factor (measured / model)", title="perf factor")
    mark(a3, False)
    fig.tight_layout()
    figs.append(("controls.png", fig))
    for name, fig in figs:
        fig.savefig(out / name, dpi=100)
        plt.close(fig)
    return _write_page(s, out, title)


def _write_page(s: MissionSummary, out: Path, title: str) -> Path:
    """report.md: the summary's rows, the turn's reason, the plots (the diversion's map when
    the bag holds a plan)."""
    lines = [f"# {title}", "", "| | |", "| --- | --- |"]
    lines += [f"| {k} | {v} |" for k, v in summary_rows(s)]
    if s.advised_turn_reason:
        lines += ["", f"The turn advisory's reason: {s.advised_turn_reason}"]
    lines += ["", "![speed](speed.png)", "", "![controls](controls.png)", ""]
    if s.diversion_last is not None:
        from oei_advisor.report.diversion_map import plot_diversion

        if plot_diversion(s.diversion_last, s.track_latlon, out / "diversion.png"):
            lines += ["![diversion](diversion.png)", ""]
    page = out / "report.md"
    page.write_text("\n".join(lines))
    return page
