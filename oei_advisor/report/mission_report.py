"""What a flown mission shows, read back from its bag: advised vs flown speeds, predicted vs
achieved endurance and specific range, advised vs used rudder and aileron, the turn side, and
how fast the advisor saw the engine go. Plots (PNG) and one Markdown page embedding them."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from oei_advisor.advisor.core import Validity
from oei_advisor.aircraft.loader import load_aircraft, reserve_fuel_kg
from oei_advisor.bag.completeness import completeness
from oei_advisor.perf.cruise import Objective
from oei_advisor.timebase import stamp_to_s
from oei_advisor.units import FT_TO_M, KT_TO_MPS, NM_TO_M

KT = KT_TO_MPS
SIDE_NAMES = {0: "LEFT", 1: "RIGHT", 2: "EITHER", 3: "NONE"}
INVALID = Validity.INVALID.value


@dataclass
class Window:
    name: str
    start_s: float
    end_s: float
    advised_tas_mps: float = float("nan")
    flown_tas_mps: float = float("nan")
    predicted_endurance_s: float = float("nan")
    achieved_endurance_s: float = float("nan")
    predicted_sr_mpkg: float = float("nan")
    achieved_sr_mpkg: float = float("nan")
    advised_rudder_rad: float = float("nan")
    used_rudder_rad: float = float("nan")
    advised_aileron_rad: float = float("nan")
    used_aileron_rad: float = float("nan")

    @property
    def speed_error_kt(self) -> float:
        return (self.flown_tas_mps - self.advised_tas_mps) / KT


@dataclass
class TurnRecord:
    side: str
    start_s: float
    end_s: float
    max_rudder_rad: float
    max_aileron_rad: float
    altitude_change_m: float


@dataclass
class MissionSummary:
    duration_s: float
    failure_s: float = float("nan")
    detection_delay_s: float = float("nan")       # input time: failure sample -> advisory inputs
    detection_publish_lag_s: float = float("nan") # that advisory's computed_at - its inputs
    range_switch_s: float = float("nan")
    perf_factor_range_leg_change: float = float("nan")   # largest |change| after the switch
    advised_turn_side: str = ""
    windows: list[Window] = field(default_factory=list)
    turns: list[TurnRecord] = field(default_factory=list)
    turn_verdict: str = ""
    perf_factor_final: float = float("nan")
    invalid_advisories: int = 0
    input_completeness: str = ""      # what the recording lost, in words
    # time series for the plots (sim seconds from the first input)
    series: dict[str, np.ndarray] = field(default_factory=dict)


def _mean(values: list[float]) -> float:
    vals = [v for v in values if math.isfinite(v)]
    return float(np.mean(vals)) if vals else float("nan")


@dataclass(frozen=True)
class MissionData:
    """A mission's messages by topic (decoded, in log-time order): air_data, engine_state,
    sim/control_surfaces and the three advisories. Anything with the messages' fields will do:
    this module imports no ROS."""

    air: list[Any]
    eng: list[Any]
    ctl: list[Any]
    spd: list[Any]
    trim: list[Any]
    turn: list[Any]


def analyse_mission(data: MissionData, bag_path: str | Path = "",
                    endurance_window_s: tuple[float, float] | None = None,
                    range_window_s: float = 80.0,
                    reserve_fraction: float | None = None) -> MissionSummary:
    """What the mission's bag says, in named steps. The achieved endurance is the fuel above
    the advisor's reserve (:func:`oei_advisor.aircraft.loader.reserve_fuel_kg`) over the
    measured fuel flow."""
    if not data.air or not data.eng:
        raise ValueError(f"{bag_path}: no air_data / engine_state to analyse")
    t0 = stamp_to_s(data.air[0].header.stamp)
    clock = _Clock(t0)
    t_air = np.array([clock(a) for a in data.air])
    summary = MissionSummary(duration_s=float(t_air[-1]))
    summary.input_completeness = completeness(
        bag_path, "/air_data", t_air + t0).describe()
    _failure_and_detection(summary, data, clock)
    _range_switch(summary, data, clock)
    _advisory_figures(summary, data)
    roll = np.array([a.roll_rad for a in data.air])
    turning = np.abs(roll) > math.radians(10)
    first_turn = float(t_air[np.argmax(turning)]) if turning.any() else summary.duration_s
    reserve_kg = reserve_fuel_kg(load_aircraft().mass, reserve_fraction)
    summary.windows = [_window_figures(w, data, clock, reserve_kg) for w in
                       _windows(summary, first_turn, endurance_window_s, range_window_s)]
    summary.turns = _turns(data, clock, t_air, roll, turning)
    summary.turn_verdict = _turn_verdict(summary)
    summary.series = _series(data, clock, t_air, roll)
    return summary


class _Clock:
    """Seconds of a message's header stamp from the first air_data sample."""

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
    sides = [SIDE_NAMES[t.preferred_side] for t in data.turn
             if t.status.validity != INVALID and t.preferred_side in (0, 1)]
    if sides:
        summary.advised_turn_side = max(set(sides), key=sides.count)
    summary.invalid_advisories = sum(1 for s in data.spd if s.status.validity == INVALID)
    summary.perf_factor_final = data.spd[-1].perf_factor if data.spd else float("nan")


def _windows(summary: MissionSummary, first_turn: float,
             endurance_window_s: tuple[float, float] | None, range_window_s: float
             ) -> list[Window]:
    """The settled endurance leg (70 s after the failure to before the first turn or the
    switch to range) and the final leg."""
    if endurance_window_s is None and math.isfinite(summary.failure_s):
        end = min(first_turn, summary.range_switch_s) if math.isfinite(
            summary.range_switch_s) else first_turn
        endurance_window_s = (summary.failure_s + 70.0, end - 5.0)
    windows = []
    if endurance_window_s and endurance_window_s[1] > endurance_window_s[0]:
        windows.append(Window("endurance leg", *endurance_window_s))
    windows.append(Window("final leg", summary.duration_s - range_window_s, summary.duration_s))
    return windows


def _window_figures(w: Window, data: MissionData, ts: _Clock, reserve_kg: float) -> Window:
    """Flown against advised in one window: speed, endurance, specific range, controls."""
    inside = lambda m: w.start_s <= ts(m) <= w.end_s  # noqa: E731
    a_w = [a for a in data.air if inside(a)]
    e_w = [e for e in data.eng if inside(e)]
    s_w = [s for s in data.spd if inside(s) and s.status.validity != INVALID]
    t_w = [t for t in data.trim if inside(t) and t.status.validity != INVALID]
    c_w = [c for c in data.ctl if inside(c)]
    w.flown_tas_mps = _mean([a.true_airspeed_mps for a in a_w])
    w.advised_tas_mps = _mean([s.target_tas_mps for s in s_w])
    # predicted (model x perf factor) and achieved (measured burn) at the window's end:
    # the endurance on the fuel then left above the reserve, and the specific range
    ff = _mean([sum(x.fuel_flow_kgps for x in e.engines) for e in e_w])
    usable = _mean([e.fuel_mass_kg for e in e_w[-1:]]) - reserve_kg
    w.achieved_endurance_s = usable / ff if ff > 0 else float("nan")
    w.achieved_sr_mpkg = w.flown_tas_mps / ff if ff > 0 else float("nan")
    endurance = Objective.ENDURANCE.value
    last = s_w[-1:]
    w.predicted_endurance_s = _mean([s.best_endurance_endurance_s if s.objective == endurance
                                     else s.best_range_endurance_s for s in last])
    w.predicted_sr_mpkg = _mean([s.best_endurance_specific_range_mpkg
                                 if s.objective == endurance
                                 else s.best_range_specific_range_mpkg for s in last])
    w.advised_rudder_rad = _mean([t.present.rudder_rad for t in t_w])
    w.advised_aileron_rad = _mean([t.present.aileron_rad for t in t_w])
    w.used_rudder_rad = _mean([c.rudder_rad for c in c_w])
    w.used_aileron_rad = _mean([c.aileron_rad for c in c_w])
    return w


def _turns(data: MissionData, ts: _Clock, t_air: np.ndarray, roll: np.ndarray,
           turning: np.ndarray) -> list[TurnRecord]:
    """Each turn as flown (|bank| > 10°): its side, time, peak controls, altitude change."""
    edges = np.flatnonzero(np.diff(turning.astype(int)))
    records = []
    for i0 in [i + 1 for i in edges if turning[i + 1]]:
        i1 = i0 + int(np.argmax(~turning[i0:])) if (~turning[i0:]).any() else len(data.air) - 1
        seg_t = (t_air[i0], t_air[i1])
        c_seg = [c for c in data.ctl if seg_t[0] <= ts(c) <= seg_t[1]]
        side = "LEFT" if roll[i0:i1].mean() < 0 else "RIGHT"
        records.append(TurnRecord(
            side, float(seg_t[0]), float(seg_t[1]),
            max((abs(c.rudder_rad) for c in c_seg), default=float("nan")),
            max((abs(c.aileron_rad) for c in c_seg), default=float("nan")),
            data.air[i1].pressure_altitude_m - data.air[i0].pressure_altitude_m))
    return records


def _turn_verdict(summary: MissionSummary) -> str:
    by_side = {t.side: t for t in summary.turns}
    if "LEFT" not in by_side or "RIGHT" not in by_side:
        return ""
    left, right = by_side["LEFT"], by_side["RIGHT"]
    easier = "LEFT" if left.max_aileron_rad + left.max_rudder_rad < \
        right.max_aileron_rad + right.max_rudder_rad else "RIGHT"
    return (f"advised {summary.advised_turn_side or '?'}; as flown, the {easier} turn needed "
            f"less control (rudder {math.degrees(by_side[easier].max_rudder_rad):.1f}°, aileron "
            f"{math.degrees(by_side[easier].max_aileron_rad):.1f}° at most)")


def _series(data: MissionData, ts: _Clock, t_air: np.ndarray, roll: np.ndarray
            ) -> dict[str, np.ndarray]:
    """The time series for the plots (sim seconds from the first input)."""
    spd, trim, ctl = data.spd, data.trim, data.ctl
    return {
        "t_s": t_air,
        "altitude_m": np.array([a.pressure_altitude_m for a in data.air]),
        "tas_mps": np.array([a.true_airspeed_mps for a in data.air]),
        "roll_rad": roll,
        "adv_t_s": np.array([stamp_to_s(s.computed_at) - ts.t0 for s in spd]),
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


def summary_rows(s: MissionSummary) -> list[tuple[str, str]]:
    rows = [("mission length", f"{s.duration_s:.0f} s sim time"),
            ("engine shut down at", f"{s.failure_s:.1f} s"),
            ("advisor saw it after", f"{s.detection_delay_s:.2f} s of input time (published "
                                     f"{s.detection_publish_lag_s:.2f} s later)"),
            ("inputs recorded", s.input_completeness),
            ("advised turn side", s.advised_turn_side or "—"),
            ("perf factor at the end", f"{s.perf_factor_final:.3f}"),
            ("invalid advisories", str(s.invalid_advisories))]
    for w in s.windows:
        p = w.name
        rows += [
            (f"{p}: advised / flown TAS",
             f"{w.advised_tas_mps / KT:.0f} / {w.flown_tas_mps / KT:.0f} kt "
             f"({w.speed_error_kt:+.1f} kt)"),
            (f"{p}: predicted / achieved endurance",
             f"{w.predicted_endurance_s / 3600:.2f} / {w.achieved_endurance_s / 3600:.2f} h"),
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
                     f"max rudder {math.degrees(t.max_rudder_rad):.1f}°, max aileron "
                     f"{math.degrees(t.max_aileron_rad):.1f}°, altitude "
                     f"{t.altitude_change_m / FT_TO_M:+.0f} ft"))
    if s.turn_verdict:
        rows.append(("turn-side verdict", s.turn_verdict))
    return rows


def write_report(s: MissionSummary, out_dir: str | Path, title: str = "OEI demo mission"
                 ) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    d = s.series
    figs = []
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    a1.plot(d["t_s"], d["altitude_m"] / FT_TO_M)
    a1.set(ylabel="pressure altitude (ft)", title="altitude")
    a2.plot(d["t_s"], d["tas_mps"] / KT, label="flown TAS")
    a2.plot(d["adv_t_s"], d["target_tas_mps"] / KT, label="advised target")
    a2.plot(d["adv_t_s"], d["best_endurance_tas_mps"] / KT, ":", label="best endurance")
    a2.plot(d["adv_t_s"], d["best_range_tas_mps"] / KT, ":", label="best range")
    a2.set(xlabel="sim time (s)", ylabel="kt", title="speed: flown vs advised")
    a2.legend(fontsize=8)
    fig.tight_layout()
    figs.append(("speed.png", fig))
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    a1.plot(d["ctl_t_s"], np.degrees(d["used_rudder_rad"]), label="rudder used (JSBSim)")
    a1.plot(d["trim_t_s"], np.degrees(d["advised_rudder_rad"]), label="rudder advised")
    a1.plot(d["ctl_t_s"], np.degrees(d["used_aileron_rad"]), label="aileron used")
    a1.plot(d["trim_t_s"], np.degrees(d["advised_aileron_rad"]), label="aileron advised")
    a1.set(ylabel="deg", title="controls: advised (straight-flight trim) vs used")
    a1.legend(fontsize=8)
    a2.plot(d["t_s"], np.degrees(d["roll_rad"]), label="bank")
    a2.plot(d["adv_t_s"], d["perf_factor"] * 10, label="perf factor x10")
    a2.set(xlabel="sim time (s)", title="bank and perf factor")
    a2.legend(fontsize=8)
    fig.tight_layout()
    figs.append(("controls.png", fig))
    for name, fig in figs:
        fig.savefig(out / name, dpi=100)
        plt.close(fig)
    lines = [f"# {title}", "", "| | |", "| --- | --- |"]
    lines += [f"| {k} | {v} |" for k, v in summary_rows(s)]
    lines += ["", "![speed](speed.png)", "", "![controls](controls.png)", ""]
    page = out / "report.md"
    page.write_text("\n".join(lines))
    return page
