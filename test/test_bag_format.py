"""Issue 6: the bag writer writes MCAP the way rosbag2 does, readable by independent readers;
splits repeat latched topics; a kill -9 leaves every complete chunk recoverable."""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from oei_advisor_msgs.msg import AirData, SpeedAdvisory
from rclpy.serialization import deserialize_message, serialize_message
from rosbags.highlevel import AnyReader

from oei_advisor.bag.offered_qos import KEYS, OfferedQos, parse_profiles
from oei_advisor.bag.reader import BagError, read_bag
from oei_advisor.bag.writer import BagWriter, SplitPolicy
from oei_advisor.cli.bag import main as bag_main


def read_ros2_decoded(path: str) -> list:
    """(schema, channel, message, decoded) of every message, through the mcap reader and
    mcap-ros2-support's decoder factory (the non-deprecated API)."""
    with open(path, "rb") as f:
        return list(make_reader(f, decoder_factories=[DecoderFactory()]).iter_decoded_messages())


T0 = 1_700_000_000_000_000_000
LATCHED = OfferedQos(durability="transient_local", depth=1)


def write_sample(path: Path, n: int = 500, split: SplitPolicy | None = None) -> None:
    with BagWriter(path, split, flush_period_s=0.5) as w:
        w.add_topic("/air_data", "oei_advisor_msgs/msg/AirData", [OfferedQos()])
        w.add_topic("/advisor/speed", "oei_advisor_msgs/msg/SpeedAdvisory", [LATCHED])
        for i in range(n):
            t = T0 + i * 20_000_000
            w.write("/air_data", serialize_message(AirData(mach=0.4, pressure_altitude_m=float(i))),
                    t, t - 5_000_000)
            if i % 50 == 0:
                w.write("/advisor/speed", serialize_message(SpeedAdvisory(target_mach=i / 1e3)),
                        t)


def test_rosbag2_conventions(tmp_path: Path) -> None:
    bag = tmp_path / "b"
    write_sample(bag)
    files = sorted(bag.glob("*.mcap"))
    assert [f.name for f in files] == ["b_0.mcap"]
    with open(files[0], "rb") as f:
        reader = make_reader(f)
        header = reader.get_header()
        summary = reader.get_summary()
        assert header.profile == "ros2"
        for schema in summary.schemas.values():
            assert schema.encoding == "ros2msg"
            assert schema.name.count("/") == 2 and "/msg/" in schema.name
            text = schema.data.decode()
            seps = [line for line in text.splitlines() if set(line) == {"="}]
            assert all(len(s) == 80 for s in seps)
            deps = [line for line in text.splitlines() if line.startswith("MSG: ")]
            assert len(deps) == len(set(deps)) == len(seps)
            assert "MSG: std_msgs/Header" in deps and "MSG: builtin_interfaces/Time" in deps
        for channel in summary.channels.values():
            assert channel.message_encoding == "cdr"
            profiles = yaml.safe_load(channel.metadata["offered_qos_profiles"])
            assert profiles and all(set(KEYS) == set(p) for p in profiles)
        assert all(c.compression == "zstd" for c in summary.chunk_indexes)
        metadata = list(reader.iter_metadata())
        assert [m.name for m in metadata] == ["rosbag2"]
        info = yaml.safe_load(metadata[0].metadata["serialized_metadata"])
        assert info["rosbag2_bagfile_information"]["storage_identifier"] == "mcap"
        times = [(m.log_time, m.publish_time) for _, c, m in reader.iter_messages()
                 if c.topic == "/air_data"]
        assert times[0] == (T0, T0 - 5_000_000)       # log = receive, publish = source
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["version"] == 9 and meta["message_count"] == 510
    assert meta["relative_file_paths"] == ["b_0.mcap"]


def test_independent_readers_decode_everything(tmp_path: Path) -> None:
    bag = tmp_path / "b"
    write_sample(bag)
    with AnyReader([bag]) as reader:
        decoded = [reader.deserialize(raw, c.msgtype) for c, _, raw in reader.messages()]
        latched = [c for c in reader.connections if c.topic == "/advisor/speed"]
        assert latched[0].ext.offered_qos_profiles[0].durability.name == "TRANSIENT_LOCAL"
    assert len(decoded) == 510
    alts = [m.pressure_altitude_m for m in decoded if hasattr(m, "pressure_altitude_m")]
    assert alts == [float(i) for i in range(500)]
    via_mcap = read_ros2_decoded(str(bag / "b_0.mcap"))
    assert len(via_mcap) == 510
    assert via_mcap[0][3].mach == pytest.approx(0.4)


def test_split_repeats_latched_topics(tmp_path: Path) -> None:
    bag = tmp_path / "s"
    write_sample(bag, n=1000, split=SplitPolicy(max_duration_s=5.0))
    files = sorted(bag.glob("*.mcap"), key=lambda f: int(f.stem.split("_")[-1]))
    assert len(files) == 4                     # 20 s of data, 5 s per file
    for f in files[1:]:
        msgs = read_ros2_decoded(str(f))
        assert msgs[0][1].topic == "/advisor/speed", f"{f.name} does not start latched"
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["relative_file_paths"] == [f.name for f in files]
    # the repeats are not counted twice in the topic totals
    counts = {t["topic_metadata"]["name"]: t["message_count"]
              for t in meta["topics_with_message_count"]}
    assert counts == {"/air_data": 1000, "/advisor/speed": 20}
    with AnyReader([bag]) as reader:
        assert sum(1 for _ in reader.messages()) == 1023


def test_size_split(tmp_path: Path) -> None:
    bag = tmp_path / "z"
    write_sample(bag, n=3000, split=SplitPolicy(max_bytes=30_000))
    assert len(list(bag.glob("*.mcap"))) >= 2
    assert len(read_bag(bag).messages) >= 3060


def test_kill_9_then_recover(tmp_path: Path) -> None:
    bag = tmp_path / "victim"
    helper = Path(__file__).parent / "helpers" / "bag_writer_victim.py"
    proc = subprocess.Popen([sys.executable, str(helper), str(bag)], stdout=subprocess.PIPE,
                            text=True)
    assert proc.stdout.readline().strip() == "ready"
    time.sleep(0.5)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    damaged = read_bag(bag)
    assert not damaged.intact
    assert damaged.files[0].chunks >= 1 and len(damaged.messages) >= 2000
    assert bag_main(["check", str(bag)]) == 1
    with pytest.raises(BagError, match="after"):
        read_bag(bag, strict=True)
    out = tmp_path / "recovered"
    assert bag_main(["recover", str(bag), str(out)]) == 0
    assert bag_main(["check", str(out)]) == 0
    with AnyReader([out]) as reader:
        alts = [reader.deserialize(raw, c.msgtype).pressure_altitude_m
                for c, _, raw in reader.messages()]
    assert len(alts) == len(damaged.messages)
    assert alts == [float(i) for i in range(len(alts))]        # in order, none missing


@pytest.mark.parametrize("damage", ["truncate", "garbage", "empty"])
def test_corrupt_file_is_a_clear_error(tmp_path: Path, damage: str) -> None:
    bag = tmp_path / "c"
    write_sample(bag)
    f = bag / "c_0.mcap"
    data = f.read_bytes()
    if damage == "truncate":
        f.write_bytes(data[: len(data) // 2])
    elif damage == "garbage":
        f.write_bytes(data[:100] + b"\xff" * 500 + data[600:])
    else:
        f.write_bytes(b"")
    with pytest.raises(BagError):
        read_bag(bag, strict=True)
    play = Path(sys.executable).parent / "oei-play"
    out = subprocess.run([str(play), str(bag)], capture_output=True, text=True, timeout=60)
    assert out.returncode == 2
    assert "cannot play" in out.stderr


def test_qos_round_trip() -> None:
    text = "- {history: 3, depth: 0, reliability: 1, durability: 1}"   # older integer form
    assert parse_profiles(text)[0].latched
    assert deserialize_message(serialize_message(AirData(mach=0.3)), AirData).mach == 0.3


# -- issue 12: bag tools with exit codes that mean something ---------------------------------

def _damaged(tmp_path: Path, damage: str) -> Path:
    bag = tmp_path / "d"
    write_sample(bag)
    f = bag / "d_0.mcap"
    data = f.read_bytes()
    if damage == "truncated":
        f.write_bytes(data[: len(data) * 2 // 3])
    elif damage == "flipped":
        f.write_bytes(data[:2000] + bytes(b ^ 0xFF for b in data[2000:2100]) + data[2100:])
    elif damage == "zeroed magic":
        f.write_bytes(b"\0" * 8 + data[8:])
    elif damage == "zeroed":
        f.write_bytes(b"\0" * len(data))
    elif damage == "empty":
        f.write_bytes(b"")
    elif damage == "not mcap":
        f.write_text("hello, I am a text file\n")
    return bag


@pytest.mark.parametrize("damage,code", [("truncated", 1), ("flipped", 1), ("zeroed magic", 2),
                                         ("zeroed", 2), ("empty", 2), ("not mcap", 2)])
def test_info_exits_non_zero_on_a_damaged_bag(tmp_path: Path, damage: str, code: int,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    """`oei-bag info` exited 0 on all six and printed only "intact: NO"."""
    bag = _damaged(tmp_path, damage)
    assert bag_main(["info", str(bag)]) == code
    err = capsys.readouterr().err
    assert ("damaged:" in err) if code == 1 else (len(err.strip().splitlines()) == 1)
    assert "unpack requires" not in err


@pytest.mark.parametrize("damage", ["zeroed magic", "zeroed", "empty", "not mcap"])
def test_recover_refuses_what_is_not_mcap(tmp_path: Path, damage: str,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    """`oei-bag recover` exited 0 on these and wrote an empty bag."""
    bag = _damaged(tmp_path, damage)
    out = tmp_path / "out"
    assert bag_main(["recover", str(bag), str(out)]) == 2
    assert not out.exists()
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


def test_recover_keeps_what_a_truncated_bag_holds(tmp_path: Path) -> None:
    bag = _damaged(tmp_path, "truncated")
    out = tmp_path / "out"
    assert bag_main(["recover", str(bag), str(out)]) == 0
    assert bag_main(["info", str(out)]) == 0


@pytest.mark.parametrize("command", ["info", "check", "recover", "replay"])
def test_a_fifo_is_refused_not_waited_on(tmp_path: Path, command: str) -> None:
    """A FIFO named x_0.mcap in a bag folder hung every command."""
    import os

    bag = tmp_path / "x"
    bag.mkdir()
    os.mkfifo(bag / "x_0.mcap")
    exe = Path(sys.executable).parent / "oei-bag"
    args = [str(exe), command, str(bag)] + ([str(tmp_path / "o")] if command == "recover"
                                             else [])
    proc = subprocess.run(args, capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2 and "not a regular file" in proc.stderr


def test_metadata_yaml_is_cross_checked(tmp_path: Path,
                                        capsys: pytest.CaptureFixture[str]) -> None:
    bag = tmp_path / "m"
    write_sample(bag)
    meta = bag / "metadata.yaml"
    data = yaml.safe_load(meta.read_text())
    data["rosbag2_bagfile_information"]["topics_with_message_count"][0]["message_count"] = 9999
    meta.write_text(yaml.safe_dump(data))
    assert bag_main(["info", str(bag)]) == 1
    assert "metadata.yaml says 9999" in capsys.readouterr().err
    # `check` said "intact" and exited 0 on the same bag (attack campaign)
    assert bag_main(["check", str(bag)]) == 1
    out = capsys.readouterr().out
    assert "DISAGREES: metadata.yaml says 9999" in out and "needs recover" in out
    meta.write_text("!!python/object:os.system [echo]\n")          # safe_load refuses it
    assert bag_main(["info", str(bag)]) == 1
    assert "unreadable" in capsys.readouterr().err


def test_replay_check_prints_its_verdict_first(tmp_path: Path) -> None:
    """`oei-bag replay --check` printed 300 JSON lines to stdout and its verdict last, on
    stderr. Now the verdict is the first line; JSON only with --json or --out."""
    exe = Path(sys.executable).parent / "oei-bag"
    bag = Path(__file__).resolve().parents[1] / "bags" / "driftdown_20kft"
    proc = subprocess.run([str(exe), "replay", str(bag), "--check"], capture_output=True,
                          text=True, timeout=300)
    lines = proc.stdout.splitlines()
    assert lines[0].startswith("replay PASS"), proc.stdout[:500]
    assert not any(line.startswith("{") for line in lines)
    out = tmp_path / "r.jsonl"
    proc = subprocess.run([str(exe), "replay", str(bag), "--out", str(out)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0 and out.read_text().startswith("{")
