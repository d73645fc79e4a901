"""Issue 14: oei-foxglove serves the topics over the Foxglove WebSocket protocol: a client
connects, subscribes, and decodes a live advisory (ros2msg schema, CDR payload).

Staged, so that a failure says where the chain broke: the advisor's advisory over DDS (seen by
the test's own node), the Foxglove node's subscription matched to the advisor's publisher, the
channel advertised over the WebSocket, then the advisory forwarded to the client."""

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
from ros_harness import LATCHED, SENSOR, Harness, start_process, stop_process
from websockets.sync.client import connect

from oei_advisor.ros.conversions import air_data_to_msg, engine_state_to_msg

pytestmark = pytest.mark.dds

STAGE_TIMEOUT_S = 60.0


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


def _foxglove_subscribed(h: Harness) -> bool:
    """The Foxglove node's subscription to the advisory is known to the graph."""
    return any(info.node_name == "oei_foxglove"
               for info in h.node.get_subscriptions_info_by_topic("/advisor/speed"))


def test_a_websocket_client_decodes_a_live_advisory():
    port = _free_port()
    fox = start_process("oei-foxglove", "-p", f"port:={port}")
    advisor = start_process("oei-advisor-node", "-p", "advisory_rate_hz:=5.0")
    h = Harness("foxglove_test")
    pub_air = h.node.create_publisher(AirData, "air_data", SENSOR)
    pub_eng = h.node.create_publisher(EngineState, "engine_state", SENSOR)
    seen: list[SpeedAdvisory] = []
    h.node.create_subscription(SpeedAdvisory, "advisor/speed", seen.append, LATCHED)
    ops: list[str] = []               # every text op the server sent, for a failure's message

    def feed() -> None:
        t = h.node.get_clock().now().nanoseconds * 1e-9
        pub_air.publish(air_data_to_msg(air(t)))
        pub_eng.publish(engine_state_to_msg(engines(t)))

    def fed_until(predicate, timeout_s: float = STAGE_TIMEOUT_S) -> bool:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            feed()
            if h.spin_until(predicate, 0.1):
                return True
        return False

    outcome = "the test ended early"
    try:
        outcome = "stage 1: the advisor published no VALID advisory over DDS"
        assert fed_until(lambda: any(s.status.validity == AdvisoryStatus.VALID for s in seen))
        outcome = "stage 2: the Foxglove node's subscription to /advisor/speed never appeared"
        assert fed_until(lambda: _foxglove_subscribed(h))
        outcome = "stage 3: oei-foxglove did not open its port"
        assert _listening(port, STAGE_TIMEOUT_S)
        outcome = "stage 4: the server did not advertise /advisor/speed"
        with connect(f"ws://127.0.0.1:{port}", subprotocols=["foxglove.sdk.v1"],
                     open_timeout=10) as ws:
            channels: dict[str, dict] = {}
            deadline = time.monotonic() + STAGE_TIMEOUT_S
            while "/advisor/speed" not in channels and time.monotonic() < deadline:
                try:
                    msg = ws.recv(timeout=1.0)
                except TimeoutError:
                    continue
                if isinstance(msg, str):
                    ops.append(msg[:200])
                    op = json.loads(msg)
                    if op.get("op") == "advertise":
                        channels.update({c["topic"]: c for c in op["channels"]})
            speed = channels["/advisor/speed"]
            assert speed["encoding"] == "cdr" and speed["schemaEncoding"] == "ros2msg"
            assert speed["schemaName"] == "oei_advisor_msgs/msg/SpeedAdvisory"
            assert re.search(r"float64 best_range_mach", speed["schema"])
            outcome = "stage 5: no advisory was forwarded to the WebSocket client"
            ws.send(json.dumps({"op": "subscribe",
                                "subscriptions": [{"id": 7, "channelId": speed["id"]}]}))
            got = None
            frames = 0
            deadline = time.monotonic() + STAGE_TIMEOUT_S
            while time.monotonic() < deadline:
                feed()
                h.spin_for(0.05)
                try:
                    msg = ws.recv(timeout=0.2)
                except TimeoutError:
                    continue
                if isinstance(msg, str):
                    ops.append(msg[:200])
                elif msg[0] == 0x01:
                    frames += 1
                    sub_id, _t = struct.unpack_from("<IQ", msg, 1)
                    assert sub_id == 7
                    got = deserialize_message(msg[13:], SpeedAdvisory)
                    if got.status.validity == AdvisoryStatus.VALID:
                        break
            assert got is not None and got.status.validity == AdvisoryStatus.VALID, \
                f"{frames} message frames, last {got and got.status.reason!r}"
            assert got.operative_engine_count == 1 and 0.3 < got.best_range_mach < 0.6
        outcome = "stage 6: the server answers on an address other than loopback"
        with socket.socket() as s:
            s.settimeout(1.0)
            other = socket.gethostbyname(socket.gethostname())
            if not other.startswith("127."):
                assert s.connect_ex((other, port)) != 0
        outcome = ""
    finally:
        h.close()
        rc_advisor, rc_fox = stop_process(advisor), stop_process(fox)
        if outcome:
            print(f"FAILED AT {outcome}; {len(seen)} advisories seen by the test's node; "
                  f"server ops: {ops[-10:]}")
            for name, proc in (("oei-advisor-node", advisor), ("oei-foxglove", fox)):
                out = proc.stdout.read() if proc.stdout else ""
                print(f"--- {name} (exit {proc.returncode}):\n{out[-4000:]}")
        assert rc_advisor == 0 and rc_fox == 0
