"""QoS profiles between rclpy and the bag's recorded offers (rosbag2's offered_qos_profiles)."""

from __future__ import annotations

from typing import Any

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from oei_advisor.bag.offered_qos import OfferedQos


def from_rclpy(profile: Any) -> OfferedQos:
    """An rclpy QoSProfile as rosbag2 records it."""

    return OfferedQos(
        "best_effort" if profile.reliability == ReliabilityPolicy.BEST_EFFORT else "reliable",
        "transient_local" if profile.durability == DurabilityPolicy.TRANSIENT_LOCAL
        else "volatile",
        "keep_all" if profile.history == HistoryPolicy.KEEP_ALL else "keep_last",
        int(profile.depth or 0))


def to_rclpy(profile: OfferedQos) -> Any:

    return QoSProfile(
        depth=max(profile.depth, 1),
        history=HistoryPolicy.KEEP_ALL if profile.history == "keep_all" else
        HistoryPolicy.KEEP_LAST,
        reliability=ReliabilityPolicy.BEST_EFFORT if profile.reliability == "best_effort"
        else ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if profile.latched else
        DurabilityPolicy.VOLATILE)

# The what-if services: rclpy's default keeps 10 requests, so an 11th sent while the node
# works on the others is dropped, and its caller waits for ever (found with 16 in flight).
# 64 queued requests; a client sending more at once should give its own QoS the same depth.
SERVICE_QUEUE_DEPTH = 64
SERVICE_QOS = QoSProfile(depth=SERVICE_QUEUE_DEPTH, history=HistoryPolicy.KEEP_LAST,
                         reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.VOLATILE)
