"""Issue 14: oei-report writes the report for any bag with the input topics, recorded by
anyone: here a bag written by another writer (mcap-ros2-support), with only the two inputs,
under a namespace, and without advisories, control surfaces or the scenario origin."""

from __future__ import annotations

import subprocess
from pathlib import Path

from mcap_ros2.writer import Writer
from ros_harness import VENV_BIN
from rosbags.highlevel import AnyReader

from oei_advisor.bag.msgdefs import full_definition

ROOT = Path(__file__).resolve().parents[1]
SAMPLE = ROOT / "bags" / "cruise_failure_10kft"        # the right engine fails at 30 s


def _as_dict(msg) -> dict:
    """A rosbags message as the plain dict mcap-ros2-support's writer encodes."""
    if hasattr(msg, "__dataclass_fields__"):
        return {k: _as_dict(getattr(msg, k)) for k in msg.__dataclass_fields__
                if k != "__msgtype__"}
    if isinstance(msg, (list, tuple)):
        return [_as_dict(m) for m in msg]
    if hasattr(msg, "tolist"):
        return msg.tolist()
    return msg


def _foreign_bag(path: Path) -> None:
    with AnyReader([SAMPLE]) as reader, open(path, "wb") as f:
        w = Writer(f)
        schemas = {t: w.register_msgdef(t, full_definition(t))
                   for t in ("oei_advisor_msgs/msg/AirData", "oei_advisor_msgs/msg/EngineState")}
        conns = [c for c in reader.connections if c.topic in ("/air_data", "/engine_state")]
        for conn, t_ns, raw in reader.messages(connections=conns):
            msg = reader.deserialize(raw, conn.msgtype)
            w.write_message(f"/ac1{conn.topic}", schemas[conn.msgtype], _as_dict(msg), t_ns)
        w.finish()


def test_report_for_a_foreign_bag(tmp_path: Path) -> None:
    bag = tmp_path / "foreign.mcap"
    _foreign_bag(bag)
    out = tmp_path / "report"
    proc = subprocess.run([str(VENV_BIN / "oei-report"), str(bag), "-o", str(out),
                           "--topic", "/air_data=/ac1/air_data",
                           "--topic", "/engine_state=/ac1/engine_state"],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    page = (out / "report.md").read_text()
    assert "advised turn side | RIGHT" in page          # advisories computed offline
    assert "first sample" in page                      # no scenario origin in this bag
    for png in ("speed.png", "controls.png"):
        assert (out / png).read_bytes()[:4] == b"\x89PNG"
    # the failure, as the bag's inputs show it: the first sample with an engine down
    shut = next(line for line in page.splitlines() if line.startswith("| engine shut down"))
    with AnyReader([SAMPLE]) as reader:
        conn = [c for c in reader.connections if c.topic == "/engine_state"]
        stamps = []
        for c, _, raw in reader.messages(connections=conn):
            m = reader.deserialize(raw, c.msgtype)
            stamps.append((m.header.stamp.sec + m.header.stamp.nanosec * 1e-9,
                           all(e.running for e in m.engines)))
    first = stamps[0][0]
    down = next(t for t, ok in stamps if not ok)
    assert f"{down - first:.1f} s" in shut


def test_report_refuses_what_is_not_a_bag(tmp_path: Path) -> None:
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"not an mcap file")
    proc = subprocess.run([str(VENV_BIN / "oei-report"), str(junk), "-o", str(tmp_path / "r")],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2 and "oei-report" in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1


def test_a_bag_with_an_older_message_definition_replays_and_reports(tmp_path: Path) -> None:
    """A bag recorded before SpeedAdvisory gained its wind fields (issue 14): read with the
    bag's own definitions, it replays (verdict, no traceback) and reports."""
    old_text = "\n".join(line for line in
                         full_definition("oei_advisor_msgs/msg/SpeedAdvisory").splitlines()
                         if not line.startswith(("float64 headwind_mps",
                                                 "builtin_interfaces/Time wind_stamp")))
    bag_dir = tmp_path / "old_bag"
    bag_dir.mkdir()
    with AnyReader([SAMPLE]) as reader, open(bag_dir / "old_bag_0.mcap", "wb") as f:
        w = Writer(f)
        schemas = {}
        for conn in reader.connections:
            text = old_text if conn.msgtype.endswith("SpeedAdvisory") else \
                full_definition(conn.msgtype)
            schemas[conn.topic] = w.register_msgdef(conn.msgtype, text)
        for conn, t_ns, raw in reader.messages():
            d = _as_dict(reader.deserialize(raw, conn.msgtype))
            d.pop("headwind_mps", None)
            d.pop("wind_stamp", None)
            w.write_message(conn.topic, schemas[conn.topic], d, t_ns)
        w.finish()
    proc = subprocess.run([str(VENV_BIN / "oei-bag"), "replay", "--check", str(bag_dir)],
                          capture_output=True, text=True, timeout=300)
    assert "Traceback" not in proc.stderr + proc.stdout
    assert proc.stdout.startswith("replay PASS"), proc.stdout[:300]
    out = tmp_path / "report"
    proc = subprocess.run([str(VENV_BIN / "oei-report"), str(bag_dir), "-o", str(out)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "advised turn side | RIGHT" in (out / "report.md").read_text()


def _tampered_copy(bag_dir: Path, changes: dict[int, float]) -> None:
    """The sample bag rewritten by another writer (mcap-ros2-support), every message as it
    was except best_range_mach of the speed advisories numbered in ``changes`` (+ that much)."""
    bag_dir.mkdir()
    with AnyReader([SAMPLE]) as reader, open(bag_dir / "tampered_0.mcap", "wb") as f:
        w = Writer(f)
        schemas = {c.topic: w.register_msgdef(c.msgtype, full_definition(c.msgtype))
                   for c in reader.connections}
        speed = 0
        for conn, t_ns, raw in reader.messages():
            d = _as_dict(reader.deserialize(raw, conn.msgtype))
            if conn.topic == "/advisor/speed":
                if speed in changes:
                    d["best_range_mach"] += changes[speed]
                speed += 1
            w.write_message(conn.topic, schemas[conn.topic], d, t_ns)
        w.finish()


def test_replay_check_fails_on_one_altered_field_and_names_it(tmp_path: Path) -> None:
    """Replay's verdict can fail: one advisory field altered by an independent writer makes
    `oei-bag replay --check` FAIL, name the topic and the field, and exit 1; the same copy
    unaltered passes."""
    clean, tampered = tmp_path / "clean", tmp_path / "tampered"
    _tampered_copy(clean, {})
    _tampered_copy(tampered, {150: 0.05})
    ok = subprocess.run([str(VENV_BIN / "oei-bag"), "replay", "--check", str(clean)],
                        capture_output=True, text=True, timeout=300)
    assert ok.returncode == 0 and ok.stdout.startswith("replay PASS"), ok.stdout[-1500:]
    bad = subprocess.run([str(VENV_BIN / "oei-bag"), "replay", "--check", str(tampered)],
                         capture_output=True, text=True, timeout=300)
    assert bad.returncode == 1 and bad.stdout.startswith("replay FAIL"), bad.stdout[-1500:]
    assert "1 difference(s)" in bad.stdout
    diffs = [line for line in bad.stdout.splitlines() if line.startswith("DIFF")]
    assert len(diffs) == 1 and "/advisor/speed.best_range_mach" in diffs[0]


def test_replay_check_says_how_many_differences_it_left_out(tmp_path: Path) -> None:
    many = tmp_path / "many"
    _tampered_copy(many, {k: 0.05 for k in range(100, 180)})
    out = subprocess.run([str(VENV_BIN / "oei-bag"), "replay", "--check", str(many)],
                         capture_output=True, text=True, timeout=300).stdout
    assert "80 difference(s)" in out
    assert sum(1 for line in out.splitlines() if line.startswith("DIFF t=")) == 50
    assert "DIFF ... and 30 more, not listed" in out
