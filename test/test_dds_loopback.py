"""Issue 2: with ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST (set by conftest and the Makefile),
a publishing node sends UDP only to loopback. Checked with strace, as in
shared/notes/ros2-from-pypi.md. There is deliberately no negative control: running without the
variable would multicast discovery out of every interface, which these machines must not do."""

from __future__ import annotations

import ipaddress
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

HELPER = Path(__file__).parent / "helpers" / "idle_publisher.py"
ADDR = re.compile(r'inet_(?:addr|pton)\((?:AF_INET6, )?"([0-9a-fA-F:.]+)"')


@pytest.mark.dds
@pytest.mark.skipif(shutil.which("strace") is None, reason="strace is not installed")
def test_publisher_sends_only_to_loopback(tmp_path: Path) -> None:
    assert os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    trace = tmp_path / "trace.txt"
    subprocess.run(
        ["strace", "-f", "-qq", "-e", "trace=sendto,sendmsg,sendmmsg", "-o", str(trace),
         sys.executable, str(HELPER), "3"],
        check=True, timeout=60, stdout=subprocess.DEVNULL,
    )
    addresses = [ipaddress.ip_address(a) for a in ADDR.findall(trace.read_text())]
    assert addresses, "strace saw no UDP sends at all; the probe did not exercise discovery"
    outside = sorted({str(a) for a in addresses if not a.is_loopback})
    assert not outside, f"DDS sent to non-loopback addresses: {outside}"
