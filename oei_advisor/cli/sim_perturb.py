"""oei-sim-check --perturb: the advice flown against sim aircraft that differ from the model
as real tails do (issue 23 item 4).

Each perturbation builds the 737-300 from the builder with one change (drag +6 %, TSFC +4 %,
thrust -5 %, the first three together, the live engine 3 % weaker than the other) and runs
the sim check against it (:func:`oei_advisor.cli.sim_check.run_check`): the sim's own optima
by its own sweep, the advisor's perf-factor filter fed for 300 s of steady flight, the
advisor's optima at that factor. Targets: the factor within 1 % of the sim's true fuel-flow
ratio (measured over model, the median over the settle), the optima within 2 % of the sim's,
the trim within its bounds. A thrust change is one a fuel-flow factor cannot express: the
optima and the factor do not see it; what it moves (the ceiling, Vmax) is reported, not
advised (README, "Known limits").
"""

from __future__ import annotations

import math
import tempfile

import numpy as np

from oei_advisor.sim.aircraft_737_300 import DRAG_SCALE, SimCalibration, build
from oei_advisor.sim.manual_fit import default_root

FACTOR_TOLERANCE = 0.01
SETTLE_S = 300.0
PERTURBATIONS = {
    "drag+6%": SimCalibration(drag_scale=DRAG_SCALE * 1.06),
    "tsfc+4%": SimCalibration(tsfc_scale=1.04),
    "thrust-5%": SimCalibration(rating_scale=0.95),
    "combined": SimCalibration(drag_scale=DRAG_SCALE * 1.06, tsfc_scale=1.04, rating_scale=0.95),
    # the live engine (the left, index 0, with the right one out) 3 % weaker
    "asymmetry-3%": SimCalibration(engine_thrust_scales=(0.97, 1.0)),
}


def run_perturbation(name: str, altitude_ft: float = 6_000.0, mass_kg: float = 55_000.0,
                     mach_grid: np.ndarray | None = None, settle_s: float = SETTLE_S) -> dict:
    """The sim check against the perturbed aircraft ``name``, right engine out."""
    from oei_advisor.cli.sim_check import run_check

    grid = np.round(np.arange(0.30, 0.601, 0.01), 3) if mach_grid is None else mach_grid
    with tempfile.TemporaryDirectory() as tmp:
        built = build(default_root(), tmp, PERTURBATIONS[name])
        result = run_check(altitude_ft, mass_kg, "right", grid, manual=False,
                           sim_source=str(built), settle_s=settle_s)
    truth = result["sweep_ratio_median_at_settle_point"]
    dev = result["perf_factor"] / truth - 1.0 if truth > 0 else math.nan
    result.update(perturbation=name, perf_factor_truth=truth, perf_factor_deviation=dev,
                  perf_factor_tolerance=FACTOR_TOLERANCE,
                  passed=bool(result["passed"] and abs(dev) <= FACTOR_TOLERANCE))
    return result


def print_perturbation(r: dict) -> None:
    print(f"oei-sim-check --perturb {r['perturbation']}: {r['altitude_ft']:.0f} ft, "
          f"{r['mass_kg']:.0f} kg, right engine out ({'PASS' if r['passed'] else 'FAIL'})")
    print(f"  perf factor {r['perf_factor']:.4f} after {SETTLE_S:.0f} s, the sim's fuel-flow "
          f"ratio {r['perf_factor_truth']:.4f} ({100 * r['perf_factor_deviation']:+.2f} %, "
          f"target ±{100 * FACTOR_TOLERANCE:.0f} %)")
    for name in ("endurance", "range"):
        s, a = r[f"sim_best_{name}_mach"], r[f"advised_best_{name}_mach"]
        print(f"  best {name:9s}: sim M {s:.4f}, advised M {a:.4f} ({100 * (a / s - 1):+.2f} %)")
    held = sorted(set(np.round(np.arange(0.30, 0.601, 0.01), 3)) -
                  set(r["machs_not_held"])) if r["machs_not_held"] else []
    if r["machs_not_held"]:
        print(f"  Mach numbers the sim could not hold: {r['machs_not_held']}"
              + (f" (held up to M {max(held):.2f})" if held else ""))
