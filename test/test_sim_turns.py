"""Issue 22: the turn advice held to steady level turns flown closed loop on the simulated
737-300 (a short version of ``oei-sim-check --turns``), and each of its verdicts turned red
by a planted fault."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from oei_advisor.aircraft.loader import load_aircraft
from oei_advisor.cli.sim_turns import (
    EDGE_CASES,
    EDGE_TOLERANCE,
    edge_case,
    fly_condition,
    judge_condition,
)
from oei_advisor.perf.model import PerformanceModel
from oei_advisor.sim.steady_turn import SteadyTurns

# a short grid: the corners of oei-sim-check's (banks 10/25°, 50/60 t, M 0.36/0.46,
# 5,000/10,000 ft) with the right engine out, and the condition with either engine
SHORT = [(h, mass, mach, bank, "right") for h in (5_000.0, 10_000.0)
         for mass in (50_000.0, 60_000.0) for mach in (0.36, 0.46) for bank in (10.0, 25.0)]
SHORT += [(10_000.0, 60_000.0, 0.40, 20.0, "right"), (10_000.0, 60_000.0, 0.40, 20.0, "left")]


@pytest.fixture(scope="module")
def turns() -> SteadyTurns:
    return SteadyTurns()


@pytest.fixture(scope="module")
def flown(turns: SteadyTurns) -> dict:
    return {c: fly_condition(turns, *c) for c in SHORT}


def _model(**aero_changes: float) -> PerformanceModel:
    """The corrected model, its aerodynamics changed (through the variant's overrides, which
    take precedence over the base table)."""
    ac = load_aircraft()
    if not aero_changes:
        return PerformanceModel(ac, "corrected")
    v = ac.variants["corrected"]
    overrides = tuple((k, x) for k, x in v.aero_overrides if k not in aero_changes)
    v = replace(v, aero_overrides=overrides + tuple(aero_changes.items()))
    return PerformanceModel(replace(ac, variants={**ac.variants, "corrected": v}), "corrected")


def test_grid_controls_and_side_match_the_flown_turns(turns, flown) -> None:
    model = _model()
    rows = [judge_condition(turns, model, flown[c], *c) for c in SHORT]
    compared = sum("rudder_ok" in s for r in rows for s in r["sides"].values())
    sided = sum("side_ok" in r for r in rows)
    assert compared >= 24 and sided >= 10           # most turns are held by the sim
    bad = [(r["altitude_ft"], r["mass_kg"], r["mach"], r["bank_deg"], r["engine_out"])
           for r in rows if not r["passed"]]
    assert not bad, bad
    # the condition: each side's rudder within 15 % of the flown one, and the advised
    # side the one flown with the larger margin (toward the dead engine)
    for engine, dead in (("right", "RIGHT"), ("left", "LEFT")):
        row = next(r for r in rows if r["mach"] == 0.40 and r["engine_out"] == engine)
        assert row["advised_side"] == row["sim_wider_side"] == dead
        for s in row["sides"].values():
            assert abs(s["advised_rudder_rad"] - s["sim_rudder_rad"]) <= \
                0.15 * abs(s["sim_rudder_rad"])


def test_a_wrong_yaw_damping_turns_the_side_verdict_red(turns, flown) -> None:
    """Planted fault: no yaw-rate damping (Cnr = 0). The turn's rudder then differs between
    the sides only by the thrust of its load factor, the wider side flips to the live-engine
    side, and the grid's side verdict must fail."""
    c = (10_000.0, 60_000.0, 0.40, 20.0, "right")
    row = judge_condition(turns, _model(cn_r_per_rad=0.0), flown[c], *c)
    assert row["advised_side"] == "LEFT" and row["side_ok"] is False and not row["passed"]


def test_a_wrong_rudder_power_turns_the_control_verdict_red(turns, flown) -> None:
    """Planted fault: the rudder 30 % stronger in the model than in the sim: every held turn's
    rudder is out of the 15 % band."""
    c = (5_000.0, 60_000.0, 0.36, 10.0, "right")
    base = _model().aircraft.aero.cn_delta_r_per_rad
    row = judge_condition(turns, _model(cn_delta_r_per_rad=1.3 * base), flown[c], *c)
    assert not row["passed"]
    assert all(s["rudder_ok"] is False for s in row["sides"].values())


def test_the_slowest_turn_matches_the_sims_and_a_weaker_engine_fails_it(turns) -> None:
    """Each side's turn slowed until the sim cannot hold it: within 5 % of the advisory's
    slowest turn. Planted fault: the model's live engine 10 % weaker (MCT ratio): the
    advised slowest turn moves out of the band."""
    case = EDGE_CASES[0]
    result = edge_case(turns, _model(), case)
    assert result["passed"], result
    for s in result["sides"].values():
        assert s["sim_limit"] == s["advised_limit"] == "thrust"
        assert abs(s["deviation"]) <= EDGE_TOLERANCE
        # the controls are not what limits: the rudder would reach 15° only below the stall
        assert math.isnan(s["advised_min_control_tas_mps"])
    ac = load_aircraft()
    weak = PerformanceModel(replace(ac, propulsion=replace(
        ac.propulsion, max_continuous_over_cruise=0.9 * ac.propulsion.max_continuous_over_cruise)),
        "corrected")
    assert not edge_case(turns, weak, case)["passed"]
