"""Issue 7: a short version of the demo mission (the three processes over DDS, the recorder's
bag, the report), under a minute of wall time, asserting on its summary."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import pytest
from rosbags.highlevel import AnyReader

from oei_advisor.report.mission_report import KT, analyse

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
    assert 0.0 <= s.detection_delay_s <= 1.0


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
