"""Issue 5: the autopilot's control laws, without JSBSim."""

from __future__ import annotations

import math

import pytest

from oei_advisor.sim.autopilot import Autopilot, Sensors, Targets, wrap_pi


def level(**kw) -> Sensors:
    base = dict(altitude_m=3000.0, vertical_speed_mps=0.0, tas_mps=150.0, pitch_rad=0.05,
                pitch_rate_radps=0.0, roll_rad=0.0, roll_rate_radps=0.0, heading_rad=1.0,
                yaw_rate_radps=0.0, sideslip_rad=0.0, live_side_sign=0)
    base.update(kw)
    return Sensors(**base)


def targets(**kw) -> Targets:
    base = dict(altitude_m=3000.0, tas_mps=150.0, heading_rad=1.0)
    base.update(kw)
    return Targets(**base)


def test_signs_of_every_loop() -> None:
    ap = Autopilot()
    below = ap.update(level(altitude_m=2900.0), targets(), 0.01)
    above = Autopilot().update(level(altitude_m=3100.0), targets(), 0.01)
    assert below.elevator < above.elevator          # climb: trailing edge up (negative)
    slow = Autopilot().update(level(tas_mps=140.0), targets(), 0.01)
    fast = Autopilot().update(level(tas_mps=160.0), targets(), 0.01)
    assert slow.throttle > fast.throttle
    right = Autopilot().update(level(heading_rad=0.9), targets(), 0.01)
    left = Autopilot().update(level(heading_rad=1.1), targets(), 0.01)
    assert right.aileron > 0 > left.aileron        # heading to the right: roll right
    slip = Autopilot().update(level(sideslip_rad=0.02), targets(), 0.01)
    assert slip.rudder < 0                         # wind from the right: nose right (TE right)


def test_oei_bank_toward_live_engine() -> None:
    for live in (-1, 1):
        ap = Autopilot()
        ap.update(level(live_side_sign=live), targets(oei_bank_rad=math.radians(5)), 0.01)
        assert ap.bank_command_rad == pytest.approx(live * math.radians(5))
    held = Autopilot()
    held.update(level(live_side_sign=1, heading_rad=0.5), targets(lateral_mode="bank"), 0.01)
    assert held.bank_command_rad == pytest.approx(math.radians(5))   # held despite the error


def test_turn_uses_commanded_bank_and_saturates() -> None:
    ap = Autopilot()
    ap.update(level(), targets(bank_rad=math.radians(-20)), 0.01)
    assert ap.bank_command_rad == pytest.approx(math.radians(-20))
    ap.update(level(), targets(bank_rad=math.radians(80)), 0.01)
    assert ap.bank_command_rad == pytest.approx(ap.gains.max_bank_rad)
    c = Autopilot().update(level(altitude_m=0.0, tas_mps=10.0, heading_rad=3.0,
                                 sideslip_rad=1.0), targets(), 0.01)
    for v in (c.elevator, c.aileron, c.rudder):
        assert -1.0 <= v <= 1.0
    assert 0.0 <= c.throttle <= 1.0


def test_integrators_are_clamped() -> None:
    ap = Autopilot()
    for _ in range(100_000):
        ap.update(level(sideslip_rad=0.5, heading_rad=0.0), targets(), 0.1)
    assert abs(ap._i_rudder) <= ap.gains.max_rudder_int
    assert abs(ap._i_heading) <= ap.gains.max_heading_int_rad
    assert abs(ap._i_bank) <= ap.gains.max_bank_int


def test_speed_protection_trades_height_for_speed() -> None:
    g = Autopilot().gains
    deficit = 20.0
    # too slow and not gaining speed: even with the target altitude above, nose down
    slow = Autopilot().update(level(tas_mps=150.0 - deficit), targets(altitude_m=3050.0), 0.01)
    ok = Autopilot().update(level(tas_mps=150.0), targets(altitude_m=3050.0), 0.01)
    assert slow.elevator > ok.elevator
    assert deficit > g.speed_protection_margin_mps
    # accelerating toward a new, higher target speed is not a reason to descend
    stuck, gaining = Autopilot(), Autopilot()
    for i in range(600):
        stuck.update(level(tas_mps=130.0), targets(altitude_m=3050.0), 0.01)
        gaining.update(level(tas_mps=130.0 + 0.5 * i * 0.01), targets(altitude_m=3050.0), 0.01)
    assert stuck.vertical_speed_command_mps < 0 < gaining.vertical_speed_command_mps


def test_roll_loop_converges_on_a_toy_plant() -> None:
    """A first-order roll plant (p' = 2(δa - p)·1.5): the aileron loop settles the bank."""
    ap = Autopilot()
    phi = p = 0.0
    dt = 1 / 120
    for _ in range(120 * 20):
        c = ap.update(level(roll_rad=phi, roll_rate_radps=p), targets(bank_rad=0.3), dt)
        p += dt * 2.0 * (1.5 * c.aileron - p)
        phi += dt * p
    assert phi == pytest.approx(0.3, abs=0.01)


def test_wrap_pi() -> None:
    assert wrap_pi(3 * math.pi / 2) == pytest.approx(-math.pi / 2)
    assert wrap_pi(-3 * math.pi / 2) == pytest.approx(math.pi / 2)


def test_unknown_lateral_mode() -> None:
    with pytest.raises(ValueError, match="lateral mode"):
        Autopilot().update(level(), targets(lateral_mode="wobble"), 0.01)
