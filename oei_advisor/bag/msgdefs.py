"""Full ``ros2msg`` definition texts, as rosbag2 writes them into MCAP schemas.

The schema data of ``pkg/msg/Type`` is the type's own .msg text, then each dependency once,
each after a line of exactly 80 ``=`` and ``MSG: pkg/Type``. The texts are read from the
installed interface packages (``share/<pkg>/msg/<Type>.msg``).
"""

from __future__ import annotations

import functools
import re
import sys
from pathlib import Path

SEPARATOR = "=" * 80
PRIMITIVES = {
    "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32",
    "uint32", "int64", "uint64", "string", "wstring", "time", "duration",
}
_FIELD = re.compile(r"^\s*([A-Za-z0-9_/]+)(?:<=\d+)?(\[[^\]]*\])?\s+([A-Za-z0-9_]+)\s*(=.*)?$")


class MessageDefinitionError(LookupError):
    """The .msg text of a type cannot be found."""


def _share_dirs(package: str) -> list[Path]:
    dirs = []
    try:
        from ament_index_python.packages import get_package_share_directory

        dirs.append(Path(get_package_share_directory(package)))
    except (ImportError, LookupError, OSError):   # no ament index (AMENT_PREFIX_PATH), or not on it
        pass
    dirs.append(Path(sys.prefix) / "share" / package)
    return dirs


@functools.lru_cache(maxsize=256)
def msg_text(type_name: str) -> str:
    """The .msg text of ``pkg/msg/Type`` (or ``pkg/Type``)."""
    package, name = _split(type_name)
    for share in _share_dirs(package):
        path = share / "msg" / f"{name}.msg"
        if path.exists():
            return path.read_text()
    raise MessageDefinitionError(f"no .msg file for {type_name} (looked in share/{package}/msg)")


def _split(type_name: str) -> tuple[str, str]:
    parts = type_name.split("/")
    if len(parts) == 3 and parts[1] == "msg":
        return parts[0], parts[2]
    if len(parts) == 2:
        return parts[0], parts[1]
    raise MessageDefinitionError(f"not a message type name: {type_name!r}")


def dependencies(type_name: str) -> list[str]:
    """Direct non-primitive field types of a message, as ``pkg/Type``, in field order."""
    package, _ = _split(type_name)
    out: list[str] = []
    for raw in msg_text(type_name).splitlines():
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        m = _FIELD.match(line)
        if not m or m.group(4):          # constants have '='
            continue
        ftype = m.group(1)
        if ftype in PRIMITIVES:
            continue
        if ftype == "Header":
            ftype = "std_msgs/Header"
        if "/" not in ftype:
            ftype = f"{package}/{ftype}"
        if ftype not in out:
            out.append(ftype)
    return out


@functools.lru_cache(maxsize=256)
def full_definition(type_name: str) -> str:
    """Top-level text, then every (transitive) dependency once, depth first."""
    order: list[str] = []

    def visit(t: str) -> None:
        for dep in dependencies(t):
            if dep not in order:
                order.append(dep)
                visit(dep)

    visit(type_name)
    parts = [msg_text(type_name).rstrip("\n")]
    for dep in order:
        parts.append(f"{SEPARATOR}\nMSG: {dep}\n{msg_text(dep).rstrip(chr(10))}")
    return "\n".join(parts) + "\n"
