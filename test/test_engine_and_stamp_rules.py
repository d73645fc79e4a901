"""Input rules an independent attack campaign broke: a stopped engine whose N1 stays high or
climbs with no fuel flow, and header stamps whose nanosec is not normalised. References: the
sample bags' own spool-downs (JSBSim's CFM56 below 30 % N1 13.8-15.2 s after the flag drops),
builtin_interfaces/Time (nanosec in [0, 10^9))."""

from __future__ import annotations

import math

import pytest
from advisor_inputs import air
from builtin_interfaces.msg import Time
from oei_advisor_msgs.msg import AirData
from rclpy.serialization import serialize_message

from oei_advisor.advisor.advisor import Advisor
from oei_advisor.advisor.inputs import SIDE_LEFT, SIDE_RIGHT, EngineInput, EngineStateInput
from oei_advisor.enums import Validity
from oei_advisor.ros.conversions import stamp_to_s
from oei_advisor.ros.input_cdr import air_data_reader


def state(t: float, dead_n1: float, dead_running: bool = False, dead_ff: float = 0.0
          ) -> EngineStateInput:
    return EngineStateInput(t, (EngineInput(0, SIDE_LEFT, True, 0.85, 0.6),
                                EngineInput(1, SIDE_RIGHT, dead_running, dead_n1, dead_ff)),
                            10_000.0, 60_000.0)


def fly(n1_by_second: list[float], running_first: bool = True) -> list:
    """One sample a second: the right engine running at t = 0 (when asked), then stopped with
    the given N1 and no fuel flow; the advisories, one per second."""
    a = Advisor()
    out = []
    for t, n1 in enumerate(n1_by_second):
        ts = float(t + 1)
        running = running_first and t == 0
        a.update_engine_state(state(ts, n1, running, 0.6 if running else 0.0), ts)
        a.update_air_data(air(ts, 10_000, 0.42), ts)
        out.append(a.compute(ts).speed.status)
    return out


def test_a_real_spool_down_is_not_a_problem() -> None:
    """N1 falling from 85 % to 12 % over 15 s, as the sample bags' engines do."""
    n1 = [0.85] + [max(0.85 - 0.05 * k, 0.12) for k in range(1, 40)]
    statuses = fly(n1)
    assert all(s.validity is not Validity.INVALID for s in statuses), \
        [s.reason for s in statuses if s.validity is Validity.INVALID][:1]


def test_n1_that_climbs_with_no_fuel_flow_is_a_contradiction() -> None:
    """The attack: N1 12 % -> 105 % with no fuel flow stayed VALID "spooling down" for 60 s."""
    statuses = fly([0.85, 0.5, 0.3, 0.12, 1.05, 1.05, 1.05], running_first=True)
    for s in statuses[4:]:
        assert s.validity is Validity.INVALID
        assert "N1 rose" in s.reason or "still" in s.reason


def test_n1_stuck_high_is_a_contradiction_after_the_window() -> None:
    """A stopped engine reading 60 % N1 and no fuel flow: a spool-down for up to 30 s (twice
    the sample bags' 15 s), then a failed sensor or a wrong flag."""
    statuses = fly([0.85] + [0.60] * 45)
    assert all(s.validity is not Validity.INVALID for s in statuses[:30])
    assert all(s.validity is Validity.INVALID and "still 60 %" in s.reason
               for s in statuses[33:])


@pytest.mark.parametrize("nanosec", [1_000_000_000, 1_500_000_000, 4_294_967_295])
def test_non_normalised_stamps_are_not_times(nanosec: int) -> None:
    # a plausible sum: sec + nanosec * 1e-9 lands on a good time, which the old edge accepted
    good = 1_797_400_000.0
    sec = int(good - nanosec * 1e-9)
    assert math.isnan(stamp_to_s(Time(sec=sec, nanosec=nanosec)))
    msg = AirData(mach=0.42, pressure_altitude_m=3048.0, static_temperature_k=268.3)
    msg.header.stamp = Time(sec=sec, nanosec=nanosec)
    sample = air_data_reader()(serialize_message(msg))
    assert math.isnan(sample.stamp_s)
    a = Advisor()
    a.update_engine_state(state(good, 0.12), good)
    a.update_air_data(sample, good)
    status = a.compute(good).speed.status
    assert status.validity is Validity.INVALID and "not a time" in status.reason
    assert stamp_to_s(Time(sec=sec, nanosec=999_999_999)) == pytest.approx(sec + 0.999999999)


def test_a_stamp_just_ahead_of_the_clock_does_not_lock_out_valid_input() -> None:
    """The attack: one air_data stamped 0.99 s ahead (inside the 1 s tolerance), then valid
    samples stamped by the clock: each was "backwards" and the advice INVALID for 1.0-1.07 s."""
    a = Advisor()
    t = 100.0
    for k in range(5):
        ts = t + 0.05 * k
        a.update_engine_state(state(ts, 0.12), ts)
        a.update_air_data(air(ts, 10_000, 0.42), ts)
    now = t + 0.25
    a.update_air_data(air(now + 0.99, 10_000, 0.42), now)          # ahead, within tolerance
    assert a.compute(now).speed.status.validity is Validity.VALID
    for k in range(1, 6):
        ts = now + 0.05 * k
        a.update_engine_state(state(ts, 0.12), ts)
        a.update_air_data(air(ts, 10_000, 0.42), ts)
        status = a.compute(ts).speed.status
        assert status.validity is Validity.VALID, status.reason
    # a true time reset is still refused: a stamp before the last good one that was not ahead
    a.update_air_data(air(now - 5.0, 10_000, 0.42), now + 0.3)
    status = a.compute(now + 0.3).speed.status
    assert status.validity is Validity.INVALID and "backwards" in status.reason
