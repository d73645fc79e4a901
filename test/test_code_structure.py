"""The code's rooms (issue 25), held by the syntax tree: the advisor core's modules stay small,
no class does five things, no function runs past a screen, and no module reads another
object's private members (``obj._name`` where ``obj`` is not ``self`` or ``cls``).

Limits (the issue's): a module of ``advisor/`` at most 350 lines, a class at most 300, a
function at most 60 (the whole package). Private reach-ins: none in the package; the names
the standard library makes public with an underscore (``_replace``, ``_asdict``, ``_fields``,
``_exit``) are allowed."""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "oei_advisor"
MAX_ADVISOR_MODULE_LINES = 350
MAX_CLASS_LINES = 300
MAX_FUNCTION_LINES = 60
PUBLIC_UNDERSCORE = {"_replace", "_asdict", "_fields", "_exit", "_make"}


def _modules() -> list[Path]:
    return sorted(PACKAGE.rglob("*.py"))


def _span(node: ast.AST) -> int:
    return node.end_lineno - node.lineno + 1


def test_no_module_of_the_advisor_core_is_over_350_lines() -> None:
    long = {p.name: n for p in (PACKAGE / "advisor").glob("*.py")
            if (n := len(p.read_text().splitlines())) > MAX_ADVISOR_MODULE_LINES}
    assert not long, long


def test_no_class_over_300_lines_and_no_function_over_60() -> None:
    long = []
    for path in _modules():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ClassDef) and _span(node) > MAX_CLASS_LINES:
                long.append(f"{path.relative_to(PACKAGE)}: class {node.name} {_span(node)}")
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef) and \
                    _span(node) > MAX_FUNCTION_LINES:
                long.append(f"{path.relative_to(PACKAGE)}: {node.name} {_span(node)}")
    assert not long, long


def test_no_module_reads_another_objects_private_members() -> None:
    reach_ins = []
    for path in _modules():
        for node in ast.walk(ast.parse(path.read_text())):
            if not isinstance(node, ast.Attribute):
                continue
            name = node.attr
            if not name.startswith("_") or name.startswith("__") or name in PUBLIC_UNDERSCORE:
                continue
            owner = node.value
            if isinstance(owner, ast.Name) and owner.id in ("self", "cls"):
                continue
            reach_ins.append(f"{path.relative_to(PACKAGE)}:{node.lineno}: "
                             f"{ast.unparse(node)}")
    assert not reach_ins, reach_ins


def test_the_checks_see_what_they_look_for(tmp_path) -> None:
    """The three checks on planted code: a reach-in, a long function, a long class."""
    planted = ast.parse("class A:\n" + "".join(f"    x{i} = {i}\n" for i in range(301)) +
                        "def f():\n" + "    pass\n" * 61 + "y = other._secret\n")
    kinds = {type(n).__name__ for n in ast.walk(planted)
             if (isinstance(n, ast.ClassDef) and _span(n) > MAX_CLASS_LINES)
             or (isinstance(n, ast.FunctionDef) and _span(n) > MAX_FUNCTION_LINES)
             or (isinstance(n, ast.Attribute) and n.attr == "_secret")}
    assert kinds == {"ClassDef", "FunctionDef", "Attribute"}
