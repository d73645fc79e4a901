"""Test-side rclpy harness: its own context, a node, an executor, and helpers to wait."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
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


def start_process(script: str, *args: str, stdout=subprocess.PIPE) -> subprocess.Popen:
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
    return subprocess.Popen(cmd, stdout=stdout, stderr=subprocess.STDOUT, text=True,
                            env=dict(os.environ))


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
