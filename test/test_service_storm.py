"""Issue 24 item 2: no request can starve the live advice. While 16 what-if requests are in
flight (patrol plans at altitudes no cache has seen, what-ifs at new conditions, and
10^6-element engine arrays, refused at once), the live advisories keep their period: no gap
over 0.5 s between two of them (the node's own computed_at), and every one VALID. Before the
what-if work had a thread of its own, one patrol plan at a new altitude held the live advice
for 0.12-1.0 s and a storm left gaps of 2.9 s (the attack campaign's figures)."""

from __future__ import annotations

import itertools
import time

import pytest
from advisor_inputs import air, engines
from oei_advisor_msgs.msg import AdvisoryStatus, AirData, EngineState, SpeedAdvisory
from oei_advisor_msgs.srv import EvaluateCondition, PlanPatrol
from ros_harness import LATCHED, SENSOR, Harness, start_process, stop_process

from oei_advisor.ros.conversions import air_data_to_msg, engine_state_to_msg, stamp_to_s
from oei_advisor.ros.qos_profiles import SERVICE_QOS

pytestmark = pytest.mark.dds
FT = 0.3048
IN_FLIGHT = 16
MAX_GAP_S = 0.5              # the bound; the period is 0.1 s
INPUT_PERIOD_S = 0.05
HANG_S = 90.0                # only a hang, or a lost request, takes this long (it takes ~10 s)


def _patrol(i: int) -> PlanPatrol.Request:
    # a station altitude no cache has seen: every call solves anew (the slow case)
    return PlanPatrol.Request(gross_mass_kg=60_000.0 - 150.0 * i, fuel_mass_kg=12_000.0,
                              reserve_fuel_kg=1_441.0,
                              cruise_pressure_altitude_m=6_000.0 + 37.0 * i,
                              station_pressure_altitude_m=2_000.0 + 61.0 * i,
                              distance_to_station_m=300e3, distance_station_to_base_m=250e3,
                              delta_isa_k=-15.0 + 1.3 * i)


def _evaluate(i: int, huge: bool = False) -> EvaluateCondition.Request:
    # both engines running (the one-engine-out analysis besides) on a day no cache has seen
    operative = [True] * 1_000_000 if huge else [True, True]
    return EvaluateCondition.Request(pressure_altitude_m=1_500.0 + 53.0 * i, mach=0.0,
                                     gross_mass_kg=58_000.0 - 90.0 * i, fuel_mass_kg=9_000.0,
                                     engine_operative=operative,
                                     objective=SpeedAdvisory.OBJECTIVE_ENDURANCE,
                                     delta_isa_k=-14.0 + 1.1 * i)


@pytest.mark.timeout(240)
def test_a_storm_of_requests_leaves_the_live_advice_on_time() -> None:
    proc = start_process("oei-advisor-node", "-p", "advisory_rate_hz:=10.0",
                         "-p", "publish_on_input:=false",
                         "-p", "perf_factor_mode:=fixed", "-p", "perf_factor_value:=1.0")
    h = Harness("storm_test")
    try:
        pub_air = h.node.create_publisher(AirData, "air_data", SENSOR)
        pub_eng = h.node.create_publisher(EngineState, "engine_state", SENSOR)
        got: list[SpeedAdvisory] = []
        h.node.create_subscription(SpeedAdvisory, "advisor/speed", got.append, LATCHED)
        last_feed = [0.0]

        def feed() -> None:
            if time.monotonic() - last_feed[0] < INPUT_PERIOD_S:
                return
            last_feed[0] = time.monotonic()
            t = h.node.get_clock().now().nanoseconds * 1e-9
            pub_air.publish(air_data_to_msg(air(t)))
            pub_eng.publish(engine_state_to_msg(engines(t, mass=60_000.0, fuel=10_000.0)))

        def live_valid() -> bool:
            feed()
            return bool(got) and got[-1].status.validity == AdvisoryStatus.VALID
        assert h.spin_until(live_valid, 60.0), got[-1].status.reason if got else "none"
        # the client keeps as many requests as it sends at once (SERVICE_QOS's note)
        patrol = h.node.create_client(PlanPatrol, "advisor/plan_patrol", qos_profile=SERVICE_QOS)
        evaluate = h.node.create_client(EvaluateCondition, "advisor/evaluate",
                                        qos_profile=SERVICE_QOS)
        assert h.spin_until(lambda: patrol.service_is_ready() and evaluate.service_is_ready()
                            and (feed() or True), 60.0)
        requests = [(patrol, _patrol(i)) for i in range(18)] + \
            [(evaluate, _evaluate(i)) for i in range(18)] + \
            [(evaluate, _evaluate(i, huge=True)) for i in range(2)]
        requests = requests[::3] + requests[1::3] + requests[2::3]     # mixed
        start = len(got)
        pending, answers = [], []
        deadline = time.monotonic() + HANG_S
        while (requests or pending) and time.monotonic() < deadline:
            while requests and len(pending) < IN_FLIGHT:
                client, req = requests.pop()
                pending.append(client.call_async(req))
            feed()
            h.executor.spin_once(timeout_sec=0.01)
            done = [f for f in pending if f.done()]
            answers += [f.result() for f in done]
            pending = [f for f in pending if not f.done()]
        storm = got[start:]
        # the huge requests were refused; the rest answered
        refused = [a for a in answers if isinstance(a, EvaluateCondition.Response)
                   and "engine_operative lists 1000000" in a.speed.status.reason]
        assert not pending, f"{len(pending)} requests never answered (lost from the queue?)"
        assert len(answers) == 38 and len(refused) == 2
        plans = [a for a in answers if isinstance(a, PlanPatrol.Response)]
        assert sum(a.status.validity == AdvisoryStatus.VALID for a in plans) >= 15
        assert len(storm) >= 10, len(storm)
        stamps = [stamp_to_s(s.computed_at) for s in storm]
        gaps = [b - a for a, b in itertools.pairwise(stamps)]
        assert max(gaps) <= MAX_GAP_S, (max(gaps), len(storm))
        bad = [s.status.reason for s in storm if s.status.validity != AdvisoryStatus.VALID]
        assert not bad, bad[:3]
    finally:
        h.close()
        assert stop_process(proc) == 0
