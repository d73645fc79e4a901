"""Issue 4: the advisor node over real DDS, as a separate process (oei-advisor-node)."""

from __future__ import annotations

import math
import signal

import pytest
from advisor_inputs import air, engines
from diagnostic_msgs.msg import DiagnosticArray
from oei_advisor_msgs.msg import (
    AdvisoryStatus,
    AirData,
    EngineState,
    SpeedAdvisory,
    TrimAdvisory,
    TurnAdvisory,
)
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from ros_harness import LATCHED, SENSOR, Harness, start_process, stop_process

from oei_advisor.ros.conversions import air_data_to_msg, engine_state_to_msg

pytestmark = pytest.mark.dds


class Rig:
    """The node under test plus a harness that feeds it and records what it says."""

    def __init__(self, *params: str) -> None:
        args = ["-p", "advisory_rate_hz:=10.0", "-p", "staleness_timeout_s:=1.0"]
        for p in params:
            args += ["-p", p]
        self.proc = start_process("oei-advisor-node", *args)
        self.h = Harness()
        n = self.h.node
        self.pub_air = n.create_publisher(AirData, "air_data", SENSOR)
        self.pub_eng = n.create_publisher(EngineState, "engine_state", SENSOR)
        self.speed: list[SpeedAdvisory] = []
        self.trim: list[TrimAdvisory] = []
        self.turn: list[TurnAdvisory] = []
        self.diag: list[DiagnosticArray] = []
        n.create_subscription(SpeedAdvisory, "advisor/speed", self.speed.append, LATCHED)
        n.create_subscription(TrimAdvisory, "advisor/trim", self.trim.append, LATCHED)
        n.create_subscription(TurnAdvisory, "advisor/turn", self.turn.append, LATCHED)
        n.create_subscription(DiagnosticArray, "/diagnostics", self.diag.append, 10)
        self.set_params = n.create_client(SetParameters, "/oei_advisor/set_parameters")

    def now(self) -> float:
        return self.h.node.get_clock().now().nanoseconds * 1e-9

    def feed(self, air_kw: dict | None = None, eng_kw: dict | None = None,
             stamp_offset_s: float = 0.0) -> float:
        t = self.now() + stamp_offset_s
        self.pub_air.publish(air_data_to_msg(air(t, **(air_kw or {}))))
        self.pub_eng.publish(engine_state_to_msg(engines(t, **(eng_kw or {}))))
        return t

    def feed_until(self, predicate, timeout_s: float = 20.0, **kw) -> bool:
        def step() -> bool:
            self.feed(**kw)
            self.h.spin_for(0.05)
            return predicate()
        return self.h.spin_until(step, timeout_s)

    def latest_after(self, t: float) -> SpeedAdvisory | None:
        fresh = [m for m in self.speed if m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 >= t]
        return fresh[-1] if fresh else None

    def close(self) -> int:
        self.h.close()
        return stop_process(self.proc)


@pytest.fixture
def rig():
    r = Rig()
    yield r
    assert r.close() == 0, "the node must exit 0 on SIGINT"


def valid(m: SpeedAdvisory | None) -> bool:
    return m is not None and m.status.validity == AdvisoryStatus.VALID


def test_publishes_valid_advisories_stamped_with_inputs(rig: Rig) -> None:
    assert rig.feed_until(lambda: valid(rig.speed[-1] if rig.speed else None), 30.0)
    t = rig.feed()
    assert rig.h.spin_until(lambda: valid(rig.latest_after(t)), 5.0)
    s = rig.latest_after(t)
    stamp = s.header.stamp.sec + s.header.stamp.nanosec * 1e-9
    assert stamp == pytest.approx(t, abs=1e-6)          # the inputs' stamp, not the node's
    assert s.operative_engine_count == 1 and list(s.engine_operative) == [True, False]
    assert 0.33 <= s.best_endurance_mach <= 0.42
    assert s.objective == SpeedAdvisory.OBJECTIVE_ENDURANCE
    assert s.target_mach == pytest.approx(s.best_endurance_mach)
    assert rig.h.spin_until(lambda: bool(rig.turn) and bool(rig.trim), 5.0)
    assert rig.turn[-1].preferred_side == TurnAdvisory.SIDE_RIGHT    # toward the dead engine
    assert rig.turn[-1].left.sideslip_rad == 0.0 and rig.turn[-1].right.held
    assert rig.trim[-1].present.rudder_rad > 0
    assert rig.h.spin_until(lambda: any(
        st.name == "oei_advisor: engines" and "engine out: right" in st.message
        for d in rig.diag for st in d.status), 5.0)


def _set(rig: Rig, name: str, value: ParameterValue) -> bool:
    assert rig.set_params.wait_for_service(timeout_sec=10.0)
    future = rig.set_params.call_async(SetParameters.Request(
        parameters=[Parameter(name=name, value=value)]))
    assert rig.h.spin_until(future.done, 10.0)
    return future.result().results[0].successful


def test_objective_change_at_run_time(rig: Rig) -> None:
    assert rig.feed_until(lambda: valid(rig.speed[-1] if rig.speed else None), 30.0)
    assert _set(rig, "objective", ParameterValue(type=ParameterType.PARAMETER_STRING,
                                                 string_value="range"))

    def switched() -> bool:
        s = rig.speed[-1]
        return valid(s) and s.objective == SpeedAdvisory.OBJECTIVE_RANGE
    assert rig.feed_until(switched, 10.0)
    s = rig.speed[-1]
    assert s.target_mach == pytest.approx(s.best_range_mach)
    # an invalid value is refused with a reason, and nothing changes
    assert not _set(rig, "objective", ParameterValue(type=ParameterType.PARAMETER_STRING,
                                                     string_value="speed"))
    assert not _set(rig, "advisory_rate_hz", ParameterValue(
        type=ParameterType.PARAMETER_DOUBLE, double_value=500.0))


BAD = {
    "nan": ({"air_kw": {"mach": float("nan")}}, "Mach is nan"),
    "inf": ({"air_kw": {"alt_ft": float("inf")}}, "pressure altitude is inf"),
    "negative mass": ({"eng_kw": {"mass": -1.0}}, "below the operating empty mass"),
    "above mtow": ({"eng_kw": {"mass": 80000.0}}, "above MTOW"),
    "fuel above capacity": ({"eng_kw": {"fuel": 30000.0}}, "above the capacity"),
    "mach zero": ({"air_kw": {"mach": 0.0}}, "Mach 0.000"),
    "altitude out of range": ({"air_kw": {"alt_ft": -5000.0}}, "outside the model"),
    "both engines out": ({"eng_kw": {"out": "both"}}, "both engines out"),
    "stamps backwards": ({"stamp_offset_s": -0.5}, "went backwards"),
}


def test_bad_inputs_invalid_with_reason_then_recovery(rig: Rig) -> None:
    assert rig.feed_until(lambda: valid(rig.speed[-1] if rig.speed else None), 30.0)
    for case, (kw, words) in BAD.items():
        def says(words=words) -> bool:
            s = rig.speed[-1]
            return s.status.validity == AdvisoryStatus.INVALID and words in s.status.reason
        assert rig.feed_until(says, 10.0, **kw), (case, rig.speed[-1].status)
        assert math.isnan(rig.speed[-1].target_mach), case
        assert rig.h.spin_until(lambda words=words: any(
            st.level == b"\x02" and words in st.message for d in rig.diag[-5:]
            for st in d.status), 5.0), case
        assert rig.feed_until(lambda: valid(rig.speed[-1]), 10.0), f"no recovery after {case}"


def test_stale_inputs_then_recovery(rig: Rig) -> None:
    assert rig.feed_until(lambda: valid(rig.speed[-1] if rig.speed else None), 30.0)
    n = len(rig.speed)
    assert rig.h.spin_until(lambda: len(rig.speed) > n and "stale" in
                            rig.speed[-1].status.reason, 10.0)
    assert rig.speed[-1].status.validity == AdvisoryStatus.INVALID
    assert rig.feed_until(lambda: valid(rig.speed[-1]), 10.0)


def test_engine_change_publishes_at_once() -> None:
    r = Rig("advisory_rate_hz:=0.1")          # timer every 10 s: a fast reply is the callback
    try:
        # the first engine_state is itself a change (nothing -> all engines): published at once
        assert r.feed_until(lambda: bool(r.speed), 30.0, eng_kw={"out": "none"})
        assert r.speed[-1].operative_engine_count == 2
        t = r.feed(eng_kw={"out": "right"})
        # well inside the 10 s timer period: the callback published it, not the timer
        assert r.h.spin_until(lambda: r.latest_after(t) is not None and
                              r.latest_after(t).operative_engine_count == 1, 8.0)
    finally:
        assert r.close() == 0


def test_sigterm_shuts_down_cleanly() -> None:
    r = Rig()
    assert r.feed_until(lambda: bool(r.speed), 30.0)
    r.h.close()
    assert stop_process(r.proc, signal.SIGTERM) == 0


def _sim_step(r: Rig, clock_pub, sim: list[float]) -> bool:
    """Advance sim time by 50 ms on /clock and feed inputs stamped just before it; True once
    the node gives a VALID advisory."""
    from rosgraph_msgs.msg import Clock

    from oei_advisor.ros.conversions import s_to_stamp

    sim[0] += 0.05
    clock_pub.publish(Clock(clock=s_to_stamp(sim[0])))
    r.pub_air.publish(air_data_to_msg(air(sim[0] - 0.02)))
    r.pub_eng.publish(engine_state_to_msg(engines(sim[0] - 0.02)))
    r.h.spin_for(0.05)
    return bool(r.speed) and valid(r.speed[-1])


def test_use_sim_time() -> None:
    """With use_sim_time the staleness check runs on /clock: inputs stamped at sim time
    1000 s are fresh when /clock says 1000.2 s (on the wall clock they would be 56 years old)."""
    from builtin_interfaces.msg import Time
    from rosgraph_msgs.msg import Clock

    from oei_advisor.ros.conversions import s_to_stamp

    r = Rig("use_sim_time:=true")
    try:
        clock_pub, sim = r.h.node.create_publisher(Clock, "/clock", 10), [1000.0]
        assert r.h.spin_until(lambda: _sim_step(r, clock_pub, sim), 30.0)
        s = r.speed[-1]
        assert 1000.0 <= s.header.stamp.sec <= 1100
        # the sim clock stops: the inputs go stale in sim time only when /clock moves on
        sim[0] += 5.0
        clock_pub.publish(Clock(clock=s_to_stamp(sim[0])))
        assert r.h.spin_until(lambda: "stale" in r.speed[-1].status.reason, 10.0)
        assert isinstance(s.header.stamp, Time)
    finally:
        assert r.close() == 0


# -- issue 10: attacks over DDS, against a node that publishes on every input ---------------

@pytest.fixture
def eager():
    r = Rig("publish_on_input:=true")
    yield r
    assert r.close() == 0, "the node must exit 0 on SIGINT"


def _stamp_s(m) -> float:
    return m.header.stamp.sec + m.header.stamp.nanosec * 1e-9


@pytest.mark.parametrize("ahead_s", [10.0, 3600.0, 1e6])
def test_future_stamps_are_invalid_over_dds(eager: Rig, ahead_s: float) -> None:
    assert eager.feed_until(lambda: valid(eager.speed[-1] if eager.speed else None), 30.0)
    t = eager.feed(stamp_offset_s=ahead_s)
    assert eager.h.spin_until(lambda: eager.latest_after(t - 1e-3) is not None, 5.0)
    s = eager.latest_after(t - 1e-3)
    assert s.status.validity == AdvisoryStatus.INVALID and "ahead" in s.status.reason
    # then 3 s of silence: nothing VALID is published, and the timer keeps saying INVALID
    n = len(eager.speed)
    eager.h.spin_for(3.0)
    assert len(eager.speed) > n
    assert all(m.status.validity != AdvisoryStatus.VALID for m in eager.speed[n:])
    assert eager.feed_until(lambda: valid(eager.speed[-1]), 10.0), "no recovery"


def test_nanosec_overflow_stamp_is_invalid(eager: Rig) -> None:
    assert eager.feed_until(lambda: valid(eager.speed[-1] if eager.speed else None), 30.0)
    t = eager.now()
    a = air_data_to_msg(air(t))
    e = engine_state_to_msg(engines(t))
    e.header.stamp.nanosec = 4294967295          # not a normalised time (nanosec < 10^9)
    eager.pub_air.publish(a)
    eager.pub_eng.publish(e)
    assert eager.h.spin_until(lambda: eager.latest_after(t) is not None, 5.0)
    s = eager.latest_after(t)
    assert s.status.validity == AdvisoryStatus.INVALID and "not a time" in s.status.reason


def test_zero_stamp_then_glitch_does_not_move_the_perf_factor(eager: Rig) -> None:
    """The issue's attack, as it was run: a pair stamped 0, then one pair with fuel flow 0.031
    kg/s, then valid input. The next advisories stayed VALID with perf factor 0.70."""
    assert eager.feed_until(lambda: valid(eager.speed[-1] if eager.speed else None), 30.0)
    before = eager.speed[-1].perf_factor
    eager.pub_air.publish(air_data_to_msg(air(0.0)))
    eager.pub_eng.publish(engine_state_to_msg(engines(0.0)))
    eager.h.spin_for(0.2)
    eager.feed(eng_kw={"ff_each": 0.031})
    eager.h.spin_for(0.2)
    end = eager.now() + 3.0
    while eager.now() < end:
        eager.feed()
        eager.h.spin_for(0.05)
    s = eager.speed[-1]
    assert valid(s)
    assert abs(s.perf_factor - before) < 0.01


def test_use_sim_time_without_clock_says_so() -> None:
    """use_sim_time and no /clock: the node went quiet on its timer, and the engine-change
    advisory was VALID with computed_at 0 while the inputs were 6.7 s old."""
    r = Rig("use_sim_time:=true")
    try:
        t = r.now()
        # inputs reach it (discovery takes a moment): its advisories carry their stamps
        assert r.feed_until(lambda: bool(r.speed) and _stamp_s(r.speed[-1]) >= t, 20.0,
                            eng_kw={"out": "none"})
        r.feed(eng_kw={"out": "right"})            # an engine change: published at once
        n = len(r.speed)
        assert r.h.spin_until(lambda: len(r.speed) >= n + 2, 10.0)    # and on the watchdog
        assert all(m.status.validity == AdvisoryStatus.INVALID for m in r.speed)
        assert all("no /clock" in m.status.reason for m in r.speed[n:])
        assert r.h.spin_until(lambda: any(
            st.level == b"\x02" and "no /clock" in st.message
            for d in r.diag for st in d.status), 5.0)
    finally:
        assert r.close() == 0


def test_stopped_clock_is_invalid() -> None:
    """A /clock that stops (simulation paused or killed): the last VALID advisory does not stay
    latched; the watchdog publishes INVALID with the reason."""
    from rosgraph_msgs.msg import Clock


    r = Rig("use_sim_time:=true")
    try:
        clock_pub, sim = r.h.node.create_publisher(Clock, "/clock", 10), [500.0]
        assert r.h.spin_until(lambda: _sim_step(r, clock_pub, sim), 30.0)
        assert r.h.spin_until(lambda: "has not advanced" in r.speed[-1].status.reason, 10.0)
        assert r.speed[-1].status.validity == AdvisoryStatus.INVALID
    finally:
        assert r.close() == 0


def test_with_publish_on_input_the_timer_is_a_heartbeat_that_never_delays_staleness() -> None:
    """publish_on_input at 10 Hz timer, inputs at 20 Hz: every advisory is made from a new
    input (the timer's ticks, which would repeat the last input's stamps and delay the next
    input's advisory, are skipped); when the inputs stop, the timer speaks again and says
    'stale' once the timeout (0.4 s here) has passed."""
    r = Rig("publish_on_input:=true", "staleness_timeout_s:=0.4")
    try:
        assert r.feed_until(lambda: valid(r.speed[-1] if r.speed else None), 30.0)
        t0 = r.now()

        def after_warm_up() -> list:
            return [m for m in r.speed if _stamp_s(m) >= t0 + 0.5]

        # feed for 3 s at least, and on until 25 advisories have been taken (a loaded machine
        # takes fewer of the latched, depth-1 advisories per second: the count is not a rate)
        deadline = t0 + 60.0
        while (r.now() < t0 + 3.0 or len(after_warm_up()) <= 25) and r.now() < deadline:
            r.feed()
            r.h.spin_for(0.05)
        r.h.spin_for(0.3)
        flowing = after_warm_up()
        assert len(flowing) > 20
        # a repeat of an input's stamp is a timer tick: allowed only once the heartbeat window
        # (min(1.5 periods, half the timeout) = 0.15 s) has passed since that input (this
        # harness's own loop can pause that long); without the skip, ticks repeat at any age
        seen: set[float] = set()
        for m in flowing:
            stamp = _stamp_s(m)
            if stamp in seen:
                age = m.computed_at.sec + m.computed_at.nanosec * 1e-9 - stamp
                assert age >= 0.15 - 0.01, f"a timer tick repeated a {age:.3f} s old input"
            seen.add(stamp)
        stopped = r.now()
        assert r.h.spin_until(lambda: r.speed[-1].status.validity == AdvisoryStatus.INVALID
                              and "stale" in r.speed[-1].status.reason, 5.0)
        computed = r.speed[-1].computed_at.sec + r.speed[-1].computed_at.nanosec * 1e-9
        # the first INVALID one: within a timer period (0.1 s) and some slack of the timeout
        assert computed - stopped < 0.4 + 0.1 + 0.5
    finally:
        assert r.close() == 0
