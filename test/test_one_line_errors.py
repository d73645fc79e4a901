"""Issue 24 item 10: one line where a traceback or a hang was. Each case was found by the
attack campaign (or by trying it after): a malformed ROS argument to any node, a topic name
that is not one, a scenario that is a device or holds a 400-digit number, a report on a bag
of 8 bytes or a quarter of one. Expected: an exit code of 1 or 2, no "Traceback", and for the
truncated bag a verdict that says so (not "complete")."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest
from ros_harness import VENV_BIN

ROOT = Path(__file__).resolve().parents[1]
SAMPLE = ROOT / "bags" / "oei_loiter" / "oei_loiter_0.mcap"


def _run(*cmd: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([str(VENV_BIN / cmd[0]), *cmd[1:]], capture_output=True, text=True,
                          timeout=60, cwd=cwd)


def _one_line(p: subprocess.CompletedProcess, code: int) -> str:
    text = p.stdout + p.stderr
    assert "Traceback" not in text, text
    assert p.returncode == code, (p.returncode, text)
    return text


@pytest.mark.parametrize("ros_args", [["--params-file", "bad.yaml"], ["-r", "::=::"],
                                      ["-r", "__ns:=bad//ns"], ["--log-level", "nonsense"]])
def test_a_malformed_ros_argument_is_one_line(ros_args, tmp_path, monkeypatch, capsys) -> None:
    """In process (every node parses its arguments with split_args): exit 2, one line."""
    from oei_advisor.nodes.cli_args import split_args

    (tmp_path / "bad.yaml").write_text("x: [1\n")
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as stop:
        split_args(["oei-advisor-node", "--ros-args", *ros_args])
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("oei-advisor-node: cannot start:") and err.count("\n") == 1, err


@pytest.mark.parametrize("script", ["oei-advisor-node", "oei-sim-bridge", "oei-record",
                                    "oei-play", "oei-foxglove"])
def test_every_node_refuses_a_bad_remap_in_one_line(script) -> None:
    _one_line(_run(script, "--ros-args", "-r", "::=::"), 2)


def test_a_topic_name_that_is_not_one_is_refused(tmp_path) -> None:
    text = _one_line(_run("oei-record", "-o", str(tmp_path / "b"), "bad!!topic"), 2)
    assert "not a topic name" in text


@pytest.mark.parametrize("script", ["oei-demo", "oei-mission"])
def test_a_scenario_that_is_not_one_is_refused(script, tmp_path) -> None:
    huge = (ROOT / "scenarios" / "demo_short.yaml").read_text().replace(
        "altitude_ft: 10000", "altitude_ft: 1" + "0" * 400, 1)
    (tmp_path / "huge.yaml").write_text(huge)
    for scenario in ("/dev/zero", str(tmp_path / "huge.yaml")):
        args = ["--scenario", scenario, "--out", str(tmp_path / "o")] if script == "oei-demo" \
            else [scenario, "-o", str(tmp_path / "o")]
        text = _one_line(_run(script, *args), 2)
        assert "not a regular file" in text or "too large" in text


def test_a_report_on_a_broken_bag_says_so(tmp_path) -> None:
    data = SAMPLE.read_bytes()
    (tmp_path / "eight.mcap").write_bytes(data[:8])
    (tmp_path / "quarter.mcap").write_bytes(data[:len(data) // 4])
    p = _run("oei-report", str(tmp_path / "eight.mcap"), "-o", str(tmp_path / "r1"))
    assert "Traceback" not in p.stdout + p.stderr and p.returncode in (1, 2)
    text = _one_line(_run("oei-report", str(tmp_path / "quarter.mcap"), "-o",
                          str(tmp_path / "r2")), 1)
    assert "damaged" in text
    page = (tmp_path / "r2" / "report.md").read_text()
    assert "DAMAGED BAG" in page
    # its inputs were called "complete" and the switch it never reached "nan s"
    assert "/air_data: complete" not in page and "in the readable part" in page
    assert "| nan s |" not in page and "not in the recording" in page


def _foreign_bag(path: Path, type_name: str, text: bytes) -> None:
    """A bag written by mcap's own writer (not ours) with the schema given."""
    from mcap.writer import Writer

    with open(path, "wb") as f:
        w = Writer(f)
        w.start(profile="ros2")
        sid = w.register_schema(name=type_name, encoding="ros2msg", data=text)
        cid = w.register_channel(topic="/air_data", message_encoding="cdr", schema_id=sid)
        for i in range(10):
            w.add_message(cid, log_time=i * 10**8, data=b"\x00\x01\x00\x00" + bytes(40),
                          publish_time=i * 10**8)
        w.finish()


@pytest.mark.parametrize("type_name,text", [
    ("oei_advisor_msgs/msg/AirData", b"this is { not a msg ]] definition"),
    ("NotAType", b"float64 x\n")])
def test_a_bag_with_a_definition_that_does_not_decode_is_one_line(type_name, text,
                                                                  tmp_path) -> None:
    bag = tmp_path / "foreign.mcap"
    _foreign_bag(bag, type_name, text)
    # replay and the report decode through the same BagTypes: one tool per case
    cmd = ["oei-bag", "replay", str(bag), "--check"] if type_name == "NotAType" else \
        ["oei-report", str(bag), "-o", str(tmp_path / "r")]
    assert "cannot be decoded" in _one_line(_run(*cmd), 2)
    rec = _run("oei-bag", "recover", str(bag), str(tmp_path / "rec"))
    assert "Traceback" not in rec.stdout + rec.stderr
    if type_name == "NotAType":            # no type rosbag2 could play back: said, refused
        assert rec.returncode == 2 and "pkg/msg/Type" in rec.stderr
    else:
        assert rec.returncode == 0


@pytest.mark.dds
def test_the_players_remap_reaches_the_player() -> None:
    """`oei-play BAG --remap FROM:=TO` (the README's form): rclpy's remove_ros_args ate the
    `FROM:=TO` and the player exited 2; now the bag's /air_data goes out on /remapped_air."""
    from ros_harness import Harness, start_process, stop_process

    proc = start_process("oei-play", str(ROOT / "bags" / "bad_data"), "--remap",
                         "/air_data:=/remapped_air", "--duration", "20", "--delay", "1")
    h = Harness("remap_probe")
    try:
        def seen() -> bool:
            return "/remapped_air" in dict(h.node.get_topic_names_and_types())
        assert h.spin_until(seen, 30.0), proc.poll()
    finally:
        h.close()
        stop_process(proc)


@pytest.mark.dds
def test_a_recorder_stopped_mid_burst_closes_its_bag_without_a_traceback(tmp_path) -> None:
    """SIGTERM while a flood arrives: rclpy's take could raise RCLError on the context the
    signal had shut down (2 of 6 runs in the campaign), a traceback and exit 1. Three stops,
    each mid-flood: exit 0, no traceback, and a bag every message of which reads back."""
    import signal
    import time

    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from ros_harness import Harness, start_process, stop_process
    from std_msgs.msg import Header

    from oei_advisor.bag.reader import read_bag

    h = Harness("burst_source")
    pub = h.node.create_publisher(Header, "burst_topic",
                                  QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE))
    try:
        for k in range(3):
            bag = tmp_path / f"b{k}"
            proc = start_process("oei-record", "-o", str(bag), "/burst_topic")
            assert h.spin_until(lambda: pub.get_subscription_count() > 0, 30.0)
            sent, t_stop = 0, time.monotonic() + 0.3 + 0.1 * k
            while time.monotonic() < t_stop:       # a flood, the stop in the middle of it
                for _ in range(200):
                    pub.publish(Header(frame_id=str(sent)))
                    sent += 1
                h.executor.spin_once(timeout_sec=0)
            proc.send_signal(signal.SIGTERM)
            for _ in range(400):
                pub.publish(Header(frame_id=str(sent)))
                sent += 1
            try:
                code = proc.wait(timeout=60)       # a bound only a hang reaches
            finally:
                stop_process(proc)
            out = proc.output()
            assert code == 0 and "Traceback" not in out, out
            assert read_bag(bag).intact
    finally:
        h.close()


def test_a_mission_whose_advisor_cannot_start_stops_at_once(tmp_path) -> None:
    """oei-mission flew the whole scenario without its advisor (a parameter of the wrong type
    stops the advisor at start) and said so only in an exit code at the end; now it stops the
    flight and names the process and its log's last line (under load the bridge may have
    started by then: it is stopped with the rest)."""
    p = _run("oei-mission", str(ROOT / "scenarios" / "demo_short.yaml"), "-o",
             str(tmp_path / "m"), "--param", "advisory_rate_hz:=-1")
    text = _one_line(p, 1)
    assert "the advisor stopped (exit code 2)" in text and "advisory_rate_hz" in text
