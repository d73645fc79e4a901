"""The rclpy side of ``oei-ctl``: one client node in a context of its own, and the four verb
families the ros2 CLI has and the venv lacks (ros2cli is not among the wheels): a topic's
messages and rate, the what-if services, a managed node's state, a node's parameters. Every
wait is on the graph or on data, with a timeout."""

from __future__ import annotations

import importlib
import math
import os
import time
from collections.abc import Callable
from typing import Any

import rclpy
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy


class CtlError(RuntimeError):
    """What went wrong, in one line for the user."""


def message_class(type_name: str) -> type:
    """``pkg/msg/Type`` (or ``pkg/srv/Type``) as its Python class."""
    parts = type_name.split("/")
    if len(parts) != 3:
        raise CtlError(f"{type_name!r} is not a type name (pkg/msg/Type)")
    try:
        return getattr(importlib.import_module(f"{parts[0]}.{parts[1]}"), parts[2])
    except (ImportError, AttributeError) as exc:
        raise CtlError(f"type {type_name} is not installed here") from exc


def as_plain(msg: Any) -> Any:
    """A message as dicts, lists and numbers (what YAML prints), field by field."""
    if hasattr(msg, "get_fields_and_field_types"):
        return {name: as_plain(getattr(msg, name)) for name in msg.get_fields_and_field_types()}
    if isinstance(msg, (list, tuple)) or type(msg).__name__ == "ndarray" or \
            type(msg).__name__ == "array":
        return [as_plain(x) for x in msg]
    if isinstance(msg, float) and not math.isfinite(msg):
        return str(msg)
    return msg


class Ctl:
    """A client node for one command; ``close`` when done."""

    def __init__(self, name: str = "oei_ctl") -> None:
        os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node(name, context=self.context)
        self.executor = rclpy.executors.SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)

    def spin_until(self, done: Callable[[], bool], timeout_s: float) -> bool:
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            if done():
                return True
            self.executor.spin_once(timeout_sec=0.05)
        return done()

    # -- topics ---------------------------------------------------------------------------
    def topic_type(self, topic: str, timeout_s: float) -> str:
        """The topic's type, from the graph (waits for a publisher to appear)."""
        found: list[str] = []

        def seen() -> bool:
            for name, types in self.node.get_topic_names_and_types():
                if name == topic and types:
                    found.append(types[0])
                    return True
            return False
        if not self.spin_until(seen, timeout_s):
            raise CtlError(f"no publisher of {topic} appeared in {timeout_s:g} s")
        return found[0]

    def _qos_for(self, topic: str) -> QoSProfile:
        """A QoS that matches every publisher of the topic: reliable only when all offer it,
        transient local (a latched topic's last message) when any does."""
        infos = self.node.get_publishers_info_by_topic(topic)
        reliable = bool(infos) and all(i.qos_profile.reliability ==
                                       ReliabilityPolicy.RELIABLE for i in infos)
        latched = any(i.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL
                      for i in infos)
        return QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE if reliable
                          else ReliabilityPolicy.BEST_EFFORT,
                          durability=DurabilityPolicy.TRANSIENT_LOCAL if latched
                          else DurabilityPolicy.VOLATILE)

    def receive(self, topic: str, count: int, timeout_s: float,
                on_message: Callable[[Any, float], None]) -> int:
        """Up to ``count`` messages of the topic (0: until the timeout), each with its arrival
        time; how many arrived."""
        cls = message_class(self.topic_type(topic, timeout_s))
        got = [0]

        def callback(msg: Any) -> None:
            got[0] += 1
            on_message(msg, time.monotonic())
        self.node.create_subscription(cls, topic, callback, self._qos_for(topic))
        self.spin_until(lambda: count > 0 and got[0] >= count, timeout_s)
        return got[0]

    # -- services -------------------------------------------------------------------------
    def call(self, srv_type: type, name: str, request: Any, timeout_s: float) -> Any:
        client = self.node.create_client(srv_type, name)
        if not self.spin_until(client.service_is_ready, timeout_s):
            raise CtlError(f"service {name} is not available (no node serves it)")
        future = client.call_async(request)
        if not self.spin_until(future.done, timeout_s):
            raise CtlError(f"service {name} did not answer in {timeout_s:g} s")
        return future.result()

    # -- parameters -----------------------------------------------------------------------
    def parameters(self, node_name: str, timeout_s: float):
        from rclpy.parameter_client import AsyncParameterClient

        client = AsyncParameterClient(self.node, node_name)
        if not self.spin_until(client.services_are_ready, timeout_s):
            raise CtlError(f"node {node_name} is not running (its parameter services are not "
                           f"available)")
        return client

    def wait(self, future, what: str, timeout_s: float) -> Any:
        if not self.spin_until(future.done, timeout_s):
            raise CtlError(f"{what} did not answer in {timeout_s:g} s")
        return future.result()
