"""Issue 15: the core's enums and constants equal the message constants they are sent as (one
definition each; the conversions pass the values straight through)."""

from __future__ import annotations

from oei_advisor_msgs.msg import AdvisoryStatus, EngineStatus, SpeedAdvisory, TurnAdvisory

from oei_advisor.advisor.inputs import SIDE_LEFT, SIDE_RIGHT
from oei_advisor.enums import Objective, Schedule, Validity
from oei_advisor.perf.turning import TurnSide


def test_validity() -> None:
    assert {v.name: v.value for v in Validity} == {
        "VALID": AdvisoryStatus.VALID, "DEGRADED": AdvisoryStatus.DEGRADED,
        "INVALID": AdvisoryStatus.INVALID}


def test_objective_and_schedule() -> None:
    assert {o.name: o.value for o in Objective} == {
        "RANGE": SpeedAdvisory.OBJECTIVE_RANGE, "ENDURANCE": SpeedAdvisory.OBJECTIVE_ENDURANCE}
    assert {s.name: s.value for s in Schedule} == {
        name[len("SCHEDULE_"):]: getattr(SpeedAdvisory, name)
        for name in dir(SpeedAdvisory) if name.startswith("SCHEDULE_")}


def test_turn_sides_and_engine_sides() -> None:
    assert {s.name: s.value for s in TurnSide} == {
        name[len("SIDE_"):]: getattr(TurnAdvisory, name)
        for name in dir(TurnAdvisory) if name.startswith("SIDE_")}
    assert (SIDE_LEFT, SIDE_RIGHT) == (EngineStatus.SIDE_LEFT, EngineStatus.SIDE_RIGHT)
