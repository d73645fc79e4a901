"""oei-fleet replay on a real Dask LocalCluster of two worker processes (127.0.0.1): every
sample bag replays PASS through the core (0 differences, as `oei-bag replay --check` says of
each), a file that is not a bag is that flight's ERROR with the reason (the fleet goes on), the
verdicts land in a Parquet table that pyarrow reads back, and a scheduler that does not answer
is one line and exit 2."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest
from ros_harness import VENV_BIN

ROOT = Path(__file__).resolve().parents[1]
SAMPLES = ["oei_loiter", "cruise_failure_10kft", "driftdown_20kft"]


def _fleet(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(VENV_BIN / "oei-fleet"), *args], capture_output=True, text=True,
                          timeout=600)


@pytest.fixture(scope="module")
def fleet_dir(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("fleet")
    for name in SAMPLES:
        shutil.copytree(ROOT / "bags" / name, d / name)
    (d / "not_a_bag.mcap").write_bytes(b"\x00" * 64)
    return d


def test_the_fleet_replays_on_two_workers_and_a_bad_file_is_its_own_error(fleet_dir,
                                                                            tmp_path) -> None:
    import pyarrow.parquet as pq

    p = _fleet("replay", str(fleet_dir), "--check", "--workers", "2", "-o", str(tmp_path))
    assert p.returncode == 1, p.stdout + p.stderr           # one flight is not a bag
    assert "Traceback" not in p.stdout + p.stderr
    lines = {ln.split()[1].rstrip(":"): ln.split()[0] for ln in p.stdout.splitlines()
             if ln[:5].strip() in ("PASS", "FAIL", "ERROR", "LOST")}
    assert lines == {**{n: "PASS" for n in SAMPLES}, "not_a_bag.mcap": "ERROR"}, p.stdout
    assert "not: not_a_bag.mcap" in p.stdout
    table = pq.read_table(tmp_path / "results.parquet").to_pylist()
    by = {r["flight"]: r for r in table}
    assert {r["verdict"] for n, r in by.items() if n in SAMPLES} == {"PASS"}
    assert all(by[n]["compared"] > 100 and by[n]["differences"] == 0 for n in SAMPLES)
    assert "not an MCAP file" in by["not_a_bag.mcap"]["reason"]
    assert "| not_a_bag.mcap | ERROR |" in (tmp_path / "summary.md").read_text()


def test_a_missing_scheduler_is_one_line() -> None:
    p = _fleet("replay", str(ROOT / "bags" / "oei_loiter"), "--scheduler",
               "tcp://127.0.0.1:9")
    assert p.returncode == 2 and "Traceback" not in p.stderr
    assert "no Dask scheduler answers at tcp://127.0.0.1:9" in p.stderr


@pytest.fixture(scope="module")
def made_fleet(tmp_path_factory) -> tuple[Path, dict[str, float]]:
    """tools/make_fleet.py's fleet from the whole loiter bag (700 s: the estimator takes steady
    cruise only, and the slow-down to the endurance speed lasts some 250 s; from the first
    300 s alone a 3 % factor read as 1.7 %)."""
    import sys

    sys.path.insert(0, str(ROOT / "tools"))
    try:
        from make_fleet import make_fleet
    finally:
        sys.path.pop(0)
    d = tmp_path_factory.mktemp("made_fleet")
    return d, make_fleet(d)


def test_the_monitor_recovers_each_tails_factor_and_the_drift(made_fleet, tmp_path) -> None:
    """The factors the fleet was made with (tools/make_fleet.py: VH-OEA 1.000, VH-OEB 1.030,
    VH-OEC 1.015 per flight) against what the monitor finds, relative to the unscaled first
    flight (whatever the source bag's own factor): each within the issue's 0.3 %, and VH-OEC's
    drift within 20 % of its true one (1.5 % a flight of 0.194 h: 7.7 x its factor per 100
    flight hours); VH-OEC flagged, the others not."""
    import pyarrow.parquet as pq

    fleet, factors = made_fleet
    p = _fleet("monitor", str(fleet), "--workers", "2", "-o", str(tmp_path))
    assert p.returncode == 0, p.stdout + p.stderr
    rows = {r["flight"]: r for r in pq.read_table(tmp_path / "results.parquet").to_pylist()}
    base = rows["VH-OEA_0"]["perf_factor"]
    for name, factor in factors.items():
        assert rows[name]["perf_factor"] / base == pytest.approx(factor, rel=0.003), name
        assert rows[name]["tail"] == name.split("_")[0]
    tails = {t["tail"]: t for t in pq.read_table(tmp_path / "tails.parquet").to_pylist()}
    hours = rows["VH-OEC_0"]["hours"]
    true_drift = 0.015 * 100.0 / hours                  # per 100 flight hours, fractional
    assert tails["VH-OEC"]["drift_per_100_h"] == pytest.approx(true_drift, rel=0.2)
    assert tails["VH-OEC"]["flagged"] and not tails["VH-OEA"]["flagged"] and \
        not tails["VH-OEB"]["flagged"]
    assert (tmp_path / "fleet.png").exists() and (tmp_path / "tail_VH-OEC.png").exists()


@pytest.mark.dds
def test_a_bag_says_whose_it_is(tmp_path) -> None:
    """oei-record --tail writes the tail and the software version into metadata.yaml;
    oei-bag info shows them."""
    from oei_advisor_msgs.msg import AirData
    from ros_harness import SENSOR, Harness, start_process, stop_process

    bag = tmp_path / "b"
    proc = start_process("oei-record", "-o", str(bag), "--tail", "VH-TST", "/air_data")
    h = Harness("whose_test")
    try:
        # the recorder subscribes once a publisher tells it the topic's type
        h.node.create_publisher(AirData, "/air_data", SENSOR)
        assert h.spin_until(lambda: any(i.node_name == "oei_recorder" for i in
                                        h.node.get_subscriptions_info_by_topic("/air_data")),
                            60.0)
    finally:
        h.close()
        assert stop_process(proc) == 0
    info = subprocess.run([str(VENV_BIN / "oei-bag"), "info", str(bag)], capture_output=True,
                          text=True, timeout=60)
    assert "tail: VH-TST" in info.stdout and "recorded by: oei_advisor" in info.stdout, \
        info.stdout + info.stderr


def test_a_worker_killed_mid_run_loses_no_bag(fleet_dir) -> None:
    """One of the two worker processes killed (SIGKILL) while it replays: every bag still
    ends with a result (done, or LOST with the reason: never missing, never the fleet's
    crash), and a rerun gives every sample bag its PASS."""
    import os
    import signal
    import threading
    import time

    from oei_advisor.cli.fleet import bag_paths, run_tasks
    from oei_advisor.fleet.cluster import open_client
    from oei_advisor.fleet.flight_tasks import replay_flight

    paths = bag_paths([str(fleet_dir)])
    client = open_client(workers=2)
    killed: list[int] = []
    try:
        pids = client.run(os.getpid)                 # {worker address: its process id}

        def kill_one_when_busy() -> None:
            deadline = time.monotonic() + 120
            while time.monotonic() < deadline and not killed:
                busy = [w for w, tasks in client.processing().items() if tasks]
                if busy:
                    os.kill(pids[busy[0]], signal.SIGKILL)
                    killed.append(pids[busy[0]])
                time.sleep(0.05)
        killer = threading.Thread(target=kill_one_when_busy, daemon=True)
        killer.start()
        rows = run_tasks(client, replay_flight, paths)
        killer.join(timeout=5)
        assert killed, "no worker was busy to kill"
        assert [r["path"] for r in rows] == paths
        assert all(r["verdict"] in ("PASS", "ERROR", "LOST") for r in rows), rows
        again = {Path(r["path"]).name: r["verdict"] for r in
                 run_tasks(client, replay_flight, [r["path"] for r in rows
                                                   if r["verdict"] != "ERROR"])}
        assert all(again[n] == "PASS" for n in SAMPLES), again
    finally:
        cluster = client.cluster
        client.close()
        cluster.close()
