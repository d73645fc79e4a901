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


def from_rclpy(profile: Any) -> OfferedQos:
    """An rclpy QoSProfile as rosbag2 records it."""
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, ReliabilityPolicy

    return OfferedQos(
        "best_effort" if profile.reliability == ReliabilityPolicy.BEST_EFFORT else "reliable",
        "transient_local" if profile.durability == DurabilityPolicy.TRANSIENT_LOCAL
        else "volatile",
        "keep_all" if profile.history == HistoryPolicy.KEEP_ALL else "keep_last",
        int(profile.depth or 0))


def to_rclpy(profile: OfferedQos) -> Any:
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    return QoSProfile(
        depth=max(profile.depth, 1),
        history=HistoryPolicy.KEEP_ALL if profile.history == "keep_all" else
        HistoryPolicy.KEEP_LAST,
        reliability=ReliabilityPolicy.BEST_EFFORT if profile.reliability == "best_effort"
        else ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if profile.latched else
        DurabilityPolicy.VOLATILE)
