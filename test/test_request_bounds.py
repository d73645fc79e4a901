"""Requests the aircraft cannot be in are refused at once, with the reason (found by an
independent attack campaign): a what-if Mach that is not a Mach, a patrol with more fuel than
the tanks hold. References: the aircraft file's tank capacity (thesis Table 6: 14,410 kg)."""

from __future__ import annotations

import math

import pytest
from advisor_inputs import air, engines

from oei_advisor.advisor.advisor import Advisor
from oei_advisor.advisor.patrol import PatrolRequest, plan_patrol
from oei_advisor.enums import Objective, Validity
from oei_advisor.perf.model import PerformanceModel

FT = 0.3048
TANK_CAPACITY_KG = 14_410.0          # thesis Table 6


@pytest.mark.parametrize("mach", [math.nan, math.inf, -math.inf, -1.0, -1e300, 1e300, 0.97])
def test_evaluate_refuses_a_mach_that_is_not_one(mach: float) -> None:
    result = Advisor().evaluate(air(1.0, 10_000, mach), engines(1.0, mass=60_000.0,
                                                               fuel=10_000.0),
                                Objective.ENDURANCE)
    assert result.speed.status.validity is Validity.INVALID
    assert "what-if Mach" in result.speed.status.reason


def test_evaluate_at_zero_mach_is_at_the_advised_speed() -> None:
    result = Advisor().evaluate(air(1.0, 10_000, 0.0), engines(1.0, mass=60_000.0,
                                                              fuel=10_000.0),
                                Objective.ENDURANCE)
    assert result.speed.status.validity is Validity.VALID, result.speed.status.reason
    assert result.trim.present.mach == pytest.approx(result.speed.target_mach, rel=1e-3)


@pytest.mark.parametrize("fuel_kg", [20_000.0, 27_000.0, TANK_CAPACITY_KG + 1.0])
def test_patrol_refuses_more_fuel_than_the_tanks_hold(fuel_kg: float) -> None:
    plan = plan_patrol(PerformanceModel(), PatrolRequest(
        60_000.0, fuel_kg, 1_441.0, 7_620.0, 10_000 * FT, 300e3, 250e3))
    assert not plan.feasible
    assert "tank capacity" in plan.reason
    full = plan_patrol(PerformanceModel(), PatrolRequest(
        60_000.0, TANK_CAPACITY_KG, 1_441.0, 7_620.0, 10_000 * FT, 300e3, 250e3))
    assert full.feasible, full.reason
