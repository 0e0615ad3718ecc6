"""Units and sizes that cannot be silently wrong (issue 20, item 3): extents in the report and
``--json``, the size and mass plausibility warnings (both sides: real parts in their real unit are
not warned, the same parts read with a unit 1000 times off are), a unit declared wrongly by the
file, an assembly's ``[[part]] units`` over the file's, and masses so far apart that float64 loses
the inertia.

References: the corpus's own files (their units known from their sources: robot links in metres,
CAD parts in millimetres), trimesh (extents), closed forms (boxes, the far point mass's limit).
"""

from __future__ import annotations

import json
import zipfile
from pathlib import Path

import numpy as np
import pytest
from cubes import CUBE_FACES, CUBE_VERTICES
from meshfiles import ascii_stl

from meshtumble.assembly import load_toml
from meshtumble.cli import main
from meshtumble.errors import MeshtumbleError
from meshtumble.geometry import load_part
from meshtumble.massprops import analyze, analyze_assembly
from meshtumble.materials import Material
from meshtumble.plausibility import PLAUSIBLE_MASS, mass_warnings, size_warnings

CORPUS = Path(__file__).parent / "data" / "corpus"
#: corpus files whose real unit is known from where they come from: robot and vehicle links in metres
#: (URDF/MJCF meshes), CAD parts in millimetres; unit-less test shapes (unit cubes, spheres) are left out
METRES = [
    "ur5e_wrist3.stl",
    "ur5_forearm.stl",
    "ur5_wrist3.stl",
    "ur10_shoulder.stl",
    "franka_link1.stl",
    "fanuc_m10ia_link_1.stl",
    "fanuc_m10ia7l_link_6.stl",
    "bullet_racecar_chassis.STL",
    "bullet_mpl_palm_collision.stl",
    "mujoco_barkour_foot.stl",
]
MILLIMETRES = [
    "trimesh_plate_holes.STL",
    "trimesh_20mm-xyz-cube.stl",
    "trimesh_round.stl",
    "manifold_ember_65004.stl",
    "manifold_Offset3.obj",
]
#: files declaring their unit (3MF millimetres and inches, glTF metres)
DECLARED = [
    "trimesh_pyramids.3mf",
    "trimesh_cube_and_sphere_same_name.3mf",
    "assimp_production_components.3mf",
    "trimesh_featuretype.3MF",
    "trimesh_testplate.glb",
]
#: plastic, aluminium, steel (kg/m³)
DENSITIES = (1000.0, 2700.0, 7850.0)


def plausibility(part) -> list[str]:
    """The warnings of the plausibility rules among a part's warnings."""
    return [w for w in part.warnings if " across: " in w or "implausibly" in w]


def mass_of(path, units, density):
    part = load_part(path, units=units)
    return analyze(part, Material("test", density, "test")).part


@pytest.mark.parametrize("density", DENSITIES)
@pytest.mark.parametrize("name, units", [(n, "m") for n in METRES] + [(n, "mm") for n in MILLIMETRES])
def test_real_parts_in_their_real_unit_are_not_warned(name, units, density):
    part = mass_of(CORPUS / name, units, density)
    assert plausibility(part) == [], part.warnings


@pytest.mark.parametrize("density", DENSITIES)
@pytest.mark.parametrize("name", DECLARED)
def test_files_declaring_their_unit_rightly_are_not_warned(name, density):
    part = mass_of(CORPUS / name, None, density)
    assert part.units_source == "file" and plausibility(part) == [], part.warnings


@pytest.mark.parametrize("density", DENSITIES)
@pytest.mark.parametrize("name", METRES)
def test_robot_links_in_metres_read_as_the_default_mm_are_warned(name, density):
    """1e9 too light (or under 0.5 mm): the warning says to pass --units m."""
    part = mass_of(CORPUS / name, None, density)
    said = plausibility(part)
    assert len(said) == 1 and said[0].endswith("pass --units m"), part.warnings


@pytest.mark.parametrize("density", DENSITIES)
@pytest.mark.parametrize("name", MILLIMETRES)
def test_mm_parts_read_in_metres_are_warned(name, density):
    """1e9 too heavy: an explicit --units m is the user's word for the size, not for the mass."""
    part = mass_of(CORPUS / name, "m", density)
    said = plausibility(part)
    assert len(said) == 1 and "implausibly heavy" in said[0] and said[0].endswith("pass --units mm"), part.warnings


def test_the_t_handle_is_plausible_in_every_material(capsys):
    for material in ("titanium", "steel", "al6061"):
        assert main(["analyze", "t-handle", "--material", material, "--json"]) == 0
        result = json.loads(capsys.readouterr().out)
        assert not any(" across: " in w or "implausibly" in w for w in result["mesh"]["warnings"])


def box_soup(size_xyz) -> np.ndarray:
    return (CUBE_VERTICES * np.asarray(size_xyz, dtype=float))[CUBE_FACES]


@pytest.mark.parametrize("length_m, density", [(0.6, 2700.0), (1.2, 7850.0), (2.0, 7850.0)])
def test_long_links_in_metres_read_as_mm_are_warned_though_over_half_a_mm(tmp_path, length_m, density):
    """The case the size rule missed (KUKA links over 0.5 m: 0.5 mm and more in mm): a link
    0.6-2 m long, 0.15 m thick, in metres, read as mm, is under 10 mg; the mass rule says so."""
    path = tmp_path / "link.stl"
    path.write_bytes(ascii_stl([("link", box_soup([length_m, 0.15, 0.15]))]))
    part = mass_of(path, None, density)
    assert not size_warnings(length_m * 1e-3, "mm", "default")  # the size alone passes
    said = plausibility(part)
    assert len(said) == 1 and "implausibly light" in said[0] and said[0].endswith("pass --units m")
    assert not plausibility(mass_of(path, "m", density))  # and in metres it is plausible


def test_a_gltf_in_metres_whose_numbers_are_millimetres_is_warned(tmp_path):
    """glTF declares metres; a 100 × 50 × 20 "m" plate (numbers written in mm) is warned, naming
    the declaration and --units mm."""
    import trimesh

    path = tmp_path / "plate.glb"
    trimesh.creation.box(extents=(100.0, 50.0, 20.0)).export(str(path))
    part = mass_of(path, None, 2700.0)
    said = plausibility(part)
    assert len(said) == 1 and said[0].startswith("the file declares metres and the part is 100 m across")
    assert said[0].endswith("pass --units mm")
    assert not plausibility(mass_of(path, "mm", 2700.0))


def test_the_mass_rule_and_its_bounds():
    low, high = PLAUSIBLE_MASS
    assert mass_warnings(1.0, 0.1, "mm", "default", "steel", 7850.0) == []
    light = mass_warnings(low / 2, 1e-3, "mm", "default", "steel", 7850.0)
    assert len(light) == 1 and "under 10 mg" in light[0] and light[0].endswith("pass --units m")
    heavy = mass_warnings(high * 2, 5.0, "m", "file", "steel", 7850.0)
    assert "over 100 t" in heavy[0] and "declared by the file in m" in heavy[0] and heavy[0].endswith("--units mm")
    # implausible whatever the unit: the density is suspect
    assert mass_warnings(1e20, 1.0, "m", "option", "lead", 1e12)[0].endswith(
        "check the density and the length unit (m)"
    )
    # said once: the size rule speaks first
    assert mass_warnings(1e-12, 1e-4, "mm", "default", "steel", 7850.0) == []


def test_json_and_report_give_the_extents(tmp_path, capsys):
    """``extents_m`` is trimesh's ``extents`` (the axis-aligned box); along the principal axes a
    box turned 30° about z has its own sides back (100, 40, 20 mm, ascending moments first)."""
    import trimesh

    box = trimesh.creation.box(extents=(100.0, 40.0, 20.0))
    box.apply_transform(trimesh.transformations.rotation_matrix(np.radians(30), [0, 0, 1]))
    box.apply_translation([5.0, -3.0, 7.0])
    path = tmp_path / "turned.stl"
    path.write_bytes(ascii_stl([("box", box.triangles)]))
    assert main(["analyze", str(path), "--material", "steel", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    np.testing.assert_allclose(result["extents_m"], box.extents * 1e-3, rtol=1e-12)
    np.testing.assert_allclose(result["bounds_m"], box.bounds * 1e-3, rtol=1e-12)
    np.testing.assert_allclose(result["principal_extents_m"], [0.1, 0.04, 0.02], rtol=1e-9)
    assert main(["analyze", str(path), "--material", "steel"]) == 0
    report = capsys.readouterr().out
    assert "Extents            " in report and "100 x 40 x 20 mm along the principal axes" in report


def _inch_3mf(path: Path) -> Path:
    vertices = "".join(f'<vertex x="{x}" y="{y}" z="{z}"/>' for x, y, z in CUBE_VERTICES)
    triangles = "".join(f'<triangle v1="{a}" v2="{b}" v3="{c}"/>' for a, b, c in CUBE_FACES)
    model = (
        '<model unit="inch" xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02"><resources>'
        f'<object id="1" type="model"><mesh><vertices>{vertices}</vertices><triangles>{triangles}</triangles>'
        '</mesh></object></resources><build><item objectid="1"/></build></model>'
    )
    with zipfile.ZipFile(path, "w") as archive:
        archive.writestr("3D/3dmodel.model", model)
    return path


def test_an_assembly_part_units_over_the_files_own_unit_is_warned_as_such(tmp_path):
    """A 1-inch cube 3MF placed with ``units = "mm"``: read in mm as the TOML asks (it wins),
    and the warning says that it was the TOML's [[part]] units, not --units; without the key the
    file's inches are used, unwarned."""
    _inch_3mf(tmp_path / "cube.3mf")
    toml = tmp_path / "a.toml"
    toml.write_text('[[part]]\nfile = "cube.3mf"\nunits = "mm"\nmaterial = "steel"\n')
    part = load_toml(toml).components[0].part
    assert part.integrals.volume == pytest.approx(1e-9, rel=1e-12)
    said = [w for w in part.warnings if "declares" in w]
    assert len(said) == 1 and "the assembly's [[part]] units = 'mm'" in said[0] and "--units" not in said[0]
    toml.write_text('[[part]]\nfile = "cube.3mf"\nmaterial = "steel"\n')
    part = load_toml(toml).components[0].part
    assert part.integrals.volume == pytest.approx(0.0254**3, rel=1e-12) and not part.warnings


def _assembly(tmp_path: Path, text: str, length: str = "m"):
    path = tmp_path / "far.toml"
    path.write_text(
        f'[units]\nlength = "{length}"\n[[part]]\nname = "handle"\nshape = "t-handle"\nmaterial = "titanium"\n' + text
    )
    return path


def test_a_point_mass_far_away_warns_of_the_digits_float64_keeps(tmp_path):
    """1 g at 1000 km (off every axis): the smallest principal moment is the handle's own moment
    about the line to the mass (the limit as m·d² → ∞, closed form uᵀ I u, exact here to 1e-14);
    the warning names the point mass and how much precision is left, and that estimate bounds
    the error actually made."""
    direction = np.array([0.6, 0.64, 0.48])
    at = [float(x) for x in 1e6 * direction]
    path = _assembly(tmp_path, f'[[point_mass]]\nname = "probe"\nmass = "1 g"\nat = {at}\n')
    analysis = analyze_assembly(load_toml(path))
    said = [w for w in analysis.part.warnings if "float64 keeps" in w]
    # the centre of gravity is 1.9 % of the way out (1 g of 52.6 g)
    assert len(said) == 1 and said[0].startswith("point mass 'probe' lies 9.81e+05 m from the centre of gravity")
    handle = analyze(load_toml(path).components[0].part, analysis.material).properties
    line = 1e6 * direction - handle.centroid
    line /= np.linalg.norm(line)
    expected = float(line @ handle.inertia_centroid @ line)
    lost = float(said[0].split("to about ")[1].split(" ")[0])
    error = abs(analysis.properties.principal_moments[0] / expected - 1)
    assert error <= 10 * lost and 1e-7 < lost < 0.1


def test_a_point_mass_nearby_is_not_warned(tmp_path):
    path = _assembly(tmp_path, '[[point_mass]]\nname = "probe"\nmass = "1 g"\nat = [0.1, 0.2, 0.3]\n')
    assert not any("float64" in w for w in analyze_assembly(load_toml(path)).part.warnings)


@pytest.mark.parametrize(
    "extra, expected",
    [
        (
            '[[part]]\nname = "far"\nshape = "t-handle"\nmaterial = "titanium"\ntranslate = [1e12, 3e11, 0]\n',
            "lies 5.22e+11 m from the centre of gravity: float64's round-off of the largest principal moment",
        ),
        (
            '[[point_mass]]\nname = "star"\nmass = "1e300 kg"\nat = [1e62, 0, 0]\n',  # mm, as the issue's
            "point mass 'star', 1e+300 kg at 1e+59 m from the centre of gravity, gives a moment of inertia",
        ),
    ],
    ids=["part-at-1e12-m", "1e300-kg-at-1e62-m"],
)
def test_masses_too_far_apart_are_refused_in_one_line_naming_the_cause(tmp_path, capsys, extra, expected):
    """No LinAlgError traceback, no "the surface probably intersects itself": exit 2, one line."""
    path = _assembly(tmp_path, extra, "m" if "translate" in extra else "mm")
    with pytest.raises(MeshtumbleError, match="m from the centre of gravity"):
        analyze_assembly(load_toml(path))
    assert main(["analyze", str(path)]) == 2
    _, err = capsys.readouterr()
    assert err.count("\n") == 1 and expected in err and "intersects" not in err, err


@pytest.mark.parametrize("offset_mm, units, warned", [(1e12, "mm", True), (0.0, "mm", False), (1e9, "m", False)])
def test_a_part_far_from_the_origin_warns_when_its_volume_lost_digits(tmp_path, offset_mm, units, warned):
    """A 10 mm cube 1e12 mm (1e9 m) away, in mm: converting to metres rounds its coordinates to
    1.1e-7 m and its volume changes by ~1e-6 (warned, with the change measured). The same cube near
    the origin, or 1e9 m away with coordinates exact in metres (nothing converted), is not warned."""
    soup = (CUBE_VERTICES * 10.0 + [offset_mm, 0.0, 0.0])[CUBE_FACES]
    path = tmp_path / "cube.stl"
    path.write_bytes(ascii_stl([("cube", soup)]))
    part = load_part(path, units=units)
    said = [w for w in part.warnings if "from the origin" in w]
    assert bool(said) == warned, part.warnings
    if warned:
        changed = float(said[0].split("changed its volume by ")[1].split(" ")[0])
        assert changed == pytest.approx(abs(part.integrals.volume / 1e-6 - 1), rel=0.05)  # 1000 mm³ exactly
        assert changed > 1e-9
