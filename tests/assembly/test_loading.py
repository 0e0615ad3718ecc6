"""Tests of meshtumble.assembly.loading: parts of an assembly TOML loaded once each, placed as
R p + t (R = Rz·Ry·Rx, worked out by hand here), given their materials; and the dispatch ``load``."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from cubes import CUBE_VERTICES, cube_soup
from partfiles import write

import meshtumble.assembly.loading as loading
from meshtumble.assembly import Assembly, load, load_toml, place_part
from meshtumble.errors import MeshtumbleError
from meshtumble.geometry import load_part, surface_integrals
from meshtumble.materials import Material, find_material
from meshtumble.requests import PartSpec
from meshtumble.shapes import build_t_handle

STEEL, ALUMINIUM = find_material("steel"), find_material("al6061")
TWO_CUBES = """
name = "two cubes"
[units]
length = "mm"

[[part]]
name = "still"
file = "cube.stl"
material = "steel"

[[part]]
name = "moved"
file = "cube.stl"
density = "2.7 g/cm^3"
translate = [100, 20, -5]
rotate_deg = [30, 45, 60]
"""


def by_hand(rx, ry, rz) -> np.ndarray:
    """Rz·Ry·Rx of angles in degrees, each elementary rotation written out."""
    (cx, sx), (cy, sy), (cz, sz) = ((math.cos(math.radians(a)), math.sin(math.radians(a))) for a in (rx, ry, rz))
    x = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    y = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    z = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return z @ y @ x


def rows(points) -> np.ndarray:
    """Points (n, 3) sorted by rows (vertex order is the loader's)."""
    points = np.round(np.asarray(points, dtype=np.float64), 12)
    return points[np.lexsort(points.T[::-1])]


def test_two_cubes_placed_as_r_p_plus_t(toml):
    assembly = load_toml(toml(TWO_CUBES))
    assert isinstance(assembly, Assembly)
    assert (assembly.name, assembly.units, assembly.point_masses) == ("two cubes", "mm", ())
    still, moved = assembly.components
    assert (still.name, moved.name) == ("still", "moved")
    assert still.material == STEEL and moved.material.density == 2700.0
    corners = CUBE_VERTICES * 0.010  # the 10 mm cube, m
    np.testing.assert_array_equal(rows(still.part.vertices), rows(corners))
    rotation, translation = by_hand(30, 45, 60), np.array([0.100, 0.020, -0.005])
    np.testing.assert_allclose(moved.rotation, rotation, atol=1e-15)
    np.testing.assert_allclose(moved.translation, translation, atol=1e-15)
    np.testing.assert_allclose(rows(moved.part.vertices), rows(corners @ rotation.T + translation), atol=1e-12)
    # one corner worked out alone: (10, 0, 0) mm goes to R[:, 0] · 10 mm + t
    np.testing.assert_allclose(
        moved.part.vertices[
            np.argmin(np.linalg.norm(moved.part.vertices - (rotation[:, 0] * 0.01 + translation), axis=1))
        ],
        rotation[:, 0] * 0.01 + translation,
        atol=1e-15,
    )
    # the integrals are those of the placed surface: same volume, centroid R c + t
    for component in (still, moved):
        assert component.part.integrals.volume == pytest.approx(1e-6, rel=1e-12)
    centroid = moved.part.integrals.first / moved.part.integrals.volume + moved.part.integrals.reference
    np.testing.assert_allclose(centroid, rotation @ [0.005, 0.005, 0.005] + translation, atol=1e-12)
    assert moved.part.faces.shape == still.part.faces.shape and moved.part.name == "moved"


def test_quarter_turn_about_z(toml):
    """rotate_deg = [0, 0, 90]: x goes to y, y to -x (the fixed-axes convention)."""
    text = "[[part]]\nfile = 'cube.stl'\nmaterial = 'steel'\nrotate_deg = [0, 0, 90]\ntranslate = [0, 0, 1]\n"
    (cube,) = load_toml(toml(text)).components
    expected = CUBE_VERTICES @ np.array([[0, 1, 0], [-1, 0, 0], [0, 0, 1]]) * 0.010 + [0, 0, 0.001]  # row vectors
    np.testing.assert_allclose(rows(cube.part.vertices), rows(expected), atol=1e-15)


def test_same_file_placed_n_times_loads_once(toml, monkeypatch):
    calls = []

    def counting(path, *args, **kwargs):
        calls.append((str(path), args))
        return load_part(path, *args, **kwargs)

    monkeypatch.setattr(loading, "load_part", counting)
    text = "".join(
        f"[[part]]\nname = 'cube {i}'\nfile = 'cube.stl'\nmaterial = 'steel'\ntranslate = [{20 * i}, 0, 0]\n"
        for i in range(5)
    )
    text += (
        "[[part]]\nname = 'in cm'\nfile = 'cube.stl'\nunits = 'cm'\nmaterial = 'steel'\n"  # another unit: loaded again
    )
    text += "[[part]]\nname = 'again'\nfile = './cube.stl'\nmaterial = 'steel'\n"  # the same file by another path
    assembly = load_toml(toml(text))
    assert len(assembly.components) == 7
    assert [args for _, args in calls] == [(None,), ("cm",)]
    for i, component in enumerate(assembly.components[:5]):
        np.testing.assert_allclose(component.part.vertices.min(axis=0), [0.020 * i, 0, 0], atol=1e-15)
    assert assembly.components[5].part.integrals.volume == pytest.approx(1e-3)  # 10 cm cube


def test_shape_entry_in_the_assembly_unit(toml):
    text = (
        "[units]\nlength = 'cm'\n[[part]]\nname = 'handle'\nshape = 't-handle'\ndiameter = 2\nstem_length = 8\n"
        "bar_length = 10\nsegments = 16\nmaterial = 'ti'\ntranslate = [1, 0, 0]\n"
    )
    (handle,) = load_toml(toml(text)).components
    built = build_t_handle(diameter=0.02, stem_length=0.08, bar_length=0.10, segments=16)
    np.testing.assert_allclose(handle.part.vertices, built.vertices + [0.01, 0, 0], atol=1e-15)
    assert handle.part.integrals.volume == pytest.approx(built.integrals.volume, rel=1e-12)
    assert handle.material == find_material("titanium") and handle.part.segments == 16
    assert type(handle.part).__name__ == "Part"  # placed: no longer compared with the unplaced exact solid


def test_shape_defaults_and_segments_from_the_caller(toml):
    (handle,) = load_toml(toml("[[part]]\nshape = 't-handle'\nmaterial = 'ti'\n"), segments=12).components
    np.testing.assert_allclose(handle.part.vertices, build_t_handle(segments=12).vertices)


def test_shape_builder_refusal_names_the_entry(refusal):
    message = refusal("[[part]]\nname = 'h'\nshape = 't-handle'\ndiameter = -1\nmaterial = 'ti'\n")
    assert message == "part 1 'h': t-handle: diameter and lengths must be positive finite numbers"


def test_mass_override(toml):
    """mass = "125 g" on the 10 mm cube (1 cm³): density 125 g/cm³, as Inventor's override."""
    (cube,) = load_toml(toml("[[part]]\nname = 'weight'\nfile = 'cube.stl'\nmass = '125 g'\n")).components
    assert cube.mass_override == pytest.approx(0.125, rel=1e-15)
    assert cube.material.density == pytest.approx(0.125 / 1e-6, rel=1e-12)
    assert cube.material.density * cube.part.integrals.volume == pytest.approx(0.125, rel=1e-14)
    assert "mass override" in cube.material.source and "125 g" in cube.material.source
    assert cube.material.name == "mass override"


def test_point_masses_in_the_assembly_unit(toml):
    text = "[units]\nlength = 'in'\n[[point_mass]]\nname = 'battery'\nmass = '45 g'\nat = [1, 0, 2]\n"
    assembly = load_toml(toml(text))
    assert assembly.components == ()
    (battery,) = assembly.point_masses
    assert battery.name == "battery" and battery.mass == pytest.approx(0.045)
    np.testing.assert_allclose(battery.at, [0.0254, 0, 0.0508])


def test_default_material_and_material_map(toml):
    text = "[[part]]\nname = 'insert a'\nfile = 'small.stl'\n[[part]]\nfile = 'cube.stl'\n"
    custom = Material("custom", 1234.0, "--density 1234 kg/m^3")
    insert, cube = load_toml(toml(text), custom).components
    assert insert.material is custom and cube.material is custom
    mapped = load_toml(toml(text), custom, material_map=(("insert*", STEEL),)).components
    assert mapped[0].material == STEEL and mapped[1].material is custom
    only_map = load_toml(toml(text), None, material_map=(("insert*", STEEL), ("*", ALUMINIUM))).components
    assert [c.material for c in only_map] == [STEEL, ALUMINIUM]


def test_part_file_refusal_names_the_entry(folder, refusal):
    (folder / "open.stl").write_bytes((folder / "cube.stl").read_bytes()[:84])  # header + count, no triangles
    message = refusal("[[part]]\nname = 'x'\nfile = 'open.stl'\nmaterial = 'steel'\n")
    assert message.startswith(f"part 1 'x': {folder / 'open.stl'}: ")


def test_file_relative_to_the_toml(folder, tmp_path_factory, monkeypatch):
    (folder / "sub").mkdir()
    write(folder / "sub" / "part.stl", cube_soup(size=3.0))
    (folder / "sub" / "a.toml").write_text("[[part]]\nfile = 'part.stl'\nmaterial = 'steel'\n")
    monkeypatch.chdir(tmp_path_factory.mktemp("elsewhere"))
    (part,) = load_toml(folder / "sub" / "a.toml").components
    assert part.name == "part" and part.part.integrals.volume == pytest.approx(27e-9)


def test_memory_checked_before_loading(toml, monkeypatch):
    import meshtumble.limits as limits

    monkeypatch.setattr(limits, "available_memory", lambda: 1000.0)
    monkeypatch.setattr(loading, "load_part", lambda *a, **k: pytest.fail("loaded a part"))
    path = toml(TWO_CUBES)
    with pytest.raises(MeshtumbleError, match=rf"^{path}: 2 parts: needs about .* GB, more than"):
        load_toml(path)


def test_place_part_keeps_the_surface(folder):
    cube = load_part(folder / "cube.stl")
    placed = place_part(cube, by_hand(0, 90, 0), np.array([1.0, 2.0, 3.0]), "turned")
    assert placed.name == "turned" and placed.source == cube.source and placed.units == "mm"
    np.testing.assert_array_equal(placed.faces, cube.faces)
    np.testing.assert_allclose(placed.vertices, cube.vertices @ by_hand(0, 90, 0).T + [1, 2, 3])
    assert placed.integrals.volume == pytest.approx(cube.integrals.volume, rel=1e-12)


@pytest.mark.parametrize(
    "angles, move", [((0, 0, 0), (0, 0, 0)), ((30, 45, 60), (0.1, 0.02, -0.005)), ((-170, 89, 5), (3, -4, 5))]
)
def test_placed_integrals_are_those_of_the_placed_surface(angles, move):
    """The moved integrals agree with surface_integrals summed over the placed faces, once both are
    taken about the same point (massprops.analyze's way of using them)."""
    handle = build_t_handle(segments=24)
    placed = place_part(handle, by_hand(*angles), np.array(move), "h")
    summed = surface_integrals(placed.vertices, placed.faces)
    moved = placed.integrals
    assert moved.area == pytest.approx(summed.area, rel=1e-13)
    assert moved.volume == pytest.approx(summed.volume, rel=1e-13)
    # about one point: the moved reference; summed's shifted by d = its reference - moved's
    d = summed.reference - moved.reference
    first = summed.first + summed.volume * d
    second = summed.second + np.outer(summed.first, d) + np.outer(d, summed.first) + summed.volume * np.outer(d, d)
    size = np.linalg.norm(handle.vertices.max(0) - handle.vertices.min(0))  # m
    np.testing.assert_allclose(moved.first, first, rtol=0, atol=1e-12 * summed.volume * size)
    np.testing.assert_allclose(moved.second, second, rtol=0, atol=1e-12 * summed.volume * size**2)


# ------------------------------------------------------------------------------------------
# load: the dispatch


@dataclasses.dataclass(frozen=True)
class MappedSpec(PartSpec):
    """A PartSpec with the material map (the field requests.PartSpec gains in issue 10)."""

    material_map: str | None = None


def test_load_plain_parts_give_none(folder):
    assert load(PartSpec(str(folder / "cube.stl")), STEEL) is None
    assert load(PartSpec("t-handle"), None) is None
    assert load(MappedSpec(str(folder / "cube.stl"), material_map=None), None) is None


def test_load_toml_takes_the_default_material_and_refuses_options_for_every_part(toml):
    """--units, --segments and --union would apply to every part at once and were not recorded for
    a re-run (found by a hostile try-out): the TOML states them per part instead."""
    path = toml("[[part]]\nfile = 'cube.stl'\n[[part]]\nshape = 't-handle'\nmaterial = 'ti'\n", name="A.TOML")
    cube, handle = load(PartSpec(str(path)), STEEL).components
    assert cube.material == STEEL and cube.part.units == "mm"
    np.testing.assert_allclose(handle.part.vertices, build_t_handle().vertices)
    for spec, named in (
        (PartSpec(str(path), units="cm"), "--units"),
        (PartSpec(str(path), segments=8), "--segments"),
        (PartSpec(str(path), union=True), "--union"),
    ):
        with pytest.raises(MeshtumbleError, match=f"A.TOML: {named} does not apply to an assembly TOML"):
            load(spec, STEEL)


def test_load_scene_with_a_material_map(folder):
    soup = np.concatenate([cube_soup(size=1.0), cube_soup(offset=(5, 0, 0), size=2.0)])
    lines = ["o insert_1"] + [f"v {x} {y} {z}" for x, y, z in soup[:12].reshape(-1, 3)]
    lines += [f"f {3 * k + 1} {3 * k + 2} {3 * k + 3}" for k in range(12)]
    lines += ["o body"] + [f"v {x} {y} {z}" for x, y, z in soup[12:].reshape(-1, 3)]
    lines += [f"f {36 + 3 * k + 1} {36 + 3 * k + 2} {36 + 3 * k + 3}" for k in range(12)]
    (folder / "scene.obj").write_text("\n".join(lines) + "\n")
    spec = MappedSpec(str(folder / "scene.obj"), material_map="insert*=steel,*=al6061")
    assembly = load(spec, None)
    assert [(c.name, c.material) for c in assembly.components] == [("insert_1", STEEL), ("body", ALUMINIUM)]
    assert load(dataclasses.replace(spec, material_map=None), None) is None  # no map: one part, as before
