"""A product placed many times is one mesh and its placements (issue 21, item 3): the mass
properties of the copies in closed form (moved integrals summed), equal to 1e-12 to those of the
expanded soup; the stages that draw or export triangles get every copy.

The reference is the same file read the old way, every copy's triangles placed, welded, checked
and integrated (the reader's ``instances`` option withdrawn), and for a mirror, the integrals of
the expanded mesh summed face by face (:func:`meshtumble.geometry.part.surface_integrals`)."""

from __future__ import annotations

import numpy as np
import pytest
from cad.reason import OCP_MISSING

pytest.importorskip("OCP", reason=OCP_MISSING)

from cad import stepfiles as sf

from meshtumble.cli import main
from meshtumble.core.triangles import properties_from_integrals
from meshtumble.geometry import load_part
from meshtumble.geometry.instances import expanded_part, instanced_part, part_points
from meshtumble.geometry.part import surface_integrals

COPIES = 5


@pytest.fixture(scope="module")
def placed(tmp_path_factory):
    """A drilled block (two bodies' worth of faces: a box less a hole) placed five times, each
    turned about a skew axis and moved."""
    shape = sf.cut(sf.box(30, 20, 10), sf.cylinder(4, 12, (10, 10, -1)))
    parts = [
        ("block", shape, sf.trsf(axis=(1, 1, 0.3), angle=0.7 * i, translation_mm=(100.0 * i, 5.0 * i, -3.0 * i)))
        for i in range(COPIES)
    ]
    return sf.write_assembly(tmp_path_factory.mktemp("placed") / "five.step", parts)


def _without_instances(request):
    """The STEP reader registered without its ``instances`` option until the test ends."""
    import dataclasses

    from meshtumble import readers

    entry = readers.READERS[".step"]
    plain = dataclasses.replace(entry, options=entry.options - {"instances"})
    readers.READERS.register(".step", plain, replace=True)
    request.addfinalizer(lambda: readers.READERS.register(".step", entry, replace=True))


def _close(a, b, rel=1e-12):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert np.max(np.abs(a - b)) <= rel * max(np.max(np.abs(b)), 1e-300), (a, b)


def test_the_copies_mass_properties_equal_the_expanded_computation(placed, request):
    instanced = load_part(placed)
    assert instanced.instances is not None and len(instanced.instances) == COPIES
    _without_instances(request)
    whole = load_part(placed)
    assert whole.instances is None
    for integrals in ("integrals", "mass_integrals"):
        mine = properties_from_integrals(getattr(instanced, integrals), 7850.0)
        reference = properties_from_integrals(getattr(whole, integrals), 7850.0)
        assert mine.volume == pytest.approx(reference.volume, rel=1e-12)
        assert mine.area == pytest.approx(reference.area, rel=1e-12)
        _close(mine.centroid, reference.centroid)
        _close(mine.inertia_centroid, reference.inertia_centroid)
    assert instanced.bodies == whole.bodies == COPIES and instanced.warnings == whole.warnings
    expanded = expanded_part(instanced)
    assert len(expanded.faces) == len(whole.faces) and len(expanded.vertices) == len(whole.vertices)
    _close(np.ptp(part_points(instanced), axis=0), np.ptp(whole.vertices, axis=0))


def test_analyze_json_is_that_of_the_expanded_soup(placed, request, analyze):
    instanced = analyze(placed)
    _without_instances(request)
    whole = analyze(placed)
    for key in ("volume_m3", "mass_kg", "area_m2"):
        assert instanced[key] == pytest.approx(whole[key], rel=1e-12)
    for key in ("centroid_m", "inertia_centroid_kg_m2", "principal_moments_kg_m2", "extents_m", "principal_extents_m"):
        _close(instanced[key], whole[key])
    for key in ("triangles", "vertices", "bodies", "warnings", "closed"):
        assert instanced["mesh"][key] == whole["mesh"][key], key


def test_a_mirrored_copy_is_wound_outwards_and_integrates_alike():
    """A unit cube's part at a mirroring placement and a turned one: the closed form of the copies
    against the integrals of their expanded mesh, face by face."""
    from cubes import cube_soup

    from meshtumble.geometry.load import part_from_soup

    cube = part_from_soup(cube_soup(size=2.0), name="cube", source="cube", units="m", units_source="option")
    mirror = np.diag([-1.0, 1.0, 1.0, 1.0])
    mirror[:3, 3] = [5.0, 0.0, 1.0]
    turn = np.eye(4)
    turn[:3, :3] = sf.rotation_matrix((0.2, 1.0, 0.5), 0.9)
    turn[:3, 3] = [-3.0, 2.0, 0.0]
    copies = instanced_part(cube, np.array([mirror, turn]))
    expanded = expanded_part(copies)
    face_by_face = surface_integrals(expanded.vertices, expanded.faces)
    mine, reference = (properties_from_integrals(i, 1.0) for i in (copies.integrals, face_by_face))
    assert reference.volume == pytest.approx(16.0, rel=1e-12)  # two 2 m cubes, by hand: wound outwards
    assert mine.volume == pytest.approx(reference.volume, rel=1e-12)
    _close(mine.centroid, reference.centroid)
    _close(mine.inertia_centroid, reference.inertia_centroid)


def test_the_stages_get_every_copy(placed, tmp_path, capsys):
    """simulate's glTF and an MJCF export hold every copy's triangles; an assembly TOML placing
    the file, every copy's vertices."""
    import trimesh

    from meshtumble.assembly import load_toml

    capsys.readouterr()
    one = len(load_part(placed).faces)
    run_argv = ["simulate", str(placed), "--material", "steel", "--duration", "0.05", "--out", str(tmp_path / "r")]
    assert main(run_argv) == 0
    (run,) = (tmp_path / "r").iterdir()
    scene = trimesh.load(run / "tumble.glb")
    assert sum(len(g.faces) for g in scene.geometry.values()) == COPIES * one
    out = tmp_path / "x"
    assert main(["export", str(placed), "--material", "steel", "--format", "mjcf", "--out", str(out)]) == 0
    assert _exported_triangles(out) == COPIES * one
    toml = tmp_path / "a.toml"
    toml.write_text(f'[[part]]\nfile = "{placed}"\nmaterial = "steel"\ntranslate = [1, 2, 3]\n')
    part = load_toml(toml).components[0].part
    assert part.instances is None and len(part.faces) == COPIES * one


def _exported_triangles(out) -> int:
    """The triangles of the export's mesh files."""
    import trimesh

    files = [path for path in out.rglob("*") if path.suffix.lower() in (".stl", ".obj")]
    assert files
    return sum(len(trimesh.load(path, force="mesh").faces) for path in files)


def test_the_reader_gives_the_whole_soup_unless_asked(placed):
    from meshtumble.readers.cad import read_cad_file

    whole = read_cad_file(placed)
    copies = read_cad_file(placed, instances=True)
    assert whole.instances is None and copies.instances is not None and len(copies.instances) == COPIES
    assert len(whole.triangles) == COPIES * len(copies.triangles)
    assert whole.body_of_triangle is not None and whole.body_names == copies.body_names
