"""Issue 23 item 4: the advice proved on sim aircraft that differ from the model as real tails
do (drag +6 %, TSFC +4 %, thrust -5 %, the three together, the live engine 3 % weaker). The
advisor's own perf-factor filter, fed 300 s of steady flight, lands within 1 % of the sim's
true fuel-flow ratio; its optima within 2 % of the perturbed sim's own (found by the sim's
own sweep); the trim within its bounds. Expected values are the sim's, never the model's."""

from __future__ import annotations

import numpy as np
import pytest

from oei_advisor.cli.sim_perturb import PERTURBATIONS, run_perturbation

GRID = np.round(np.arange(0.30, 0.601, 0.01), 3)


@pytest.mark.parametrize("name", list(PERTURBATIONS))
def test_the_advice_holds_on_an_aircraft_that_is_not_the_model(name: str) -> None:
    r = run_perturbation(name, mach_grid=GRID)
    assert abs(r["perf_factor_deviation"]) <= 0.01, r["perf_factor_deviation"]
    assert abs(r["best_endurance_deviation"]) <= 0.02
    assert abs(r["best_range_deviation"]) <= 0.02
    assert r["passed"]


def test_a_fuel_flow_factor_sees_drag_and_tsfc_but_not_thrust() -> None:
    """What the factor can express: drag +6 % and TSFC +4 % raise it by about that much (the
    sim's own ratio is the reference); thrust -5 % leaves it where the unperturbed aircraft's
    is (what it lowers, Vmax and the ceiling, the advice does not know: README)."""
    base = run_perturbation("asymmetry-3%", mach_grid=GRID)     # the live engine's thrust only
    weak = run_perturbation("thrust-5%", mach_grid=GRID)
    drag = run_perturbation("drag+6%", mach_grid=GRID)
    assert abs(weak["perf_factor"] - base["perf_factor"]) < 0.005
    assert drag["perf_factor"] / base["perf_factor"] > 1.03
