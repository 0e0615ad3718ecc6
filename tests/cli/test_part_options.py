"""The options of every command that reads a part: --units (and where the unit came from),
--weld-tol, --union. Reference values: cubes, whose volumes are known in closed form."""

import json
import struct

import numpy as np
import pytest
from cubes import CUBE_FACES, CUBE_VERTICES

from meshtumble.cli import main
from meshtumble.readers import STL_RECORD


def write_stl(path, soup):
    records = np.zeros(len(soup), dtype=STL_RECORD)
    records["corners"] = soup
    path.write_bytes(b"t".ljust(80) + struct.pack("<I", len(soup)) + records.tobytes())
    return str(path)


def analyze_json(capsys, *argv):
    code = main(["analyze", *argv, "--density", "1000 kg/m^3", "--json"])
    return code, json.loads(capsys.readouterr().out)


def test_union_merges_a_solid_nested_in_a_solid(tmp_path, capsys):
    outer = (CUBE_VERTICES * 10)[CUBE_FACES]
    inner = (CUBE_VERTICES * 4 + 3)[CUBE_FACES]
    path = write_stl(tmp_path / "nested.stl", np.concatenate([outer, inner]))
    code, counted = analyze_json(capsys, path)
    assert code == 0 and counted["volume_m3"] == pytest.approx(1064e-9, rel=1e-12)
    assert any("bodies overlap: 64 mm³" in w for w in counted["mesh"]["warnings"])
    assert counted["overlap_m3"] == pytest.approx(64e-9, rel=1e-12)
    code, united = analyze_json(capsys, path, "--union")
    assert code == 0 and united["volume_m3"] == pytest.approx(1000e-9, rel=1e-9)
    assert counted["units"] == "mm" and counted["units_source"] == "default"


def test_weld_tol_widens_the_weld(tmp_path, capsys):
    soup = (CUBE_VERTICES * 10)[CUBE_FACES]
    soup[0, 0] += [1e-3, 0, 0]  # one corner 1 µm off: 5.8e-5 of the diagonal, a real crack
    path = write_stl(tmp_path / "cracked.stl", soup.astype(np.float32))
    assert main(["analyze", path, "--density", "1000 kg/m^3"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "not closed" in err and path in err and "--weld-tol" in err
    code, result = analyze_json(capsys, path, "--weld-tol", "1e-4")
    assert code == 0 and any("welded 1 vertex" in n for n in result["mesh"]["notes"])  # a routine repair: a note
    assert not any("welded" in w for w in result["mesh"]["warnings"])
    # the welded corner sits 1 µm off the cube corner: the volume moves by ~1e-3 mm × 50 mm² / 1000 mm³
    assert result["volume_m3"] == pytest.approx(1000e-9, rel=1e-4)


@pytest.mark.parametrize("bad", ["-1", "1", "x", "nan"])
def test_bad_weld_tol_is_one_line_exit_2(tmp_path, capsys, bad):
    assert main(["analyze", "t-handle", "--material", "titanium", "--weld-tol", bad]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--weld-tol" in err


def _crossing_cubes(tmp_path):
    """Two 10 mm cubes, the second shifted by 5 mm along x: 500 mm³ common."""
    a = (CUBE_VERTICES * 10)[CUBE_FACES]
    return write_stl(tmp_path / "crossing.stl", np.concatenate([a, a + [5.0, 0, 0]]))


def test_json_has_the_overlap_and_the_method(tmp_path, capsys):
    path = _crossing_cubes(tmp_path)
    code, out = analyze_json(capsys, path, "--units", "mm")
    assert code == 0 and out["method"] == "exact" and "error_bound_rel" not in out
    assert out["overlap_m3"] == pytest.approx(500e-9, rel=1e-9)  # counted twice
    assert out["volume_m3"] == pytest.approx(2000e-9, rel=1e-12)
    assert any(
        "surfaces cross (bodies 1 and 2): 500 mm³ (33.333% of the part's solid" in w for w in out["mesh"]["warnings"]
    )
    code, out = analyze_json(capsys, path, "--units", "mm", "--union")
    assert out["method"] == "united" and out["overlap_m3"] == 0.0
    assert out["volume_m3"] == pytest.approx(1500e-9, rel=1e-9)
    code, out = analyze_json(capsys, "t-handle", "--units", "mm")
    assert out["method"] == "exact" and out["overlap_m3"] == 0.0


def test_strict_refuses_a_crossing_in_one_line(tmp_path, capsys):
    path = _crossing_cubes(tmp_path)
    assert main(["analyze", path, "--units", "mm", "--density", "1000 kg/m^3", "--strict"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        f"meshtumble: error: {path}: surfaces cross (bodies 1 and 2): 500 mm³ counted wrongly; refused (--strict)"
    ]
    assert main(["analyze", "t-handle", "--material", "titanium", "--strict"]) == 0
    capsys.readouterr()
    assert main(["analyze", path, "--units", "mm", "--density", "1000 kg/m^3", "--union"]) == 0
    assert "solid: united by the winding rules (--union)" in capsys.readouterr().out.splitlines()[0]
