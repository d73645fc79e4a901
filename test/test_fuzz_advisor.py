"""Issue 10: tools/fuzz_advisor.py, briefly, against a live node over loopback DDS. The full run
(10,000 malformed inputs) is `python tools/fuzz_advisor.py`; its figures are in the README."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.dds


def test_fuzz_gives_no_valid_advisory_on_invalid_input_and_no_crash() -> None:
    # recovery is judged on wall time, which a loaded CI machine stretches: the tool's 1 s
    # target is for `make bench`-like runs; here only that every burst recovers at all
    proc = subprocess.run([sys.executable, str(ROOT / "tools" / "fuzz_advisor.py"),
                           "--malformed", "400", "--seed", "7", "--recovery-limit-s", "10",
                           "--json"], capture_output=True, text=True, timeout=400)
    out = proc.stdout
    report = json.loads(out[:out.rindex("}") + 1])
    assert report["malformed_inputs"] >= 400
    assert report["valid_on_invalid"] == 0, report["valid_on_invalid_examples"]
    assert report["crashes"] == 0, proc.stderr[-2000:]
    assert report["unrecovered_bursts"] == 0
    assert proc.returncode == 0, out[-2000:] + proc.stderr[-2000:]
