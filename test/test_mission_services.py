"""Issue 14: advisor/evaluate and advisor/plan_patrol over real DDS, and the wind topic."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import pytest
from advisor_inputs import air, engines
from geometry_msgs.msg import Vector3Stamped
from oei_advisor_msgs.msg import AdvisoryStatus, AirData, EngineState, SpeedAdvisory
from oei_advisor_msgs.srv import EvaluateCondition, PlanPatrol
from ros_harness import LATCHED, SENSOR, VENV_BIN, Harness, start_process, stop_process

from oei_advisor.ros.conversions import air_data_to_msg, engine_state_to_msg, s_to_stamp

pytestmark = pytest.mark.dds
FT = 0.3048


@pytest.fixture(scope="module")
def node():
    proc = start_process("oei-advisor-node", "-p", "advisory_rate_hz:=10.0",
                         "-p", "perf_factor_mode:=fixed", "-p", "perf_factor_value:=1.0")
    h = Harness("services_test")
    yield proc, h
    h.close()
    assert stop_process(proc) == 0


def _call(h: Harness, srv_type, name: str, req, timeout_s: float = 30.0):
    client = h.node.create_client(srv_type, name)
    assert h.spin_until(client.service_is_ready, timeout_s), f"{name} not up"
    future = client.call_async(req)
    assert h.spin_until(future.done, timeout_s), f"{name} did not answer"
    h.node.destroy_client(client)
    return future.result()


def _oei_perf_point(*args: str) -> dict:
    out = subprocess.run([str(VENV_BIN / "oei-perf"), "point", *args, "--json"],
                         capture_output=True, text=True, check=True, timeout=120)
    return json.loads(out.stdout)


def _evaluate(h, alt_ft=10_000.0, mach=0.0, mass=60_000.0, fuel=10_000.0,
              operative=(True, False), objective=SpeedAdvisory.OBJECTIVE_ENDURANCE,
              headwind=0.0):
    req = EvaluateCondition.Request(pressure_altitude_m=alt_ft * FT, mach=mach,
                                    gross_mass_kg=mass, fuel_mass_kg=fuel,
                                    engine_operative=list(operative), objective=objective,
                                    headwind_mps=headwind)
    return _call(h, EvaluateCondition, "advisor/evaluate", req)


@pytest.mark.parametrize("headwind", [0.0, 15.0])
def test_evaluate_equals_oei_perf_point(node, headwind):
    _, h = node
    resp = _evaluate(h, objective=SpeedAdvisory.OBJECTIVE_RANGE, headwind=headwind)
    s = resp.speed
    assert s.status.validity == AdvisoryStatus.VALID, s.status.reason
    ref = _oei_perf_point("--alt-ft", "10000", "--mass-kg", "60000", "--engine-out", "right",
                          "--fuel-kg", "10000", "--headwind-mps", str(headwind))
    for name in ("best_range", "best_endurance"):
        for field in ("mach", "tas_mps", "range_m", "endurance_s", "fuel_flow_kgps",
                      "specific_range_mpkg"):
            got = getattr(s, f"{name}_{field}")
            assert got == pytest.approx(ref[name][field], rel=1e-3), (name, field)   # 0.1 %
    assert s.target_mach == pytest.approx(ref["best_range"]["mach"], rel=1e-3)
    assert s.headwind_mps == pytest.approx(headwind)
    # at the advised speed: the trim there, the turn there
    assert resp.trim.present.mach == pytest.approx(s.target_mach, rel=1e-3)
    assert resp.turn.preferred_side == resp.turn.SIDE_LEFT


def test_evaluate_applies_the_same_validity_rules(node):
    _, h = node
    below_empty = _evaluate(h, mass=30_000.0, fuel=1_000.0)
    assert below_empty.speed.status.validity == AdvisoryStatus.INVALID
    assert "empty" in below_empty.speed.status.reason
    absurd = _evaluate(h, alt_ft=1e300)
    assert absurd.speed.status.validity == AdvisoryStatus.INVALID
    gale = _evaluate(h, headwind=1e300)
    assert gale.speed.status.validity == AdvisoryStatus.INVALID
    assert "headwind" in gale.speed.status.reason
    bad_objective = _evaluate(h, objective=7)
    assert bad_objective.speed.status.validity == AdvisoryStatus.INVALID
    assert "not evaluated" in bad_objective.speed.status.reason


def test_evaluate_does_not_disturb_the_live_advisories(node):
    _, h = node
    pub_air = h.node.create_publisher(AirData, "air_data", SENSOR)
    pub_eng = h.node.create_publisher(EngineState, "engine_state", SENSOR)
    got: list[SpeedAdvisory] = []
    sub = h.node.create_subscription(SpeedAdvisory, "advisor/speed", got.append, LATCHED)

    def feed() -> float:
        t = h.node.get_clock().now().nanoseconds * 1e-9
        pub_air.publish(air_data_to_msg(air(t)))
        pub_eng.publish(engine_state_to_msg(engines(t)))
        return t

    def live_valid() -> bool:
        feed()
        h.spin_for(0.05)
        return bool(got) and got[-1].status.validity == AdvisoryStatus.VALID
    assert h.spin_until(live_valid, 30.0)
    before = got[-1]
    # a very different what-if: two engines, 25,000 ft, light
    assert _evaluate(h, alt_ft=25_000.0, mass=45_000.0, fuel=5_000.0,
                     operative=(True, True)).speed.status.validity == AdvisoryStatus.VALID
    n = len(got)
    assert h.spin_until(lambda: live_valid() and len(got) > n + 3, 30.0)
    after = got[-1]
    assert after.operative_engine_count == before.operative_engine_count == 1
    assert after.best_range_mach == pytest.approx(before.best_range_mach, abs=1e-9)
    assert after.perf_factor == before.perf_factor
    h.node.destroy_subscription(sub)


def test_wind_topic_moves_best_range_and_says_which(node):
    _, h = node
    pub_air = h.node.create_publisher(AirData, "air_data", SENSOR)
    pub_eng = h.node.create_publisher(EngineState, "engine_state", SENSOR)
    pub_wind = h.node.create_publisher(Vector3Stamped, "wind", SENSOR)
    got: list[SpeedAdvisory] = []
    sub = h.node.create_subscription(SpeedAdvisory, "advisor/speed", got.append, LATCHED)

    def feed(with_wind: bool) -> None:
        t = h.node.get_clock().now().nanoseconds * 1e-9
        pub_air.publish(air_data_to_msg(air(t, heading_rad=math.pi)))    # heading south
        pub_eng.publish(engine_state_to_msg(engines(t)))
        if with_wind:
            w = Vector3Stamped()
            w.header.stamp = s_to_stamp(t)
            w.vector.y = 25.0                                   # air moving north: headwind
            pub_wind.publish(w)

    def have(pred, with_wind: bool) -> bool:
        feed(with_wind)
        h.spin_for(0.05)
        return bool(got) and pred(got[-1])
    assert h.spin_until(lambda: have(lambda m: m.status.validity == AdvisoryStatus.VALID and
                                     math.isnan(m.headwind_mps), False), 30.0)
    still = got[-1]
    assert h.spin_until(lambda: have(lambda m: m.headwind_mps == pytest.approx(25.0), True),
                        30.0)
    windy = got[-1]
    assert windy.best_range_mach > still.best_range_mach
    assert windy.best_endurance_mach == pytest.approx(still.best_endurance_mach, abs=1e-9)
    assert windy.wind_stamp.sec > 0
    h.node.destroy_subscription(sub)


def test_plan_patrol_over_dds(node):
    _, h = node
    req = PlanPatrol.Request(gross_mass_kg=60_000.0, fuel_mass_kg=12_000.0,
                             reserve_fuel_kg=1_441.0, cruise_pressure_altitude_m=7_620.0,
                             station_pressure_altitude_m=10_000 * FT,
                             distance_to_station_m=300e3, distance_station_to_base_m=250e3,
                             headwind_to_station_mps=15.0, headwind_to_base_mps=-5.0)
    r = _call(h, PlanPatrol, "advisor/plan_patrol", req)
    assert r.status.validity == AdvisoryStatus.VALID, r.reason
    assert r.recommended_engines_on_station == 1
    assert r.time_on_station_one_engine_shut_down_s > r.time_on_station_all_engines_s > 3600
    assert r.transit_fuel_kg + r.loiter_fuel_kg + r.bingo_fuel_kg == pytest.approx(12_000.0)
    req.distance_to_station_m = 6_000e3
    no = _call(h, PlanPatrol, "advisor/plan_patrol", req)
    assert no.status.validity == AdvisoryStatus.INVALID and "cannot be reached" in no.reason


if __name__ == "__main__":       # pragma: no cover
    sys.exit(pytest.main([__file__]))
