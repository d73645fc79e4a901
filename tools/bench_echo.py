"""Echoes bench/ping to bench/pong (the bare one-hop latency reference)."""

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.qos import QoSProfile, ReliabilityPolicy
from std_msgs.msg import Header

rclpy.init()
node = rclpy.create_node("bench_echo")
qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
pong = node.create_publisher(Header, "bench/pong", qos)
node.create_subscription(Header, "bench/ping", pong.publish, qos)
try:
    rclpy.spin(node)
except (KeyboardInterrupt, ExternalShutdownException):
    pass
finally:
    node.destroy_node()
    rclpy.try_shutdown()
