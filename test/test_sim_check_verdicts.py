"""Issue 23 item 2: oei-sim-check's verdict can fail on trim. A sim aircraft whose rudder is
30 % weaker than the model's (its Cn_dr scaled in the JSBSim file) needs 1/0.7 of the rudder the
advice states: the check must FAIL on the rudder comparison, while its optima still agree (a
rudder's power moves no fuel flow at zero sideslip beyond the trim drag)."""

from __future__ import annotations

import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from oei_advisor.cli.sim_check import run_check
from oei_advisor.sim.jsbsim_model import SHIPPED_AIRCRAFT_DIR


def _weaker_rudder(tmp: Path, scale: float) -> Path:
    src = SHIPPED_AIRCRAFT_DIR / "737-300"
    dst = tmp / "737-300"
    shutil.copytree(src, dst)
    path = dst / "737-300.xml"
    tree = ET.parse(path)
    fn = next(f for f in tree.getroot().iter("function")
              if f.get("name") == "aero/coefficient/Cndr")
    value = fn.find("product/value")
    value.text = f"{float(value.text) * scale:.6g}"
    tree.write(path)
    return dst


def test_a_weaker_rudder_in_the_sim_fails_the_trim_verdict(tmp_path: Path) -> None:
    grid = np.round(np.arange(0.34, 0.521, 0.02), 3)
    result = run_check(10_000.0, 60_000.0, "right", grid, manual=False,
                       sim_source=str(_weaker_rudder(tmp_path, 0.7)))
    assert not result["passed"]
    flown = [t for t in result["trim"] if t["flown"]]
    assert flown and not any(t["rudder_ok"] for t in flown)
    for t in flown:      # the sim needs about 1/0.7 of the advised rudder
        ratio = t["sim"]["rudder_rad"] / t["advised"]["rudder_rad"]
        assert 1.3 < ratio < 1.6
    # the optima are not what failed it
    assert abs(result["best_endurance_deviation"]) <= result["tolerance"]
