"""What a small part's analysis imports (issue 23: a 12-triangle cube within 3× Python's start
with numpy): none of the heavy libraries, whose import would cost more than all its work."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

HEAVY = ("scipy", "trimesh", "matplotlib", "rerun", "manifold3d", "OCP", "lxml", "mujoco", "dask", "distributed")

CUBE_V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], float)
CUBE_F = np.array(
    [[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4], [1, 2, 6], [1, 6, 5], [2, 3, 7], [2, 7, 6]]
    + [[3, 0, 4], [3, 4, 7]]
)


def imported_by(argv: list[str]) -> list[str]:
    """The heavy modules in ``sys.modules`` after ``meshtumble <argv>`` ran (exit code 0 asserted)."""
    code = (
        "import sys, json\n"
        "from meshtumble.cli import main\n"
        f"code = main({argv!r})\n"
        f"print(json.dumps([code, sorted({{m.split('.')[0] for m in sys.modules}} & set({HEAVY!r}))]))\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    status, heavy = json.loads(result.stdout.strip().splitlines()[-1])
    assert status == 0, result.stdout
    return heavy


@pytest.fixture
def cube(tmp_path):
    from meshtumble.readers import write_binary_stl

    path = tmp_path / "cube.stl"
    with open(path, "wb") as stream:
        write_binary_stl(stream, 10.0 * CUBE_V[CUBE_F])
    return str(path)


def test_a_small_part_is_analyzed_without_heavy_imports(cube):
    assert imported_by(["analyze", cube, "--material", "steel"]) == []
    assert imported_by(["analyze", cube, "--material", "steel", "--json"]) == []


def test_a_small_part_with_cavities_and_cracks_too(tmp_path):
    """Two bodies, one a cavity, and a corner 1e-6 mm off to be welded: still no scipy."""
    from meshtumble.geometry import load_part
    from meshtumble.readers import write_binary_stl

    outer = 10.0 * CUBE_V[CUBE_F]
    inner = (2.0 + 6.0 * CUBE_V[CUBE_F])[:, ::-1]  # wound inwards: a cavity
    inner[0, 0] += 1e-6  # a crack to weld
    path = tmp_path / "hollow.stl"
    with open(path, "wb") as stream:
        write_binary_stl(stream, np.concatenate([outer, inner]))
    part = load_part(path, weld_tol=1e-6)
    warnings, notes = " ".join(part.warnings), " ".join(part.notes)  # the weld is a routine repair: a note
    assert "welded 1 vertex" in notes and "cavities" in warnings, (warnings, notes)
    assert imported_by(["analyze", str(path), "--material", "steel", "--json", "--weld-tol", "1e-6"]) == []


def test_a_glb_part_too():
    """glTF is read natively (json, struct, numpy): analyzing a GLB imports no trimesh either."""
    from pathlib import Path

    glb = Path(__file__).parent / "data" / "readers" / "cube.glb"
    assert imported_by(["analyze", str(glb), "--material", "steel"]) == []
