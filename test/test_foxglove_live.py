"""Issue 14: oei-foxglove serves the topics over the Foxglove WebSocket protocol: a client
connects, subscribes, and decodes a live advisory (ros2msg schema, CDR payload).

The client connects the moment the port opens, as Foxglove does when it reconnects to a node
that restarts. CI once saw the race this exposes: the server was up before its channels, so a
client was offered a channel in one advertisement and told "Unknown channel ID" when it
subscribed to it at once. The node now makes every channel before it starts the server.

Then staged, so that a failure says where the chain broke: the advisor's advisory over DDS
(seen by the test's own node), the Foxglove node's subscription in the ROS graph, then the
advisory forwarded to the client. A failure prints the stage, the server's text ops and both
processes' output."""

from __future__ import annotations

import json
import random
import re
import socket
import struct
import time

import pytest
from advisor_inputs import air, engines
from oei_advisor_msgs.msg import AdvisoryStatus, AirData, EngineState, SpeedAdvisory
from rclpy.serialization import deserialize_message
from ros_harness import LATCHED, SENSOR, Harness, start_process, stop_process
from websockets.exceptions import InvalidHandshake
from websockets.sync.client import connect

from oei_advisor.nodes.foxglove_node import MAP_TOPIC, TOPICS
from oei_advisor.ros.conversions import air_data_to_msg, engine_state_to_msg

pytestmark = pytest.mark.dds

STAGE_TIMEOUT_S = 60.0
SUBPROTOCOL = "foxglove.sdk.v1"


def _free_port() -> int:
    """A free port below Linux's ephemeral range (32768 up): a client that dials a port in
    that range before anything listens can be given the same port as its source and connect
    to itself, which then keeps the server from binding it (seen here with a 1 ms retry)."""
    rng = random.Random()
    for _ in range(200):
        port = rng.randrange(20000, 32000)
        with socket.socket() as s:
            try:
                s.bind(("127.0.0.1", port))
            except OSError:
                continue
            return port
    raise RuntimeError("no free port in 20000..32000")


def _connect_as_soon_as_listening(port: int, timeout_s: float):
    deadline = time.monotonic() + timeout_s
    while True:
        try:
            return connect(f"ws://127.0.0.1:{port}", subprotocols=[SUBPROTOCOL], open_timeout=10)
        except (OSError, InvalidHandshake):     # not listening yet, or closed mid-handshake
            if time.monotonic() > deadline:
                raise
            time.sleep(0.002)


def _receive(ws, timeout_s: float, ops: list[str]) -> bytes | dict | None:
    """The next frame: a binary one as bytes, a text op parsed (and kept in ``ops``, for a
    failure's message); None when nothing came within ``timeout_s``."""
    try:
        msg = ws.recv(timeout=timeout_s)
    except TimeoutError:
        return None
    if isinstance(msg, str):
        ops.append(msg[:200])
        return json.loads(msg)
    return msg


def _foxglove_subscribed(h: Harness) -> bool:
    """The Foxglove node's subscription to the advisory is known to the graph."""
    return any(info.node_name == "oei_foxglove"
               for info in h.node.get_subscriptions_info_by_topic("/advisor/speed"))


def test_a_websocket_client_decodes_a_live_advisory():
    port = _free_port()
    fox = start_process("oei-foxglove", "-p", f"port:={port}")
    advisor = h = None
    ops: list[str] = []               # every text op the server sent, for a failure's message
    seen: list[SpeedAdvisory] = []
    outcome = "stage 1: no WebSocket connection"
    try:
        with _connect_as_soon_as_listening(port, STAGE_TIMEOUT_S) as ws:
            outcome = "stage 2: the first advertisement does not offer every topic"
            channels: dict[str, dict] = {}
            first_advertised: set[str] | None = None
            deadline = time.monotonic() + STAGE_TIMEOUT_S
            while first_advertised is None and time.monotonic() < deadline:
                op = _receive(ws, 1.0, ops)
                if isinstance(op, dict) and op.get("op") == "advertise":
                    channels.update({c["topic"]: c for c in op["channels"]})
                    first_advertised = set(channels)
            assert first_advertised == {"/" + t.lstrip("/") for t, _, _ in TOPICS} | \
                {"/" + MAP_TOPIC}
            speed = channels["/advisor/speed"]
            assert speed["encoding"] == "cdr" and speed["schemaEncoding"] == "ros2msg"
            assert speed["schemaName"] == "oei_advisor_msgs/msg/SpeedAdvisory"
            assert re.search(r"float64 best_range_mach", speed["schema"])
            # subscribed at once, as a client does: the server must know the channel it offered
            ws.send(json.dumps({"op": "subscribe",
                                "subscriptions": [{"id": 7, "channelId": speed["id"]}]}))

            advisor = start_process("oei-advisor-node", "-p", "advisory_rate_hz:=5.0")
            h = Harness("foxglove_test")
            pub_air = h.node.create_publisher(AirData, "air_data", SENSOR)
            pub_eng = h.node.create_publisher(EngineState, "engine_state", SENSOR)
            h.node.create_subscription(SpeedAdvisory, "advisor/speed", seen.append, LATCHED)

            def feed() -> None:
                t = h.node.get_clock().now().nanoseconds * 1e-9
                pub_air.publish(air_data_to_msg(air(t)))
                pub_eng.publish(engine_state_to_msg(engines(t)))

            def fed_until(predicate) -> bool:
                deadline = time.monotonic() + STAGE_TIMEOUT_S
                while time.monotonic() < deadline:
                    feed()
                    if h.spin_until(predicate, 0.1):
                        return True
                return False

            outcome = "stage 3: the advisor published no VALID advisory over DDS"
            assert fed_until(lambda: any(s.status.validity == AdvisoryStatus.VALID
                                         for s in seen))
            outcome = "stage 4: the Foxglove node's subscription to /advisor/speed never appeared"
            assert fed_until(lambda: _foxglove_subscribed(h))
            outcome = "stage 5: no VALID advisory was forwarded to the WebSocket client"
            got = None
            frames = 0
            deadline = time.monotonic() + STAGE_TIMEOUT_S
            while time.monotonic() < deadline:
                feed()
                h.spin_for(0.05)
                msg = _receive(ws, 0.2, ops)
                if isinstance(msg, bytes) and msg[0] == 0x01:
                    frames += 1
                    sub_id, _t = struct.unpack_from("<IQ", msg, 1)
                    assert sub_id == 7
                    got = deserialize_message(msg[13:], SpeedAdvisory)
                    if got.status.validity == AdvisoryStatus.VALID:
                        break
            assert got is not None and got.status.validity == AdvisoryStatus.VALID, \
                f"{frames} message frames, last {got and got.status.reason!r}"
            assert got.operative_engine_count == 1 and 0.3 < got.best_range_mach < 0.6
            assert not [o for o in ops if '"op":"status"' in o], ops
        outcome = "stage 6: the server answers on an address other than loopback"
        with socket.socket() as s:
            s.settimeout(1.0)
            other = socket.gethostbyname(socket.gethostname())
            if not other.startswith("127."):
                assert s.connect_ex((other, port)) != 0
        outcome = ""
    finally:
        if h is not None:
            h.close()
        procs = [("oei-foxglove", fox)] + ([("oei-advisor-node", advisor)] if advisor else [])
        codes = [stop_process(proc) for _, proc in procs]
        if outcome:
            print(f"FAILED AT {outcome}; {len(seen)} advisories seen by the test's node; "
                  f"server ops: {ops[-12:]}")
            for (name, proc), code in zip(procs, codes, strict=True):
                out = proc.output()
                print(f"--- {name} (exit {code}):\n{out[-4000:]}")
        assert codes == [0] * len(codes)


def _geojson_payload(data: bytes, encoding: str) -> dict:
    """foxglove.GeoJSON's one field (geojson, a string) out of a message frame's payload:
    JSON as it is, or protobuf (field 1, wire type 2: 0x0a, a varint length, the bytes)."""
    if encoding == "json":
        return json.loads(json.loads(data)["geojson"])
    assert encoding == "protobuf" and data[0] == 0x0A, (encoding, data[:8])
    length, shift, i = 0, 0, 1
    while True:
        byte = data[i]
        length |= (byte & 0x7F) << shift
        i += 1
        if not byte & 0x80:
            break
        shift += 7
    return json.loads(data[i:i + length].decode())


def test_the_diversion_reaches_foxgloves_map_as_geojson():
    """A Diversion published over DDS comes out of oei-foxglove on the map channel as a
    foxglove.GeoJSON message whose GeoJSON is the plan: the aircraft and the alternates."""
    from oei_advisor_msgs.msg import Diversion, DiversionOption

    port = _free_port()
    fox = start_process("oei-foxglove", "-p", f"port:={port}")
    h = None
    ops: list[str] = []
    try:
        with _connect_as_soon_as_listening(port, STAGE_TIMEOUT_S) as ws:
            channels: dict[str, dict] = {}
            deadline = time.monotonic() + STAGE_TIMEOUT_S
            while "/" + MAP_TOPIC not in channels and time.monotonic() < deadline:
                op = _receive(ws, 1.0, ops)
                if isinstance(op, dict) and op.get("op") == "advertise":
                    channels.update({c["topic"]: c for c in op["channels"]})
            chan = channels["/" + MAP_TOPIC]
            assert chan["schemaName"] == "foxglove.GeoJSON", chan
            ws.send(json.dumps({"op": "subscribe",
                                "subscriptions": [{"id": 3, "channelId": chan["id"]}]}))
            h = Harness("foxglove_map_test")
            pub = h.node.create_publisher(Diversion, "advisor/diversion", LATCHED)
            msg = Diversion(latitude_deg=-33.95, longitude_deg=152.26, fuel_mass_kg=9000.0,
                            still_air_range_m=800e3, options=[DiversionOption(
                                icao="YSSY", latitude_deg=-33.9461, longitude_deg=151.177,
                                time_s=646.0, verdict=DiversionOption.REACHABLE,
                                reason="YSSY 54 nm")])
            fc = None
            deadline = time.monotonic() + STAGE_TIMEOUT_S
            while fc is None and time.monotonic() < deadline:
                pub.publish(msg)
                h.spin_for(0.1)
                frame = _receive(ws, 0.3, ops)
                if isinstance(frame, bytes) and frame[0] == 0x01:
                    sub_id, _t = struct.unpack_from("<IQ", frame, 1)
                    assert sub_id == 3
                    fc = _geojson_payload(frame[13:], chan["encoding"])
            assert fc is not None, ops[-5:]
            assert fc["type"] == "FeatureCollection"
            names = [f["properties"].get("name") for f in fc["features"]]
            assert names[:2] == ["aircraft", "YSSY"] and "track to YSSY" in names
    finally:
        if h is not None:
            h.close()
        assert stop_process(fox) == 0
