"""`make bench` runs its benches one after another in one process: one that shut rclpy's
default context down left the next with a global executor it could not build, and the whole
bench died before writing bench.json (found by running `make bench`). This runs a short
sequence of such benches and checks that each printed its figure and the JSON holds them.
Figures are not judged here (they are measurements, never assertions)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.dds


def test_a_bench_sequence_runs_through_and_writes_its_figures(tmp_path: Path):
    out = subprocess.run(
        [sys.executable, str(ROOT / "tools" / "bench.py"), "--seconds", "2", "--only",
         "latency_on_input", "player_timing", "replay", "--out", str(tmp_path)],
        capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    lines = out.stdout
    assert "latency: input -> advisory receipt" in lines
    assert "player: send interval error at rate 1" in lines
    assert "offline replay" in lines
    figures = json.loads((tmp_path / "bench.json").read_text())["figures"]
    for key in ("latency_p50_ms", "latency_p99_ms", "hop_p50_ms", "hop_p99_ms", "replay_x"):
        assert key in figures and figures[key] > 0, key


def test_a_helper_that_will_not_stop_is_killed_not_fatal():
    """The bench stops its helpers with SIGINT; one that did not stop within the bound (the
    bench's echo node, once, on a loaded machine) ended the whole bench with TimeoutExpired.
    Planted: a process that ignores SIGINT; it is killed and the bench goes on."""
    sys.path.insert(0, str(ROOT / "tools"))
    try:
        import bench
    finally:
        sys.path.pop(0)
    stubborn = subprocess.Popen([sys.executable, "-c", "import signal, sys, time; "
                                 "signal.signal(signal.SIGINT, signal.SIG_IGN); "
                                 "print('ready', flush=True); time.sleep(60)"],
                                stdout=subprocess.PIPE, text=True)
    assert stubborn.stdout.readline().strip() == "ready"      # SIGINT ignored from here on
    bench._stop(stubborn, 0.5)
    assert stubborn.returncode == -9
    # SIGINT's handler set explicitly: a child of an xdist worker inherits SIGINT ignored
    polite = subprocess.Popen([sys.executable, "-c", "import signal, time; "
                               "signal.signal(signal.SIGINT, signal.default_int_handler); "
                               "print('ready', flush=True); time.sleep(60)"],
                              stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    assert polite.stdout.readline().strip() == "ready"
    bench._stop(polite, 30.0)
    assert polite.returncode != -9                            # stopped by SIGINT itself
