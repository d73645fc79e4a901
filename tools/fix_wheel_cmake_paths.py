"""Rewrite build-machine paths baked into the ROS 2 wheels' exported CMake files.

The ros-jazzy-* wheels were built in a manylinux image; their exported targets name include
directories (/opt/python/cp311-cp311/...) that do not exist here, and CMake refuses to
generate. See shared/notes/ros2-from-pypi.md. Idempotent: run it as often as you like.
"""

from __future__ import annotations

import sys
import sysconfig
from pathlib import Path

import numpy

BUILD_PYTHON_INCLUDE = "/opt/python/cp311-cp311/include/python3.11"
BUILD_NUMPY_INCLUDE = "/opt/python/cp311-cp311/lib/python3.11/site-packages/numpy/_core/include"


def main(venv: Path) -> int:
    replacements = {
        BUILD_PYTHON_INCLUDE: sysconfig.get_paths()["include"],
        BUILD_NUMPY_INCLUDE: numpy.get_include(),
    }
    changed = 0
    for cmake_file in sorted(venv.glob("share/*/cmake/*.cmake")):
        text = cmake_file.read_text()
        new = text
        for old, replacement in replacements.items():
            new = new.replace(old, replacement)
        if new != text:
            cmake_file.write_text(new)
            changed += 1
    print(f"fix_wheel_cmake_paths: rewrote {changed} CMake file(s) under {venv}")
    return 0


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1] if len(sys.argv) > 1 else sys.prefix)))
