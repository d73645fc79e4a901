"""Issue 14: wind (best range over the ground) and the patrol planner, without DDS."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from advisor_inputs import air, engines

from oei_advisor.advisor.advisor import Advisor
from oei_advisor.advisor.inputs import WindInput
from oei_advisor.advisor.patrol import PatrolRequest, plan_patrol
from oei_advisor.cli import perf as perf_cli
from oei_advisor.enums import Validity
from oei_advisor.perf.atmosphere import isa
from oei_advisor.perf.model import EngineOut, PerformanceModel
from oei_advisor.perf.point import analyse_point
from oei_advisor.wind import headwind_mps

FT = 0.3048
H = 10_000 * FT


@pytest.fixture(scope="module")
def model() -> PerformanceModel:
    return PerformanceModel()


def test_headwind_component_signs():
    # the wind vector is where the air moves TO (ENU): air moving north is a tailwind for an
    # aircraft heading north, a headwind heading south, nothing heading east
    north = WindInput(0.0, 0.0, 10.0)
    assert headwind_mps(north.east_mps, north.north_mps, 0.0) == pytest.approx(-10.0)
    assert headwind_mps(north.east_mps, north.north_mps, math.pi) == pytest.approx(10.0)
    assert headwind_mps(north.east_mps, north.north_mps, math.pi / 2) == \
        pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("headwind", [-30.0, -10.0, 10.0, 30.0])
def test_best_range_over_the_ground_against_a_brute_force_sweep(model, headwind):
    """Instantaneous best ground specific range, (V - Vw)/ṁ, swept finely on the model itself:
    the optimum within 0.002 in Mach."""
    still = analyse_point(model, H, 60_000.0, EngineOut.RIGHT, usable_fuel_kg=0.0)
    windy = analyse_point(model, H, 60_000.0, EngineOut.RIGHT, usable_fuel_kg=0.0,
                          headwind_mps=headwind)
    mach = np.linspace(still.envelope.min_level_mach + 1e-3, windy.envelope.max_speed_mach
                       - 1e-3, 4001)
    lf = model.level_flight(mach, H, 60_000.0, EngineOut.RIGHT, atm=isa(H))
    ground_sr = (lf.tas_mps - headwind) / lf.fuel_flow_kgps
    assert windy.best_range.mach == pytest.approx(float(mach[np.argmax(ground_sr)]), abs=2e-3)
    # a headwind speeds the best range up, a tailwind slows it down; endurance does not move
    assert (windy.best_range.mach - still.best_range.mach) * headwind > 0
    assert windy.best_endurance.mach == still.best_endurance.mach
    assert windy.best_range.specific_range_mpkg == pytest.approx(float(ground_sr.max()),
                                                                 rel=1e-3)


def _advisor_with(wind: WindInput | None, heading: float = math.pi, **air_kw) -> Advisor:
    a = Advisor()
    a.update_engine_state(engines(100.0, out="right", mass=60_000.0, fuel=10_000.0))
    a.update_air_data(air(100.0, heading_rad=heading, **air_kw))
    if wind is not None:
        a.update_wind(wind)
    return a


def test_no_wind_input_is_as_before():
    s = _advisor_with(None).compute(100.0).speed
    assert s.status.validity is Validity.VALID and math.isnan(s.headwind_mps)
    p = analyse_point(PerformanceModel(), H, 60_000.0, EngineOut.RIGHT, fuel_on_board_kg=10_000.0)
    # the advisor solves at its cache's bucket centre (5 m, 5 kg): within 0.05 % (its note)
    assert s.best_range.mach == pytest.approx(p.best_range.mach, rel=5e-4)


def test_a_fresh_wind_is_used_and_named():
    # heading south into air moving north at 20 m/s: a 20 m/s headwind
    s = _advisor_with(WindInput(99.0, 0.0, 20.0)).compute(100.0).speed
    assert s.headwind_mps == pytest.approx(20.0) and s.wind_stamp_s == 99.0
    still = _advisor_with(None).compute(100.0).speed
    assert s.best_range.mach > still.best_range.mach
    assert s.best_endurance.mach == still.best_endurance.mach
    assert s.status.validity is Validity.VALID


@pytest.mark.parametrize("wind,needle,degraded", [
    (WindInput(99.0, 1e300, 0.0), "beyond 292 kt", True),      # W2: 150 m/s, said in kt
    (WindInput(99.0, float("nan"), 0.0), "east is nan", True),
    (WindInput(80.0, 0.0, 20.0), "older than the air data", False),
])
def test_a_bad_or_stale_wind_is_not_used_and_said(wind, needle, degraded):
    s = _advisor_with(wind).compute(100.0).speed
    assert math.isnan(s.headwind_mps)
    assert needle in s.status.reason
    assert (s.status.validity is Validity.DEGRADED) is degraded
    still = _advisor_with(None).compute(100.0).speed
    assert s.best_range.mach == still.best_range.mach


def test_no_heading_no_wind():
    s = _advisor_with(WindInput(99.0, 0.0, 20.0), heading=float("nan")).compute(100.0).speed
    assert "no heading" in s.status.reason and math.isnan(s.headwind_mps)


def _point(capsys, mass: float, engine_out: str, alt_ft: float = 10_000.0,
           headwind: float = 0.0) -> dict:
    """`oei-perf point --json` at one mass, nothing to burn: the instantaneous optima."""
    assert perf_cli.main(["point", "--alt-ft", str(alt_ft), "--mass-kg", str(mass),
                          "--engine-out", engine_out, "--usable-fuel-kg", "0",
                          "--headwind-mps", str(headwind), "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_patrol_against_a_hand_calculation_from_oei_perf_point(model, capsys):
    r = PatrolRequest(60_000.0, 12_000.0, 1_441.0, 7_620.0, H, 300e3, 250e3, 15.0, -5.0)
    plan = plan_patrol(model, r)
    assert plan.feasible and plan.recommended_engines_on_station == 1
    # transit by hand: fuel = distance / ground specific range, the specific range averaged
    # over the leg's start and end masses (oei-perf point at 25,000 ft, 15 m/s headwind)
    start = _point(capsys, 60_000.0, "none", 25_000.0, 15.0)["best_range"]
    end = _point(capsys, 60_000.0 - plan.transit_fuel_kg, "none", 25_000.0,
                 15.0)["best_range"]
    sr = 0.5 * (start["specific_range_mpkg"] + end["specific_range_mpkg"])
    assert plan.transit_fuel_kg == pytest.approx(300e3 / sr, rel=0.01)
    # the loiter by hand: time = fuel / fuel flow, averaged over its start and end masses
    on_station = 60_000.0 - plan.transit_fuel_kg
    leave = on_station - plan.loiter_fuel_kg
    for engine_out, got in (("none", plan.time_on_station_all_engines_s),
                            ("right", plan.time_on_station_one_engine_shut_down_s)):
        ff = 0.5 * (_point(capsys, on_station, engine_out)["best_endurance"]["fuel_flow_kgps"]
                    + _point(capsys, leave, engine_out)["best_endurance"]["fuel_flow_kgps"])
        assert got == pytest.approx(plan.loiter_fuel_kg / ff, rel=0.01)
    # bingo = the return's fuel + the reserve; everything adds up to the fuel on board
    assert plan.bingo_fuel_kg == pytest.approx(plan.return_fuel_kg + 1_441.0)
    assert plan.transit_fuel_kg + plan.loiter_fuel_kg + plan.bingo_fuel_kg == \
        pytest.approx(12_000.0, abs=1e-6)


def test_one_engine_loiter_beats_two_at_10000_ft_by_the_models_margin(model, capsys):
    r = PatrolRequest(60_000.0, 12_000.0, 1_441.0, H, H, 100e3, 100e3)
    plan = plan_patrol(model, r)
    gain = plan.time_on_station_one_engine_shut_down_s / plan.time_on_station_all_engines_s - 1
    mid = 60_000.0 - plan.transit_fuel_kg - 0.5 * plan.loiter_fuel_kg
    aeo = _point(capsys, mid, "none")["best_endurance"]["fuel_flow_kgps"]
    oei = _point(capsys, mid, "right")["best_endurance"]["fuel_flow_kgps"]
    assert gain > 0.0
    assert gain == pytest.approx(aeo / oei - 1.0, abs=0.01)     # within 1 percentage point
    assert str(round(100 * gain, 1)) in plan.reason


def test_patrol_says_no_clearly(model):
    far = plan_patrol(model, PatrolRequest(60_000.0, 12_000.0, 1_441.0, 7_620.0, H, 6_000e3,
                                           100e3))
    assert not far.feasible and "cannot be reached" in far.reason
    stuck = plan_patrol(model, PatrolRequest(60_000.0, 12_000.0, 1_441.0, 7_620.0, H, 1_800e3,
                                             1_800e3))
    assert not stuck.feasible and "reached but not left" in stuck.reason
    bad = plan_patrol(model, PatrolRequest(60_000.0, float("nan"), 1_441.0, 7_620.0, H, 1e5,
                                           1e5))
    assert not bad.feasible and "finite" in bad.reason
    light = plan_patrol(model, PatrolRequest(20_000.0, 5_000.0, 1_441.0, 7_620.0, H, 1e5, 1e5))
    assert not light.feasible and "empty" in light.reason


def test_a_wind_stamped_in_the_future_is_ignored():
    a = Advisor()
    a.update_engine_state(engines(100.0, out="right", mass=60_000.0, fuel=10_000.0),
                          received_s=100.0)
    a.update_air_data(air(100.0, heading_rad=math.pi), received_s=100.0)
    a.update_wind(WindInput(130.0, 0.0, 20.0), received_s=100.0)     # 30 s ahead of the clock
    s = a.compute(100.0).speed
    assert math.isnan(s.headwind_mps) and s.status.validity is Validity.DEGRADED
    assert "wind ignored" in s.status.reason and "ahead" in s.status.reason


@pytest.mark.parametrize("change,needle", [
    ({"reserve_fuel_kg": 20_000.0}, "reserve must be within"),
    ({"fuel_mass_kg": 20_000.0}, "above the tank capacity"),          # capacity 14,410 kg
    ({"distance_to_station_m": -1.0}, "negative"),
    ({"station_pressure_altitude_m": 1e300}, "outside the model's range"),
    ({"gross_mass_kg": 1e300}, "outside empty"),
    ({"headwind_to_station_mps": float("inf")}, "finite"),
])
def test_patrol_refuses_impossible_requests(model, change, needle):
    base = dict(gross_mass_kg=60_000.0, fuel_mass_kg=12_000.0, reserve_fuel_kg=1_441.0,
                cruise_pressure_altitude_m=7_620.0, station_pressure_altitude_m=H,
                distance_to_station_m=1e5, distance_station_to_base_m=1e5)
    plan = plan_patrol(model, PatrolRequest(**{**base, **change}))
    assert not plan.feasible and needle in plan.reason


def test_a_headwind_beyond_any_wind_is_refused_and_a_strong_one_costs_fuel(model):
    beyond = plan_patrol(model, PatrolRequest(60_000.0, 12_000.0, 1_441.0, 7_620.0, H, 1e5,
                                              1e5, headwind_to_base_mps=-400.0))
    assert not beyond.feasible and "beyond 292 kt" in beyond.reason   # 150 m/s
    calm = plan_patrol(model, PatrolRequest(60_000.0, 12_000.0, 1_441.0, 0.0, H, 1e5, 1e5))
    gale = plan_patrol(model, PatrolRequest(60_000.0, 12_000.0, 1_441.0, 0.0, H, 1e5, 1e5,
                                            headwind_to_station_mps=145.0))
    # at sea level, into 145 m/s, the ground speed is a fraction of the air speed: the
    # transit costs several times the fuel, and the loiter shrinks by as much
    assert gale.transit_fuel_kg > 3 * calm.transit_fuel_kg
    assert gale.loiter_fuel_kg == pytest.approx(calm.loiter_fuel_kg - (
        gale.transit_fuel_kg - calm.transit_fuel_kg), rel=1e-6)


def test_a_wind_stamped_backwards_is_ignored():
    """Rule S3 as for every input: a stamp before the last good one is a reset or a bad
    publisher (an equal stamp is a repeat, taken as the latest, as for air_data)."""
    a = _advisor_with(WindInput(99.0, 0.0, 20.0))
    a.update_wind(WindInput(95.0, 0.0, -20.0))
    s = a.compute(100.0).speed
    assert math.isnan(s.headwind_mps) and s.status.validity is Validity.DEGRADED
    assert "wind ignored" in s.status.reason and "backwards" in s.status.reason
    a.update_wind(WindInput(99.5, 0.0, 20.0))           # a good sample again: used
    assert a.compute(100.0).speed.headwind_mps == pytest.approx(20.0)


def test_the_live_advisors_cache_keeps_the_headwind_apart() -> None:
    """Still air first (the analysis is cached), then a 20 m/s headwind: the advised best
    range must move to the headwind's optimum (faster: physics says a headwind raises the
    best-range speed) and equal a fresh analysis with that headwind, not the cached still-air
    one (a cache key without the headwind advised M 0.4796 for 0.4970, no test failing)."""
    from advisor_inputs import air, engines

    from oei_advisor.advisor.advisor import Advisor
    from oei_advisor.advisor.inputs import WindInput
    from oei_advisor.enums import Objective, Validity
    from oei_advisor.perf.model import EngineOut, PerformanceModel
    from oei_advisor.perf.point import analyse_point

    a = Advisor()
    a.reconfigure(objective=Objective.RANGE)
    heading_north = 0.0
    a.update_engine_state(engines(1.0, mass=60_000.0, fuel=10_000.0), 1.0)
    a.update_air_data(air(1.0, 10_000, 0.45, heading_rad=heading_north), 1.0)
    still = a.compute(1.0).speed
    a.update_wind(WindInput(1.5, 0.0, -20.0), 1.5)          # from the north: a 20 m/s headwind
    a.update_engine_state(engines(2.0, mass=60_000.0, fuel=10_000.0), 2.0)
    a.update_air_data(air(2.0, 10_000, 0.45, heading_rad=heading_north), 2.0)
    windy = a.compute(2.0).speed
    assert windy.status.validity is Validity.VALID, windy.status.reason
    assert windy.headwind_mps == pytest.approx(20.0)
    assert windy.best_range.mach > still.best_range.mach + 0.005
    fresh = analyse_point(PerformanceModel(), 10_000 * 0.3048, 60_000.0, EngineOut.RIGHT,
                          usable_fuel_kg=10_000.0 - 1_441.0, mach=0.45, headwind_mps=20.0,
                          bank_toward_live_engine_rad=0.0)
    assert windy.best_range.mach == pytest.approx(fresh.best_range.mach, abs=2e-3)
