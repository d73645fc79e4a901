"""The perf factor's dynamics, each held to what the filter is defined to do (a first-order lag
of time constant tau on the window's median, fed from paired, steady samples), so that a filter
that follows the latest ratio, one with no low-pass, and one fed air and engine samples far
apart in time each fail a test of their own."""

from __future__ import annotations

import math

import pytest
from advisor_inputs import air, engines

from oei_advisor.advisor.advisor import Advisor
from oei_advisor.advisor.config import AdvisorConfig
from oei_advisor.advisor.perf_factor import FuelSample, PerfFactorEstimator


def sample(t: float, measured: float = 0.6, modelled: float = 0.6) -> FuelSample:
    """Steady level cruise: wings level, no climb, no acceleration."""
    return FuelSample(t, measured, modelled, 135.0, 0.0, 0.0, 60_000.0, 38_000.0)


def test_a_step_is_followed_with_the_time_constant() -> None:
    """A sustained ratio of 1.10 from the start: v(t) = 1.10 - 0.10 exp(-(t - t1)/tau) from the
    first update t1 (the window full), to 0.1 % of the step."""
    tau = 20.0
    est = PerfFactorEstimator(tau_s=tau)
    first = None
    values = {}
    for k in range(200):
        t = 0.5 * k
        if est.update(sample(t, measured=0.66)) and first is None:
            first = t - 0.5                  # the lag runs from the sample before
        values[t] = est.value
    assert first is not None
    for elapsed in (tau / 2, tau, 2 * tau):
        expected = 1.10 - 0.10 * math.exp(-elapsed / tau)
        assert values[first + elapsed] == pytest.approx(expected, abs=1e-4)


def test_one_outlying_ratio_is_outvoted_by_the_median() -> None:
    """The measured fuel flow steady (the spread gate passes), one sample's modelled flow 4 %
    low (a ratio of 1.04): the median ignores it; a filter on the latest ratio would move."""
    est = PerfFactorEstimator(tau_s=1.0)
    for k in range(40):
        est.update(sample(0.5 * k))
    before = est.value
    assert before == pytest.approx(1.0, abs=1e-12)
    assert est.update(sample(20.0, modelled=0.6 / 1.04))
    assert est.value == pytest.approx(before, abs=1e-12)
    # a new level held for more than half the window is followed
    for k in range(1, 8):
        est.update(sample(20.0 + 0.5 * k, modelled=0.6 / 1.04))
    assert est.value > before + 0.01


def test_air_and_engine_samples_apart_in_time_do_not_feed_it() -> None:
    """Engine samples stamped 2 s after the air data they would be paired with (both advancing,
    as a skewed clock gives): the fuel flow does not belong to that flight condition."""
    advisor = Advisor(AdvisorConfig(perf_factor_tau_s=1.0))
    for k in range(60):
        t = 10.0 + 0.5 * k
        advisor.update_air_data(air(t, 10_000, 0.42))
        advisor.update_engine_state(engines(t + 2.0, mass=60_000.0, fuel=10_000.0,
                                            ff_each=0.9))
    assert advisor.perf.factor == pytest.approx(1.0, abs=1e-12)
    assert advisor.perf.samples == 0
    # the same flow, paired within the staleness timeout, does move it (the test can fail)
    for k in range(60):
        t = 50.0 + 0.5 * k
        advisor.update_air_data(air(t, 10_000, 0.42))
        advisor.update_engine_state(engines(t, mass=60_000.0, fuel=10_000.0, ff_each=0.9))
    assert advisor.perf.samples > 0 and advisor.perf.factor != 1.0
