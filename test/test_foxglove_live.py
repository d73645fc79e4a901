"""Issue 14: oei-foxglove serves the topics over the Foxglove WebSocket protocol: a client
connects, subscribes, and decodes a live advisory (ros2msg schema, CDR payload)."""

from __future__ import annotations

import json
import re
import socket
import struct
import time

import pytest
from advisor_inputs import air, engines
from oei_advisor_msgs.msg import AdvisoryStatus, AirData, EngineState, SpeedAdvisory
from rclpy.serialization import deserialize_message
from ros_harness import SENSOR, Harness, start_process, stop_process
from websockets.sync.client import connect

from oei_advisor.ros.conversions import air_data_to_msg, engine_state_to_msg

pytestmark = pytest.mark.dds


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _listening(port: int, timeout_s: float) -> bool:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return True
        time.sleep(0.1)
    return False


def test_a_websocket_client_decodes_a_live_advisory():
    port = _free_port()
    fox = start_process("oei-foxglove", "-p", f"port:={port}")
    advisor = start_process("oei-advisor-node", "-p", "advisory_rate_hz:=5.0")
    h = Harness("foxglove_test")
    pub_air = h.node.create_publisher(AirData, "air_data", SENSOR)
    pub_eng = h.node.create_publisher(EngineState, "engine_state", SENSOR)

    def feed() -> None:
        t = h.node.get_clock().now().nanoseconds * 1e-9
        pub_air.publish(air_data_to_msg(air(t)))
        pub_eng.publish(engine_state_to_msg(engines(t)))
    try:
        assert _listening(port, 30.0), "oei-foxglove did not open its port"
        with connect(f"ws://127.0.0.1:{port}", subprotocols=["foxglove.sdk.v1"],
                     open_timeout=10) as ws:
            channels: dict[str, dict] = {}
            deadline = time.monotonic() + 30.0
            while "/advisor/speed" not in channels and time.monotonic() < deadline:
                msg = ws.recv(timeout=5)
                if isinstance(msg, str):
                    op = json.loads(msg)
                    if op.get("op") == "advertise":
                        channels.update({c["topic"]: c for c in op["channels"]})
            speed = channels["/advisor/speed"]
            assert speed["encoding"] == "cdr" and speed["schemaEncoding"] == "ros2msg"
            assert speed["schemaName"] == "oei_advisor_msgs/msg/SpeedAdvisory"
            assert re.search(r"float64 best_range_mach", speed["schema"])
            ws.send(json.dumps({"op": "subscribe",
                                "subscriptions": [{"id": 7, "channelId": speed["id"]}]}))
            got = None
            deadline = time.monotonic() + 40.0
            while time.monotonic() < deadline:
                feed()
                h.spin_for(0.05)
                try:
                    msg = ws.recv(timeout=0.2)
                except TimeoutError:
                    continue
                if isinstance(msg, bytes) and msg[0] == 0x01:
                    sub_id, _t = struct.unpack_from("<IQ", msg, 1)
                    assert sub_id == 7
                    got = deserialize_message(msg[13:], SpeedAdvisory)
                    if got.status.validity == AdvisoryStatus.VALID:
                        break
            assert got is not None and got.status.validity == AdvisoryStatus.VALID
            assert got.operative_engine_count == 1 and 0.3 < got.best_range_mach < 0.6
        # bound to loopback only: nothing else listens on that port
        with socket.socket() as s:
            s.settimeout(1.0)
            other = socket.gethostbyname(socket.gethostname())
            if not other.startswith("127."):
                assert s.connect_ex((other, port)) != 0
    finally:
        h.close()
        assert stop_process(advisor) == 0
        assert stop_process(fox) == 0
