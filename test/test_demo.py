"""Issue 7: a short version of the demo mission (the three processes over DDS, the recorder's
bag, the report), under a minute of wall time, asserting on its summary."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import pytest
from rosbags.highlevel import AnyReader

from oei_advisor.report.mission_report import KT
from oei_advisor.ros.mission_bag import analyse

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
    return out


def test_engine_out_detected_within_1_s(demo_out: Path) -> None:
    s = analyse(demo_out / "mission_bag")
    # the shutdown (20 s into the scenario) is in the bag; the bridge waits for the recorder,
    # so the bag misses at most the first seconds
    assert math.isfinite(s.failure_s) and 10.0 <= s.failure_s <= 20.5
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

    s = analyse(demo_out / "mission_bag")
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
    s = analyse(demo_out / "mission_bag")
    assert math.isfinite(s.range_switch_s)
    assert s.perf_factor_range_leg_change <= 0.02


def test_turn_side_left_and_speed_converged(demo_out: Path) -> None:
    s = analyse(demo_out / "mission_bag")
    assert s.advised_turn_side == "LEFT"
    leg = s.windows[0]
    assert leg.name == "endurance leg"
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
