"""A bag topic's messages, deserialised, streamed from the bag one topic at a time."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from rclpy.serialization import deserialize_message

from oei_advisor.bag.reader import stream_topics


def topic_series(bag_path: str | Path, topics: dict[str, type]) -> dict[str, list[Any]]:
    """{topic: [message, ...]} in log-time order, for the named topics only (one pass)."""
    out: dict[str, list[Any]] = {t: [] for t in topics}
    for m in stream_topics(bag_path, list(topics)):
        out[m.topic].append(deserialize_message(m.data, topics[m.topic]))
    return out

