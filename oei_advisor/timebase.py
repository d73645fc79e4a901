"""Time stamps as seconds: the one conversion, for anything with ``sec`` and ``nanosec`` (a
``builtin_interfaces/Time`` message, or any object shaped like one). No ROS import."""

from __future__ import annotations

from typing import Any


def stamp_to_s(stamp: Any) -> float:
    return stamp.sec + stamp.nanosec * 1e-9
