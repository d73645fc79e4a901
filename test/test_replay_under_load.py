"""Issue 23 item 1: a bag recorded on a loaded machine replays to the live node's decisions.
The advisories carry the decision record (when the node received the samples they name), so
replay judges stamps and ages as the node did. The mission is flown by the three processes
over DDS beside a CPU burner on every core, then `oei-bag replay --check`: PASS, 0 differences.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
pytestmark = pytest.mark.dds


def test_a_bag_recorded_beside_a_cpu_burner_replays_with_no_difference(tmp_path: Path) -> None:
    bag = tmp_path / "loaded"
    burners = [subprocess.Popen([sys.executable, "-c", "while True: pass"])
               for _ in range(os.cpu_count() or 2)]
    try:
        proc = subprocess.run([str(BIN / "oei-mission"), str(ROOT / "test" / "data" /
                                                              "replay_under_load.yaml"),
                               "-o", str(bag), "--rtf", "10"],
                              capture_output=True, text=True, timeout=600)
    finally:
        for b in burners:
            b.kill()
            b.wait()
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    check = subprocess.run([str(BIN / "oei-bag"), "replay", str(bag), "--check"],
                           capture_output=True, text=True, timeout=300)
    first = check.stdout.splitlines()[0] if check.stdout else ""
    assert first.startswith("replay PASS"), check.stdout[:2000]
    assert " 0 difference" in first, first
    compared = int(first.split("compared ")[1].split()[0])
    assert compared >= 30, first                  # 50 s of advice at 1 Hz, most of it compared
    assert check.returncode == 0


def _lagging_recorder_copy(bag_dir: Path, lag_s: float, keep_record: bool) -> None:
    """The sample bag rewritten by another writer (mcap-ros2-support) as a recorder whose clock
    ran ``lag_s`` behind the node's would have logged it: every input's log time ``lag_s``
    early. ``keep_record``: False strips the decision record from the speed advisories (a bag
    of the kind recorded before it existed)."""
    from mcap_ros2.writer import Writer
    from rosbags.highlevel import AnyReader
    from test_report_any_bag import SAMPLE, _as_dict

    from oei_advisor.bag.msgdefs import full_definition

    record = ("air_data_received_at", "engine_state_received_at", "wind_received_at")
    speed_text = "\n".join(
        line for line in full_definition("oei_advisor_msgs/msg/SpeedAdvisory").splitlines()
        if keep_record or not line.startswith("builtin_interfaces/Time") or
        line.split()[1] not in record)
    bag_dir.mkdir()
    with AnyReader([SAMPLE]) as reader, open(bag_dir / f"{bag_dir.name}_0.mcap", "wb") as f:
        w = Writer(f)
        schemas = {c.topic: w.register_msgdef(c.msgtype, speed_text if c.msgtype.endswith(
            "SpeedAdvisory") else full_definition(c.msgtype)) for c in reader.connections}
        for conn, t_ns, raw in reader.messages():
            d = _as_dict(reader.deserialize(raw, conn.msgtype))
            if conn.topic in ("/air_data", "/engine_state"):
                t_ns -= round(lag_s * 1e9)
            if conn.topic == "/advisor/speed" and not keep_record:
                for name in record:
                    d.pop(name, None)
            w.write_message(conn.topic, schemas[conn.topic], d, t_ns)
        w.finish()


def _check(bag_dir: Path) -> str:
    proc = subprocess.run([str(BIN / "oei-bag"), "replay", str(bag_dir), "--check"],
                          capture_output=True, text=True, timeout=300)
    assert "Traceback" not in proc.stdout + proc.stderr
    return proc.stdout


def test_the_decision_record_not_the_recorders_clock_judges_the_stamps(tmp_path: Path) -> None:
    """A recorder whose clock lagged the node's by 1.5 s (as on the loaded machine of issue 23,
    where replay then said "stamped 1.06 s ahead of the advisor's clock" of advisories the node
    had published VALID): with the decision record replay reproduces every decision; the same
    bag without it (a planted fault) fails, naming the validity."""
    with_record = tmp_path / "lagging"
    _lagging_recorder_copy(with_record, 1.5, keep_record=True)
    out = _check(with_record)
    assert out.startswith("replay PASS") and ", 0 difference(s)" in out.splitlines()[0], out[:800]
    without = tmp_path / "lagging_no_record"
    _lagging_recorder_copy(without, 1.5, keep_record=False)
    out = _check(without)
    assert out.startswith("replay FAIL"), out[:800]
    assert "status.validity" in out
