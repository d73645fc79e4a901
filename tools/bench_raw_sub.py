"""The recorder benchmark's ceiling: a bare rclpy subscriber taking raw (serialized) messages,
with the recorder's QoS, counting them. Prints "received seconds" (first to last) on SIGINT.

    bench_raw_sub.py TOPIC
"""

import sys
import time

import rclpy
from oei_advisor_msgs.msg import AirData
from rclpy.executors import ExternalShutdownException
from rclpy.qos import QoSProfile, ReliabilityPolicy

rclpy.init()
node = rclpy.create_node("bench_raw_sub")
times: list[float] = []
node.create_subscription(AirData, sys.argv[1], lambda _data: times.append(time.monotonic()),
                         QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE), raw=True)
try:
    rclpy.spin(node)
except (KeyboardInterrupt, ExternalShutdownException):
    pass
finally:
    span = times[-1] - times[0] if len(times) > 1 else 0.0
    print(len(times), span, flush=True)
    node.destroy_node()
    rclpy.try_shutdown()
