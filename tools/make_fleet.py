"""A fleet to test the monitor on, derived from a sample bag: 3 tails x 4 flights, each flight
the sample's inputs with every engine's fuel flow scaled by the tail's known factor for that
flight, re-timed a day apart, the tail in the bag's metadata (custom_data).

    python tools/make_fleet.py OUT_DIR [--bag bags/oei_loiter] [--seconds 0]

Tails: VH-OEA as flown (1.000), VH-OEB 3 % thirstier (1.030), VH-OEC degrading 1.5 % a flight
(1.000, 1.015, 1.030225, ...). The monitor must find each factor to 0.3 % and VH-OEC's drift
to 20 % (test/test_fleet.py)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from rclpy.serialization import deserialize_message, serialize_message

ROOT = Path(__file__).resolve().parents[1]
DAY_NS = 86_400 * 10**9
FLIGHTS = 4
TAILS = {"VH-OEA": lambda k: 1.0, "VH-OEB": lambda k: 1.03, "VH-OEC": lambda k: 1.015 ** k}
TOPICS = ("/air_data", "/engine_state")


def _scaled(data: bytes, factor: float) -> bytes:
    from oei_advisor_msgs.msg import EngineState

    msg = deserialize_message(data, EngineState)
    for e in msg.engines:
        e.fuel_flow_kgps *= factor
    return serialize_message(msg)


def _retimed(data: bytes, topic: str, shift_ns: int) -> bytes:
    from oei_advisor_msgs.msg import AirData, EngineState

    msg = deserialize_message(data, AirData if topic == "/air_data" else EngineState)
    t = msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec + shift_ns
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(t, 10**9)
    return serialize_message(msg)


def make_fleet(out_dir: str | Path, source: str | Path = ROOT / "bags" / "oei_loiter",
               seconds: float = 0.0) -> dict[str, float]:
    """Writes the fleet (each flight the source's first ``seconds``, 0: all of it);
    {bag name: the fuel-flow factor it was given}."""
    from oei_advisor.bag.offered_qos import OfferedQos
    from oei_advisor.bag.reader import read_bag
    from oei_advisor.bag.writer import BagWriter

    bag = read_bag(source, strict=True)
    types = {t: bag.channels[t].type_name for t in TOPICS}
    first_ns = bag.messages[0].log_time_ns
    keep = [m for m in bag.messages if m.topic in TOPICS and
            (seconds <= 0 or m.log_time_ns - first_ns <= seconds * 1e9)]
    made = {}
    for tail, factor_of in TAILS.items():
        for k in range(FLIGHTS):
            name = f"{tail}_{k}"
            factor = factor_of(k)
            with BagWriter(Path(out_dir) / name) as w:
                for t in TOPICS:
                    w.add_topic(t, types[t], [OfferedQos()])
                w.custom_data.update({"tail": tail, "fuel_flow_factor": f"{factor:.6f}",
                                      "software_version": "tools/make_fleet.py (derived)"})
                for m in keep:
                    data = _retimed(m.data, m.topic, k * DAY_NS)
                    if m.topic == "/engine_state":
                        data = _scaled(data, factor)
                    w.write(m.topic, data, m.log_time_ns + k * DAY_NS,
                            m.publish_time_ns + k * DAY_NS)
            made[name] = factor
    return made


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("out", help="the directory to write the fleet's bags into")
    p.add_argument("--bag", default=str(ROOT / "bags" / "oei_loiter"))
    p.add_argument("--seconds", type=float, default=0.0,
                   help="each flight the source's first this many seconds (0: all)")
    args = p.parse_args(argv)
    made = make_fleet(args.out, args.bag, args.seconds)
    for name, factor in made.items():
        print(f"{name}: fuel flow x {factor:.6f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
