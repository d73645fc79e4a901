"""Issue 10: property tests of the advisor core (hypothesis).

1. No VALID advisory from any input that breaks a validity rule (advisor/input_checks.py).
2. A VALID advisory has no NaN in the fields that the messages do not document as NaN, and
   its advised speed lies inside the envelope's hard limits (stall, Vmo/Mmo).
"""

from __future__ import annotations

import math
from dataclasses import replace

import pytest
from advisor_inputs import air, engines
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from oei_advisor.advisor import Advisor, AdvisorConfig, Validity
from oei_advisor.perf.atmosphere import FT_TO_M, cas_from_mach, isa

T = 5_000.0
ADVISOR = Advisor(AdvisorConfig(perf_factor_mode="frozen"))
SETTINGS = settings(max_examples=150, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])

huge = st.floats(min_value=1e6, max_value=1e308) | st.just(float("inf"))
nan = st.just(float("nan"))

# each breaker: (what it breaks, a strategy of (air kwargs, engine kwargs, ahead_s, received))
BREAKERS = {
    "Mach not a number / out of range": st.tuples(
        st.fixed_dictionaries({"mach": nan | huge | st.floats(-1e3, 0.0) |
                               st.floats(0.951, 50.0)}), st.just({})),
    "altitude out of range": st.tuples(
        st.fixed_dictionaries({"alt_ft": nan | huge.map(lambda x: x) |
                               st.floats(-1e6, -1000.0) | st.floats(45_000.0, 1e7)}),
        st.just({})),
    "roll beyond 90°": st.tuples(
        st.fixed_dictionaries({"roll_rad": st.floats(1.571, 1e300) | st.floats(-1e300, -1.571) |
                               nan}), st.just({})),
    "vertical speed beyond 100 m/s": st.tuples(
        st.fixed_dictionaries({"vertical_speed_mps": st.floats(100.01, 1e300) |
                               st.floats(-1e300, -100.01) | nan}), st.just({})),
    "airspeed below half the stall speed": st.tuples(
        st.fixed_dictionaries({"mach": st.floats(1e-9, 0.09)}), st.just({})),
    "gross mass out of range": st.tuples(
        st.just({}), st.fixed_dictionaries({"mass": st.floats(-1e300, 32_000.0) |
                                            st.floats(62_821.0, 1e300) | nan})),
    "fuel out of range": st.tuples(
        st.just({}), st.fixed_dictionaries({"fuel": st.floats(-1e300, -0.01) |
                                            st.floats(14_500.0, 1e300) | nan})),
    "fuel that does not fit the mass": st.tuples(
        st.just({}), st.fixed_dictionaries({"mass": st.floats(33_000.0, 44_000.0),
                                            "fuel": st.just(14_000.0)})),
    "fuel flow out of bounds": st.tuples(
        st.just({}), st.fixed_dictionaries({"ff_each": st.floats(1.61, 1e300) | nan |
                                            st.floats(-1e300, -1e-6)})),
}


def _advise(air_kw: dict, eng_kw: dict, ahead_s: float = 0.0):
    # share the physics (the model and its cache) between examples
    adv = Advisor(AdvisorConfig(perf_factor_mode="frozen"), cache=ADVISOR.cache)
    t = T + ahead_s
    adv.update_air_data(air(t, **air_kw), received_s=T)
    adv.update_engine_state(engines(t, **eng_kw), received_s=T)
    return adv.compute(T + 0.01)


@pytest.mark.parametrize("rule", BREAKERS)
def test_no_valid_advisory_from_input_that_breaks_a_rule(rule: str) -> None:
    @SETTINGS
    @given(BREAKERS[rule])
    def check(kws: tuple[dict, dict]) -> None:
        a = _advise(*kws)
        for advisory in (a.speed, a.trim, a.turn):
            assert advisory.status.validity is Validity.INVALID, (rule, kws,
                                                                  advisory.status.reason)
            assert advisory.status.reason
    check()


@SETTINGS
@given(ahead_s=st.floats(1.01, 1e9))
def test_no_valid_advisory_from_a_future_stamp(ahead_s: float) -> None:
    assert _advise({}, {}, ahead_s).speed.status.validity is Validity.INVALID


@SETTINGS
@given(engine=st.integers(0, 1), field=st.sampled_from(["n1_fraction", "fuel_flow_kgps",
                                                        "thrust_n", "index", "side"]),
       value=st.floats(allow_nan=True, allow_infinity=True) | st.integers(-5, 300))
def test_no_valid_advisory_from_impossible_engine_values(engine: int, field: str, value) -> None:
    state = engines(T)
    e = state.engines[engine]
    bounds = {"n1_fraction": (0.0, 1.10), "fuel_flow_kgps": (0.0, 1.6),
              "thrust_n": (-0.25 * 98100, 1.10 * 98100)}
    if field in ("index", "side"):
        value = int(value) if isinstance(value, int) else 7
        if value == getattr(e, field):
            return                                 # not a broken rule
    else:
        lo, hi = bounds[field]
        if (field == "thrust_n" and math.isnan(value)) or lo <= value <= hi:
            return                                 # within bounds: not a broken rule
    broken = replace(state, engines=tuple(replace(x, **{field: value}) if i == engine else x
                                          for i, x in enumerate(state.engines)))
    adv = Advisor(AdvisorConfig(perf_factor_mode="frozen"), cache=ADVISOR.cache)
    adv.update_air_data(air(T), received_s=T)
    adv.update_engine_state(broken, received_s=T)
    assert adv.compute(T + 0.01).speed.status.validity is Validity.INVALID


# fields a VALID SpeedAdvice may leave NaN, as SpeedAdvisory.msg documents them
MAY_BE_NAN = {"vmca_tas_mps",                      # all engines operating
              "min_level_tas_mps",                 # sustainable down to the sweep floor
              "driftdown_altitude_m", "driftdown_tas_mps",   # the altitude can be held
              "one_engine_out_best_endurance_s", "shutdown_endurance_gain_fraction",  # OEI
              "best_glide_tas_mps",                # both engines out only
              "headwind_mps", "wind_stamp_s",      # no wind input: still air
              "wind_received_s"}                   # and so no arrival to record
WHEN_HOLDABLE = {"max_level_tas_mps"}              # no level flight when it cannot be held
# no level flight at the assured thrust above the assured ceiling (SpeedAdvisory.msg)
WHEN_ASSURED = {"assured_max_level_tas_mps"}


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(alt_ft=st.floats(0.0, 44_000.0), mach=st.floats(0.1, 0.95),
       mass=st.floats(33_500.0, 62_820.0), fuel=st.floats(0.0, 14_410.0),
       out=st.sampled_from(["none", "left", "right"]),
       roll=st.floats(-1.5, 1.5), vz=st.floats(-99.0, 99.0))
def test_valid_advisories_have_numbers_and_respect_hard_limits(
        alt_ft: float, mach: float, mass: float, fuel: float, out: str, roll: float,
        vz: float) -> None:
    fuel = min(fuel, mass - 32_820.0)
    a = _advise({"alt_ft": alt_ft, "mach": mach, "roll_rad": roll, "vertical_speed_mps": vz},
                {"mass": mass, "fuel": fuel, "out": out})
    s = a.speed
    if s.status.validity is not Validity.VALID:
        return
    names = [n for n in s.__dataclass_fields__ if isinstance(getattr(s, n), float)]
    for name in names:
        if name in MAY_BE_NAN or (name in WHEN_HOLDABLE and not s.altitude_holdable):
            continue
        if name in WHEN_ASSURED and not alt_ft * FT_TO_M < s.assured_ceiling_m - 1.0:
            continue
        assert math.isfinite(getattr(s, name)), (name, s)
    for o in (s.best_range, s.best_endurance):
        if s.altitude_holdable:
            assert all(math.isfinite(getattr(o, f)) for f in ("mach", "tas_mps", "range_m",
                                                             "endurance_s")), o
    h = alt_ft * FT_TO_M if s.altitude_holdable else s.driftdown_altitude_m
    atm = isa(h)
    assert s.target_mach <= 0.82 + 1e-6                                     # Mmo
    assert float(cas_from_mach(s.target_mach, atm.pressure_pa)) <= 340 * 0.51444 + 0.1  # Vmo
    if s.altitude_holdable:
        assert s.target_tas_mps >= s.stall_tas_mps - 1e-6
    for t in (a.trim.present, a.trim.advised):
        assert t is not None and math.isfinite(t.rudder_rad) and math.isfinite(t.aileron_rad)
    assert a.trim.advised.feasible, a.trim.advised
