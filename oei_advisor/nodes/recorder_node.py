"""oei-record: record topics to an MCAP bag the way rosbag2 does.

    oei-record -o BAG_DIR [TOPIC ...] [--all] [--max-bytes N] [--max-duration S]
               [--ros-args -p use_sim_time:=true]

Raw (serialized) subscriptions: nothing is deserialized on the hot path. Each topic is
subscribed once a publisher appears, with a QoS adapted to the publishers' offers (reliable
only if all offer it, transient-local only if all do, as rosbag2 does). Log time = receive
time on the node clock; publish time = the DDS source timestamp. SIGINT and SIGTERM close the
bag properly; after a kill -9, ``oei-bag recover`` gets back every complete chunk.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from typing import Any

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from oei_advisor.bag.msgdefs import MessageDefinitionError
from oei_advisor.bag.qos import OfferedQos, from_rclpy
from oei_advisor.bag.writer import BagWriter, SplitPolicy

EXCLUDED_BY_DEFAULT = {"/rosout", "/parameter_events"}
DISCOVERY_PERIOD_S = 0.25


def message_class(type_name: str) -> Any:
    package, kind, name = type_name.split("/")
    return getattr(importlib.import_module(f"{package}.{kind}"), name)


def adapted_qos(offers: list[OfferedQos]) -> QoSProfile:
    reliable = bool(offers) and all(o.reliability == "reliable" for o in offers)
    latched = bool(offers) and all(o.latched for o in offers)
    return QoSProfile(depth=100,
                      reliability=ReliabilityPolicy.RELIABLE if reliable else
                      ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else
                      DurabilityPolicy.VOLATILE)


class RecorderNode(Node):
    def __init__(self, writer: BagWriter, topics: list[str], record_all: bool,
                 **kwargs: Any) -> None:
        super().__init__("oei_recorder", **kwargs)
        self.writer = writer
        self.wanted = {t if t.startswith("/") else "/" + t for t in topics}
        self.record_all = record_all
        self.subscriptions_by_topic: dict[str, Any] = {}
        self.received = 0
        self.dropped_before_clock = 0
        self.create_timer(DISCOVERY_PERIOD_S, self.discover)
        self.discover()

    def _want(self, topic: str) -> bool:
        if self.record_all:
            return topic not in EXCLUDED_BY_DEFAULT
        return topic in self.wanted

    def discover(self) -> None:
        for topic, types in self.get_topic_names_and_types():
            if topic in self.subscriptions_by_topic or not self._want(topic) or not types:
                continue
            type_name = types[0]
            offers = [from_rclpy(info.qos_profile)
                      for info in self.get_publishers_info_by_topic(topic)]
            if not offers:
                continue
            try:
                cls = message_class(type_name)
                self.writer.add_topic(topic, type_name, offers)
            except (ImportError, AttributeError, MessageDefinitionError, ValueError) as exc:
                self.get_logger().warning(f"not recording {topic} ({type_name}): {exc}")
                self.subscriptions_by_topic[topic] = None
                continue
            self.subscriptions_by_topic[topic] = self.create_subscription(
                cls, topic, lambda data, info, t=topic: self._on_message(t, data, info),
                adapted_qos(offers), raw=True)
            self.get_logger().info(f"recording {topic} [{type_name}]")

    def _on_message(self, topic: str, data: bytes, info: dict) -> None:
        log_ns = self.get_clock().now().nanoseconds
        if log_ns == 0:                 # use_sim_time before the first /clock: no time yet
            self.dropped_before_clock += 1
            return
        source = info.get("source_timestamp", 0) if isinstance(info, dict) else 0
        self.writer.write(topic, data, log_ns, source or log_ns)
        self.received += 1


def main(argv: list[str] | None = None) -> int:
    args_in = list(sys.argv[1:] if argv is None else argv)
    ros_args: list[str] = []
    if "--ros-args" in args_in:
        i = args_in.index("--ros-args")
        ros_args = args_in[i:]
        args_in = args_in[:i]
    parser = argparse.ArgumentParser(prog="oei-record", description=__doc__.split("\n")[0])
    parser.add_argument("topics", nargs="*")
    parser.add_argument("-o", "--output", required=True, help="bag directory to create")
    parser.add_argument("-a", "--all", action="store_true", help="record every topic found")
    parser.add_argument("--max-bytes", type=int, default=0, help="split files at this size")
    parser.add_argument("--max-duration", type=float, default=0.0,
                        help="split files after this many seconds")
    parser.add_argument("--flush-period", type=float, default=1.0,
                        help="close a chunk at least this often (seconds of log time)")
    args = parser.parse_args(args_in)
    if not args.topics and not args.all:
        parser.error("give topics to record, or --all")
    try:
        writer = BagWriter(args.output, SplitPolicy(args.max_bytes, args.max_duration),
                           flush_period_s=args.flush_period)
    except (FileExistsError, OSError) as exc:
        print(f"oei-record: {exc}", file=sys.stderr)
        return 2
    rclpy.init(args=["oei-record", *ros_args])
    node = None
    try:
        node = RecorderNode(writer, args.topics, args.all)
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        writer.close()
        if node is not None:
            print(f"oei-record: wrote {sum(t.count for t in writer.topics.values())} messages "
                  f"on {len(writer.topics)} topics to {writer.dir}", file=sys.stderr)
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
