"""``meshtumble analyze`` through ``main(argv)``; exit codes, JSON, comparison, bad input."""

import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from meshtumble.cli import main

IPROPERTIES = str(Path(__file__).resolve().parents[2] / "shapes" / "t_handle.iproperties.toml")

# The T-handle's exact solid, published in docs/mass-properties.md §5 (converged values, checked against the
# closed-form volume π r² (100 + 50) − (8/3) r³, r = 5 mm), SI; its area by hand: both lateral
# surfaces less the 4r² of each inside the other, and three end caps
EXACT_VOLUME = 11447.6391e-9  # m³
EXACT_MASS = 0.05162885  # kg, titanium at 4510 kg/m³
EXACT_CENTROID_X = 8.511664e-3  # m
EXACT_AT_COG = np.array([0.2994311, 0.4084842, 0.1155443]) * 1e-4  # Ixx, Iyy, Izz, kg·m²
EXACT_AREA = 2 * np.pi * 5e-3 * 150e-3 + 3 * np.pi * 5e-3**2 - 8 * 5e-3**2  # m²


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
    for key in (
        "file",
        "units",
        "material",
        "mesh",
        "volume_m3",
        "area_m2",
        "mass_kg",
        "centroid_m",
        "inertia_centroid_kg_m2",
        "inertia_origin_kg_m2",
        "principal_moments_kg_m2",
        "principal_axes",
        "rotation_to_principal_deg",
    ):
        assert key in data
    for key in ("triangles", "bodies", "closed", "inverted_fixed", "warnings"):
        assert key in data["mesh"]
    assert data["material"] == {"name": "Titanium", "density_kg_m3": 4510.0, "source": data["material"]["source"]}
    # the exact solid (published, independent of the mesh); the 512-segment mesh is within 3e-5 of it
    np.testing.assert_allclose(np.diag(data["inertia_centroid_kg_m2"]), EXACT_AT_COG, rtol=1e-4)
    assert data["volume_m3"] == pytest.approx(EXACT_VOLUME, rel=1e-4)
    assert data["area_m2"] == pytest.approx(EXACT_AREA, rel=1e-4)
    assert data["mass_kg"] == pytest.approx(EXACT_MASS, rel=1e-4)
    assert data["centroid_m"] == pytest.approx([EXACT_CENTROID_X, 0.0, 0.0], rel=1e-4, abs=1e-15)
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
    code, out, _ = run(
        capsys, "analyze", "t-handle", "--material", "ti", "--report-units", "lb-in2", "--products", "positive"
    )
    assert code == 0 and "lb·in²" in out and "+∫ x y dm" in out


def _printed(out: str, label: str) -> tuple[float, str]:
    """(value, unit) of a report line ``  <label>  <value> <unit>``."""
    line = next(line for line in out.splitlines() if line.strip().startswith(label))
    value, unit = line.split()[-2:]
    return float(value), unit


# every --report-units choice is one consistent set: (mass unit, kg per it, length unit, m per it)
REPORT_SETS = {
    "kg-cm2": ("kg", 1.0, "mm", 1e-3),  # Inventor's default: lengths stay in the part's unit
    "kg-mm2": ("kg", 1.0, "mm", 1e-3),
    "g-mm2": ("g", 1e-3, "mm", 1e-3),
    "kg-m2": ("kg", 1.0, "m", 1.0),
    "lb-in2": ("lb", 0.45359237, "in", 0.0254),
}


@pytest.mark.parametrize("choice", list(REPORT_SETS))
def test_report_units_are_a_consistent_set_and_said_in_one_line(capsys, choice):
    mass_unit, kg, length_unit, metres = REPORT_SETS[choice]
    code, out, _ = run(capsys, "analyze", "t-handle", "--material", "titanium", "--report-units", choice)
    assert code == 0
    inertia = choice.replace("2", "²").replace("-", "·")
    assert f"Units: mass {mass_unit}, length {length_unit}, inertia {inertia}" in out.splitlines()
    # the exact solid (docs/mass-properties.md §5); the 512-segment mesh is within 3e-5 of it
    mass, unit = _printed(out, "Mass")
    assert unit == mass_unit and mass == pytest.approx(EXACT_MASS / kg, rel=1e-4)
    volume, unit = _printed(out, "Volume")
    assert unit == f"{length_unit}³" and volume == pytest.approx(EXACT_VOLUME / metres**3, rel=1e-4)
    cog = re.search(r"Center of Gravity  X (\S+) (\S+)", out)  # in the same length unit
    assert cog[2] == length_unit and float(cog[1]) == pytest.approx(EXACT_CENTROID_X / metres, rel=1e-4)


def test_part_line_and_json_say_where_the_length_unit_came_from(capsys, tmp_path):
    code, out, _ = run(capsys, "analyze", "t-handle", "--material", "titanium")
    assert code == 0 and "lengths in mm (default))" in out.splitlines()[0]
    code, out, _ = run(capsys, "analyze", "t-handle", "--material", "titanium", "--json")
    data = json.loads(out)
    assert data["units"] == "mm" and data["units_source"] == "default"


@pytest.mark.parametrize(
    "argv, message",
    [
        (["analyze", "missing.stl", "--material", "titanium"], "missing.stl"),
        (["analyze", "t-handle", "--material", "unobtainium"], "unknown material"),
        (["analyze", str(Path(__file__).parents[1] / "data" / "readers" / "unit_cube.STL")], "no material"),
        (["analyze", "t-handle", "--density", "-4 g/cm^3"], "--density"),
        (
            ["analyze", "t-handle", "--density", "2.7"],
            "--density '2.7': give a unit, e.g. '2.7 g/cm^3' or '2700 kg/m^3'",
        ),
        (["analyze", "t-handle", "--report-units", "lb-ft2", "--material", "ti"], "--report-units"),
    ],
)
def test_refusals_are_one_line_exit_2(capsys, argv, message):
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and message in err and "Traceback" not in err


def test_errors_are_json_with_json(capsys):
    code, out, _err = run(capsys, "analyze", "missing.stl", "--material", "titanium", "--json")
    assert code == 2 and "missing.stl" in json.loads(out)["error"]


def test_cli_import_is_light():
    code = (
        "import sys, meshtumble.cli as c; c.build_parser(); "
        "heavy = [m for m in ('trimesh', 'scipy', 'rerun', 'matplotlib') if m in sys.modules]; "
        "print(heavy); sys.exit(bool(heavy))"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


def tessellated(kind, path):
    """A torus, rod or cube turned off the part axes and written as STL: float32 corners leave
    its equal principal moments unequal by 1e-10..1e-7 (docs/stability.md §4), mm."""
    import trimesh
    from scipy.spatial.transform import Rotation

    shape = {
        "torus": lambda: trimesh.creation.torus(major_radius=20, minor_radius=5, major_sections=128, minor_sections=64),
        "rod": lambda: trimesh.creation.cylinder(radius=2, height=100, sections=128),
        "cube": lambda: trimesh.creation.box(extents=(10, 10, 10)),
    }[kind]()
    turn = np.eye(4)
    turn[:3, :3] = Rotation.from_euler("xyz", [17, 29, 41], degrees=True).as_matrix()
    shape.apply_transform(turn)
    shape.export(path)
    return str(path)


@pytest.mark.parametrize("kind, symmetry", [("torus", "axisymmetric"), ("rod", "axisymmetric"), ("cube", "spherical")])
def test_symmetric_parts_are_said_to_be_so(capsys, tmp_path, kind, symmetry):
    path = tessellated(kind, tmp_path / f"{kind}.stl")
    code, out, _ = run(capsys, "analyze", path, "--material", "steel", "--json")
    data = json.loads(out)
    moments = np.array(data["principal_moments_kg_m2"])
    gaps = np.diff(moments) / moments[1:]
    equal = gaps[gaps < 1e-3]
    assert equal.size and np.all((equal > 0) & (equal < 1e-6))  # unequal by noise only
    assert data["symmetry"] == symmetry and data["symmetry_tolerance"] == 1e-6
    code, out, _ = run(capsys, "analyze", path, "--material", "steel")
    assert code == 0 and f"Symmetry         {symmetry}" in out and "arbitrary" in out
    code, out, _ = run(capsys, "analyze", path, "--material", "steel", "--json", "--symmetry-tol", "0")
    assert json.loads(out)["symmetry"] == "asymmetric"  # exact equality asked: the noise shows


def test_the_t_handle_is_asymmetric_and_a_bad_symmetry_tol_is_refused(capsys):
    code, out, _ = run(capsys, "analyze", "t-handle", "--material", "titanium", "--json")
    assert json.loads(out)["symmetry"] == "asymmetric"
    for value, shown in (("-1e-6", "-1e-06"), ("0.5", "0.5"), ("nan", "nan")):
        code, out, err = run(capsys, "analyze", "t-handle", "--material", "titanium", f"--symmetry-tol={value}")
        assert (
            code == 2
            and out == ""
            and err.strip() == (f"meshtumble: error: --symmetry-tol {shown}: must be a relative tolerance in [0, 0.1]")
        )


def test_a_torus_gets_axes_nearest_the_part_axes_in_its_equal_moment_plane(capsys, tmp_path):
    """Untilted, its symmetry axis is z: the in-plane axes are x and y, no rotation to principal."""
    import trimesh

    path = tmp_path / "torus.stl"
    trimesh.creation.torus(major_radius=20, minor_radius=5, major_sections=96, minor_sections=48).export(path)
    _code, out, _ = run(capsys, "analyze", str(path), "--material", "steel", "--json")
    data = json.loads(out)
    np.testing.assert_allclose(np.abs(data["principal_axes"]), np.eye(3), atol=1e-12)
    np.testing.assert_allclose(data["rotation_to_principal_deg"], 0.0, atol=1e-9)


@pytest.fixture
def bracket_loader(monkeypatch):
    """``meshtumble.assembly.load`` standing in for the loaders: ``bracket.toml`` is the two boxes
    of test_massprops_assembly, anything else a plain part. Records what it was asked."""
    from test_massprops_assembly import two_boxes

    import meshtumble.assembly

    asked = []

    def load(spec, default_material):
        asked.append((spec, default_material))
        return two_boxes() if spec.source == "bracket.toml" else None

    monkeypatch.setattr(meshtumble.assembly, "load", load, raising=False)
    return asked


def test_an_assembly_needs_no_material_and_reports_its_parts(capsys, bracket_loader):
    from test_massprops_assembly import two_boxes_by_hand

    code, out, err = run(capsys, "analyze", "bracket.toml", "--material-map", "insert*=steel,*=al6061", "--json")
    assert code == 0, err
    ((spec, material),) = bracket_loader
    assert spec.source == "bracket.toml" and spec.material_map == "insert*=steel,*=al6061" and material is None
    result = json.loads(out)
    mass, volume, _area, centroid, inertia = two_boxes_by_hand()
    assert result["mass_kg"] == pytest.approx(mass) and result["volume_m3"] == pytest.approx(volume)
    assert result["centroid_m"] == pytest.approx(centroid.tolist())
    np.testing.assert_allclose(result["inertia_centroid_kg_m2"], inertia, rtol=1e-10, atol=1e-16)
    assert [p["name"] for p in result["parts"]] == ["body", "insert"]
    assert result["material"]["name"] == "mixed (2 materials)" and result["file"] == "bracket.toml"
    code, out, err = run(capsys, "analyze", "bracket.toml", "--about", "0,0,0")
    assert code == 0 and "Parts              2 parts, 0 point masses (" in out and "(--about)" in out


def test_a_given_material_is_the_assemblys_default(capsys, bracket_loader):
    assert run(capsys, "analyze", "bracket.toml", "--density", "2 g/cm^3", "--json")[0] == 0
    ((_spec, material),) = bracket_loader
    assert material.density == 2000.0 and material.name == "custom"


def test_a_plain_part_still_needs_a_material(capsys, bracket_loader):
    cube = str(Path(__file__).parents[1] / "data" / "readers" / "unit_cube.STL")
    code, out, err = run(capsys, "analyze", cube)
    assert code == 2 and out == ""
    assert err.startswith(f"meshtumble: error: {cube}: no material: give --material NAME or --density VALUE")
    assert err.count("\n") == 1


def test_an_assembly_toml_end_to_end(capsys, tmp_path):
    """The two boxes of test_massprops_assembly written as an assembly TOML and read by the
    loaders: the same totals by hand, the battery in the parts."""
    import trimesh
    from test_massprops_assembly import BODY, INSERT, INSERT_ANGLES, INSERT_AT, steiner, two_boxes_by_hand

    for name, sides in (("body", BODY), ("insert", INSERT)):
        trimesh.creation.box(extents=[1000 * s for s in sides]).export(tmp_path / f"{name}.stl")
    toml = tmp_path / "bracket.toml"
    toml.write_text(
        'name = "bracket"\n[units]\nlength = "mm"\n'
        '[[part]]\nname = "body"\nfile = "body.stl"\nunits = "mm"\nmaterial = "al6061"\n'
        '[[part]]\nname = "insert"\nfile = "insert.stl"\nunits = "mm"\nmaterial = "steel"\n'
        f"translate = {[1000 * t for t in INSERT_AT]}\nrotate_deg = {list(INSERT_ANGLES)}\n"
        '[[point_mass]]\nname = "battery"\nmass = "45 g"\nat = [10, 0, 5]\n'
    )
    code, out, err = run(capsys, "analyze", str(toml), "--json", "--about", "0,0,0")
    assert code == 0, err
    result = json.loads(out)
    mass, volume, _area, centroid, inertia = two_boxes_by_hand()
    at = np.array([0.010, 0.0, 0.005])
    total = mass + 0.045
    c = (mass * centroid + 0.045 * at) / total
    expected = inertia + steiner(mass, centroid - c) + steiner(0.045, at - c)
    assert result["mass_kg"] == pytest.approx(total) and result["volume_m3"] == pytest.approx(volume)
    assert result["centroid_m"] == pytest.approx(c.tolist())
    np.testing.assert_allclose(result["inertia_centroid_kg_m2"], expected, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(result["inertia_about_point_kg_m2"], expected + steiner(total, c), rtol=1e-9)
    assert [p["name"] for p in result["parts"]] == ["body", "insert", "battery"]
    assert result["parts"][2]["material"] is None and result["parts"][2]["volume_m3"] == 0.0


@pytest.mark.parametrize("value", ["", "  "])
def test_an_empty_material_map_is_refused_not_ignored(capsys, value):
    code, out, err = run(capsys, "analyze", "t-handle", "--material", "titanium", "--material-map", value)
    assert code == 2 and out == ""
    assert err.strip() == f"meshtumble: error: --material-map {value!r}: empty (give GLOB=MATERIAL,...)"
