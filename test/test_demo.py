"""Issue 7: a short version of the demo mission (the three processes over DDS, the recorder's
bag, the report), under a minute of wall time, asserting on its summary."""

from __future__ import annotations

import functools
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from rosbags.highlevel import AnyReader

from oei_advisor.report.mission_report import KT
from oei_advisor.ros.mission_loader import analyse

ROOT = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.dds


@pytest.fixture(scope="module")
def demo_out(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("demo") / "out"
    proc = subprocess.run(
        [str(Path(sys.executable).parent / "oei-demo"), "--no-panel", "--rtf", "10",
         "--scenario", str(ROOT / "scenarios" / "demo_short.yaml"), "--out", str(out)],
        capture_output=True, text=True, timeout=180)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    assert "Summary" in proc.stdout
    (out / "stdout.txt").write_text(proc.stdout)
    return out


@functools.cache
def _summary(demo_out: Path):
    """The bag's summary, analysed once for the module's tests (each reads it, none alters it)."""
    return analyse(demo_out / "mission_bag")


def test_engine_out_detected_within_1_s(demo_out: Path) -> None:
    s = _summary(demo_out)
    # the shutdown is at 20 s on the scenario's clock (issue 13: not from the first sample the
    # recorder happened to catch, which moved it by a second from run to run)
    assert s.clock == "scenario"
    assert 20.0 - 1e-6 <= s.failure_s <= 20.0 + 0.05
    # timed on the inputs' clock (the node publishes at once on the change): not on computed_at,
    # which at 10x sim time carries ten times the node's wall-clock lag
    assert 0.0 <= s.detection_delay_s <= 1.0
    # computed_at is the node's sim clock, which under load can trail the inputs' stamps
    # (it is only as fresh as the last /clock it processed): finite, of either sign
    assert math.isfinite(s.detection_publish_lag_s)


def test_shutdown_gives_no_invalid_advisory(demo_out: Path) -> None:
    """Issue 10: the bridge's failure sample (running = false, fuel flow still 0.505 kg/s) was
    a contradiction: an INVALID advisory at a real failure."""
    from oei_advisor_msgs.msg import SpeedAdvisory
    from rclpy.serialization import deserialize_message

    from oei_advisor.bag.reader import read_bag

    s = _summary(demo_out)
    bag = read_bag(demo_out / "mission_bag")
    speeds = [deserialize_message(m.data, SpeedAdvisory)
              for m in bag.topic_messages("/advisor/speed")]
    t0 = min(m.log_time_ns for m in bag.messages) * 1e-9
    around = [m for m in speeds if "running flag" in m.status.reason]
    assert not around, [m.status.reason for m in around]
    in_flight = [m for m in speeds if m.header.stamp.sec > 0 and
                 abs(m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 - t0) > 5.0]
    # on a loaded machine at 10x sim time the node's /clock can fall behind its inputs or the
    # inputs behind its clock, and it then says they are ahead or stale (rightly: the clock it
    # judges them by is skewed); nothing else may make an advisory INVALID in this flight
    # (and an advisory from before the first inputs reached it says it is waiting for them)
    skew = ("is stale", "/clock", "ahead of the advisor's clock", "waiting for")
    invalid = [m.status.reason for m in in_flight if m.status.validity == m.status.INVALID
               and not all(any(w in part for w in skew)
                           for part in m.status.reason.split("; "))]
    assert not invalid, f"INVALID advisories in flight: {invalid[:5]}"
    assert math.isfinite(s.failure_s)


def test_range_leg_acceleration_does_not_move_the_perf_factor(demo_out: Path) -> None:
    """Issue 10: the old steadiness test let a full-thrust acceleration drive the factor to its
    1.6 clamp. After the switch to range the factor moves by at most 0.02."""
    s = _summary(demo_out)
    assert math.isfinite(s.range_switch_s)
    assert s.perf_factor_range_leg_change <= 0.02


def test_turn_side_and_speed_converged(demo_out: Path) -> None:
    s = _summary(demo_out)
    assert s.advised_turn_side == "RIGHT"     # toward the dead engine (issue 22)
    leg = s.windows[0]
    assert leg.name == "endurance leg" and leg.settled
    assert abs(leg.flown_tas_mps - leg.advised_tas_mps) / KT <= 5.0


def test_bag_opens_with_rosbags_and_report_written(demo_out: Path) -> None:
    with AnyReader([demo_out / "mission_bag"]) as reader:
        topics = {c.topic for c in reader.connections}
        n = sum(1 for _ in reader.messages())
    assert {"/air_data", "/engine_state", "/advisor/speed", "/advisor/turn"} <= topics
    assert n > 1000
    report = demo_out / "report" / "report.md"
    assert "advised turn side" in report.read_text()
    for png in ("speed.png", "controls.png"):
        assert (demo_out / "report" / png).read_bytes()[:4] == b"\x89PNG"


def _t(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def test_summary_agrees_with_an_independent_analysis_of_its_bag(demo_out: Path) -> None:
    """Issue 13: every figure the summary prints about the legs and turns, recomputed from the
    bag with another reader (rosbags) and plain numpy."""
    s = _summary(demo_out)
    with AnyReader([demo_out / "mission_bag"]) as reader:
        by_topic: dict[str, list] = {}
        for conn, _, raw in reader.messages():
            by_topic.setdefault(conn.topic, []).append(reader.deserialize(raw, conn.msgtype))
    origin = _t(by_topic["/sim/scenario_origin"][0].stamp)
    air = by_topic["/air_data"]
    t_air = np.array([_t(a.header.stamp) - origin for a in air])
    tas = np.array([a.true_airspeed_mps for a in air])
    alt = np.array([a.pressure_altitude_m for a in air])
    eng = by_topic["/engine_state"]
    t_eng = np.array([_t(e.header.stamp) - origin for e in eng])
    down = next(t for t, e in zip(t_eng, eng, strict=True) if not all(x.running for x in e.engines))
    assert s.failure_s == pytest.approx(down, abs=1e-6)
    held = np.median(alt[t_air < down])
    # the endurance leg: steady where the summary says, and its figures
    leg = s.windows[0]
    k = (t_air >= leg.settled_from_s) & (t_air <= leg.end_s)
    assert k.sum() > 30 * 40                                    # ≥ 30 s of 50 Hz samples
    assert np.ptp(tas[k]) <= 2 * 1.0 + 1e-9                     # the ±2 kt band
    assert abs(np.polyfit(t_air[k], tas[k], 1)[0]) <= 0.005     # not accelerating
    assert leg.flown_tas_mps == pytest.approx(tas[k].mean(), abs=0.01)
    assert np.max(np.abs(alt[k] - held)) / 0.3048 <= 40.0       # held within 40 ft
    assert leg.max_altitude_error_m == pytest.approx(np.max(np.abs(alt[k] - held)), abs=0.01)
    ke = (t_eng >= leg.settled_from_s) & (t_eng <= leg.end_s)
    fuel = np.array([e.fuel_mass_kg for e in eng])[ke]
    assert leg.measured_burn_kg == pytest.approx(fuel[0] - fuel[-1], abs=1e-6)
    spd = [m for m in by_topic["/advisor/speed"]
           if leg.settled_from_s <= _t(m.header.stamp) - origin <= leg.end_s]
    flow = np.mean([m.best_endurance_fuel_flow_kgps for m in spd])
    span = t_eng[ke][-1] - t_eng[ke][0]
    assert leg.predicted_burn_kg == pytest.approx(flow * span, rel=0.02)
    # like for like, the calibrated aircraft burns what the advisor predicts (within 5 %)
    assert leg.predicted_burn_kg == pytest.approx(leg.measured_burn_kg, rel=0.05)
    # the range leg is too short to settle: still accelerating at its end, and said so
    rng = s.windows[1]
    assert rng.name == "range leg" and not rng.settled
    last = t_air >= t_air[-1] - 30.0
    assert np.polyfit(t_air[last], tas[last], 1)[0] > 0.005
    # turns: steady-turn means (the bank within 1.5° of the turn's median), not the peaks
    ctl = by_topic["/sim/control_surfaces"]
    t_ctl = np.array([_t(c.header.stamp) - origin for c in ctl])
    rudder = np.array([c.rudder_rad for c in ctl])
    aileron = np.array([c.aileron_rad for c in ctl])
    roll = np.array([a.roll_rad for a in air])
    means, margins = {}, {}
    for turn in s.turns:
        seg = (t_air >= turn.start_s) & (t_air < turn.end_s)
        bank = np.abs(roll[seg])
        steady_t = t_air[seg][np.abs(bank - np.median(bank)) <= np.radians(1.5)]
        pick = np.isin(np.round(t_ctl, 3), np.round(steady_t, 3))
        means[turn.side] = float(np.mean(np.abs(rudder[pick])))
        assert abs(turn.mean_rudder_rad) == pytest.approx(means[turn.side], abs=np.radians(0.05))
        # the margin on the tighter control, out of the aircraft file's limits (15°, 25°)
        margins[turn.side] = min(1 - means[turn.side] / np.radians(15.0),
                                 1 - abs(float(np.mean(aileron[pick]))) / np.radians(25.0))
    assert set(means) == {"LEFT", "RIGHT"}
    wider = max(margins, key=margins.get)
    assert f"the {wider} turn left the larger margin" in s.turn_verdict
    # the verdict is the advised side against that one: the demo's right engine is out, and
    # the turn toward it needs less rudder; the advice says so
    assert s.advised_turn_side == wider == "RIGHT"
    assert s.turn_verdict.endswith(": AGREE")


def test_the_demo_says_whether_it_kept_up(demo_out: Path) -> None:
    """Issue 23 item 6: the summary's first line says the rate reached against the rate asked
    and what the recorder lost; a run that fell behind says FELL BEHIND."""
    from oei_advisor.cli.demo import pace_line

    assert pace_line(11.5, 12.0, 0).startswith("kept up: 11.5x of 12x reached")
    assert pace_line(4.8, 12.0, 0).startswith("FELL BEHIND: 4.8x of 12x")
    assert pace_line(12.0, 12.0, 1411).startswith("FELL BEHIND") and "lost 1411" in \
        pace_line(12.0, 12.0, 1411)
    first = (demo_out / "stdout.txt").read_text().splitlines()
    line = next(x for x in first if x.startswith(("kept up", "FELL BEHIND")))
    s = _summary(demo_out)
    if line.startswith("kept up"):
        assert s.recorder_lost == 0 and "no input lost" in line


def test_the_summary_counts_an_invalid_advisory_in_flight_apart_from_the_start(demo_out: Path
                                                                               ) -> None:
    """The summary's INVALID count: those before the first usable advisory (the advisor waiting
    for its first inputs) apart, and one planted mid-flight counted. Expected: the bag's own
    advisories, counted here."""
    import copy
    from dataclasses import replace

    from oei_advisor.report.mission_report import analyse_mission, summary_rows
    from oei_advisor.ros.mission_loader import load_mission

    data = load_mission(demo_out / "mission_bag")
    first = next(i for i, m in enumerate(data.spd) if m.status.validity != m.status.INVALID)
    after = sum(1 for m in data.spd[first:] if m.status.validity == m.status.INVALID)
    s = analyse_mission(data, demo_out / "mission_bag")
    assert (s.invalid_at_start, s.invalid_advisories) == (first, after)
    assert dict(summary_rows(s))["invalid advisories"].startswith(
        f"{after} after the first usable one")
    planted = copy.deepcopy(data.spd)
    mid = next(i for i in range(len(planted) // 2, len(planted))
               if planted[i].status.validity != planted[i].status.INVALID)
    planted[mid].status.validity = planted[mid].status.INVALID
    s = analyse_mission(replace(data, spd=planted), demo_out / "mission_bag")
    assert s.invalid_advisories == after + 1 and s.invalid_at_start == first
