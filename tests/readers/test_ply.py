"""Tests of meshtumble.readers.ply: PLY (ASCII and binary, either byte order) and OFF, read without
trimesh; trimesh's own readers are the independent reference (the same triangles to the bit where
both fan polygons alike, else the same volume), and public files (assimp's and trimesh's test
models) are tried in tests/test_corpus.py."""

from __future__ import annotations

import numpy as np
import pytest
from meshfiles import CUBE, CUBE_FACES, CUBE_VERTICES, write

from meshtumble.errors import MeshtumbleError
from meshtumble.readers import read_mesh


def ply_header(fmt: str, vertex_props: str, face_props: str, n_vertices: int, n_faces: int) -> bytes:
    return (
        f"ply\nformat {fmt} 1.0\ncomment made by a test\nelement vertex {n_vertices}\n{vertex_props}"
        f"element face {n_faces}\n{face_props}end_header\n"
    ).encode()


XYZ = "property double x\nproperty double y\nproperty double z\n"
INDICES = "property list uchar int vertex_indices\n"


def test_ply_and_off(tmp_path):
    ply = (
        ply_header("ascii", XYZ, INDICES, 8, 12)
        + (
            "".join(f"{x:g} {y:g} {z:g}\n" for x, y, z in CUBE_VERTICES)
            + "".join(f"3 {a} {b} {c}\n" for a, b, c in CUBE_FACES)
        ).encode()
    )
    off = (
        "OFF\n8 12 0\n"
        + "".join(f"{x:g} {y:g} {z:g}\n" for x, y, z in CUBE_VERTICES)
        + "".join(f"3 {a} {b} {c}\n" for a, b, c in CUBE_FACES)
    ).encode()
    for name, data in (("cube.PLY", ply), ("cube.off", off)):
        mesh = read_mesh(write(tmp_path, name, data))
        assert mesh.unit is None and mesh.triangles.dtype == np.float64
        np.testing.assert_array_equal(mesh.triangles, CUBE)


def _binary(order: str, polygons: list[list[int]], vertices: np.ndarray, extra: bool) -> bytes:
    """A binary PLY: float vertices with a color, faces as uchar counts of uint indices (and a
    trailing uchar flag per face when ``extra``)."""
    end = "<" if order == "little" else ">"
    vertex_props = "property float x\nproperty float y\nproperty float z\nproperty uchar red\n"
    face_props = "property list uchar uint vertex_indices\n" + ("property uchar flags\n" if extra else "")
    data = ply_header(f"binary_{order}_endian", vertex_props, face_props, len(vertices), len(polygons))
    record = np.dtype([("xyz", end + "f4", 3), ("red", "u1")])
    rows = np.zeros(len(vertices), record)
    rows["xyz"], rows["red"] = vertices, 200
    data += rows.tobytes()
    for polygon in polygons:
        data += np.uint8(len(polygon)).tobytes() + np.asarray(polygon, end + "u4").tobytes()
        data += b"\x07" if extra else b""
    return data


@pytest.mark.parametrize("order", ["little", "big"])
@pytest.mark.parametrize("extra", [False, True])
def test_binary_ply_is_read_as_trimesh_reads_it(tmp_path, order, extra):
    """Triangles only (read at once) and with a property after the list (record by record): the
    corners trimesh reads, to the bit (float32 coordinates, the file's own)."""
    import trimesh

    rng = np.random.default_rng(5)
    vertices = rng.normal(size=(40, 3)).astype(np.float32)
    faces = rng.integers(0, 40, size=(60, 3)).tolist()
    path = write(tmp_path, f"soup-{order}-{extra}.ply", _binary(order, faces, vertices, extra))
    ours = read_mesh(path).triangles
    theirs = trimesh.load(str(path), process=False)
    np.testing.assert_array_equal(ours, np.asarray(theirs.vertices)[np.asarray(theirs.faces)])


@pytest.mark.parametrize("fmt", ["ascii", "binary"])
def test_polygons_are_fanned_with_trimesh_volume(tmp_path, fmt):
    """A prism of a pentagon, capped by two pentagons, with quads for sides: fanned in file order,
    the prism's closed form, and (ASCII) the volume trimesh's triangulation gives."""
    import trimesh

    angles = 2 * np.pi * np.arange(5) / 5
    ring = np.stack([np.cos(angles), np.sin(angles)], axis=1)
    vertices = np.vstack([np.column_stack([ring, np.zeros(5)]), np.column_stack([ring, np.full(5, 2.0)])])
    polygons = [[4, 3, 2, 1, 0], [5, 6, 7, 8, 9]] + [[i, (i + 1) % 5, 5 + (i + 1) % 5, 5 + i] for i in range(5)]
    if fmt == "ascii":
        data = (
            ply_header("ascii", XYZ, INDICES, len(vertices), len(polygons))
            + (
                "".join(f"{float(x)!r} {float(y)!r} {float(z)!r}\n" for x, y, z in vertices)
                + "".join(f"{len(p)} {' '.join(map(str, p))}\n" for p in polygons)
            ).encode()
        )
    else:
        data = _binary("little", polygons, vertices.astype(np.float32), False)
    path = write(tmp_path, f"prism-{fmt}.ply", data)
    mesh = read_mesh(path)
    assert len(mesh.triangles) == 2 * 3 + 5 * 2

    def volume(t):
        return float(np.einsum("ij,ij->i", t[:, 0], np.cross(t[:, 1], t[:, 2])).sum() / 6)

    if fmt == "ascii":  # trimesh refuses a binary PLY whose lists differ in length ("unexpected length")
        theirs = trimesh.load(str(path), process=False)
        assert volume(mesh.triangles) == pytest.approx(abs(theirs.volume), rel=1e-12)
    area = 5 / 2 * np.sin(2 * np.pi / 5)  # the unit pentagon
    assert volume(mesh.triangles) == pytest.approx(2 * area, rel=1e-6 if fmt == "binary" else 1e-12)


def test_ascii_ply_values_past_a_record_and_float_rounding(tmp_path):
    """A line with more values than its header declares (trimesh's fuze.ply has them) passes them
    over; a ``float`` coordinate is the float32 its digits round to, as a binary file stores it."""
    header = ply_header("ascii", XYZ.replace("double", "float"), INDICES + "property uchar red\n", 3, 1)
    data = header + b"0.1 0 0 9 9\n0 0.1 0\n0 0 0.1\n3 0 1 2 255 1 2 3\n"
    mesh = read_mesh(write(tmp_path, "extra.ply", data))
    assert mesh.triangles[0, 0, 0] == float(np.float32(0.1)) != 0.1


def test_a_header_line_ply_does_not_define_is_passed_over_and_said(tmp_path):
    """Blender 2.4 wrote its credit in the header without ``comment`` (assimp's Wuson.ply)."""
    data = ply_header("ascii", XYZ, INDICES, 8, 12).replace(b"comment made by a test\n", b"Created by Blender3D\n")
    data += (
        "".join(f"{x:g} {y:g} {z:g}\n" for x, y, z in CUBE_VERTICES)
        + "".join(f"3 {a} {b} {c}\n" for a, b, c in CUBE_FACES)
    ).encode()
    mesh = read_mesh(write(tmp_path, "credit.ply", data))
    np.testing.assert_array_equal(mesh.triangles, CUBE)
    assert mesh.warnings == ("passed over header line 3, which PLY does not define: 'Created by Blender3D'",)


def test_off_variants(tmp_path):
    """Counts on the keyword's line (even glued to it, as trimesh's whitespace.off has them),
    colors after the coordinates and the corners, comments; 4OFF and binary OFF refused."""
    body = "".join(f"{x:g} {y:g} {z:g} 0.5 0.5 0.5\n" for x, y, z in CUBE_VERTICES)
    body += "".join(f"3 {a} {b} {c} 1 0 0 # a face\n" for a, b, c in CUBE_FACES)
    for first in ("COFF 8 12 0\n", "OFF8 12 0\n", "# cube\nOFF\n\n8 12 0\n", "8 12 0\n"):
        np.testing.assert_array_equal(read_mesh(write(tmp_path, "c.off", (first + body).encode())).triangles, CUBE)
    for first, cause in (("4OFF\n8 12 0\n", "another dimension"), ("OFF BINARY\n", "binary OFF")):
        with pytest.raises(MeshtumbleError, match=cause):
            read_mesh(write(tmp_path, "c.off", (first + body).encode()))


@pytest.mark.parametrize(
    "data, cause",
    [
        (b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n0\n0\n0\n", "no y, z property"),
        (ply_header("ascii", XYZ, INDICES, 3, 1) + b"0 0 0\n1 0 0\n", "truncated: 3 vertex records announced"),
        (ply_header("ascii", XYZ, INDICES, 3, 1) + b"0 0 0\n1 0 0\n0 1 0\n7 0 1 2\n", "a malformed face line"),
        (ply_header("ascii", XYZ, INDICES, 3, 1) + b"0 0 0\n1 0 0\n0 1 0\nnan 0 1 2\n", "a malformed face line"),
        (ply_header("binary_little_endian", XYZ, INDICES, 3, 1) + b"\0" * 40, "truncated: its 3 vertex records"),
        (
            ply_header("ascii", XYZ, INDICES, 3, 1) + b"0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n",
            "face vertex index 9 out of range",
        ),
        (b"ply\nformat ascii 1.0\nelement vertex 99999999999999\nproperty float x\n", "no end_header"),
        (b"ply\nformat ascii 1.0\nelement vertex -1\nend_header\n", "count '-1'"),
        (b"ply\nformat xml 1.0\nend_header\n", "unknown format 'xml'"),
        (b"OFF\n99999999999 1 0\n0 0 0\n", "99999999999 vertices and 1 faces announced, 1 lines"),
        (
            ply_header("binary_little_endian", XYZ, "property list int int vertex_indices\n", 1, 1)
            + b"\0" * 24
            + b"\xff\xff\xff\xff",
            "a list of -1 values",
        ),
        (
            ply_header("binary_big_endian", XYZ, INDICES, 1, 1) + b"\0" * 24 + b"\xff" + b"\0" * 12,
            "truncated or malformed: a list of 255 values",
        ),
        (b"OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n", "fewer than 3 numbers"),
    ],
)
def test_malformed_files_are_refused_in_one_line_naming_the_cause(tmp_path, data, cause):
    path = write(tmp_path, "bad.off" if data.startswith(b"OFF") else "bad.ply", data)
    with pytest.raises(MeshtumbleError) as info:
        read_mesh(path)
    message = str(info.value)
    assert message.startswith(f"{path}: ") and "\n" not in message and cause in message, message


def test_reading_ply_and_off_does_not_import_trimesh(tmp_path):
    """The point of reading them here: ``import trimesh`` (0.4 s idle) is not paid for them."""
    import subprocess
    import sys

    path = write(
        tmp_path,
        "cube.off",
        (
            "OFF\n8 12 0\n"
            + "".join(f"{x:g} {y:g} {z:g}\n" for x, y, z in CUBE_VERTICES)
            + "".join(f"3 {a} {b} {c}\n" for a, b, c in CUBE_FACES)
        ).encode(),
    )
    code = f"import sys; from meshtumble.readers import read_mesh; read_mesh({str(path)!r}); "
    code += "print('trimesh' in sys.modules)"
    assert (
        subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
        == "False"
    )
