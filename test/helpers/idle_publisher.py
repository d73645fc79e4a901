"""Publishes a std_msgs/String a few times a second for argv[1] seconds (loopback check)."""

import sys
import time

import rclpy
from std_msgs.msg import String

rclpy.init()
node = rclpy.create_node("loopback_probe")
pub = node.create_publisher(String, "loopback_probe", 10)
end = time.monotonic() + float(sys.argv[1])
while time.monotonic() < end:
    pub.publish(String(data="probe"))
    rclpy.spin_once(node, timeout_sec=0.2)
node.destroy_node()
rclpy.shutdown()
