"""Writes a bag as fast as it can until killed (the kill -9 test's victim)."""

import sys
import time

from oei_advisor_msgs.msg import AirData
from rclpy.serialization import serialize_message

from oei_advisor.bag.offered_qos import OfferedQos
from oei_advisor.bag.writer import BagWriter

w = BagWriter(sys.argv[1], flush_period_s=0.2)
w.add_topic("/air_data", "oei_advisor_msgs/msg/AirData", [OfferedQos()])
t = 1_000_000_000_000
i = 0
while True:
    msg = AirData(mach=0.4, pressure_altitude_m=float(i))
    w.write("/air_data", serialize_message(msg), t + i * 20_000_000)
    i += 1
    if i == 2000:
        print("ready", flush=True)
    if i > 2000:
        time.sleep(0.0005)
