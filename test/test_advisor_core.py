"""Issue 4: the advisor core, without ROS."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest
from advisor_inputs import air, engines

from oei_advisor.advisor import Advisor, AdvisorConfig, Validity
from oei_advisor.advisor.inputs import EngineInput
from oei_advisor.enums import Objective
from oei_advisor.perf.model import EngineOut
from oei_advisor.perf.turning import TurnSide

# The band the physics documents (README, "Advisor": corrected model, 10,000 ft, 62,820 kg,
# one engine out): best-range Mach 0.44-0.53, best-endurance Mach 0.33-0.42. The thesis's
# Table 15 puts them at 0.53 (0.50 in Table 16) and 0.40.
BEST_RANGE_BAND = (0.44, 0.53)
BEST_ENDURANCE_BAND = (0.33, 0.42)


def advise(out: str = "right", t: float = 100.0, **cfg) -> tuple[Advisor, object]:
    adv = Advisor(AdvisorConfig(**cfg))
    adv.update_air_data(air(t))
    adv.update_engine_state(engines(t, out))
    return adv, adv.compute(t + 0.1)


@pytest.mark.parametrize("out,live_sign", [("right", +1), ("left", -1)])
def test_oei_advisory_at_10kft_mtow(out: str, live_sign: int) -> None:
    _, a = advise(out)
    assert a.speed.status.validity is Validity.VALID
    assert a.engine_out is EngineOut(out)
    assert BEST_RANGE_BAND[0] <= a.speed.best_range.mach <= BEST_RANGE_BAND[1]
    assert BEST_ENDURANCE_BAND[0] <= a.speed.best_endurance.mach <= BEST_ENDURANCE_BAND[1]
    assert a.speed.best_endurance.mach < a.speed.best_range.mach
    assert a.speed.target_mach == pytest.approx(a.speed.best_endurance.mach)  # default objective
    rec = a.turn.recommendation
    # the steady turn toward the dead engine leaves the larger control margin (issue 22)
    assert rec.preferred is (TurnSide.RIGHT if out == "right" else TurnSide.LEFT)
    # rudder pushes toward the live engine: +δr is nose-left (toward a live left engine)
    assert a.trim.present.rudder_rad * live_sign > 0
    assert a.trim.advised.rudder_rad * live_sign > 0
    assert a.speed.vmca_tas_mps < a.speed.best_endurance.tas_mps
    assert a.speed.altitude_holdable and math.isnan(a.speed.driftdown_altitude_m)
    assert a.speed.engine_operative == ((out != "left"), (out != "right"))


def test_range_objective_and_runtime_switch() -> None:
    adv, a = advise("right")
    assert a.speed.objective is Objective.ENDURANCE
    adv.reconfigure(objective=Objective.RANGE)
    b = adv.compute(100.2)
    assert b.speed.objective is Objective.RANGE
    assert b.speed.target_mach == pytest.approx(b.speed.best_range.mach)
    assert b.speed.target_mach > a.speed.target_mach


def test_aeo_answers_the_shutdown_question() -> None:
    _, a = advise("none")
    assert a.engine_out is EngineOut.NONE
    assert a.turn.recommendation.preferred is TurnSide.EITHER
    assert a.speed.shutdown_altitude_holdable
    gain = a.speed.shutdown_endurance_gain_fraction
    assert math.isfinite(gain)
    assert gain == pytest.approx(a.speed.one_engine_out_best_endurance_s /
                                 a.speed.best_endurance.endurance_s - 1.0)
    # the thesis: OEI endurance better than AEO at low altitude (11-14 %, Table 16)
    assert 0.0 < gain < 0.3


def test_shutdown_not_possible_high_up() -> None:
    adv = Advisor()
    adv.update_air_data(air(5.0, alt_ft=30000.0, mach=0.74))
    adv.update_engine_state(engines(5.0, "none"))
    a = adv.compute(5.1)
    assert a.speed.status.validity is Validity.VALID
    assert not a.speed.shutdown_altitude_holdable
    assert math.isnan(a.speed.shutdown_endurance_gain_fraction)


def test_driftdown_when_altitude_cannot_be_held() -> None:
    adv = Advisor()
    adv.update_air_data(air(5.0, alt_ft=25000.0, mach=0.6))
    adv.update_engine_state(engines(5.0, "right"))
    a = adv.compute(5.1)
    assert not a.speed.altitude_holdable
    assert 0 < a.speed.driftdown_altitude_m < a.speed.ceiling_m + 1 < 25000 * 0.3048
    assert a.speed.target_tas_mps == pytest.approx(a.speed.driftdown_tas_mps)
    assert "drift down" in a.speed.status.reason


BAD_CASES = {
    "nan mach": (lambda: air(100.0, mach=float("nan")), None, "Mach is nan"),
    "inf altitude": (lambda: air(100.0, alt_ft=float("inf")), None, "pressure altitude is inf"),
    "mach zero": (lambda: air(100.0, mach=0.0), None, "Mach 0.000 is outside"),
    "altitude out of range": (lambda: air(100.0, alt_ft=60000.0), None, "outside the model"),
    "negative mass": (None, lambda: engines(100.0, mass=-5.0), "below the operating empty mass"),
    "mass above mtow": (None, lambda: engines(100.0, mass=70000.0), "above MTOW"),
    "fuel above capacity": (None, lambda: engines(100.0, fuel=20000.0), "above the capacity"),
    "nan fuel": (None, lambda: engines(100.0, fuel=float("nan")), "fuel mass is nan"),
}


@pytest.mark.parametrize("case", BAD_CASES)
def test_bad_input_is_invalid_with_reason_and_recovers(case: str) -> None:
    make_air, make_eng, words = BAD_CASES[case]
    adv = Advisor()
    adv.update_air_data(make_air() if make_air else air(100.0))
    adv.update_engine_state(make_eng() if make_eng else engines(100.0))
    a = adv.compute(100.1)
    for advisory in (a.speed, a.trim, a.turn):
        assert advisory.status.validity is Validity.INVALID
        assert words in advisory.status.reason
    assert math.isnan(a.speed.target_mach)
    assert any(d.level == 2 and words in d.message for d in a.diagnostics)
    adv.update_air_data(air(101.0))
    adv.update_engine_state(engines(101.0))
    b = adv.compute(101.1)
    assert b.speed.status.validity is Validity.VALID


def test_stale_inputs() -> None:
    adv, a = advise("right", t=100.0, staleness_timeout_s=0.5)
    assert a.speed.status.validity is Validity.VALID
    late = adv.compute(100.8)
    assert late.speed.status.validity is Validity.INVALID
    assert "stale" in late.speed.status.reason and "0.80 s old" in late.speed.status.reason
    adv.update_air_data(air(100.9))
    adv.update_engine_state(engines(100.9))
    assert adv.compute(101.0).speed.status.validity is Validity.VALID


def test_stamps_going_backwards() -> None:
    adv, _ = advise("right", t=100.0)
    adv.update_air_data(air(99.0))
    a = adv.compute(100.2)
    assert a.speed.status.validity is Validity.INVALID
    assert "went backwards by 1.000 s" in a.speed.status.reason
    adv.update_air_data(air(100.3))          # time moves forward again: recovers
    assert adv.compute(100.35).speed.status.validity is Validity.VALID


def test_waiting_for_inputs() -> None:
    adv = Advisor()
    a = adv.compute(0.0)
    assert a.speed.status.validity is Validity.INVALID
    assert "waiting for air_data" in a.speed.status.reason


@pytest.mark.parametrize("engine,words", [
    (EngineInput(1, 1, True, 0.12, 0.0), "running flag says running"),
    (EngineInput(1, 1, False, 0.85, 0.6), "says not running but N1 is 85 % and fuel flow 0.600"),
    (EngineInput(1, 1, True, 0.85, 0.0), "fuel flow 0.000 kg/s"),
    (EngineInput(1, 0, True, 0.85, 0.6), "not one left and one right"),
])
def test_contradictory_engine_data_is_reported(engine: EngineInput, words: str) -> None:
    adv = Advisor()
    adv.update_air_data(air(10.0))
    state = engines(10.0, "none")
    adv.update_engine_state(replace(state, engines=(state.engines[0], engine)))
    a = adv.compute(10.1)
    assert a.speed.status.validity is Validity.INVALID
    assert words in a.speed.status.reason
    assert a.engine_out is None


def test_both_engines_out_gives_best_glide() -> None:
    _, a = advise("both")
    assert a.speed.status.validity is Validity.INVALID
    assert "both engines out" in a.speed.status.reason
    assert 100.0 < a.speed.best_glide_tas_mps < 200.0


def test_engine_change_is_signalled() -> None:
    adv = Advisor()
    adv.update_air_data(air(1.0))
    assert adv.update_engine_state(engines(1.0, "none"))
    assert not adv.update_engine_state(engines(1.1, "none"))
    assert adv.update_engine_state(engines(1.2, "right"))


def test_deterministic() -> None:
    _, a = advise("right")
    _, b = advise("right")
    assert repr(a) == repr(b)          # repr: NaN fields compare unequal with ==
    _, c = advise("left")
    assert repr(a) != repr(c)


def test_perf_factor_converges_and_scales_predictions() -> None:
    """Synthetic fuel flow 28 % above the model (the JSBSim 737's excess at 10 kft OEI): the
    factor reaches 1.28 ± 0.02 within 150 s of steady flight (tau 30 s), and the predicted
    endurance drops by the same factor."""
    adv = Advisor()
    t, mach = 0.0, 0.42
    base = None
    model = adv.model
    lf = model.level_flight(mach, 3048.0, 62820.0, EngineOut.RIGHT)
    synthetic = 1.28 * float(lf.fuel_flow_kgps)
    while t <= 150.0:
        adv.update_air_data(air(t, mach=mach))
        adv.update_engine_state(engines(t, "right", ff_each=synthetic))
        if base is None:
            base = adv.compute(t).speed.best_endurance.endurance_s
        t += 0.1
    assert adv.perf.factor == pytest.approx(1.28, abs=0.02)
    after = adv.compute(t).speed
    assert after.perf_factor == pytest.approx(adv.perf.factor)
    assert after.best_endurance.endurance_s == pytest.approx(base / adv.perf.factor, rel=0.01)


def test_perf_factor_ignores_unsteady_flight_and_can_be_fixed() -> None:
    adv = Advisor(AdvisorConfig(perf_factor_mode="estimate"))
    for i in range(300):                       # climbing at 5 m/s: not steady
        t = i * 0.1
        adv.update_air_data(air(t, vertical_speed_mps=5.0))
        adv.update_engine_state(engines(t, "right", ff_each=1.2))
    assert adv.perf.factor == 1.0 and adv.perf.samples == 0
    adv.reconfigure(perf_factor_mode="fixed", perf_factor_value=1.1)
    adv.update_air_data(air(40.0))
    adv.update_engine_state(engines(40.0, "right"))
    assert adv.compute(40.1).speed.perf_factor == pytest.approx(1.1)


def test_engine_spooling_down_is_out_not_contradictory() -> None:
    """Just after a shutdown the fan is still at 70 % N1 with no fuel: the engine is out (the
    advisory is valid at once, with a note), not a contradiction."""
    adv = Advisor()
    adv.update_air_data(air(10.0))
    state = engines(10.0, "none")
    spooling = EngineInput(1, 1, False, 0.70, 0.0)
    assert adv.update_engine_state(replace(state, engines=(state.engines[0], spooling)))
    a = adv.compute(10.1)
    assert a.speed.status.validity is Validity.VALID
    assert a.engine_out is EngineOut.RIGHT
    assert "spooling down" in a.speed.status.reason


def test_the_outputs_are_the_same_with_caching_off() -> None:
    """One cache, whose entries are computed at their key's bucket centre (issue 25): the
    advisories cannot depend on which sample filled an entry. A flight of 120 samples through
    an advisor that caches (64 entries) and one that keeps nothing, the same inputs in the
    same order: every advisory, every what-if and the perf factor are the same to the bit
    (repr: NaN equals NaN). The flight wanders over 9,000-11,000 ft, M 0.40-0.46, 62.8 to
    61 t, loses its right engine at t = 130 s, gets a wind at t = 150 s, and revisits its
    early conditions (cache hits on entries another sample filled)."""
    from oei_advisor.advisor.inputs import WindInput

    cached, uncached = Advisor(), Advisor(cache_size=0)
    seen: list[tuple[str, str]] = []
    for k in range(120):
        t = 100.0 + k * 0.5
        j = k % 40                                  # the second and third passes revisit
        a = air(t, alt_ft=9_000 + 50.0 * j + 0.37 * k, mach=0.40 + 0.0015 * j,
                heading_rad=1.0)
        e = engines(t, "right" if t >= 130.0 else "none", mass=62_820.0 - 15.0 * k,
                    fuel=14_000.0 - 15.0 * k, ff_each=0.6 + 0.0005 * j)
        outs = []
        for adv in (cached, uncached):
            adv.update_air_data(a, received_s=t)
            adv.update_engine_state(e, received_s=t)
            if t >= 150.0:
                adv.update_wind(WindInput(t, 3.0, -8.0), received_s=t)
            outs.append(repr(adv.compute(t + 0.01)))
        seen.append((outs[0], outs[1]))
        assert outs[0] == outs[1], f"sample {k}"
    assert cached.perf.factor == uncached.perf.factor
    for mach in (0.0, 0.43):
        what_ifs = [repr(adv.evaluate(air(1.0, 12_000, mach), engines(1.0, mass=60_000.0),
                                      Objective.RANGE, headwind=4.0))
                    for adv in (cached, uncached)]
        assert what_ifs[0] == what_ifs[1]
    assert len({s for s, _ in seen}) == len(seen)      # the flight did move
