"""Issue 12: `oei-mission --rtf 0` lost 32 s of 197 s of air_data and nobody was told. The run
now says how complete the recorded inputs are, checked here against the bag itself."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from oei_advisor_msgs.msg import AirData
from rclpy.serialization import deserialize_message

from oei_advisor.bag.reader import read_bag

pytestmark = pytest.mark.dds


def test_mission_at_rtf_0_says_what_it_lost(tmp_path: Path) -> None:
    scenario = tmp_path / "short.yaml"
    scenario.write_text(
        "name: short\n"
        "initial: {altitude_ft: 10000, mach: 0.45, heading_deg: 90, gross_mass_kg: 60000,"
        " fuel_mass_kg: 10000}\n"
        "events:\n"
        "  - {t_s: 5, fail_engine: right}\n"
        "  - {t_s: 40, end: true}\n")
    bag = tmp_path / "bag"
    proc = subprocess.run([str(Path(sys.executable).parent / "oei-mission"), str(scenario),
                           "-o", str(bag), "--rtf", "0"], capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    line = next((x for x in proc.stdout.splitlines() if "/air_data:" in x), "")
    assert line, proc.stdout
    # an independent count of the gaps in the bag's air_data stamps
    stamps = np.array(sorted(
        (lambda h: h.sec + h.nanosec * 1e-9)(deserialize_message(m.data, AirData).header.stamp)
        for m in read_bag(bag).topic_messages("/air_data")))
    steps = np.diff(stamps)
    gaps = int(np.sum(steps > 2.5 * np.median(steps)))
    if gaps == 0:
        assert "complete" in line
    else:
        assert re.search(rf"\b{gaps} gap\(s\)", line), (gaps, line)
