"""A bag topic's messages, decoded with the bag's OWN message definitions, streamed from the
bag one topic at a time.

The definitions come from the MCAP schema records (the full ``ros2msg`` texts rosbag2 and our
writer store), registered in a rosbags type store made for that bag. So a bag recorded with an
older or newer version of a message (issue 14 added fields to SpeedAdvisory), or by another
project's nodes, still reads by field name; with the installed rclpy types it would not
deserialise at all. The objects have the same field names as the rclpy messages.
"""

from __future__ import annotations

import struct
from pathlib import Path
from typing import Any

from rosbags.serde import SerdeError
from rosbags.typesys import Stores, TypesysError, get_types_from_msg, get_typestore

from oei_advisor.bag.mcap_records import seeking_summary
from oei_advisor.bag.msgdefs import SEPARATOR as DEFINITION_SEPARATOR
from oei_advisor.bag.reader import BagError, bag_files, scan_file, stream_topics

SEPARATOR = f"\n{DEFINITION_SEPARATOR}\n"


def _interface_name(header: str) -> str:
    """'MSG: pkg/Name' or 'MSG: pkg/msg/Name' -> 'pkg/msg/Name'."""
    name = header.removeprefix("MSG:").strip()
    return name if "/msg/" in name else name.replace("/", "/msg/", 1)


class BagTypes:
    """The bag's own message definitions (a rosbags type store): a message its definition
    cannot decode is a :class:`BagError` naming the type, never a traceback."""

    def __init__(self, store: Any) -> None:
        self._store = store

    def deserialize_cdr(self, data: bytes, type_name: str) -> Any:
        try:
            return self._store.deserialize_cdr(data, type_name)
        except (KeyError, SerdeError, TypesysError, struct.error, IndexError, ValueError,
                UnicodeDecodeError) as exc:
            raise BagError(f"a {type_name!r} message cannot be decoded with the bag's own "
                           f"definition ({type(exc).__name__}: {exc})") from None


def typestore_from(texts: dict[str, str]) -> BagTypes:
    """A type store holding these full definitions ({type name: ros2msg text}); a definition
    that does not parse is a :class:`BagError` naming its type."""
    store = get_typestore(Stores.ROS2_JAZZY)
    types: dict = {}
    for name, text in texts.items():
        if not text:
            continue
        try:
            main, *dependencies = text.split(SEPARATOR)
            types.update(get_types_from_msg(main, name))
            for section in dependencies:
                header, _, body = section.partition("\n")
                dep = _interface_name(header)
                types.setdefault(dep, get_types_from_msg(body, dep)[dep])
        except (TypesysError, KeyError, ValueError, IndexError) as exc:
            raise BagError(f"the bag's definition of {name!r} does not parse "
                           f"({type(exc).__name__}: {' '.join(str(exc).split())[:200]})") \
                from None
    standard = set(store.fielddefs)
    try:
        store.register({k: v for k, v in types.items() if k not in standard or
                        k.startswith("oei_advisor_msgs/")})
    except (TypesysError, KeyError, ValueError) as exc:
        raise BagError(f"the bag's message definitions do not register ({exc})") from None
    return BagTypes(store)


def bag_typestore(bag_path: str | Path) -> BagTypes:
    """A type store holding every message definition the bag's files carry."""
    texts: dict[str, str] = {}
    for file in bag_files(bag_path):
        with open(file, "rb") as f:
            _, summary = seeking_summary(f)   # damaged: the tolerant scan finds its schemas
        schemas = summary.schemas if summary is not None else scan_file(file).schemas
        for schema in schemas.values():
            texts.setdefault(schema.name, schema.data.decode(errors="replace"))
    return typestore_from(texts)


def topic_series(bag_path: str | Path, topics: dict[str, type | str],
                 damage: list[str] | None = None) -> dict[str, list[Any]]:
    """{topic: [message, ...]} in log-time order, for the named topics only (one pass),
    decoded with the bag's own definitions (the dict's values are kept for the callers that
    name the installed types; the bag's type name is what decodes). ``damage`` collects
    what was found damaged on the way."""
    out: dict[str, list[Any]] = {t: [] for t in topics}
    store = bag_typestore(bag_path)
    for m in stream_topics(bag_path, list(topics), damage):
        out[m.topic].append(store.deserialize_cdr(m.data, m.type_name))
    return out
