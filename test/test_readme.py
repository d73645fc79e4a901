"""Issue 12: the README points only at files a clone has, names what it must, and recommends
no deprecated API."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()
TOP = ("oei_advisor/", "config/", "scenarios/", "bags/", "launch/", "test/", "tools/",
       "msg_defs/", ".ci/")


def test_no_reference_outside_the_clone() -> None:
    assert "shared/" not in README, "the README points at ../shared, which a clone lacks"


def test_every_repository_path_it_names_exists() -> None:
    paths = {p for p in re.findall(r"`([\w./-]+)`", README) if p.startswith(TOP)}
    assert paths
    missing = sorted(p for p in paths if "*" not in p and "NAME" not in p and
                     not (ROOT / p.rstrip("/")).exists())
    assert not missing, missing


def test_no_deprecated_reader_api() -> None:
    assert "read_ros2_messages" not in README


def test_colcon_users_are_told_what_to_type() -> None:
    assert "colcon build --base-paths . msg_defs" in README
