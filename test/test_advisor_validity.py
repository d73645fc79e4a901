"""Issue 10: no VALID advisory from bad input (the core, without ROS). Every case of the issue's
"What goes wrong today" list that lives in the core has a test here; the DDS ones are in
test_advisor_node.py, the physics limits in test_envelope_limits.py."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest
from advisor_inputs import air, engines

from oei_advisor.advisor import Advisor, AdvisorConfig, Validity
from oei_advisor.advisor.inputs import SIDE_LEFT, SIDE_RIGHT, EngineInput, EngineStateInput

T0 = 1_000.0


def fed(adv: Advisor, t: float, received: float | None = None, air_kw: dict | None = None,
        eng_kw: dict | None = None, ff: float | None = None) -> None:
    """One input pair stamped ``t`` arriving at ``received`` (default: at ``t``)."""
    rx = t if received is None else received
    adv.update_air_data(air(t, **(air_kw or {})), received_s=rx)
    e = engines(t, **(eng_kw or {}))
    if ff is not None:
        e = replace(e, engines=(replace(e.engines[0], fuel_flow_kgps=ff), e.engines[1]))
    adv.update_engine_state(e, received_s=rx)


def settled(t_end: float = T0, **cfg) -> Advisor:
    """An advisor fed 60 s of steady one-engine-out cruise at 20 Hz (the perf factor warm)."""
    adv = Advisor(AdvisorConfig(**cfg))
    t = t_end - 60.0
    while t <= t_end + 1e-9:
        fed(adv, t)
        t += 0.05
    return adv


def test_settled_advisory_is_valid() -> None:
    adv = settled()
    assert adv.compute(T0 + 0.05).speed.status.validity is Validity.VALID


@pytest.mark.parametrize("ahead_s", [10.0, 3600.0, 1e6, 4.294967295])
def test_future_stamps_are_invalid(ahead_s: float) -> None:
    """Stamps 10 s, 1 h, 1e6 s ahead, and nanosec = 4294967295 (4.29 s ahead) - rule S2."""
    adv = settled()
    fed(adv, T0 + 0.05 + ahead_s, received=T0 + 0.05)
    a = adv.compute(T0 + 0.06)
    assert a.speed.status.validity is Validity.INVALID
    assert "ahead of the advisor's clock" in a.speed.status.reason


def test_a_stamp_ahead_at_arrival_stays_invalid_once_the_clock_nears_it() -> None:
    """Rule S2 at arrival: a sample stamped 1.5 s ahead of the clock when it came (tolerance
    1 s) is a bad clock, even when the advisory is computed 0.55 s later, when it is only 0.95 s
    ahead and not stale (the rule at use alone would pass it)."""
    adv = settled()
    fed(adv, T0 + 1.55, received=T0 + 0.05)
    a = adv.compute(T0 + 0.6)
    assert a.speed.status.validity is Validity.INVALID
    assert "ahead of the advisor's clock" in a.speed.status.reason


def test_silence_after_a_future_stamp_stays_invalid() -> None:
    """A future-stamped input, then 3 s of silence: every advisory in the silence INVALID."""
    adv = settled()
    fed(adv, T0 + 10.0, received=T0 + 0.05)
    for k in range(1, 31):
        a = adv.compute(T0 + 0.05 + 0.1 * k)
        assert a.speed.status.validity is Validity.INVALID, k
    # and at 10 s, when the clock passes the bad stamp: still INVALID (judged on arrival)
    late = adv.compute(T0 + 10.2)
    assert late.speed.status.validity is Validity.INVALID


def test_valid_input_right_after_a_future_stamp_recovers() -> None:
    adv = settled()
    fed(adv, T0 + 3600.0, received=T0 + 0.05)
    fed(adv, T0 + 0.1)
    assert adv.compute(T0 + 0.12).speed.status.validity is Validity.VALID


def test_zero_stamp_then_glitch_cannot_move_the_perf_factor() -> None:
    """The issue's attack: one pair stamped 0, one pair with fuel flow 0.031 kg/s, then valid
    input. Today the factor went 1.00 -> 0.70 and best endurance +43 %. Now: < 0.01."""
    adv = settled()
    before = adv.perf.factor
    endurance_before = adv.compute(T0 + 0.01).speed.best_endurance.endurance_s
    fed(adv, 0.0, received=T0 + 0.05)                          # stamped 0: stale (rule S4)
    assert adv.compute(T0 + 0.06).speed.status.validity is Validity.INVALID
    fed(adv, T0 + 0.1, ff=0.031)                                # one glitch
    t = T0 + 0.15
    while t < T0 + 30.0:
        fed(adv, t)
        t += 0.05
    a = adv.compute(t)
    assert a.speed.status.validity is Validity.VALID
    assert abs(adv.perf.factor - before) < 0.01
    assert a.speed.best_endurance.endurance_s == pytest.approx(endurance_before, rel=0.01)


def test_a_far_past_stamp_cannot_make_one_ratio_count_whole() -> None:
    """dt is bounded: a sample after a long gap restarts the filter's clock, not its value."""
    adv = settled()
    before = adv.perf.factor
    fed(adv, T0 + 5000.0, ff=1.5)        # the first sample after a 5000 s gap, burning 2.5x
    assert abs(adv.perf.factor - before) < 1e-9


def test_huge_fuel_flow_is_invalid_and_ignored() -> None:
    adv = settled()
    before = adv.perf.factor
    fed(adv, T0 + 0.1, ff=1e9)
    a = adv.compute(T0 + 0.12)
    assert a.speed.status.validity is Validity.INVALID and "fuel flow" in a.speed.status.reason
    assert adv.perf.factor == before


def test_a_new_level_must_persist_before_the_factor_follows() -> None:
    adv = settled()
    before = adv.perf.factor
    t = T0 + 0.05
    for _ in range(40):                  # 2 s of a 30 % higher burn: not yet a level
        fed(adv, t, ff=0.78)
        t += 0.05
    assert abs(adv.perf.factor - before) < 0.01
    for _ in range(600):                 # 30 s of it: followed
        fed(adv, t, ff=0.78)
        t += 0.05
    assert adv.perf.factor > before + 0.1


def test_accelerating_at_full_thrust_does_not_move_the_perf_factor() -> None:
    """The range-leg acceleration (0.002 Mach/s passed the old test): 0.6 m/s² at full thrust
    burns about twice what level flight at the same Mach needs."""
    adv = settled()
    before = adv.perf.factor
    t, mach = T0 + 0.05, 0.42
    for _ in range(400):                 # 20 s
        fed(adv, t, air_kw={"mach": mach}, ff=1.2)
        mach += 0.002 * 0.05
        t += 0.05
    assert abs(adv.perf.factor - before) < 0.005


def test_a_dive_and_pull_up_at_full_thrust_does_not_move_the_perf_factor() -> None:
    """Found in the short demo (issue 11): the autopilot dived and climbed back while
    accelerating at full thrust. Averaged over the window, the climb term (W·Vz/V < 0) and the
    acceleration term (m·dV/dt > 0) cancelled, and a fuel-flow ratio of 1.75 moved the factor
    by 0.03. Here: 0.1 m/s² of acceleration while sinking at 1.4 m/s, which the energy balance
    alone calls steady (a·V/g = 1.4 m/s). Every sample must be level (within 100 ft/min)."""
    adv = settled()
    before = adv.perf.factor
    t, mach = T0 + 0.05, 0.42
    for _ in range(400):                 # 20 s
        fed(adv, t, air_kw={"mach": mach, "vertical_speed_mps": -1.4}, ff=1.08)
        mach += 0.0003 * 0.05
        t += 0.05
    assert abs(adv.perf.factor - before) < 0.005


def test_a_throttle_step_is_not_steady_until_it_has_settled() -> None:
    """The fuel flow moves before the speed does: a window that holds a 20 % step in the burn
    is not steady, whatever the kinematics say."""
    from oei_advisor.advisor.perf_factor import STEADY_FUEL_FLOW_SPREAD
    adv = settled()
    t = T0 + 0.05
    for k in range(40):                  # 2 s: the step lands in the window
        fed(adv, t, ff=0.6 if k < 20 else 0.72)
        t += 0.05
    assert adv.perf.fuel_flow_spread() > STEADY_FUEL_FLOW_SPREAD
    assert not adv.perf.steady()


def _two(e0: dict, e1: dict) -> EngineStateInput:
    base = dict(running=True, n1_fraction=0.85, fuel_flow_kgps=0.6)
    return EngineStateInput(T0 + 0.1, (EngineInput(**{**base, **e0}), EngineInput(**{**base,
                                                                                   **e1})),
                            14000.0, 62820.0)


IMPOSSIBLE = {
    "indices (0,0)": (_two({"index": 0, "side": SIDE_LEFT}, {"index": 0, "side": SIDE_RIGHT}),
                      "not unique"),
    "indices (1,1)": (_two({"index": 1, "side": SIDE_LEFT}, {"index": 1, "side": SIDE_RIGHT}),
                      "not unique"),
    "indices (5,9)": (_two({"index": 5, "side": SIDE_LEFT}, {"index": 9, "side": SIDE_RIGHT}),
                      "out of range"),
    "index 0 on the right": (_two({"index": 0, "side": SIDE_RIGHT},
                                  {"index": 1, "side": SIDE_LEFT}), "aircraft has it on"),
    "N1 1e9": (_two({"index": 0, "side": SIDE_LEFT, "n1_fraction": 1e9},
                    {"index": 1, "side": SIDE_RIGHT}), "N1"),
    "N1 1e300": (_two({"index": 0, "side": SIDE_LEFT, "n1_fraction": 1e300},
                      {"index": 1, "side": SIDE_RIGHT}), "N1"),
    "fuel flow 1e9": (_two({"index": 0, "side": SIDE_LEFT, "fuel_flow_kgps": 1e9},
                           {"index": 1, "side": SIDE_RIGHT}), "fuel flow"),
    "dead engine N1 1e13, fuel flow 1e9": (
        _two({"index": 0, "side": SIDE_LEFT},
             {"index": 1, "side": SIDE_RIGHT, "running": False, "n1_fraction": 1e13,
              "fuel_flow_kgps": 1e9}), "outside"),
    "thrust 1e12": (_two({"index": 0, "side": SIDE_LEFT, "thrust_n": 1e12},
                         {"index": 1, "side": SIDE_RIGHT}), "thrust"),
}


@pytest.mark.parametrize("case", IMPOSSIBLE)
def test_impossible_engine_states_are_invalid(case: str) -> None:
    state, words = IMPOSSIBLE[case]
    adv = settled()
    adv.update_air_data(air(T0 + 0.1), received_s=T0 + 0.1)
    adv.update_engine_state(state, received_s=T0 + 0.1)
    a = adv.compute(T0 + 0.12)
    assert a.speed.status.validity is Validity.INVALID, a.speed.status
    assert words in a.speed.status.reason
    assert math.isnan(a.speed.target_mach)


@pytest.mark.parametrize("air_kw,eng_kw,words", [
    ({}, {"mass": 10_000.0}, "below the operating empty mass"),        # gave 96,490 s
    ({}, {"mass": 40_000.0, "fuel": 14_000.0}, "does not fit gross mass"),
    ({"mach": 1e-6}, {}, "below half the stall speed"),               # was VALID
    ({"mach": 0.1}, {}, "below half the stall speed"),
    ({"mach": 1.5}, {}, "is outside (0, 0.95]"),                     # rule A1
    ({"mach": -0.3}, {}, "is outside (0, 0.95]"),
    ({"roll_rad": 1e300}, {}, "roll"),
    ({"roll_rad": -1e300}, {}, "roll"),
    ({"vertical_speed_mps": 1e300}, {}, "vertical speed"),
    ({"vertical_speed_mps": -1e300}, {}, "vertical speed"),
])
def test_impossible_air_data_and_masses_are_invalid(air_kw: dict, eng_kw: dict, words: str
                                                    ) -> None:
    adv = settled()
    fed(adv, T0 + 0.1, air_kw=air_kw, eng_kw=eng_kw)
    a = adv.compute(T0 + 0.12)
    assert a.speed.status.validity is Validity.INVALID, a.speed.status
    assert words in a.speed.status.reason
    fed(adv, T0 + 0.2)
    assert adv.compute(T0 + 0.22).speed.status.validity is Validity.VALID


def test_core_exception_is_an_invalid_advisory(monkeypatch: pytest.MonkeyPatch) -> None:
    adv = settled()

    def broken(*_a, **_k):
        raise ZeroDivisionError("injected")
    monkeypatch.setattr(adv.cache, "analysis", broken)
    fed(adv, T0 + 0.1, air_kw={"alt_ft": 10500.0})
    a = adv.compute(T0 + 0.12)
    for advisory in (a.speed, a.trim, a.turn):
        assert advisory.status.validity is Validity.INVALID
        assert "advisor core failed: ZeroDivisionError: injected" in advisory.status.reason
    assert any(d.level == 2 and "injected" in d.message for d in a.diagnostics)


def test_missing_clock_is_invalid_with_its_reason() -> None:
    adv = settled()
    a = adv.compute(T0 + 0.05, clock_problem="use_sim_time is set but no /clock has been "
                                             "received")
    assert a.speed.status.validity is Validity.INVALID
    assert "no /clock" in a.speed.status.reason


def test_inputs_ahead_of_a_zero_clock_are_invalid() -> None:
    """use_sim_time with no /clock: the node's clock reads 0 while the inputs are stamped 6.7 s:
    the engine-change advisory was VALID with computed_at 0."""
    adv = Advisor()
    fed(adv, 6.7, received=0.0)
    a = adv.compute(0.0)
    assert a.speed.status.validity is Validity.INVALID


def test_failure_transition_sample_is_degraded_not_invalid() -> None:
    """The bridge's first sample after a shutdown: running = false, fuel flow 0.505 kg/s."""
    adv = Advisor()
    t = T0
    for _ in range(40):
        fed(adv, t, eng_kw={"out": "none"})
        t += 0.05
    state = engines(t, out="none")
    right = replace(state.engines[1], running=False, fuel_flow_kgps=0.505)
    adv.update_air_data(air(t), received_s=t)
    changed = adv.update_engine_state(replace(state, engines=(state.engines[0], right)),
                                      received_s=t)
    a = adv.compute(t + 0.01)
    assert changed
    assert a.speed.status.validity is Validity.DEGRADED, a.speed.status
    assert "decaying" in a.speed.status.reason
    assert a.speed.engine_operative == (True, False)
    t += 0.05
    fed(adv, t, eng_kw={"out": "right"})                    # the fuel flow reaches 0
    assert adv.compute(t + 0.01).speed.status.validity is Validity.VALID


def test_a_stopped_engine_whose_fuel_flow_rises_is_a_contradiction() -> None:
    adv = Advisor()
    t = T0
    for _ in range(10):
        fed(adv, t, eng_kw={"out": "none"})
        t += 0.05
    for ff in (0.3, 0.5):                                   # flag down, fuel flow going UP
        state = engines(t, out="none")
        right = replace(state.engines[1], running=False, fuel_flow_kgps=ff)
        adv.update_air_data(air(t), received_s=t)
        adv.update_engine_state(replace(state, engines=(state.engines[0], right)), received_s=t)
        t += 0.05
    a = adv.compute(t)
    assert a.speed.status.validity is Validity.INVALID
    assert "running flag says not running" in a.speed.status.reason


def test_a_stopped_engine_still_burning_after_the_window_is_a_contradiction() -> None:
    adv = Advisor()
    t = T0
    for _ in range(10):
        fed(adv, t, eng_kw={"out": "none"})
        t += 0.05
    for _ in range(60):                                     # 3 s of a flat 0.2 kg/s
        state = engines(t, out="none")
        right = replace(state.engines[1], running=False, fuel_flow_kgps=0.2)
        adv.update_air_data(air(t), received_s=t)
        adv.update_engine_state(replace(state, engines=(state.engines[0], right)), received_s=t)
        t += 0.05
    assert adv.compute(t).speed.status.validity is Validity.INVALID
