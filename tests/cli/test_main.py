"""``meshtumble.cli.main``: help and usage errors stay light (no numpy), one line, the right exit code."""

from __future__ import annotations

import subprocess
import sys

import pytest

from meshtumble.cli import SUBCOMMANDS, main

HEAVY = ("numpy", "scipy", "trimesh", "matplotlib", "rerun")


@pytest.mark.parametrize("argv", [["--help"], ["--version"], *[[name, "--help"] for name in SUBCOMMANDS]])
def test_help_imports_no_heavy_library(argv):
    code = (
        "import sys; from meshtumble.cli import main; code = main(sys.argv[1:]); "
        f"heavy = [m for m in {HEAVY!r} if m in sys.modules]; "
        "sys.stderr.write(repr(heavy)); sys.exit(code)"
    )
    result = subprocess.run([sys.executable, "-c", code, *argv], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0
    assert result.stderr == "[]", f"{argv} imported {result.stderr}"


def test_no_command_is_one_line_exit_2(capsys):
    assert main([]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith("meshtumble: error: no command given")


def test_usage_error_is_one_line_exit_2(capsys):
    assert main(["simulate", "--spin", "fast"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "--spin" in err and "(see meshtumble simulate --help)" in err


def test_no_stage_module_imports_the_command_line():
    """The flow is one way (cli → stages → core): importing every stage leaves meshtumble.cli out."""
    stages = [
        "config", "compare", "massprops", "materials", "options", "replay", "report", "requests", "runs",
        "shapes", "summaries", "units",
    ]  # fmt: skip
    code = (
        f"import importlib, sys; [importlib.import_module('meshtumble.' + m) for m in {stages!r}]; "
        "sys.exit(any(m.startswith('meshtumble.cli') for m in sys.modules))"
    )
    assert subprocess.run([sys.executable, "-c", code], timeout=120).returncode == 0
