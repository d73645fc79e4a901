"""Snapshot what the performance core says on a grid of conditions, for the regression test
of a rewritten core (test/test_core_regression.py).

    python tools/make_core_reference.py test/data/core_reference.json

The snapshot is taken by the core BEFORE a rewrite (its commit is written into the file) and
compared with the core AFTER it: the reference is the old code, never the code under test.
Every figure is read through public functions that both cores keep (``analyse_point`` and
``PerformanceModel.level_flight``).
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np

from oei_advisor.perf.atmosphere import FT_TO_M
from oei_advisor.perf.model import EngineOut, PerformanceModel
from oei_advisor.perf.point import analyse_point

ALTITUDES_FT = (0.0, 5000.0, 10000.0, 17000.0, 25000.0, 33000.0)
MASSES_KG = (45000.0, 55000.0, 62820.0)
ENGINE_OUT = (EngineOut.NONE, EngineOut.RIGHT, EngineOut.LEFT)
LEVEL_MACH = (0.30, 0.40, 0.50, 0.60, 0.70)
VARIANTS = ("corrected", "thesis")


def _f(x: float) -> float | None:
    x = float(x)
    return x if np.isfinite(x) else None


def snapshot(variant: str) -> list[dict]:
    model = PerformanceModel(variant=variant)
    rows = []
    for ft in ALTITUDES_FT:
        for mass in MASSES_KG:
            for eo in ENGINE_OUT:
                h = ft * FT_TO_M
                p = analyse_point(model, h, mass, eo, mach=0.45)
                lf = model.level_flight(np.array(LEVEL_MACH), h, mass, eo)
                row = {
                    "altitude_ft": ft, "mass_kg": mass, "engine_out": eo.value,
                    "stall_mach": _f(p.envelope.stall_mach),
                    "vmca_mach": _f(p.envelope.vmca_mach),
                    "min_level_mach": _f(p.envelope.min_level_mach),
                    "max_level_mach": _f(p.envelope.max_level_mach),
                    "ceiling_m": _f(p.ceiling_m),
                    "drift_down_mach": _f(p.drift_down.target_mach),
                    "best_range_mach": _f(p.best_range.mach),
                    "best_range_m": _f(p.best_range.range_m),
                    "best_range_fuel_flow_kgps": _f(p.best_range.fuel_flow_kgps),
                    "best_endurance_mach": _f(p.best_endurance.mach),
                    "best_endurance_s": _f(p.best_endurance.endurance_s),
                    "best_endurance_fuel_flow_kgps": _f(p.best_endurance.fuel_flow_kgps),
                    "trim_at_m045": None if p.trim is None else {
                        k: _f(getattr(p.trim, k)) for k in (
                            "rudder_rad", "aileron_rad", "elevator_rad", "bank_rad",
                            "angle_of_attack_rad", "sideslip_rad", "drag_n",
                            "fuel_flow_kgps")},
                    # the straight-flight banked Vmca (the old core's "min_control_tas_mps");
                    # the turn's own controls are issue 22's, held to the sim instead
                    "turn": {side: {"min_control_tas_mps": _f(getattr(
                        p.turn_margins, side).banked_vmca_tas_mps)} for side in ("left", "right")},
                    "level_flight": {
                        "mach": list(LEVEL_MACH),
                        **{k: [_f(v) for v in getattr(lf, k)] for k in (
                            "fuel_flow_kgps", "drag_n", "rudder_rad", "aileron_rad", "bank_rad",
                            "angle_of_attack_rad", "elevator_rad", "sideslip_rad")}},
                }
                rows.append(row)
    return rows


def main() -> int:
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "test/data/core_reference.json")
    commit = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True,
                            cwd=Path(__file__).resolve().parents[1]).stdout.strip()
    data = {"commit": commit, "note": "taken by tools/make_core_reference.py on the core "
            "before the one-solve rewrite (issue 11)",
            "variants": {v: snapshot(v) for v in VARIANTS}}
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(data, indent=1) + "\n")
    print(f"wrote {out} ({sum(len(r) for r in data['variants'].values())} conditions)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
