"""``meshtumble analyze`` through ``main(argv)``; exit codes, JSON, comparison, bad input."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from meshtumble.cli import main
from meshtumble.core.solids import t_handle_exact

IPROPERTIES = str(Path(__file__).resolve().parents[2] / "shapes" / "t_handle.iproperties.toml")


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_article_values_through_compare(capsys):
    code, out, err = run(capsys, "analyze", "t-handle", "--material", "titanium", "--compare", IPROPERTIES)
    assert code == 0, out + err
    assert "6 of 6 agree" in out and "DISAGREES" not in out
    assert "kg·cm²" in out and "tensor convention" in out


def test_json_is_si_and_matches_the_exact_solid_to_1e_4(capsys):
    code, out, _ = run(capsys, "analyze", "t-handle", "--material", "titanium", "--json")
    assert code == 0
    data = json.loads(out)
    for key in ("file", "units", "material", "mesh", "volume_m3", "area_m2", "mass_kg", "centroid_m",
                "inertia_centroid_kg_m2", "inertia_origin_kg_m2", "principal_moments_kg_m2",
                "principal_axes", "rotation_to_principal_deg"):
        assert key in data
    for key in ("triangles", "bodies", "closed", "inverted_fixed", "warnings"):
        assert key in data["mesh"]
    assert data["material"] == {"name": "Titanium", "density_kg_m3": 4510.0, "source": data["material"]["source"]}
    exact = t_handle_exact()  # closed form, independent of the mesh
    np.testing.assert_allclose(np.diag(data["inertia_centroid_kg_m2"]), exact.inertia_centroid(4510.0).diagonal(), rtol=1e-4)
    assert data["volume_m3"] == pytest.approx(exact.volume, rel=1e-4)
    assert data["area_m2"] == pytest.approx(exact.area, rel=1e-4)
    assert data["mass_kg"] == pytest.approx(exact.volume * 4510.0, rel=1e-4)
    assert all(abs(e) < 1e-4 for e in data["tessellation_error"].values())
    axes = np.array(data["principal_axes"])
    assert np.linalg.det(axes) == pytest.approx(1.0)
    assert np.all(np.diff(data["principal_moments_kg_m2"]) > 0)
    np.testing.assert_allclose(data["rotation_to_principal_deg"], 0.0, atol=1e-6)


def test_disagreeing_value_exits_1(capsys, tmp_path):
    ref = tmp_path / "wrong.toml"
    ref.write_text('[units]\ninertia = "kg-cm2"\n[center_of_gravity_inertia]\nIxx = "0.310"\n')
    code, out, _ = run(capsys, "analyze", "t-handle", "--material", "titanium", "--compare", str(ref))
    assert code == 1 and "DISAGREES" in out


def test_report_units_and_products_label(capsys):
    code, out, _ = run(capsys, "analyze", "t-handle", "--material", "ti", "--report-units", "lb-in2", "--products", "positive")
    assert code == 0 and "lb·in²" in out and "+∫ x y dm" in out


@pytest.mark.parametrize("argv, message", [
    (["analyze", "missing.stl", "--material", "titanium"], "missing.stl"),
    (["analyze", "t-handle", "--material", "unobtainium"], "unknown material"),
    (["analyze", "t-handle"], "no material"),
    (["analyze", "t-handle", "--density", "-4 g/cm^3"], "--density"),
])
def test_refusals_are_one_line_exit_2(capsys, argv, message):
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and message in err and "Traceback" not in err


def test_errors_are_json_with_json(capsys):
    code, out, err = run(capsys, "analyze", "missing.stl", "--material", "titanium", "--json")
    assert code == 2 and "missing.stl" in json.loads(out)["error"]


def test_cli_import_is_light():
    code = ("import sys, meshtumble.cli as c; c.build_parser(); "
            "heavy = [m for m in ('trimesh', 'scipy', 'rerun', 'matplotlib') if m in sys.modules]; "
            "print(heavy); sys.exit(bool(heavy))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


def test_materials_command(capsys):
    code, out, _ = run(capsys, "materials")
    assert code == 0 and "Titanium" in out and "4510" in out
