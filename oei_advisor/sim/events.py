"""A scenario event applied to the simulated flight: pure simulation logic. What only the
ROS node can do (ask the advisor to change its objective) comes back as a request."""

from __future__ import annotations

from dataclasses import dataclass

from oei_advisor.sim.faults import FaultInjector
from oei_advisor.sim.flight import SimulatedFlight
from oei_advisor.sim.scenario import Event


@dataclass(frozen=True)
class EventOutcome:
    """What the bridge must do beyond the flight itself."""

    set_objective: str | None = None      # ask the advisor for this objective
    follow_advisor: bool | None = None    # start or stop flying the advice
    divert_bank_rad: float | None = None  # turn onto the best alternate's course at this bank
    end: bool = False                     # the scenario is over


def apply_event(event: Event, flight: SimulatedFlight, faults: FaultInjector) -> EventOutcome:
    kind, value = event.kind, event.value
    if kind == "fail_engine":
        flight.fail_engine(value, True)
    elif kind == "restore_engine":
        flight.fail_engine(value, False)
    elif kind == "turn":
        flight.start_turn(value["heading_change_rad"], value["bank_rad"])
    elif kind == "set_speed":
        flight.targets.tas_mps = value
    elif kind == "set_altitude":
        flight.targets.altitude_m = value
    elif kind == "inject_fault":
        faults.start(value["kind"], flight.time_s, value["duration_s"],
                     value.get("engine", 1))
    elif kind == "follow_advisor":
        return EventOutcome(follow_advisor=value)
    elif kind == "set_objective":
        return EventOutcome(set_objective=value)
    elif kind == "divert":
        return EventOutcome(divert_bank_rad=value["bank_rad"])
    elif kind == "end":
        return EventOutcome(end=True)
    return EventOutcome()
