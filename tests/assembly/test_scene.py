"""Tests of meshtumble.assembly.scene: a scene file's named objects as components (names, placements
and materials by --material-map), each checked as a closed solid of its own."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from cubes import CUBE_FACES, CUBE_VERTICES

from meshtumble.assembly import parse_material_map
from meshtumble.assembly.scene import load_scene, unique_names
from meshtumble.errors import MeshtumbleError
from meshtumble.geometry import load_part
from meshtumble.materials import find_material

CORPUS = Path(__file__).resolve().parents[1] / "data" / "corpus"
STEEL, ALUMINIUM, PLA = (find_material(name) for name in ("steel", "al6061", "pla"))
MAP = parse_material_map("insert*=steel,*=al6061")
#: Rz(90°) on column vectors, and the 3MF transform of it moved by (20, 0, 5) (row vectors: Rᵀ, then t)
QUARTER_Z = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
QUARTER_Z_3MF = "0 1 0 -1 0 0 0 0 1 20 0 5"


def rows(points) -> np.ndarray:
    points = np.round(np.asarray(points, dtype=np.float64), 12)
    return points[np.lexsort(points.T[::-1])]


@pytest.fixture
def scene(tmp_path, cube_object, write_3mf):
    """A 3MF (mm) of a 2 mm cube 'insert-1' turned a quarter about z and moved by (20, 0, 5) mm, and
    a 10 mm cube 'body' where it is."""
    objects = cube_object(1, "insert-1", 2.0) + cube_object(2, "body", 10.0)
    items = f'<item objectid="1" transform="{QUARTER_Z_3MF}"/><item objectid="2"/>'
    return write_3mf(tmp_path / "scene.3mf", objects, items)


def test_named_objects_become_components(scene):
    assembly = load_scene(scene, MAP)
    assert (assembly.name, assembly.source, assembly.units) == ("scene", str(scene), "mm")
    insert, body = assembly.components
    assert (insert.name, insert.material) == ("insert-1", STEEL)
    assert (body.name, body.material) == ("body", ALUMINIUM)
    np.testing.assert_array_equal(insert.rotation, QUARTER_Z)
    np.testing.assert_allclose(insert.translation, [0.020, 0, 0.005], atol=1e-18)
    np.testing.assert_array_equal(body.rotation, np.eye(3))
    np.testing.assert_array_equal(body.translation, np.zeros(3))
    placed = CUBE_VERTICES * 0.002 @ QUARTER_Z.T + [0.020, 0, 0.005]
    np.testing.assert_allclose(rows(insert.part.vertices), rows(placed), atol=1e-15)
    np.testing.assert_allclose(rows(body.part.vertices), rows(CUBE_VERTICES * 0.010), atol=1e-15)
    assert insert.part.integrals.volume == pytest.approx(8e-9, rel=1e-12)
    assert insert.part.name == "insert-1" and insert.mass_override is None


def test_unmatched_object_refused_unless_a_default(scene):
    only_inserts = parse_material_map("insert*=steel")
    with pytest.raises(MeshtumbleError) as info:
        load_scene(scene, only_inserts)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(f"{scene}: object 'body': no --material-map pattern matches it (insert*)")
    insert, body = load_scene(scene, only_inserts, PLA).components
    assert (insert.material, body.material) == (STEEL, PLA)


def test_first_match_wins(scene):
    insert, body = load_scene(scene, parse_material_map("*=pla,insert*=steel")).components
    assert insert.material == PLA and body.material == PLA


def test_unit_of_the_file(tmp_path, cube_object, write_3mf):
    items = f'<item objectid="1" transform="{QUARTER_Z_3MF}"/><item objectid="2"/>'
    path = write_3mf(tmp_path / "inch.3mf", cube_object(1, "insert", 1.0) + cube_object(2, "b"), items, unit="inch")
    insert, _ = load_scene(path, MAP).components
    np.testing.assert_allclose(insert.translation, [20 * 0.0254, 0, 5 * 0.0254])
    assert insert.part.units == "in" and insert.part.integrals.volume == pytest.approx(0.0254**3)


def test_repeated_names_made_unique(tmp_path, cube_object, write_3mf):
    items = '<item objectid="1"/><item objectid="1" transform="1 0 0 0 1 0 0 0 1 5 0 0"/><item objectid="2"/>'
    path = write_3mf(tmp_path / "twice.3mf", cube_object(1, "cube") + cube_object(2, "cube_2"), items)
    names = [c.name for c in load_scene(path, MAP).components]
    assert names == ["cube", "cube_3", "cube_2"]  # cube_2 is taken by the third object


@pytest.mark.parametrize(
    "names, unique",
    [
        (["a", "b"], ["a", "b"]),
        (["a", "a", "a"], ["a", "a_2", "a_3"]),
        (["a", "a", "a_2"], ["a", "a_3", "a_2"]),
        (["a_2", "a", "a"], ["a_2", "a", "a_3"]),
    ],
)
def test_unique_names(names, unique):
    assert unique_names(names) == unique


def test_scaled_placement_is_baked_in(tmp_path, cube_object, write_3mf):
    items = '<item objectid="1" transform="2 0 0 0 2 0 0 0 2 1 0 0"/><item objectid="2"/>'
    path = write_3mf(tmp_path / "scaled.3mf", cube_object(1, "big") + cube_object(2, "plain"), items)
    big, _ = load_scene(path, MAP).components
    np.testing.assert_array_equal(big.rotation, np.eye(3))
    np.testing.assert_array_equal(big.translation, np.zeros(3))
    assert big.part.integrals.volume == pytest.approx(8e-9)  # the 1 mm cube scaled by 2
    assert any("scales, shears or mirrors" in w for w in big.part.warnings)


def test_each_object_checked_as_a_closed_solid(tmp_path, cube_object, write_3mf):
    path = write_3mf(
        tmp_path / "open.3mf",
        cube_object(1, "insert-1", drop_faces=1) + cube_object(2, "body", 10.0),
        '<item objectid="1"/><item objectid="2"/>',
    )
    with pytest.raises(MeshtumbleError) as info:
        load_scene(path, MAP)
    assert str(info.value).startswith(f"{path} (object 'insert-1'): ")


def test_halves_closed_only_together_are_refused(tmp_path):
    """A cube whose two halves of its faces are named apart: one closed part as a whole file, two
    open objects as a scene."""
    lines = [f"v {x:g} {y:g} {z:g}" for x, y, z in CUBE_VERTICES]
    faces = [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in CUBE_FACES.tolist()]
    path = tmp_path / "halves.obj"
    path.write_text("\n".join(lines + ["o left"] + faces[:6] + ["o right"] + faces[6:]) + "\n")
    assert load_part(path).integrals.volume == pytest.approx(1e-9)
    with pytest.raises(MeshtumbleError, match=r"halves.obj \(object 'left'\): "):
        load_scene(path, MAP)


def test_corpus_pyramids_3mf():
    """trimesh's pyramids.3mf: nine build items (three of one object), each a component named by
    its partnumber, placed by its item's translation."""
    assembly = load_scene(CORPUS / "trimesh_pyramids.3mf", parse_material_map("Pyramid_labeled*=steel,*=pla"))
    names = [c.name for c in assembly.components]
    assert names == [
        "Pyramid",
        "Pyramid_1",
        "Pyramid_2",
        "Pyramid_labeled_1",
        "Pyramid_labeled_2",
        "Pyramid_labeled_3",
        "Composed Part",
        "Composed Part_1",
        "Composed Part_2",
    ]
    assert [c.material for c in assembly.components] == [PLA] * 3 + [STEEL] * 3 + [PLA] * 3
    first, second = assembly.components[:2]
    np.testing.assert_allclose(first.translation, [0.0252377, 0.0288, 0.022525])
    np.testing.assert_allclose(second.translation - first.translation, [0.05025, 0, 0], atol=1e-15)
    np.testing.assert_allclose(second.part.vertices - [0.05025, 0, 0], first.part.vertices, atol=1e-15)


def test_corpus_same_name_3mf_and_nested_glb():
    same = load_scene(CORPUS / "trimesh_cube_and_sphere_same_name.3mf", MAP)
    assert [c.name for c in same.components] == ["Object", "Object_2"]  # both wrap an object named "Object"
    np.testing.assert_allclose(same.components[1].translation, [0.0327103, -0.0202523, 0.010])
    nested = load_scene(CORPUS / "trimesh_nested.glb", MAP)
    assert [c.name for c in nested.components] == ["block01", "block02", "block03"]
    assert nested.units == "m" and all(c.material == ALUMINIUM for c in nested.components)


def test_a_built_in_shape_has_no_objects_to_map():
    with pytest.raises(MeshtumbleError, match=r"^--material-map: t-handle is a built-in shape, one solid"):
        load_scene("t-handle", MAP)


def test_too_many_objects_refused_before_any_is_checked(tmp_path, monkeypatch):
    import meshtumble.assembly.scene as scene_module
    import meshtumble.geometry.load as geometry_load

    monkeypatch.setattr(scene_module, "MAX_ENTRIES", 2)
    monkeypatch.setattr(geometry_load, "part_from_soup", lambda *a, **k: pytest.fail("checked an object"))
    lines = [f"v {x:g} {y:g} {z:g}" for x, y, z in CUBE_VERTICES]
    for name in ("a", "b", "c"):
        lines += [f"o {name}"] + [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in CUBE_FACES.tolist()]
    path = tmp_path / "three.obj"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(MeshtumbleError, match=r"three.obj: 3 named objects, more than the 2 allowed$"):
        load_scene(path, MAP)


def test_patterns_that_match_no_object_are_warned(scene):
    """A typo in --material-map ('INSERT*': names are case-sensitive) must not pass silently for a
    material: the pattern that matched nothing is warned (found by a hostile try-out)."""
    insert, body = load_scene(scene, parse_material_map("INSERT*=steel,*=al6061,extra=pla")).components
    assert insert.material == ALUMINIUM and body.material == ALUMINIUM
    (note,) = [w for w in insert.part.warnings if "--material-map" in w]
    assert note == (
        f"{scene}: --material-map patterns 'INSERT*', 'extra' match no object "
        "(names are case-sensitive: 'insert-1', 'body'; or by place: #1 to #2)"
    )
    assert not [w for w in load_scene(scene, MAP).components[0].part.warnings if "--material-map" in w]
