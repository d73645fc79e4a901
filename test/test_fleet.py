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
