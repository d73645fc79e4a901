"""Trim (Eq. 19-25) solves its equations; OEI turning (§6.5, Tables 24/25) behaves as the
thesis says qualitatively; a left engine out mirrors a right engine out."""

from __future__ import annotations

import math

import numpy as np
import pytest

from oei_advisor.advisor.turn_advice import preferred_turn
from oei_advisor.perf.atmosphere import FT_TO_M, isa
from oei_advisor.perf.model import EngineOut, PerformanceModel
from oei_advisor.perf.trim import (
    aileron_for_zero_roll_rad,
    lateral_matrix,
    lateral_trim,
    longitudinal_trim,
    max_sideslip_rad,
    rudder_for_sideslip_rad,
)
from oei_advisor.perf.turn_trim import steady_turn
from oei_advisor.perf.turning import TurnSide

H10 = 10000 * FT_TO_M


@pytest.fixture(scope="module", params=["thesis", "corrected"])
def model(request: pytest.FixtureRequest) -> PerformanceModel:
    return PerformanceModel(variant=request.param)


def test_longitudinal_trim_satisfies_eq19(model: PerformanceModel) -> None:
    a = model.aircraft.aero
    cl = np.array([0.3, 0.6, 0.9])
    t = longitudinal_trim(a, cl)
    lift = a.cl0 + a.cl_alpha_per_rad * t.angle_of_attack_rad + a.cl_delta_e_per_rad * \
        t.elevator_rad
    moment = a.cm0 + a.cm_alpha_per_rad * t.angle_of_attack_rad + a.cm_delta_e_per_rad * \
        t.elevator_rad
    assert np.allclose(lift, cl) and np.allclose(moment, 0.0)
    # §4.9.2: at 35 kft, M 0.78, MTOW the elevator is about -2° (nose-down trim)
    lf = model.level_flight(0.78, 35000 * FT_TO_M, 62820.0)
    assert math.degrees(float(lf.elevator_rad)) == pytest.approx(-2.0, abs=1.0)


@pytest.mark.parametrize("mode", ["bank", "sideslip"])
def test_lateral_trim_solves_eq20(model: PerformanceModel, mode: str) -> None:
    a = model.aircraft.aero
    w_qs, cn_t = np.array([0.4, 0.8]), np.array([0.004, 0.012])
    kw = {"bank_rad": -math.radians(5)} if mode == "bank" else {"sideslip_rad": 0.0}
    t = lateral_trim(a, w_qs, cn_t, **kw)
    x = np.stack([t.sideslip_rad, t.aileron_rad, t.rudder_rad], axis=-1)
    lhs = x @ lateral_matrix(a).T
    rhs = np.stack([-w_qs * np.sin(t.bank_rad), np.zeros(2), -cn_t], axis=-1)
    assert np.allclose(lhs, rhs, atol=1e-12)


def test_eq23_to_25_consistency(model: PerformanceModel) -> None:
    a = model.aircraft.aero
    cn_t = 0.006
    beta_max = max_sideslip_rad(a, cn_t)               # Eq. 23: free controls
    assert rudder_for_sideslip_rad(a, cn_t, beta_max) == pytest.approx(0.0, abs=1e-12)
    dr = rudder_for_sideslip_rad(a, cn_t, 0.0)         # Eq. 24: zero sideslip, no aileron
    assert dr > 0                                      # right engine out -> left (positive) rudder
    da = aileron_for_zero_roll_rad(a, 0.0, dr)         # Eq. 25
    assert a.cl_delta_a_per_rad * da + a.cl_delta_r_per_rad * dr == pytest.approx(0.0, abs=1e-12)


def test_right_engine_out_trim_signs(model: PerformanceModel) -> None:
    lf = model.level_flight(0.45, H10, 60000.0, EngineOut.RIGHT)
    assert float(lf.yawing_moment_nm) > 0          # nose-right moment from the live left engine
    assert float(lf.rudder_rad) > 0                # left rudder
    assert float(lf.bank_rad) < 0                  # left wing down (toward the live engine)
    assert float(lf.trim_drag_fraction) > 0


def test_left_engine_out_mirrors_right(model: PerformanceModel) -> None:
    r = model.level_flight(0.45, H10, 60000.0, EngineOut.RIGHT)
    left = model.level_flight(0.45, H10, 60000.0, EngineOut.LEFT)
    for name in ("rudder_rad", "aileron_rad", "bank_rad", "sideslip_rad", "yawing_moment_nm"):
        assert float(getattr(left, name)) == pytest.approx(-float(getattr(r, name)), abs=1e-12)
    assert float(left.drag_n) == pytest.approx(float(r.drag_n), rel=1e-12)
    tr = preferred_turn(model, 0.45, H10, 60000.0, EngineOut.RIGHT)
    tl = preferred_turn(model, 0.45, H10, 60000.0, EngineOut.LEFT)
    mirror = {TurnSide.LEFT: TurnSide.RIGHT, TurnSide.RIGHT: TurnSide.LEFT}
    assert tl.preferred is mirror[tr.preferred]
    if model.name == "corrected":
        # the steady turn toward the dead engine leaves the larger margin (issue 22); the
        # thesis variant's Table 8 aileron power (0.046/rad) makes the aileron the tighter
        # control, and the sides' aileron margins are within 1 % there
        assert tr.preferred is TurnSide.RIGHT
    assert tl.right.banked_vmca_tas_mps == pytest.approx(tr.left.banked_vmca_tas_mps, rel=1e-9)
    assert tl.right.rudder_rad == pytest.approx(-tr.left.rudder_rad, abs=1e-12)
    assert tl.right.aileron_rad == pytest.approx(-tr.left.aileron_rad, abs=1e-12)
    assert tl.right.turn_min_tas_mps == pytest.approx(tr.left.turn_min_tas_mps, rel=1e-9)


@pytest.mark.parametrize("bank_deg", [10.0, 30.0, 45.0, 60.0])
def test_table24_bank_toward_live_engine_is_better(model: PerformanceModel,
                                                   bank_deg: float) -> None:
    """Table 24 / §6.5.2 (qualitative): with the right engine out, banking toward the live
    (left) engine needs less rudder and gives a lower Vmca than banking toward the dead one.
    (The thesis variant has no straight-flight trim at 60°: the next test.)"""
    if bank_deg == 60.0 and model.name == "thesis":
        pytest.skip("no straight-flight trim at 60° in the thesis variant: held by the next test")
    bank = math.radians(bank_deg)
    toward_live = model.level_flight(0.40, H10, 62820.0, EngineOut.RIGHT, bank_rad=-bank)
    toward_dead = model.level_flight(0.40, H10, 62820.0, EngineOut.RIGHT, bank_rad=bank)
    assert abs(float(toward_live.rudder_rad)) < abs(float(toward_dead.rudder_rad))
    turn = preferred_turn(model, 0.40, H10, 62820.0, EngineOut.RIGHT, bank)
    assert turn.left.banked_vmca_tas_mps < turn.right.banked_vmca_tas_mps


def test_no_straight_flight_trim_at_60_deg_bank_is_nan_and_beyond_limits() -> None:
    """At 60° of bank in straight flight the sideslip the bank needs (~40-60°) makes the
    controls' trim drag outgrow any thrust: the drag balance has no root. The model says so
    (NaN, and the trim check names the limit) instead of a number from an unconverged
    iteration (the pre-issue-11 core gave 36° and 77° of rudder, 1,800 % trim drag)."""
    from oei_advisor.perf.point import trim_state
    model = PerformanceModel(variant="thesis")         # its 9 m engine arm (Table 13)
    bank = math.radians(60.0)
    for sign in (-1.0, 1.0):
        lf = model.level_flight(0.40, H10, 62820.0, EngineOut.RIGHT, bank_rad=sign * bank)
        assert math.isnan(float(lf.rudder_rad)) and math.isnan(float(lf.drag_n))
        assert trim_state(model, lf).limiting_surface != ""


def test_table25_steady_turn_needs_more_controls_than_trim(model: PerformanceModel) -> None:
    """Table 25 (qualitative): a 20° level turn with the right engine out needs more elevator
    (pitch-up, i.e. more negative δe) and α than straight flight, and rudder of the same sign
    as the OEI trim rudder on both sides; more toward the live engine (its yaw rate's damping
    adds to the thrust moment), less toward the dead one."""
    t = steady_turn(model, 0.45, isa(H10), 60000.0, EngineOut.RIGHT,
                    np.radians([0.0, 20.0, -20.0]))
    trim, right, left = 0, 1, 2
    assert t.elevator_rad[right] < t.elevator_rad[trim]
    assert t.elevator_rad[left] < t.elevator_rad[trim]
    assert t.angle_of_attack_rad[right] > t.angle_of_attack_rad[trim]
    assert np.all(t.rudder_rad > 0)
    assert t.rudder_rad[left] > t.rudder_rad[right]
    # with all engines operating the turn controls are mirror images
    aeo = steady_turn(model, 0.45, isa(H10), 60000.0, EngineOut.NONE, np.radians([20.0, -20.0]))
    assert aeo.rudder_rad[0] == pytest.approx(-aeo.rudder_rad[1], abs=1e-12)
    assert aeo.aileron_rad[0] == pytest.approx(-aeo.aileron_rad[1], abs=1e-12)


def test_all_engines_operating_has_no_preference(model: PerformanceModel) -> None:
    turn = preferred_turn(model, 0.45, H10, 60000.0, EngineOut.NONE)
    assert turn.preferred is TurnSide.EITHER


def test_minimum_turn_radius_eq46_to_48_consistent(model: PerformanceModel) -> None:
    """Eq. 46-48: at V(Rmin) with n(Rmin) the level-turn radius V²/(g√(n²-1)) (Eq. 45 with
    Eq. 40) is R_min, and a neighbouring speed, flown at its own sustained n, turns wider."""
    from oei_advisor.perf.turning import minimum_turn_radius

    thrust = 80_000.0
    r_min, n_r, v_r = minimum_turn_radius(model, H10, 62820.0, thrust)
    assert n_r > 1.0 and v_r > 0
    g = 9.80665
    assert v_r**2 / (g * math.sqrt(n_r**2 - 1.0)) == pytest.approx(r_min, rel=1e-9)
    a = model.aircraft.aero
    from oei_advisor.perf.atmosphere import isa

    rho = float(isa(H10).density_kgpm3)
    w_s = 62820.0 * g / model.wing_area_m2

    def radius(v: float) -> float:      # Eq. 39 with thrust T, then Eq. 45/40
        q = 0.5 * rho * v**2
        n2 = q / (a.k_induced_clean * w_s) * (thrust / (62820.0 * g) - q * a.cd0_clean / w_s)
        return v**2 / (g * math.sqrt(n2 - 1.0))
    assert radius(v_r * 0.9) > r_min and radius(v_r * 1.1) > r_min
