"""Issue 12: every console script answers --help with usage and exits 0 without starting a
node (oei-advisor-node --help and oei-sim-bridge --help used to start the node); every option
has help text and shows its default."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

BIN = Path(sys.executable).parent
SCRIPTS = ["oei-advisor-node", "oei-sim-bridge", "oei-record", "oei-play", "oei-bag",
           "oei-perf", "oei-mission", "oei-demo"]


@pytest.mark.parametrize("script", SCRIPTS)
def test_help_prints_usage_and_starts_nothing(script: str) -> None:
    proc = subprocess.run([str(BIN / script), "--help"], capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 0, proc.stderr
    out = proc.stdout
    assert out.startswith("usage:"), out[:200]
    # a started node would log its start-up line ("OEI advisor up", "JSBSim 737 at")
    assert "advisor up" not in proc.stderr + out and "JSBSim 737 at" not in proc.stderr + out
    description = out.split("\n\n")[1]
    assert description.rstrip().endswith("."), f"{script}: the description is not a sentence"


@pytest.mark.parametrize("script", ["oei-record", "oei-play", "oei-mission", "oei-demo"])
def test_every_option_has_help_and_its_default(script: str) -> None:
    out = subprocess.run([str(BIN / script), "--help"], capture_output=True, text=True,
                         timeout=60).stdout
    options = out.split("options:", 1)[1]
    entries = re.split(r"\n  (?=-)", options)
    for entry in entries[1:]:
        name = entry.split()[0]
        text = " ".join(entry.split()[1:])
        if name.startswith("-h"):
            continue
        assert len(text) > 10, f"{script} {name}: no help text"
        if "store_true" not in text and "(default:" not in text and not text.endswith("."):
            pytest.fail(f"{script} {name}: {text!r}")


@pytest.mark.parametrize("script", ["oei-advisor-node", "oei-sim-bridge"])
def test_node_help_lists_its_parameters_with_defaults(script: str) -> None:
    out = subprocess.run([str(BIN / script), "--help"], capture_output=True, text=True,
                         timeout=60).stdout
    assert "ROS parameters" in out and "(default " in out


def test_bag_help_describes_its_subcommands() -> None:
    out = subprocess.run([str(BIN / "oei-bag"), "--help"], capture_output=True, text=True,
                         timeout=60).stdout
    for sub in ("info", "check", "recover", "replay"):
        assert re.search(rf"^\s+{sub}\s+\S", out, re.M), f"{sub} is not described"


def test_out_of_range_parameter_at_start_is_one_line() -> None:
    """It gave a 17-line traceback."""
    proc = subprocess.run([str(BIN / "oei-advisor-node"), "--ros-args", "-p",
                           "advisory_rate_hz:=500.0"], capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 2
    lines = [line for line in proc.stderr.strip().splitlines() if line.strip()]
    assert len(lines) == 1 and "advisory_rate_hz" in lines[0], proc.stderr
