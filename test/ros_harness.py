"""Test-side rclpy harness: its own context, a node, an executor, and helpers to wait."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
SENSOR = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                    durability=DurabilityPolicy.VOLATILE)
VENV_BIN = Path(sys.executable).parent


class Harness:
    def __init__(self, name: str = "test_harness") -> None:
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node(name, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)

    def spin_until(self, predicate: Callable[[], bool], timeout_s: float) -> bool:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if predicate():
                return True
            self.executor.spin_once(timeout_sec=0.05)
        return predicate()

    def spin_for(self, seconds: float) -> None:
        self.spin_until(lambda: False, seconds)

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)


class ScriptProcess(subprocess.Popen):
    """One of our console scripts as a process, its output (stdout and stderr) into a
    temporary file. Not a pipe: one the test does not read holds 64 KB, and the process then
    blocks on its next line (a node refusing 300 transitions, two warnings each, hung inside
    change_state; tools/advisor_probe.py found it first)."""

    def __init__(self, cmd: list[str]) -> None:
        self.log = tempfile.TemporaryFile(mode="w+")  # noqa: SIM115 (lives with the process)
        super().__init__(cmd, stdout=self.log, stderr=subprocess.STDOUT, text=True,
                         env=dict(os.environ))

    def output(self) -> str:
        """Everything the process has written so far."""
        self.log.flush()
        self.log.seek(0)
        return self.log.read()


def start_process(script: str, *args: str) -> ScriptProcess:
    """Start one of our console scripts (env inherited from conftest). Arguments up to the
    first ``-p`` go to the program; from there on they are ROS arguments."""
    cmd = [str(VENV_BIN / script)]
    plain = list(args)
    ros: list[str] = []
    if "-p" in plain:
        i = plain.index("-p")
        plain, ros = plain[:i], plain[i:]
    cmd += plain
    if ros:
        cmd += ["--ros-args", *ros]
    return ScriptProcess(cmd)


def stop_process(proc: subprocess.Popen, sig: int = signal.SIGINT, timeout_s: float = 10.0
                 ) -> int:
    if proc.poll() is None:
        proc.send_signal(sig)
        try:
            proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
            return -9
    return proc.returncode
