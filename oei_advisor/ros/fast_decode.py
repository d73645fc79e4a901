"""The input topics decoded for offline replay by rosbags' CDR deserializer.

Replay decodes every air_data and engine_state sample of a bag (20-50 Hz each). rclpy's
``deserialize_message`` builds each one through the generated message classes' checked setters
(a Header and a Time object per message): about 18 µs a message here, against 6-9 µs for
rosbags. The objects rosbags returns have the same field names, so the same conversions
(:mod:`oei_advisor.ros.conversions`) read them. The types are registered from the same full
definitions the bag writer stores (:func:`oei_advisor.bag.msgdefs.full_definition`).
"""

from __future__ import annotations

import functools
from typing import Any

from oei_advisor.bag.msgdefs import full_definition
from oei_advisor.ros.bag_messages import typestore_from

INPUT_TYPES = ("oei_advisor_msgs/msg/AirData", "oei_advisor_msgs/msg/EngineState")


@functools.lru_cache(maxsize=1)
def _typestore() -> Any:
    return typestore_from({name: full_definition(name) for name in INPUT_TYPES})


def decode(data: bytes | memoryview, msgtype: str) -> Any:
    """One CDR message of ``msgtype`` (one of :data:`INPUT_TYPES`)."""
    return _typestore().deserialize_cdr(bytes(data), msgtype)
