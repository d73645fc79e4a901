"""Command lines of the node executables: ``--help`` that documents the ROS parameters and
exits without starting a node, plain options split from ROS arguments with rclpy's own
``remove_ros_args``, and start-up errors in one line."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import rclpy
from rclpy.utilities import remove_ros_args


def parameter_help(parameters: dict[str, tuple[Any, str, dict]]) -> str:
    """The epilog of a node's --help: every declared parameter, its default and its range."""
    lines = ["ROS parameters (set with --ros-args -p NAME:=VALUE):"]
    for name, (default, text, extra) in parameters.items():
        rng = extra.get("floating_point_range") or extra.get("integer_range")
        bounds = f" [{rng[0].from_value:g} .. {rng[0].to_value:g}]" if rng else ""
        ro = " (read-only)" if extra.get("read_only") else ""
        lines.append(f"  {name} (default {default!r}){bounds}{ro}: {text}")
    return "\n".join(lines)


class _Formatter(argparse.RawDescriptionHelpFormatter, argparse.ArgumentDefaultsHelpFormatter):
    """Keeps the parameter list's lines and shows every option's default."""


def node_parser(prog: str, description: str, parameters: dict[str, tuple[Any, str, dict]]
                ) -> argparse.ArgumentParser:
    return argparse.ArgumentParser(prog=prog, description=description,
                                   epilog=parameter_help(parameters), formatter_class=_Formatter)


def split_args(argv: list[str] | None) -> tuple[list[str], list[str]]:
    """(the program's own arguments, the argv for rclpy.init). ROS arguments are those inside
    ``--ros-args`` ... [``--``] sections, as ROS 2 defines them; everything else is the
    program's. rclpy's ``remove_ros_args`` is not used to split: it also strips a plain
    ``FROM:=TO`` (oei-play's ``--remap /a:=/b`` lost its value). The ROS part is checked
    here: a malformed one is one line and exit 2."""
    from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy

    full = list(sys.argv if argv is None else argv) or ["node"]
    own: list[str] = []
    ros: list[str] = [full[0]]
    inside = False
    for arg in full[1:]:
        if arg == "--ros-args":
            inside = True
            ros.append(arg)
        elif arg == "--" and inside:
            inside = False
        elif inside:
            ros.append(arg)
        else:
            own.append(arg)
    try:
        remove_ros_args(args=ros)
    except _rclpy.RCLInvalidROSArgsError as exc:
        # a malformed --params-file, remap, namespace or log level: rcl's own words, one line
        raise SystemExit(one_line(Path(full[0]).name, exc)) from None
    return own, ros


def run_node(prog: str, argv: list[str], make: Callable[[], Any],
             spin: Callable[[Any], None], errors: tuple[type[BaseException], ...]) -> int:
    """rclpy.init, build the node, spin it until SIGINT/SIGTERM or the end, and shut down
    cleanly; a start-up error in ``errors`` is one line and exit code 2."""
    from rclpy.exceptions import ParameterException
    from rclpy.executors import ExternalShutdownException
    from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy

    try:
        rclpy.init(args=argv)
    except _rclpy.RCLInvalidROSArgsError as exc:
        return one_line(prog, exc)
    node = None
    try:
        node = make()
        spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception as exc:
        if node is not None and not rclpy.ok():
            # raised by a callback that the shutdown (SIGINT/SIGTERM) cut short, e.g. a
            # publish on a context being torn down: the shutdown's doing, not a failure
            print(f"{prog}: a callback was cut short by the shutdown: "
                  f"{type(exc).__name__}: {' '.join(str(exc).split())}", file=sys.stderr)
            return 0
        if isinstance(exc, (*errors, ParameterException)):
            return one_line(prog, exc)
        raise
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


def one_line(prog: str, exc: BaseException) -> int:
    """Print a start-up failure as one line naming the cause; the exit code 2."""
    text = " ".join(str(exc).split()) or type(exc).__name__
    print(f"{prog}: cannot start: {text}", file=sys.stderr)
    return 2
