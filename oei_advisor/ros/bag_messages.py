"""A bag topic's messages, deserialised, streamed from the bag one topic at a time."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

from rclpy.serialization import deserialize_message

from oei_advisor.bag.reader import BagMessage, stream_topics
from oei_advisor.ros.message_types import message_class


def deserialized(messages: list[BagMessage] | Iterator[BagMessage], cls: type) -> list[Any]:
    return [deserialize_message(m.data, cls) for m in messages]


def topic_series(bag_path: str | Path, topics: dict[str, type]) -> dict[str, list[Any]]:
    """{topic: [message, ...]} in log-time order, for the named topics only (one pass)."""
    out: dict[str, list[Any]] = {t: [] for t in topics}
    for m in stream_topics(bag_path, list(topics)):
        out[m.topic].append(deserialize_message(m.data, topics[m.topic]))
    return out


def decode(m: BagMessage) -> Any:
    return deserialize_message(m.data, message_class(m.type_name))
