"""Publishes AirData for the recorder benchmark; prints "sent seconds".

    bench_publisher.py flat TOPICS SECONDS     as fast as possible
    bench_publisher.py rate TOPICS SECONDS     100 Hz per topic
"""

import sys
import time

import rclpy
from oei_advisor_msgs.msg import AirData
from rclpy.qos import QoSProfile, ReliabilityPolicy

mode, n_topics, seconds = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
rclpy.init()
node = rclpy.create_node("bench_publisher")
qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
pubs = [node.create_publisher(AirData, f"bench/t{i}", qos) for i in range(n_topics)]
deadline = time.monotonic() + 10
while time.monotonic() < deadline and any(p.get_subscription_count() == 0 for p in pubs):
    time.sleep(0.05)
time.sleep(0.5)
msg = AirData(mach=0.4)
sent = 0
t0 = time.monotonic()
next_t = t0
while time.monotonic() - t0 < seconds:
    if mode == "rate":
        while time.monotonic() < next_t:
            time.sleep(0.0002)
        next_t += 0.01
    for p in pubs:
        p.publish(msg)
        sent += 1
print(sent, time.monotonic() - t0)
node.destroy_node()
rclpy.shutdown()
