"""Issue 6: the sample bags in bags/ open in independent readers, follow rosbag2's conventions,
and replay offline through the advisor core to what was recorded."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from mcap_ros2.decoder import DecoderFactory
from rosbags.highlevel import AnyReader

from oei_advisor.bag.offered_qos import KEYS
from oei_advisor.bag.reader import read_bag
from oei_advisor.ros.replay import replay


def read_ros2_decoded(path: str) -> list:
    """(schema, channel, message, decoded) of every message, through the mcap reader and
    mcap-ros2-support's decoder factory (the non-deprecated API)."""
    from mcap.reader import make_reader

    with open(path, "rb") as f:
        return list(make_reader(f, decoder_factories=[DecoderFactory()]).iter_decoded_messages())


BAGS = Path(__file__).resolve().parents[1] / "bags"
NAMES = ["cruise_failure_10kft", "driftdown_20kft", "oei_loiter", "bad_data"]


@pytest.fixture(scope="module", params=NAMES)
def bag_dir(request: pytest.FixtureRequest) -> Path:
    path = BAGS / request.param
    assert path.is_dir(), f"{path} missing: run `make bags`"
    return path


def test_under_5_mb_and_listed(bag_dir: Path) -> None:
    assert sum(f.stat().st_size for f in bag_dir.iterdir()) < 5_000_000
    assert f"## {bag_dir.name}" in (BAGS / "README.md").read_text()


def test_independent_readers_decode_every_message(bag_dir: Path) -> None:
    ours = read_bag(bag_dir, strict=True)
    with AnyReader([bag_dir]) as reader:
        n = sum(1 for c, _, raw in reader.messages() if reader.deserialize(raw, c.msgtype))
    assert n == len(ours.messages) > 1000
    m = 0
    for f in sorted(bag_dir.glob("*.mcap")):
        for _, _, _, decoded in read_ros2_decoded(str(f)):
            assert decoded is not None
            m += 1
    assert m == n


def test_conventions(bag_dir: Path) -> None:
    bag = read_bag(bag_dir, strict=True)
    for topic, info in bag.channels.items():
        assert info.type_name.count("/") == 2
        profiles = yaml.safe_load(info.metadata["offered_qos_profiles"])
        assert profiles and all(set(p) == set(KEYS) for p in profiles), topic
        if topic.startswith("/advisor/"):
            assert all(p["durability"] == "transient_local" for p in profiles)
    meta = yaml.safe_load((bag_dir / "metadata.yaml").read_text())
    assert meta["rosbag2_bagfile_information"]["version"] == 9


def test_offline_replay_matches_recording(bag_dir: Path) -> None:
    bag = read_bag(bag_dir, strict=True)
    first = replay(bag)
    assert first.compared > 100
    assert not first.differences, "\n".join(str(d) for d in first.differences[:10])
    # the perf-factor estimate is compared where the bag ends in settled cruise
    if bag_dir.name == "cruise_failure_10kft":
        assert first.perf_factor_checked
    again = replay(read_bag(bag_dir, strict=True))
    assert again.lines == first.lines                      # deterministic, byte for byte
