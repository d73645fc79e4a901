"""Issue 14: the advisor as a managed (lifecycle) node, and two advisors in two namespaces."""

from __future__ import annotations

import pytest
from advisor_inputs import air, engines
from diagnostic_msgs.msg import DiagnosticArray
from lifecycle_msgs.msg import State, Transition
from lifecycle_msgs.srv import ChangeState, GetState
from oei_advisor_msgs.msg import AdvisoryStatus, AirData, EngineState, SpeedAdvisory
from oei_advisor_msgs.srv import PlanPatrol
from ros_harness import LATCHED, SENSOR, Harness, start_process, stop_process

from oei_advisor.ros.conversions import air_data_to_msg, engine_state_to_msg

pytestmark = pytest.mark.dds


def _call(h: Harness, srv_type, name: str, req, timeout_s: float = 30.0):
    client = h.node.create_client(srv_type, name)
    assert h.spin_until(client.service_is_ready, timeout_s), f"{name} not up"
    future = client.call_async(req)
    assert h.spin_until(future.done, timeout_s)
    h.node.destroy_client(client)
    return future.result()


class Feeder:
    def __init__(self, h: Harness, ns: str = "") -> None:
        self.h = h
        prefix = f"/{ns}/" if ns else ""
        self.pub_air = h.node.create_publisher(AirData, f"{prefix}air_data", SENSOR)
        self.pub_eng = h.node.create_publisher(EngineState, f"{prefix}engine_state", SENSOR)
        self.speed: list[SpeedAdvisory] = []
        h.node.create_subscription(SpeedAdvisory, f"{prefix}advisor/speed", self.speed.append,
                                   LATCHED)

    def feed(self, **eng_kw) -> None:
        t = self.h.node.get_clock().now().nanoseconds * 1e-9
        self.pub_air.publish(air_data_to_msg(air(t)))
        self.pub_eng.publish(engine_state_to_msg(engines(t, **eng_kw)))

    def run(self, seconds: float, **eng_kw) -> None:
        self.h.spin_until(lambda: (self.feed(**eng_kw), False)[1], seconds)


def _transition(h: Harness, node: str, transition_id: int) -> bool:
    return _call(h, ChangeState, f"/{node}/change_state",
                 ChangeState.Request(transition=Transition(id=transition_id))).success


def _state(h: Harness, node: str) -> int:
    return _call(h, GetState, f"/{node}/get_state", GetState.Request()).current_state.id


def test_lifecycle_transitions_over_dds():
    proc = start_process("oei-advisor-node", "--lifecycle", "-p", "advisory_rate_hz:=10.0")
    h = Harness("lifecycle_test")
    f = Feeder(h)
    try:
        assert _state(h, "oei_advisor") == State.PRIMARY_STATE_UNCONFIGURED
        f.run(1.5)
        assert not f.speed, "an unconfigured advisor publishes nothing"
        assert _transition(h, "oei_advisor", Transition.TRANSITION_CONFIGURE)
        assert _state(h, "oei_advisor") == State.PRIMARY_STATE_INACTIVE
        f.run(1.5)
        assert not f.speed, "an inactive advisor publishes nothing"
        inactive = _call(h, PlanPatrol, "/advisor/plan_patrol", PlanPatrol.Request())
        assert inactive.status.validity == AdvisoryStatus.INVALID and "inactive" in \
            inactive.reason
        assert _transition(h, "oei_advisor", Transition.TRANSITION_ACTIVATE)
        assert _state(h, "oei_advisor") == State.PRIMARY_STATE_ACTIVE
        assert h.spin_until(lambda: (f.feed(), bool(f.speed) and f.speed[-1].status.validity ==
                                     AdvisoryStatus.VALID)[1], 30.0)
        assert _transition(h, "oei_advisor", Transition.TRANSITION_DEACTIVATE)
        # the deactivation replaces the latched VALID advisory by an INVALID one, which is what
        # a subscriber joining later receives (it used to get the last VALID one, stale)
        assert h.spin_until(lambda: f.speed[-1].status.validity == AdvisoryStatus.INVALID, 30.0)
        assert "deactivated" in f.speed[-1].status.reason
        late: list[SpeedAdvisory] = []
        h.node.create_subscription(SpeedAdvisory, "advisor/speed", late.append, LATCHED)
        assert h.spin_until(lambda: bool(late), 30.0)
        assert late[-1].status.validity == AdvisoryStatus.INVALID
        assert "deactivated" in late[-1].status.reason
        n = len(f.speed)
        f.run(1.5)
        assert len(f.speed) == n, "deactivated: silent again"
        assert _transition(h, "oei_advisor", Transition.TRANSITION_CLEANUP)
        assert _state(h, "oei_advisor") == State.PRIMARY_STATE_UNCONFIGURED
        # and back up: configure + activate after a cleanup works
        assert _transition(h, "oei_advisor", Transition.TRANSITION_CONFIGURE)
        assert _transition(h, "oei_advisor", Transition.TRANSITION_ACTIVATE)
        assert h.spin_until(lambda: (f.feed(), len(f.speed) > n)[1], 30.0)
    finally:
        h.close()
        assert stop_process(proc) == 0


def test_two_advisors_in_two_namespaces_do_not_cross_talk():
    """Two aircraft in one DDS domain: ac1 has its right engine out, ac2 both running. Each
    advisor answers about its own inputs only, and /diagnostics says which is which."""
    procs = [start_process("oei-advisor-node", "-p", "advisory_rate_hz:=10.0",
                           "-r", f"__ns:=/{ns}") for ns in ("ac1", "ac2")]
    h = Harness("namespace_test")
    a, b = Feeder(h, "ac1"), Feeder(h, "ac2")
    diag: list[DiagnosticArray] = []
    h.node.create_subscription(DiagnosticArray, "/diagnostics", diag.append, 10)
    try:
        def both_valid() -> bool:
            a.feed(out="right")
            b.feed(out="none")
            h.spin_for(0.05)
            return all(x.speed and x.speed[-1].status.validity == AdvisoryStatus.VALID
                       for x in (a, b))
        assert h.spin_until(both_valid, 40.0)
        h.spin_until(lambda: (both_valid(), False)[1], 1.5)
        assert {m.operative_engine_count for m in a.speed[-5:]} == {1}
        assert {m.operative_engine_count for m in b.speed[-5:]} == {2}
        names = {s.name for d in diag for s in d.status}
        assert any(n.startswith("ac1/") for n in names) and any(n.startswith("ac2/")
                                                                for n in names)
    finally:
        h.close()
        for p in procs:
            assert stop_process(p) == 0


# lifecycle_msgs/Transition ids and the transitions each primary state allows (design of
# managed nodes, ros2 design "Node lifecycle"): everything else must be refused
ALLOWED = {State.PRIMARY_STATE_UNCONFIGURED: {Transition.TRANSITION_CONFIGURE,
                                              Transition.TRANSITION_UNCONFIGURED_SHUTDOWN},
           State.PRIMARY_STATE_INACTIVE: {Transition.TRANSITION_CLEANUP,
                                          Transition.TRANSITION_ACTIVATE,
                                          Transition.TRANSITION_INACTIVE_SHUTDOWN},
           State.PRIMARY_STATE_ACTIVE: {Transition.TRANSITION_DEACTIVATE,
                                        Transition.TRANSITION_ACTIVE_SHUTDOWN},
           State.PRIMARY_STATE_FINALIZED: set()}
TRANSITIONS = [1, 2, 3, 4, 5, 6, 7, 99]


def _refused_everywhere_but(h: Harness, proc, state_id: int) -> None:
    for tid in TRANSITIONS:
        if tid in ALLOWED[state_id]:
            continue
        assert not _transition(h, "oei_advisor", tid), (state_id, tid)
        assert proc.poll() is None, f"the node died on transition {tid} from state {state_id}"
        assert _state(h, "oei_advisor") == state_id
    by_label = _call(h, ChangeState, "/oei_advisor/change_state",
                     ChangeState.Request(transition=Transition(label="nonsense")))
    assert not by_label.success and proc.poll() is None


def test_every_invalid_transition_is_refused_and_the_node_lives():
    """rclpy 7.1.5 raised RCLError out of the change_state service on a transition the state
    does not allow, and the node exited 1 (49 of 49 such requests in an attack campaign)."""
    proc = start_process("oei-advisor-node", "--lifecycle", "-p", "advisory_rate_hz:=10.0")
    h = Harness("lifecycle_storm")
    try:
        _refused_everywhere_but(h, proc, State.PRIMARY_STATE_UNCONFIGURED)
        assert _transition(h, "oei_advisor", Transition.TRANSITION_CONFIGURE)
        _refused_everywhere_but(h, proc, State.PRIMARY_STATE_INACTIVE)
        assert _transition(h, "oei_advisor", Transition.TRANSITION_ACTIVATE)
        _refused_everywhere_but(h, proc, State.PRIMARY_STATE_ACTIVE)
        assert _transition(h, "oei_advisor", Transition.TRANSITION_ACTIVE_SHUTDOWN)
        assert _state(h, "oei_advisor") == State.PRIMARY_STATE_FINALIZED
        _refused_everywhere_but(h, proc, State.PRIMARY_STATE_FINALIZED)
    finally:
        h.close()
        assert stop_process(proc) == 0


def test_a_node_that_logs_more_than_a_pipe_holds_is_not_blocked_by_the_harness():
    """300 refused transitions, two warnings each (about 120 KB of log): every one answered.
    With the harness's old unread stdout pipe (64 KB) the node blocked in write(2) inside
    change_state after about 160 of them and the next call timed out."""
    proc = start_process("oei-advisor-node", "--lifecycle", "-p", "advisory_rate_hz:=10.0")
    h = Harness("lifecycle_log_flood")
    try:
        client = h.node.create_client(ChangeState, "/oei_advisor/change_state")
        assert h.spin_until(client.service_is_ready, 30.0)
        for i in range(300):            # cleanup and activate, from unconfigured: refused
            future = client.call_async(ChangeState.Request(
                transition=Transition(id=TRANSITIONS[i % 2 + 1])))
            assert h.spin_until(future.done, 30.0), f"request {i} not answered in 30 s"
            assert not future.result().success
        assert _state(h, "oei_advisor") == State.PRIMARY_STATE_UNCONFIGURED
        assert proc.output().count("refused") >= 300
    finally:
        h.close()
        assert stop_process(proc) == 0
