"""Deterministic, fully populated instances of every interface type, for round-trip tests.

Every field gets a distinct value derived from a seed and the field's path, so a field that is
dropped, swapped or truncated on the way shows up as a mismatch.
"""

from __future__ import annotations

import hashlib
import importlib
from typing import Any

MESSAGE_TYPES = [
    "AirData", "EngineStatus", "EngineState", "AdvisoryStatus", "SpeedAdvisory",
    "TrimSolution", "TrimAdvisory", "TurnSideMargins", "TurnAdvisory", "ControlSurfaces",
]
ADVISORY_TYPES = ["SpeedAdvisory", "TrimAdvisory", "TurnAdvisory"]
SERVICE_TYPES = ["SetEngineFailure"]


def _h(seed: int, path: str) -> int:
    return int.from_bytes(hashlib.sha256(f"{seed}:{path}".encode()).digest()[:8], "little")


def _value(field_type: str, seed: int, path: str) -> Any:
    h = _h(seed, path)
    if field_type.startswith("sequence<"):
        inner = field_type[len("sequence<"):-1]
        return [_value(inner, seed, f"{path}[{i}]") for i in range(1 + h % 3)]
    if field_type in ("double", "float"):
        return (h % 2_000_000) / 1000.0 - 1000.0 + (0.5 if field_type == "float" else 0.123)
    if field_type == "boolean":
        return bool(h % 2)
    if field_type in ("uint8", "octet"):
        return h % 256
    if field_type.startswith(("int", "uint")):
        return h % 30000
    if field_type == "string":
        return f"reason-{h % 100000}"
    if "/" in field_type:
        pkg, name = field_type.split("/")
        cls = getattr(importlib.import_module(f"{pkg}.msg"), name)
        return fill(cls(), seed, path)
    raise TypeError(f"no sample value for field type {field_type!r}")


def fill(msg: Any, seed: int, path: str = "") -> Any:
    """Populate every field of ``msg`` (recursively) and return it."""
    for name, field_type in msg.get_fields_and_field_types().items():
        setattr(msg, name, _value(field_type, seed, f"{path}.{name}"))
    return msg


def sample(type_name: str, seed: int = 1) -> Any:
    module = importlib.import_module("oei_advisor_msgs.msg")
    return fill(getattr(module, type_name)(), seed, type_name)


def as_dict(msg: Any) -> Any:
    """Plain nested structure for equality checks with readable diffs."""
    if hasattr(msg, "get_fields_and_field_types"):
        return {k: as_dict(getattr(msg, k)) for k in msg.get_fields_and_field_types()}
    if isinstance(msg, (list, tuple)) or type(msg).__name__ == "array":
        return [as_dict(v) for v in msg]
    return msg
