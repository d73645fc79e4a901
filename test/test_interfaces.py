"""Issue 2: every message and service type imports and survives CDR serialization intact."""

from __future__ import annotations

import importlib
import math

import pytest
from msg_samples import MESSAGE_TYPES, SERVICE_TYPES, as_dict, sample
from rclpy.serialization import deserialize_message, serialize_message


@pytest.mark.parametrize("type_name", MESSAGE_TYPES)
def test_message_round_trip(type_name: str) -> None:
    cls = getattr(importlib.import_module("oei_advisor_msgs.msg"), type_name)
    original = sample(type_name, seed=7)
    data = serialize_message(original)
    assert isinstance(data, bytes) and len(data) > 4
    restored = deserialize_message(data, cls)
    assert as_dict(restored) == as_dict(original)
    # a different sample must not compare equal: the check above is not vacuous
    assert as_dict(sample(type_name, seed=8)) != as_dict(original)


@pytest.mark.parametrize("type_name", SERVICE_TYPES)
def test_service_round_trip(type_name: str) -> None:
    from msg_samples import fill

    srv = getattr(importlib.import_module("oei_advisor_msgs.srv"), type_name)
    for part in (srv.Request, srv.Response):
        original = fill(part(), seed=3, path=part.__name__)
        restored = deserialize_message(serialize_message(original), part)
        assert as_dict(restored) == as_dict(original)


def test_nan_survives() -> None:
    from oei_advisor_msgs.msg import AirData

    msg = AirData(mach=float("nan"), true_airspeed_mps=123.5)
    restored = deserialize_message(serialize_message(msg), AirData)
    assert math.isnan(restored.mach) and restored.true_airspeed_mps == 123.5


def test_enum_constants_are_named() -> None:
    from oei_advisor_msgs.msg import AdvisoryStatus, EngineStatus, SpeedAdvisory, TurnAdvisory

    assert {AdvisoryStatus.VALID, AdvisoryStatus.DEGRADED, AdvisoryStatus.INVALID} == {0, 1, 2}
    assert SpeedAdvisory.OBJECTIVE_RANGE != SpeedAdvisory.OBJECTIVE_ENDURANCE
    sides = {TurnAdvisory.SIDE_LEFT, TurnAdvisory.SIDE_RIGHT, TurnAdvisory.SIDE_EITHER,
             TurnAdvisory.SIDE_NONE}
    assert len(sides) == 4
    assert EngineStatus.SIDE_LEFT != EngineStatus.SIDE_RIGHT


def test_every_advisory_has_header_and_status() -> None:
    from msg_samples import ADVISORY_TYPES

    module = importlib.import_module("oei_advisor_msgs.msg")
    for name in ADVISORY_TYPES:
        fields = getattr(module, name).get_fields_and_field_types()
        assert fields["header"] == "std_msgs/Header", name
        assert fields["status"] == "oei_advisor_msgs/AdvisoryStatus", name
    for name in ("AirData", "EngineState"):
        assert getattr(module, name).get_fields_and_field_types()["header"] == "std_msgs/Header"


def test_invalid_fallback_messages_serialise() -> None:
    """The node's last line of defence (issue 10): minimal INVALID advisories, every number
    NaN, that still serialise and carry the reason."""
    import math

    from rclpy.serialization import deserialize_message, serialize_message

    from oei_advisor.ros.conversions import invalid_msgs

    speed, trim, turn, diag = invalid_msgs("advisory could not be built: boom", 12.5)
    for msg in (speed, trim, turn):            # NaN != NaN: compare what must survive
        back = deserialize_message(serialize_message(msg), type(msg))
        assert back.status == msg.status and back.header == msg.header
    assert deserialize_message(serialize_message(diag), type(diag)) == diag
    assert speed.status.validity == speed.status.INVALID and "boom" in speed.status.reason
    assert math.isnan(speed.target_mach) and math.isnan(trim.advised.rudder_rad)
    assert diag.status[0].level == b"\x02"
