"""Issue 10: tools/fuzz_advisor.py, briefly, against a live node over loopback DDS. The full run
(10,000 malformed inputs) is `python tools/fuzz_advisor.py`; its figures are in the README."""

from __future__ import annotations

import json
import subprocess
import sys
from itertools import pairwise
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


def test_the_fuzzers_stamps_never_run_ahead_of_the_clock() -> None:
    """Rounds answered in under 2 ms pushed the fuzzer's stamps ahead of the wall clock (each
    stamp at least 2 ms after the last), until the node's rule S2 refused every round as a
    future stamp and no burst recovered: `make bench`'s fuzz ran 1.4 million rounds. Ahead
    by at most one 2 ms step, however fast the stamps are asked for."""
    import time

    sys.path.insert(0, str(ROOT / "tools"))
    try:
        from fuzz_advisor import Fuzzer
    finally:
        sys.path.pop(0)
    fz = Fuzzer(1)
    try:
        ahead = max(fz.now() - time.time() for _ in range(2000))
        stamps = [fz.now() for _ in range(100)]
    finally:
        fz.close()
    assert ahead <= 0.0021
    assert all(b - a >= 0.002 - 1e-9 for a, b in pairwise(stamps))
