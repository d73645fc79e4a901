"""Message classes by their ROS type name (``pkg/msg/Type``)."""

from __future__ import annotations

import importlib
from typing import Any


def message_class(type_name: str) -> Any:
    """The Python class of ``pkg/msg/Type`` (ImportError / AttributeError when unknown)."""
    package, kind, name = type_name.split("/")
    return getattr(importlib.import_module(f"{package}.{kind}"), name)
