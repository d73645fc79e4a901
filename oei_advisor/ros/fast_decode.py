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

from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from oei_advisor.bag.msgdefs import full_definition

SEPARATOR = "\n" + "=" * 80 + "\n"
OUR_PACKAGE = "oei_advisor_msgs/"
INPUT_TYPES = ("oei_advisor_msgs/msg/AirData", "oei_advisor_msgs/msg/EngineState")


def _interface_name(header: str) -> str:
    """'MSG: pkg/Name' or 'MSG: pkg/msg/Name' -> 'pkg/msg/Name'."""
    name = header.removeprefix("MSG:").strip()
    return name if "/msg/" in name else name.replace("/", "/msg/", 1)


@functools.lru_cache(maxsize=1)
def _typestore() -> Any:
    store = get_typestore(Stores.ROS2_JAZZY)
    types: dict = {}
    for name in INPUT_TYPES:
        main, *dependencies = full_definition(name).split(SEPARATOR)
        types.update(get_types_from_msg(main, name))
        for section in dependencies:
            header, _, body = section.partition("\n")
            dep = _interface_name(header)
            if dep.startswith(OUR_PACKAGE):      # the standard ones the store already has
                types.update(get_types_from_msg(body, dep))
    store.register(types)
    return store


def decode(data: bytes | memoryview, msgtype: str) -> Any:
    """One CDR message of ``msgtype`` (one of :data:`INPUT_TYPES`)."""
    return _typestore().deserialize_cdr(bytes(data), msgtype)
