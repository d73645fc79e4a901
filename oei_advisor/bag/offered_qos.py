"""QoS profiles in rosbag2's ``offered_qos_profiles`` YAML (metadata version 9, Jazzy).

Every key is always present: rosbag2 crashes on a missing one.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import yaml

# rmw "unspecified" durations as rosbag2 writes them
INFINITE = {"sec": 9223372036, "nsec": 854775807}
KEYS = ("history", "depth", "reliability", "durability", "deadline", "lifespan", "liveliness",
        "liveliness_lease_duration", "avoid_ros_namespace_conventions")


@dataclass(frozen=True)
class OfferedQos:
    reliability: str = "reliable"        # reliable | best_effort
    durability: str = "volatile"         # volatile | transient_local
    history: str = "keep_last"
    depth: int = 10
    liveliness: str = "automatic"

    @property
    def latched(self) -> bool:
        return self.durability == "transient_local"

    def as_dict(self) -> dict[str, Any]:
        return {
            "history": self.history, "depth": int(self.depth),
            "reliability": self.reliability, "durability": self.durability,
            "deadline": dict(INFINITE), "lifespan": dict(INFINITE),
            "liveliness": self.liveliness, "liveliness_lease_duration": dict(INFINITE),
            "avoid_ros_namespace_conventions": False,
        }


def dump_profiles(profiles: list[OfferedQos]) -> str:
    return yaml.safe_dump([p.as_dict() for p in profiles], sort_keys=False).strip()


def parse_profiles(text: str) -> list[OfferedQos]:
    """Read rosbag2's YAML back (strings or the older integer enums)."""
    if not text:
        return []
    items = yaml.safe_load(text) or []
    ints = {"reliability": {1: "reliable", 2: "best_effort"},
            "durability": {1: "transient_local", 2: "volatile"},
            "history": {1: "keep_last", 2: "keep_all"}}
    out = []
    for item in items:
        def get(key: str, default: str, item=item) -> str:
            value = item.get(key, default)
            return ints[key].get(value, default) if isinstance(value, int) else str(value)
        out.append(OfferedQos(get("reliability", "reliable"), get("durability", "volatile"),
                              get("history", "keep_last"), int(item.get("depth", 10) or 10)))
    return out
