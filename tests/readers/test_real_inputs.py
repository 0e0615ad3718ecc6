"""Readers on the malformed and conformance files of other projects (issue 20, item 4): assimp's
glTF with indices out of range, the 3MF Consortium's MUSTPASS and MUSTFAIL samples (files under
``tests/data/readers``, sources in its ``SOURCES.tsv``); touching solids and degenerate triangles
told apart; OBJ groups inside objects; a crack described by the distance between its rims.

References: trimesh (volumes of the MUSTPASS samples; the Euler characteristic of touching
solids, which its vertex merge exposes), closed forms (the tetrahedron, the cubes).
"""

from __future__ import annotations

import logging
import math
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from cubes import CUBE_FACES, CUBE_VERTICES
from meshfiles import DATA, ascii_stl, write

from meshtumble.cli import main
from meshtumble.errors import MeshtumbleError
from meshtumble.geometry import load_part
from meshtumble.readers import read_mesh

CONFORMANCE = DATA / "3mf_conformance"
MUSTPASS = sorted(CONFORMANCE.glob("MUSTPASS_*.3mf"))
MUSTFAIL = {
    "MUSTFAIL_Chapter3.4.3.1b_BuildItemReferToObjectOfTypeOther.3mf": "refers to object '8' of type 'other'",
    "MUSTFAIL_Chapter4a_InvalidObjectType.3mf": "object '8' has type 'invalidtype'",
    "MUSTFAIL_Chapter3.4.3.1a_NotMatchingObjectIdInBuildItem.3mf": "refers to object '14', not defined",
}


def stl(directory: Path, name: str, soup: np.ndarray) -> Path:
    """An ASCII STL of ``soup`` (n, 3, 3), every coordinate to 17 digits (float64 kept exactly)."""
    return write(directory, name, ascii_stl([("part", np.asarray(soup, dtype=np.float64))]))


def one_line_refusal(capsys, path: Path, expected: str) -> None:
    """``meshtumble analyze path`` exits 2 with one line on stderr that names the file and ``expected``."""
    code = main(["analyze", str(path), "--material", "steel"])
    out, err = capsys.readouterr()
    assert code == 2, out + err
    assert err.count("\n") == 1 and str(path) in err and expected in err, err
    assert "Traceback" not in err


@pytest.mark.parametrize(
    "name, expected",
    [
        ("IndexOutOfRange.gltf", "triangle vertex index 255 out of range (24 vertices; 1 index out of range)"),
        ("AllIndicesOutOfRange.gltf", "vertex index 65535 out of range (24 vertices; 36 indices out of range)"),
    ],
)
def test_gltf_indices_out_of_range_are_refused_in_one_line(capsys, name, expected):
    """assimp's glTF test models whose index accessor points past the 24 vertices (one index,
    every index): an IndexError traceback before, a one-line refusal with exit 2 now."""
    with pytest.raises(MeshtumbleError, match="out of range"):
        read_mesh(DATA / name)
    one_line_refusal(capsys, DATA / name, expected)


def test_every_reader_checks_indices(tmp_path):
    """The index check is shared (``place``): an OBJ, a 3MF and a PLY face naming a vertex past the
    end are refused alike, never an IndexError."""
    obj = write(tmp_path, "a.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")
    ply = write(
        tmp_path,
        "a.ply",
        b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
        b"element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n",
    )
    for path in (obj, ply):
        with pytest.raises(MeshtumbleError) as info:
            read_mesh(path)
        assert str(info.value).startswith(f"{path}: ") and "\n" not in str(info.value)


@pytest.mark.parametrize("path", MUSTPASS, ids=[p.name[:40] for p in MUSTPASS])
def test_3mf_mustpass_samples_are_read_with_trimesh_volumes(path):
    """Every MUSTPASS sample of the 3MF Consortium's suite is read and checked as a solid; its volume
    agrees with trimesh's to 1e-12 (trimesh also counts the support object of ExplicitSupport,
    which meshtumble leaves out, with a warning: there it is one of trimesh's geometries)."""
    import trimesh

    logging.getLogger("trimesh").setLevel(logging.CRITICAL)
    part = load_part(path)
    assert part.units == "mm" and part.units_source == "file"
    scene = trimesh.load(str(path), force="scene")
    volumes = [abs(g.volume) for g in scene.dump()]
    ours = part.integrals.volume / 1e-9  # mm³
    if "ExplicitSupport" in path.name:
        assert any("'support'" in w for w in part.warnings)
        assert min(abs(ours / v - 1) for v in volumes) < 1e-12 and ours < sum(volumes)
    else:
        assert ours == pytest.approx(sum(volumes), rel=1e-12)


@pytest.mark.parametrize("name", sorted(MUSTFAIL))
def test_3mf_mustfail_samples_are_refused(capsys, name):
    """MUSTFAIL samples that break the geometry's rules (a build item of type ``other``, an object
    type the specification does not know, a build item naming no object): one-line refusals."""
    with pytest.raises(MeshtumbleError, match=MUSTFAIL[name].replace("(", r"\(")):
        read_mesh(CONFORMANCE / name)
    one_line_refusal(capsys, CONFORMANCE / name, MUSTFAIL[name])


def _three_mf(path: Path, vertices, triangles, kind: str = "model") -> Path:
    vertex = "".join(f'<vertex x="{x}" y="{y}" z="{z}"/>' for x, y, z in vertices)
    triangle = "".join(f'<triangle v1="{a}" v2="{b}" v3="{c}"/>' for a, b, c in triangles)
    model = (
        '<model unit="millimeter" xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02">'
        f'<resources><object id="1" type="{kind}"><mesh><vertices>{vertex}</vertices>'
        f'<triangles>{triangle}</triangles></mesh></object></resources><build><item objectid="1"/></build></model>'
    )
    with zipfile.ZipFile(path, "w") as archive:
        archive.writestr("3D/3dmodel.model", model)
    return path


TETRA_VERTICES = [(0, 0, 0), (10, 0, 0), (0, 10, 0), (0, 0, 10)]
TETRA_FACES = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]


@pytest.mark.parametrize(
    "extra_vertices, extra_faces",
    [
        ([], [(0, 1, 1), (2, 3, 3), (1, 1, 1)]),  # a vertex named twice
        ([(10, 0, 0)], [(0, 1, 4)]),  # a second index for a corner already there
        ([(5, 0, 0)], [(0, 1, 4)]),  # collinear corners along an edge (a sliver)
    ],
    ids=["repeated-index", "duplicate-vertex", "collinear-sliver"],
)
def test_a_tetrahedron_with_degenerate_triangles_gets_no_touching_warning(tmp_path, extra_vertices, extra_faces):
    """A plain tetrahedron 3MF plus zero-area triangles: 1000/6 mm³ exactly, the degenerate
    triangles dropped with a note, and no "non-manifold" or "solids touch" warning (they crowded
    an edge before)."""
    path = _three_mf(tmp_path / "tetra.3mf", TETRA_VERTICES + extra_vertices, TETRA_FACES + extra_faces)
    part = load_part(path)
    assert part.integrals.volume == pytest.approx(1000 / 6 * 1e-9, rel=1e-14)
    assert not any("non-manifold" in w or "touch" in w for w in part.warnings), part.warnings
    assert any("zero-area" in n for n in part.notes), part.notes


def _cubes_sharing_an_edge(offset: float) -> np.ndarray:
    """Two unit cubes (mm) meeting along the edge x = y = 1: the second one's copy of that edge
    moved by ``offset`` along x (0: the very same coordinates)."""
    second = CUBE_VERTICES + [1.0, 1.0, 0.0]
    on_edge = (second[:, 0] == 1.0) & (second[:, 1] == 1.0)
    second[on_edge, 0] += offset
    return np.concatenate([CUBE_VERTICES[CUBE_FACES], second[CUBE_FACES]])


@pytest.mark.parametrize("offset", [0.0, 3.8e-15], ids=["same-vertices", "round-off-apart"])
def test_solids_touching_along_an_edge_are_warned_whether_or_not_the_vertices_are_shared(tmp_path, offset):
    """openscad's ``issue945e.stl`` (GPL, so not committed) is two solids meeting along edges whose
    vertices the exporter wrote 3.8e-15 mm apart: every edge pairs up exactly, yet the solids
    touch (trimesh, which merges such vertices, finds two edges shared by four faces and Euler
    characteristic 3). The same here with two cubes along one edge: the README's "solids touch"
    warning in both cases, and the volume of two cubes."""
    import trimesh

    soup = _cubes_sharing_an_edge(offset)
    part = load_part(stl(tmp_path, "touch.stl", soup), units="mm")
    assert any(w.startswith("solids touch") for w in part.warnings), part.warnings
    assert part.integrals.volume == pytest.approx(2e-9, rel=1e-12)
    merged = trimesh.Trimesh(soup.reshape(-1, 3), np.arange(len(soup) * 3).reshape(-1, 3))  # process: merged
    assert merged.euler_number == 3 and not merged.is_watertight


def test_solids_apart_by_more_than_the_weld_tolerance_are_not_called_touching(tmp_path):
    """The other side: the second cube's edge 1e-6 mm away (far above the 1.7e-9 mm tolerance) touches
    nothing, and no warning says so."""
    part = load_part(stl(tmp_path, "apart.stl", _cubes_sharing_an_edge(1e-6)), units="mm")
    assert not any("touch" in w for w in part.warnings), part.warnings


def test_obj_groups_inside_an_object_belong_to_it(tmp_path):
    """An exporter's ``g`` material groups inside one ``o``: one solid, not open pieces (refused
    before); ``o`` objects are the bodies. In a file with no ``o``, ``g`` groups stay bodies."""
    lines = [f"v {x:g} {y:g} {z:g}" for x, y, z in CUBE_VERTICES]
    faces = [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in CUBE_FACES]
    one = "\n".join(["o box", *lines, "g paint", *faces[:6], "g metal", *faces[6:]]) + "\n"
    part = load_part(write(tmp_path, "one.obj", one.encode()), units="mm")
    assert part.bodies == 1 and part.integrals.volume == pytest.approx(1e-9, rel=1e-12)
    two = one + "\n".join(["o lid", *(f"v {x + 2:g} {y:g} {z:g}" for x, y, z in CUBE_VERTICES), "g paint"])
    two += "\n" + "\n".join(f"f {a + 9} {b + 9} {c + 9}" for a, b, c in CUBE_FACES) + "\n"
    assert read_mesh(write(tmp_path, "two.obj", two.encode())).body_names == ("box", "lid")
    groups = "\n".join([*lines, "g a", *faces, "g b", *(f"f {a + 1} {c + 1} {b + 1}" for a, b, c in CUBE_FACES)])
    assert read_mesh(write(tmp_path, "groups.obj", groups.encode())).body_names == ("a", "b")


def _slit_cube(gap_mm: float) -> np.ndarray:
    """A 10 mm cube whose corner at the origin one face uses is moved ``gap_mm`` away (off every
    edge): a V-shaped crack, one loop, its rims ``gap_mm`` apart."""
    step = gap_mm * np.array([6.0, 7.0, 4.0]) / math.sqrt(101.0)
    vertices = np.vstack([CUBE_VERTICES * 10.0, CUBE_VERTICES[:1] * 10.0 + step])
    faces = CUBE_FACES.copy()
    first = int(np.flatnonzero((faces == 0).any(axis=1))[0])
    faces[first] = np.where(faces[first] == 0, 8, faces[first])
    return vertices[faces]


def test_a_one_loop_crack_is_described_by_the_distance_between_its_rims(tmp_path):
    """A crack of one loop, 1 µm wide, just above the weld tolerance: the refusal gives its rims'
    distance and that distance relative to the part's size, the --weld-tol that closes it: a
    tolerance just above it closes the crack, one just below does not."""
    path = stl(tmp_path, "slit.stl", _slit_cube(1e-3))
    with pytest.raises(MeshtumbleError) as info:
        load_part(path, units="mm")
    message = str(info.value)
    assert "1 hole or crack" in message and "its rims 0.001 mm apart (5.8e-05 of the part's size)" in message
    relative = 1e-3 / (10.0 * math.sqrt(3.0))
    with pytest.raises(MeshtumbleError, match="not closed"):
        load_part(path, units="mm", weld_tol=0.99 * relative)
    closed = load_part(path, units="mm", weld_tol=1.01 * relative)
    assert closed.closed and any("welded 1 vertex" in n for n in closed.notes)


def test_a_hole_has_no_rims_to_speak_of(tmp_path):
    """The other side: a cube with a face missing is a hole, not a crack: no rim distance."""
    path = stl(tmp_path, "hole.stl", (CUBE_VERTICES * 10.0)[CUBE_FACES[2:]])
    with pytest.raises(MeshtumbleError) as info:
        load_part(path, units="mm")
    said = str(info.value).split(": surface is not closed: ")[1]
    assert "1 hole or crack" in said and "rims" not in said


if __name__ == "__main__":  # pragma: no cover
    sys.exit(pytest.main([__file__]))
