"""Every command the README and docs/ show is one a user can type here: our commands exist,
take the subcommands and options written (each checked against the command's own --help),
and name files the clone has; a `ros2`, `colcon` or `rosdep` command is marked as needing a
full ROS 2 install (ros2cli is not among the wheels). The user docs name no "issue N"."""

from __future__ import annotations

import functools
import re
import shlex
import subprocess
from pathlib import Path

import pytest
from ros_harness import VENV_BIN

ROOT = Path(__file__).resolve().parents[1]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
OURS = re.compile(r"^(oei-[a-z-]+|make|python tools/\S+)\b")
FULL_ROS = ("ros2", "colcon", "rosdep")
MARK = "full ROS install"
REPO_DIRS = ("scenarios/", "bags/", "config/", "tools/", "msg_defs/", "launch/", "docs/")


def _commands(text: str) -> list[tuple[str, str]]:
    """(command, the text around it: twelve lines before, three after) for code blocks
    (indented or fenced) and inline code."""
    found = []
    lines = text.splitlines()
    fenced = False
    pending = ""                   # a block line continued with a backslash
    for i, line in enumerate(lines):
        if line.strip().startswith("```"):
            fenced = not fenced
            continue
        context = "\n".join(lines[max(0, i - 12):i + 4])
        if fenced or line.startswith("    "):
            whole = f"{pending} {line.strip()}".strip()
            if whole.endswith("\\"):
                pending = whole[:-1]
                continue
            pending = ""
            found.append((whole, context))
        for span in re.findall(r"`([^`]+)`", line):
            found.append((span.strip(), context))
    found = [(c.removeprefix(".venv/bin/"), ctx) for c, ctx in found]
    return [(c, ctx) for c, ctx in found if OURS.match(c) or c.split(" ")[0] in FULL_ROS]


def _all() -> list[tuple[str, str, str]]:
    out = []
    for doc in DOCS:
        for cmd, ctx in _commands(doc.read_text()):
            out.append((doc.name, cmd, ctx))
    return out


@functools.cache
def _help(words: tuple[str, ...]) -> str:
    exe = VENV_BIN / words[0]
    if not exe.exists():
        return ""
    p = subprocess.run([str(exe), *words[1:], "--help"], capture_output=True, text=True,
                       timeout=120)
    return p.stdout + p.stderr


def _check_ours(cmd: str) -> list[str]:
    problems = []
    code = cmd.split(" #")[0].strip()
    words = shlex.split(code)
    if words[0] == "make":
        targets = re.findall(r"^([a-z-]+):", (ROOT / "Makefile").read_text(), re.M)
        return [f"make {w}: no such target" for w in words[1:2] if "=" not in w and
                w not in targets]
    if words[0] == "python":
        return [] if (ROOT / words[1]).exists() else [f"{words[1]}: no such file"]
    ros_args = words.index("--ros-args") if "--ros-args" in words else len(words)
    own, ros = words[:ros_args], words[ros_args + 1:]
    subs = []
    for w in own[1:]:
        if w.startswith("-") or "/" in w or "." in w or w[0].isdigit():
            break
        subs.append(w)
    text = _help((own[0], *subs))
    if not text or "usage:" not in text:
        return [f"{own[0]} {' '.join(subs)}: no --help (not installed?)"]
    for w in own[1:]:
        option = w.split("=")[0]
        if option.startswith("--") and option != "--help" and option not in text:
            problems.append(f"{own[0]} {' '.join(subs)}: no option {option}")
        if w.startswith(REPO_DIRS) and not (ROOT / w).exists():
            problems.append(f"{w}: not in the clone")
    for i, w in enumerate(ros):
        if w == "-p" and i + 1 < len(ros):
            name = ros[i + 1].split(":=")[0]
            if name not in text:
                problems.append(f"{own[0]}: no ROS parameter {name}")
    return problems


COMMANDS = _all()


def test_the_docs_show_commands() -> None:
    assert len(COMMANDS) >= 20
    assert any(c.startswith("oei-ctl ") for _, c, _ in COMMANDS)


@pytest.mark.parametrize("doc,cmd,context", COMMANDS,
                         ids=[f"{d}:{c[:40]}" for d, c, _ in COMMANDS])
def test_every_command_runs_here_or_says_it_needs_ros(doc, cmd, context) -> None:
    if cmd.split(" ")[0] in FULL_ROS:
        assert MARK in context or MARK in cmd, f"{doc}: {cmd!r} is not marked '{MARK}'"
        return
    problems = _check_ours(cmd)
    assert not problems, f"{doc}: {cmd!r}: {problems}"


def test_the_checks_see_a_stale_option_and_a_missing_file() -> None:
    assert _check_ours("oei-bag check bags/oei_loiter --no-such-flag")
    assert _check_ours("oei-play scenarios/no_such_file.yaml")
    assert _check_ours("make no-such-target")
    assert not _check_ours("oei-bag check bags/oei_loiter")


def test_no_issue_numbers_in_the_user_docs() -> None:
    hits = [f"{d.name}: {m.group(0)}" for d in DOCS
            for m in re.finditer(r"\b[Ii]ssues? \d+", d.read_text())]
    assert not hits, hits


def test_the_readme_is_short() -> None:
    assert len((ROOT / "README.md").read_text().splitlines()) <= 400
