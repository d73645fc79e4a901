"""Issue 22: the turn side decided on the steady turn's own physics, held against an
independent closed loop on the simulated 737-300, stable under noisy input."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from advisor_inputs import air, engines

from oei_advisor.advisor import Advisor, AdvisorConfig, Validity
from oei_advisor.advisor.turn_advice import (
    EITHER_TOLERANCE,
    HYSTERESIS,
    decide_side,
    recommend_turn,
)
from oei_advisor.perf.atmosphere import isa
from oei_advisor.perf.model import EngineOut, PerformanceModel
from oei_advisor.perf.turning import TurnSide, turn_margins

FT = 0.3048
H10 = 10_000 * FT

# Issue 22's independent closed loop on the shipped JSBSim 737-300 (10,000 ft, 60 t, right
# engine out, M 0.40, 20° zero-sideslip level turns): rudder 4.29° left, 3.51° right. The
# issue asks for the model within 15 %.
SIM_RUDDER_DEG = {"left": 4.29, "right": 3.51}
RUDDER_TOLERANCE = 0.15


@pytest.fixture(scope="module")
def model() -> PerformanceModel:
    return PerformanceModel()


def test_turn_rudder_matches_the_closed_loop_and_the_side_is_its_wider_one(model) -> None:
    m = turn_margins(model, 0.40, H10, 60_000.0, EngineOut.RIGHT, math.radians(20.0))
    for name, side in (("left", m.left), ("right", m.right)):
        assert math.degrees(side.rudder_rad) == pytest.approx(SIM_RUDDER_DEG[name],
                                                              rel=RUDDER_TOLERANCE), name
        assert side.sideslip_rad == 0.0 and side.held
    rec = recommend_turn(m)
    # the sim flew the right turn with less rudder: the larger margin is the right turn's
    assert rec.preferred is TurnSide.RIGHT
    assert "toward the dead engine" in rec.reason and "§6.5.3, not a turn" in rec.reason
    # the straight-flight banked Vmca is still there, for what it is: toward the dead engine
    # it sits at the one-engine Vmax (the issue: 165 m/s)
    assert m.right.banked_vmca_tas_mps == pytest.approx(165.0, abs=3.0)
    assert m.left.banked_vmca_tas_mps < m.right.banked_vmca_tas_mps


def test_left_engine_out_mirrors(model) -> None:
    r = turn_margins(model, 0.40, H10, 60_000.0, EngineOut.RIGHT)
    lo = turn_margins(model, 0.40, H10, 60_000.0, EngineOut.LEFT)
    assert recommend_turn(lo).preferred is TurnSide.LEFT
    assert lo.left.rudder_rad == pytest.approx(-r.right.rudder_rad, abs=1e-12)
    assert lo.left.margin_fraction == pytest.approx(r.right.margin_fraction, abs=1e-12)


def test_at_the_advised_endurance_speed_the_side_is_not_none(model) -> None:
    """The issue's condition at its advised endurance speed (where the old rule said NONE,
    "neither side can hold a 20° bank"), through the core's what-if."""
    adv = Advisor()
    t = 10.0
    a = adv.evaluate(air(t, 10_000.0, 0.0), engines(t, "right", mass=60_000.0, fuel=8_000.0),
                     adv.config.objective)
    assert a.speed.status.validity is Validity.VALID
    rec = a.turn.recommendation
    assert rec.preferred is TurnSide.RIGHT, rec.reason
    assert a.turn.status.validity is Validity.VALID
    assert rec.left.held and rec.right.held


def test_none_only_when_neither_turn_can_be_held(model) -> None:
    slow = turn_margins(model, 0.22, H10, 60_000.0, EngineOut.RIGHT)    # below the stall
    assert not (slow.left.held or slow.right.held)
    rec = recommend_turn(slow)
    assert rec.preferred is TurnSide.NONE and "neither side" in rec.reason
    # one side beyond its limit: the other, whatever the margins say
    m = turn_margins(model, 0.40, H10, 60_000.0, EngineOut.RIGHT)
    only_left = replace(m, right=replace(m.right, held=False))
    assert recommend_turn(only_left).preferred is TurnSide.LEFT


def test_either_when_both_wide_and_alike() -> None:
    assert decide_side(0.5 * EITHER_TOLERANCE, True, None) is TurnSide.EITHER
    assert decide_side(0.5 * EITHER_TOLERANCE, False, None) is TurnSide.LEFT
    assert decide_side(-2 * EITHER_TOLERANCE, True, None) is TurnSide.RIGHT


def test_the_hysteresis_holds_a_side_against_noise_at_the_boundary() -> None:
    """d noisy around a boundary: without hysteresis the side flips tens of times; with it,
    at most once (a planted fault, hysteresis 0, turns this red)."""
    rng = np.random.default_rng(22)
    d = EITHER_TOLERANCE + rng.normal(0.0, HYSTERESIS / 3.0, 12_000)

    def flips(h: float) -> int:
        prev, n = None, 0
        for x in d:
            side = decide_side(float(x), True, prev, hysteresis=h)
            n += prev is not None and side is not prev
            prev = side
        return n

    assert flips(0.0) > 100
    assert flips(HYSTERESIS) <= 1
    # a real change of side still comes through
    assert decide_side(-EITHER_TOLERANCE - 2 * HYSTERESIS, True, TurnSide.LEFT) is \
        TurnSide.RIGHT


def test_ten_minutes_of_noisy_steady_input_never_flip_the_side() -> None:
    """10 minutes at 20 Hz at the advised endurance speed of the issue's condition, with the
    air data's noise (TAS/Mach 1 m/s 1σ, altitude 5 m, static temperature 0.1 K): the side
    stays RIGHT in every advisory, never NONE. (The gross mass comes from the fuel totaliser,
    smooth: not a noisy input.)"""
    probe = Advisor()
    at = probe.evaluate(air(0.0, 10_000.0, 0.0), engines(0.0, "right", mass=60_000.0,
                                                         fuel=8_000.0), probe.config.objective)
    mach0 = at.speed.target_mach
    adv = Advisor(AdvisorConfig())
    rng = np.random.default_rng(2022)
    a0 = float(isa(H10).speed_of_sound_mps)
    sides = set()
    n = 20 * 600
    noise = rng.normal(size=(n, 3))
    for i in range(n):
        t = 1.0 + i / 20.0
        mach = mach0 + noise[i, 0] * 1.0 / a0
        sample = air(t, 10_000.0 + noise[i, 1] * 5.0 / FT, mach,
                     static_temperature_k=float(isa(H10).temperature_k) + 0.1 * noise[i, 2])
        adv.update_air_data(sample)
        adv.update_engine_state(engines(t, "right", mass=60_000.0, fuel=8_000.0))
        rec = adv.compute(t + 0.01).turn.recommendation
        sides.add(rec.preferred)
    assert sides == {TurnSide.RIGHT}


def test_the_demo_summarys_turn_verdict_can_fail() -> None:
    """The mission report judges the flown turns on the advice's criterion; a planted fault
    (the advised side swapped) turns AGREE into DISAGREE."""
    from oei_advisor.report.mission_report import (
        MissionSummary,
        TurnRecord,
        control_limits,
        turn_verdict,
    )

    def record(side: str, rudder_deg: float, aileron_deg: float) -> TurnRecord:
        return TurnRecord(side, 0.0, 60.0, 40.0, math.radians(20.0), math.radians(rudder_deg),
                          math.radians(aileron_deg), 0.1, 0.05, 0.0)

    s = MissionSummary(duration_s=100.0, advised_turn_side="RIGHT",
                       turns=[record("LEFT", 4.45, -0.70), record("RIGHT", 3.67, -0.78)])
    assert turn_verdict(s, control_limits()).endswith(": AGREE")
    assert turn_verdict(replace(s, advised_turn_side="LEFT"), control_limits()).endswith(
        ": DISAGREE")
    # the aileron counts when it is the tighter control
    tight = replace(s, turns=[record("LEFT", 4.45, -0.70), record("RIGHT", 3.67, -22.0)])
    assert turn_verdict(tight, control_limits()).endswith(": DISAGREE")
