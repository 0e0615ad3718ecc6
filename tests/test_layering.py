"""The house as the README draws it: ``cli`` → stages → ``core``, one way, no cycles.

Every module's imports are read from its source (``ast``), lazy ones (inside functions) included;
imports under ``if TYPE_CHECKING:`` never run and only name types in annotations, so they are left
out. Importing ``a.b.c`` from outside the package ``a.b`` runs ``a/b/__init__.py`` too, so it counts
as importing ``a.b`` as well. Then: ``core`` imports only ``core``; no stage imports the command
line or ``options`` (only ``cli`` and the request builder ``config`` do); no module reaches itself
again through its imports, but for the one cycle still named in :data:`KNOWN_CYCLE`.
"""

from __future__ import annotations

import ast
from functools import cache
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"
PACKAGE = "meshtumble"
#: the edge that turns user input into typed requests, and who may import it
EDGE = {"meshtumble.options"}
EDGE_USERS = ("meshtumble.cli", "meshtumble.config", "meshtumble.options", "meshtumble.__main__")


@cache
def modules() -> dict[str, tuple[Path, bool]]:
    """Module name → (file, is a package)."""
    found = {}
    for path in (SRC / PACKAGE).rglob("*.py"):
        parts = list(path.relative_to(SRC).with_suffix("").parts)
        package = parts[-1] == "__init__"
        found[".".join(parts[:-1] if package else parts)] = (path, package)
    return found


def _type_checking_only(tree: ast.Module) -> set[int]:
    """ids of the import nodes under ``if TYPE_CHECKING:``."""
    skipped = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and isinstance(node.test, ast.Name | ast.Attribute):
            name = node.test.id if isinstance(node.test, ast.Name) else node.test.attr
            if name == "TYPE_CHECKING":
                skipped |= {id(inner) for stmt in node.body for inner in ast.walk(stmt)}
    return skipped


def _absolute(module: str, package: bool, node: ast.ImportFrom) -> str:
    if not node.level:
        return node.module or ""
    base = module.split(".")
    base = base if package else base[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def _with_packages(target: str, importer: str) -> set[str]:
    """``target`` and the packages whose ``__init__`` importing it runs (those not around ``importer``)."""
    names = {target}
    parts = target.split(".")
    for end in range(1, len(parts)):
        package = ".".join(parts[:end])
        if not (importer == package or importer.startswith(package + ".")):
            names.add(package)
    return names


@cache
def imports_of(module: str) -> frozenset[str]:
    """The meshtumble modules ``module`` imports, at import time or later."""
    path, package = modules()[module]
    tree = ast.parse(path.read_text(encoding="utf-8"))
    skipped = _type_checking_only(tree)
    known = modules()
    found: set[str] = set()
    for node in ast.walk(tree):
        if id(node) in skipped:
            continue
        targets = []
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = _absolute(module, package, node)
            targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in known else base for a in node.names]
        for target in targets:
            if target == PACKAGE or target.startswith(PACKAGE + "."):
                assert target in known, f"{module} imports {target}, which is not a module of {PACKAGE}"
                found |= _with_packages(target, module)
    found.discard(module)
    return frozenset(found)


def test_the_graph_is_read():
    assert len(modules()) > 100
    assert "meshtumble.core.triangles" in imports_of("meshtumble.massprops")
    assert "meshtumble.limits" in imports_of("meshtumble.readers.threemf")  # a lazy import, inside a function


def test_core_imports_only_core():
    for module in modules():
        if module == "meshtumble.core" or module.startswith("meshtumble.core."):
            outside = {m for m in imports_of(module) if not m.startswith("meshtumble.core")}
            assert not outside, f"{module} imports {sorted(outside)}"


def test_no_stage_imports_the_command_line_or_options():
    for module in modules():
        if module.startswith(EDGE_USERS) or module == PACKAGE:
            continue
        above = {m for m in imports_of(module) if m in EDGE or m.startswith("meshtumble.cli")}
        assert not above, f"{module} imports {sorted(above)}"


def cycles() -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[list[str]] = []

    def visit(node: str) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        for other in imports_of(node):
            if other not in index:
                visit(other)
                low[node] = min(low[node], low[other])
            elif other in stack:
                low[node] = min(low[node], index[other])
        if low[node] == index[node]:
            component = []
            while True:
                member = stack.pop()
                component.append(member)
                if member == node:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for module in sorted(modules()):
        if module not in index:
            visit(module)
    return found


#: the one cycle left (issue 24 item 1, for a later session): ``geometry.load_part`` resolves a
#: built-in shape's name through ``meshtumble.shapes``, whose builders make checked parts with
#: ``geometry``. Breaking it moves name resolution above geometry (``Part`` with an origin field
#: instead of ``BuiltinPart``); until then it is named here, and any other cycle fails.
KNOWN_CYCLE = [
    "meshtumble.geometry",
    "meshtumble.geometry.load",
    "meshtumble.shapes",
    "meshtumble.shapes._base",
    "meshtumble.shapes.explorer_1",
    "meshtumble.shapes.t_handle",
]


def test_no_import_cycles_but_the_one_named():
    assert cycles() == [KNOWN_CYCLE]


@pytest.mark.parametrize(
    "module", ["meshtumble.options", "meshtumble.limits", "meshtumble.core.tolerances", "meshtumble.registry"]
)
def test_the_light_modules_stay_light(module):
    import subprocess
    import sys

    code = f"import sys, {module}; sys.exit('numpy' in sys.modules)"
    assert subprocess.run([sys.executable, "-c", code], check=False).returncode == 0
