"""The shape of the code (README "Shape of the code"): no module of the package over 450 lines and
no function over 80 lines of code (its docstring not counted), but the ones listed here, which
may only shrink: a listed module or function that is now within the limit must leave the list,
so the list is the debt, measured. Ruff's complexity rules (C901, PLR0912, PLR0915, pyproject.toml)
hold the other line."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "meshtumble"
MAX_MODULE_LINES = 450
MAX_FUNCTION_LINES = 80

#: modules over the limit today (path under src/meshtumble: lines when listed)
LONG_MODULES: dict[str, int] = {
    "config.py": 626,
    "core/crossing_kernels.py": 458,
    "core/mesh.py": 465,
    "massprops.py": 563,
}
#: functions over the limit today ("path:function": code lines when listed)
LONG_FUNCTIONS: dict[str, int] = {
    "batch/run.py:run_batch": 102,
    "config.py:read_run_config": 105,
    "geometry/checks.py:checked_part": 171,
    "geometry/load.py:_read_file": 86,
    "readers/stl_ascii.py:_parse_careful": 102,
    "recording/log.py:log_run": 92,
    "report.py:analysis_report": 98,
}


def _modules():
    return sorted(PACKAGE.rglob("*.py"))


def _code_lines(node: ast.FunctionDef | ast.AsyncFunctionDef) -> int:
    """Lines of ``node`` without its docstring."""
    lines = node.end_lineno - node.lineno + 1
    body = node.body
    if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
        if isinstance(body[0].value.value, str):
            lines -= body[0].end_lineno - body[0].lineno + 1
    return lines


def module_lines() -> dict[str, int]:
    return {str(p.relative_to(PACKAGE)): len(p.read_text(encoding="utf-8").splitlines()) for p in _modules()}


def function_lines() -> dict[str, int]:
    found = {}
    for path in _modules():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                found[f"{path.relative_to(PACKAGE)}:{node.name}"] = max(
                    found.get(f"{path.relative_to(PACKAGE)}:{node.name}", 0), _code_lines(node)
                )
    return found


def test_no_module_is_over_the_limit_but_the_listed_ones():
    lines = module_lines()
    over = {name: n for name, n in lines.items() if n > MAX_MODULE_LINES}
    new = set(over) - set(LONG_MODULES)
    assert not new, f"new modules over {MAX_MODULE_LINES} lines: {new}"
    for name, listed in LONG_MODULES.items():
        assert lines.get(name, 0) > MAX_MODULE_LINES, f"{name} is within the limit now: take it off LONG_MODULES"
        assert lines[name] <= listed, f"{name} grew from {listed} to {lines[name]} lines"


def test_no_function_is_over_the_limit_but_the_listed_ones():
    lines = function_lines()
    over = {name: n for name, n in lines.items() if n > MAX_FUNCTION_LINES}
    assert set(over) <= set(LONG_FUNCTIONS), (
        f"new functions over {MAX_FUNCTION_LINES} lines: {set(over) - set(LONG_FUNCTIONS)}"
    )
    for name, listed in LONG_FUNCTIONS.items():
        assert lines.get(name, 0) > MAX_FUNCTION_LINES, f"{name} is within the limit now: take it off LONG_FUNCTIONS"
        assert lines[name] <= listed, f"{name} grew from {listed} to {lines[name]} lines"


@pytest.mark.parametrize("source, expected", [("def f():\n    '''doc\n    more'''\n    return 1\n", 2)])
def test_a_docstring_is_not_counted(source, expected):
    (node,) = ast.parse(source).body
    assert _code_lines(node) == expected
