"""Publisher process for the cross-process DDS test: latches one sample of each advisory type."""

from __future__ import annotations

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import rclpy
from msg_samples import ADVISORY_TYPES, sample
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy


def main() -> int:
    seed, lifetime_s = int(sys.argv[1]), float(sys.argv[2])
    rclpy.init()
    node = rclpy.create_node("sample_publisher")
    qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
    pubs = []
    for name in ADVISORY_TYPES:
        msg = sample(name, seed)
        pub = node.create_publisher(type(msg), f"test_advisory/{name}", qos)
        pub.publish(msg)
        pubs.append(pub)
    print("published", flush=True)
    end = time.monotonic() + lifetime_s
    while time.monotonic() < end and rclpy.ok():
        rclpy.spin_once(node, timeout_sec=0.1)
    node.destroy_node()
    rclpy.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
