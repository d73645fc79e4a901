"""The direct CDR reader of the two input topics (oei_advisor.ros.input_cdr), used by offline
replay and by the advisor node's raw subscriptions: it must read exactly what rclpy reads, and
refuse, with a reason, what is not a sample (never another exception, never a wrong sample)."""

from __future__ import annotations

import contextlib
import math
import random
import struct
from pathlib import Path

import pytest
from advisor_inputs import air, engines
from oei_advisor_msgs.msg import AdvisoryStatus, AirData, EngineState, SpeedAdvisory
from rclpy.serialization import deserialize_message, serialize_message
from ros_harness import LATCHED, SENSOR, Harness, start_process, stop_process

from oei_advisor.bag.msgdefs import full_definition
from oei_advisor.bag.reader import read_bag
from oei_advisor.ros.bag_messages import typestore_from
from oei_advisor.ros.conversions import (
    air_data_from_msg,
    air_data_to_msg,
    engine_state_from_msg,
    engine_state_to_msg,
)
from oei_advisor.ros.input_cdr import CdrError, air_data_reader, engine_state_reader

BAGS = Path(__file__).resolve().parents[1] / "bags"
ODD = (0.0, -0.0, 1e300, -1e300, 5e-324, math.inf, -math.inf, math.nan, 3048.0, -1.5)


def _same(a: object, b: object) -> bool:
    """Dataclass equality where NaN equals NaN (repr writes floats exactly)."""
    return repr(a) == repr(b)


def _random_air(rng: random.Random) -> AirData:
    msg = air_data_to_msg(air(rng.uniform(0, 2e9)), frame_id="x" * rng.randrange(0, 12))
    for name in AirData.get_fields_and_field_types():
        if name != "header":
            setattr(msg, name, rng.choice(ODD) if rng.random() < 0.3 else rng.uniform(-1e5, 1e5))
    msg.header.stamp.sec = rng.randrange(-2**31, 2**31)
    msg.header.stamp.nanosec = rng.choice((rng.randrange(0, 10**9), rng.randrange(0, 2**32)))
    return msg


def _random_engines(rng: random.Random) -> EngineState:
    msg = engine_state_to_msg(engines(rng.uniform(0, 2e9), out=rng.choice(
        ["none", "left", "right", "both"])), frame_id="f" * rng.randrange(0, 12))
    msg.engines = msg.engines[:rng.randrange(0, 3)] * rng.randrange(1, 3)
    for e in msg.engines:
        e.index, e.side = rng.randrange(0, 256), rng.randrange(0, 256)
        e.running, e.windmilling = rng.random() < 0.5, rng.random() < 0.5
        e.n1_fraction, e.fuel_flow_kgps, e.thrust_n = (rng.choice(ODD) for _ in range(3))
    msg.fuel_mass_kg, msg.gross_mass_kg = rng.choice(ODD), rng.uniform(0, 1e5)
    msg.header.stamp.sec = rng.randrange(-2**31, 2**31)
    msg.header.stamp.nanosec = rng.choice((rng.randrange(0, 10**9), rng.randrange(0, 2**32)))
    return msg


def test_reads_exactly_what_rclpy_reads() -> None:
    """500 random samples of each (every frame_id length modulo 8, 0-4 engines, NaN, inf,
    1e300, negative zero, any stamp: a negative second, a nanosec beyond 1e9 up to 2^32-1):
    the reader's input equals rclpy's message converted."""
    rng = random.Random(11)
    read_air, read_eng = air_data_reader(), engine_state_reader()
    for _ in range(500):
        a = _random_air(rng)
        data = serialize_message(a)
        assert _same(read_air(data), air_data_from_msg(deserialize_message(data, AirData)))
        e = _random_engines(rng)
        data = serialize_message(e)
        assert _same(read_eng(data), engine_state_from_msg(deserialize_message(data,
                                                                               EngineState)))


@pytest.mark.parametrize("bag", ["oei_loiter", "cruise_failure_10kft", "driftdown_20kft",
                                 "bad_data"])
def test_reads_every_input_of_the_shipped_bags_as_rosbags_does(bag: str) -> None:
    """rosbags, an independent CDR reader, on the bags' own definitions, is the reference."""
    b = read_bag(BAGS / bag)
    store = typestore_from({c.type_name: c.schema_text for c in b.channels.values()})
    checked = 0
    for topic, type_name, read, convert in (
            ("/air_data", "oei_advisor_msgs/msg/AirData", air_data_reader(), air_data_from_msg),
            ("/engine_state", "oei_advisor_msgs/msg/EngineState", engine_state_reader(),
             engine_state_from_msg)):
        for m in b.topic_messages(topic)[::7]:
            assert b.channels[topic].schema_text == full_definition(type_name)
            assert _same(read(m.data), convert(store.deserialize_cdr(m.data, type_name)))
            checked += 1
    assert checked > 100


def test_refuses_what_is_not_a_sample() -> None:
    """Every truncation, a big-endian or XCDR2 encapsulation, a frame_id or an engine count
    running past the end: CdrError, with a reason, and nothing else."""
    read_air, read_eng = air_data_reader(), engine_state_reader()
    good_air = serialize_message(air_data_to_msg(air(12.5)))
    good_eng = serialize_message(engine_state_to_msg(engines(12.5)))
    for read, good in ((read_air, good_air), (read_eng, good_eng)):
        read(good)                                          # the whole sample reads
        for n in range(len(good) - 1):
            with pytest.raises(CdrError):
                read(good[:n])
        for header in (b"\x00\x00\x00\x00", b"\x00\x07\x00\x00"):
            with pytest.raises(CdrError, match="encapsulation"):
                read(header + good[4:])
        long_id = good[:12] + struct.pack("<I", 10**6) + good[16:]
        with pytest.raises(CdrError, match="frame_id"):
            read(long_id)
    # the engine count just after the 10-byte frame_id "base_link\0" (offset 24, 4-aligned)
    count_at = 4 + 12 + 12
    assert struct.unpack_from("<I", good_eng, count_at)[0] == 2
    many = good_eng[:count_at] + struct.pack("<I", 2**31) + good_eng[count_at + 4:]
    with pytest.raises(CdrError, match="engines"):
        read_eng(many)
    rng = random.Random(3)
    for _ in range(2000):          # random bytes: a CdrError or a sample, never a crash
        data = bytes(rng.randrange(256) for _ in range(rng.randrange(0, 200)))
        for read in (read_air, read_eng):
            with contextlib.suppress(CdrError):
                read(data)


@pytest.mark.dds
def test_the_node_survives_bytes_that_are_not_samples() -> None:
    """A publisher of the input types that sends garbage (rclpy publishes raw bytes as they
    are): the node neither crashes nor uses it; good samples that follow are used (VALID), and
    garbage alone lets the advisories age into INVALID 'stale'. (Garbage that happens to read
    as a sample meets the value rules, like any malformed sample: tools/fuzz_advisor.py.)"""
    proc = start_process("oei-advisor-node", "-p", "advisory_rate_hz:=10.0")
    h = Harness()
    try:
        pub_air = h.node.create_publisher(AirData, "air_data", SENSOR)
        pub_eng = h.node.create_publisher(EngineState, "engine_state", SENSOR)
        speed: list[SpeedAdvisory] = []
        h.node.create_subscription(SpeedAdvisory, "advisor/speed", speed.append, LATCHED)
        now = lambda: h.node.get_clock().now().nanoseconds * 1e-9  # noqa: E731
        rng = random.Random(5)

        def garbage() -> None:
            t = now()
            good = (serialize_message(air_data_to_msg(air(t))),
                    serialize_message(engine_state_to_msg(engines(t))))
            for pub, data in zip((pub_air, pub_eng), good, strict=True):
                # truncated by 9 bytes or more: DDS pads a payload to 4 bytes with zeros, so a
                # cut of 1-3 bytes can arrive as the very sample (62,820.0's low bytes are 0)
                pub.publish(data[:rng.randrange(4, len(data) - 9)])
                pub.publish(b"\x00\x00" + data[2:])                          # big-endian
                pub.publish(bytes(rng.randrange(256) for _ in range(60)))   # noise

        def feed(with_good: bool) -> None:
            garbage()
            if with_good:
                t = now()
                pub_air.publish(air_data_to_msg(air(t)))
                pub_eng.publish(engine_state_to_msg(engines(t)))

        def last_validity() -> int | None:
            return speed[-1].status.validity if speed else None

        def step(with_good: bool, want: int) -> bool:
            feed(with_good)
            h.spin_for(0.05)
            return last_validity() == want

        assert h.spin_until(lambda: step(True, AdvisoryStatus.VALID), 30.0)
        assert proc.poll() is None
        assert h.spin_until(lambda: step(False, AdvisoryStatus.INVALID), 10.0)
        assert "stale" in speed[-1].status.reason, \
            speed[-1].status.reason
        assert h.spin_until(lambda: step(True, AdvisoryStatus.VALID), 10.0)
        assert proc.poll() is None, "garbage on an input topic must not stop the node"
    finally:
        h.close()
        assert stop_process(proc) == 0
