"""Test-wide fixtures. DDS stays on loopback and every test run gets its own ROS domain."""

from __future__ import annotations

import os
from pathlib import Path

# Set before anything initialises rclpy (rcl reads these at context init), and inherited by
# every subprocess a test starts. Without the first, Fast DDS multicasts discovery out of every
# interface; see shared/notes/ros2-from-pypi.md.
os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.pop("ROS_LOCALHOST_ONLY", None)
# ... and the Fast DDS profile that binds UDP to 127.0.0.1 only (config/fastdds_loopback.xml)
LOOPBACK_PROFILE = str(Path(__file__).resolve().parents[1] / "config" / "fastdds_loopback.xml")
os.environ["FASTRTPS_DEFAULT_PROFILES_FILE"] = LOOPBACK_PROFILE
os.environ["FASTDDS_DEFAULT_PROFILES_FILE"] = LOOPBACK_PROFILE
if "OEI_TEST_ROS_DOMAIN_ID" not in os.environ:
    # 1..100: a domain per test run, so a running demo and a test run never see each other.
    os.environ["OEI_TEST_ROS_DOMAIN_ID"] = str(1 + os.getpid() % 100)
# pytest-xdist's workers (gw0, gw1, ...) each take the next domain: two workers' nodes (each
# named oei_advisor) must not see each other
_worker = os.environ.get("PYTEST_XDIST_WORKER", "")
_offset = int(_worker[2:]) + 1 if _worker.startswith("gw") and _worker[2:].isdigit() else 0
os.environ["ROS_DOMAIN_ID"] = str(1 + (int(os.environ["OEI_TEST_ROS_DOMAIN_ID"]) - 1 + _offset)
                                  % 100)

import pytest  # noqa: E402


@pytest.fixture(scope="session")
def ros_domain_id() -> int:
    return int(os.environ["ROS_DOMAIN_ID"])
