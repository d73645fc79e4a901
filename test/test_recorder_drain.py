"""The recorder takes everything already queued on a subscription in one dispatch (rclpy's
executor costs ten times the recording itself per dispatch; draining is what lets oei-record
keep up with a flood: `make bench`, recorder). Behaviour, not speed: one dispatch records more
than one sample, none is lost or reordered, and the loss accounting stays at zero."""

from __future__ import annotations

import time
from pathlib import Path

import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile, ReliabilityPolicy
from std_msgs.msg import Header

from oei_advisor.bag.reader import read_bag
from oei_advisor.bag.writer import BagWriter, SplitPolicy
from oei_advisor.nodes.recorder_node import DRAIN_MAX, RecorderNode

pytestmark = pytest.mark.dds
BURST = 60                       # below the recorder's queue depth (100) and DRAIN_MAX


def test_one_dispatch_takes_the_whole_queue_in_order(tmp_path: Path) -> None:
    assert BURST <= DRAIN_MAX
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    writer = BagWriter(tmp_path / "bag", SplitPolicy(0, 0), flush_period_s=1.0)
    source = rclpy.create_node("drain_source", context=ctx)
    pub = source.create_publisher(Header, "drain/topic",
                                  QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE))
    recorder = RecorderNode(writer, ["drain/topic"], False, context=ctx)
    ex = SingleThreadedExecutor(context=ctx)
    ex.add_node(recorder)
    try:
        deadline = time.monotonic() + 20.0
        while "/drain/topic" not in recorder.subscriptions_by_topic or \
                pub.get_subscription_count() == 0:
            assert time.monotonic() < deadline, "the recorder never subscribed"
            ex.spin_once(timeout_sec=0.05)
        for i in range(BURST):
            h = Header()
            h.frame_id = str(i)
            pub.publish(h)
        time.sleep(2.0)               # let DDS deliver the burst into the reader's queue
        deadline = time.monotonic() + 20.0
        while recorder.received == 0 and time.monotonic() < deadline:
            ex.spin_once(timeout_sec=0.05)     # one callback per call: timers, or the sample
        assert recorder.received > 1, "the dispatch that recorded recorded one sample only"
        deadline = time.monotonic() + 20.0
        while recorder.received < BURST and time.monotonic() < deadline:
            ex.spin_once(timeout_sec=0.05)
        assert recorder.received == BURST
        assert recorder.stats["/drain/topic"].lost == 0
        assert recorder.stats["/drain/topic"].out_of_order == 0
    finally:
        ex.shutdown()
        recorder.destroy_node()
        source.destroy_node()
        writer.close()
        rclpy.shutdown(context=ctx)
    bag = read_bag(tmp_path / "bag")
    from rclpy.serialization import deserialize_message

    ids = [deserialize_message(m.data, Header).frame_id for m in bag.topic_messages(
        "/drain/topic")]
    assert ids == [str(i) for i in range(BURST)]
