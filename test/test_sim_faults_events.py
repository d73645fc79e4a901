"""Issue 15: the sim bridge's fault injection and event dispatch are pure simulation logic in
sim/, tested here without ROS (on the real JSBSim flight where the flight is involved)."""

from __future__ import annotations

import math

import pytest
from advisor_inputs import air, engines

from oei_advisor.sim.events import apply_event
from oei_advisor.sim.faults import BELOW_EMPTY_MASS_KG, FUTURE_STAMP_FAULT_S, FaultInjector
from oei_advisor.sim.scenario import Event, parse_scenario


def test_faults_apply_while_active_then_clear() -> None:
    f = FaultInjector()
    f.start("nan_mach", 10.0, 5.0)
    a, e = f.apply(12.0, air(12.0), engines(12.0))
    assert math.isnan(a.mach) and e is not None
    a, _ = f.apply(15.0, air(15.0), engines(15.0))         # over at its end time
    assert a.mach == pytest.approx(0.42)


def test_dropout_publishes_nothing() -> None:
    f = FaultInjector()
    f.start("dropout", 0.0, 1.0)
    assert f.apply(0.5, air(0.5), engines(0.5)) == (None, None)


def test_stale_air_data_repeats_one_sample() -> None:
    f = FaultInjector()
    f.start("stale_air_data", 0.0, 1.0)
    first, _ = f.apply(0.1, air(0.1), engines(0.1))
    later, _ = f.apply(0.5, air(0.5, alt_ft=11000.0), engines(0.5))
    assert later is first and later.stamp_s == pytest.approx(0.1)
    after, _ = f.apply(1.2, air(1.2), engines(1.2))
    assert after.stamp_s == pytest.approx(1.2)


def test_stamp_and_mass_faults() -> None:
    f = FaultInjector()
    f.start("future_stamp", 0.0, 1.0)
    f.start("mass_below_empty", 0.0, 1.0)
    a, e = f.apply(0.5, air(0.5), engines(0.5))
    assert a.stamp_s == pytest.approx(0.5 + FUTURE_STAMP_FAULT_S)
    assert e.gross_mass_kg == BELOW_EMPTY_MASS_KG


@pytest.mark.parametrize("engine", [0, 1])
def test_engine_contradiction_flips_the_named_engine(engine: int) -> None:
    f = FaultInjector()
    f.start("engine_contradiction", 0.0, 1.0, engine)
    _, e = f.apply(0.5, air(0.5), engines(0.5, out="none"))
    assert [x.running for x in e.engines] == [engine != 0, engine != 1]


def test_scenario_names_the_fault_engine() -> None:
    s = parse_scenario({"initial": {}, "events": [
        {"t_s": 1, "inject_fault": {"kind": "engine_contradiction", "engine": "left"}},
        {"t_s": 2, "end": True}]})
    assert s.events[0].value["engine"] == 0


def test_events_drive_the_flight_and_say_what_the_node_must_do() -> None:
    from oei_advisor.sim.flight import SimulatedFlight
    from oei_advisor.sim.jsbsim_model import InitialConditions

    flight = SimulatedFlight(InitialConditions(), math.radians(5.0), "zero_sideslip")
    faults = FaultInjector()
    assert apply_event(Event(1.0, "fail_engine", 1), flight, faults).set_objective is None
    assert flight.sim.failed[1]
    assert apply_event(Event(2.0, "set_objective", "range"), flight, faults).set_objective \
        == "range"
    assert apply_event(Event(3.0, "follow_advisor", True), flight, faults).follow_advisor
    apply_event(Event(4.0, "inject_fault", {"kind": "dropout", "duration_s": 2.0,
                                            "engine": 1}), flight, faults)
    assert faults.active("dropout", flight.time_s)
    apply_event(Event(5.0, "set_speed", 150.0), flight, faults)
    assert flight.targets.tas_mps == 150.0
    assert apply_event(Event(9.0, "end", True), flight, faults).end
