"""Tests of meshtumble.readers.stl: binary STL, and telling binary from ASCII."""

from __future__ import annotations

import numpy as np
import pytest
from cubes import CUBE_FACES, CUBE_VERTICES
from meshfiles import CUBE, binary_stl, volume, write

from meshtumble.errors import MeshtumbleError
from meshtumble.readers import STL_RECORD, read_mesh

# ------------------------------------------------------------------------------------------
# binary STL


def test_binary_stl_is_float32_contiguous_without_negative_zero(tmp_path):
    soup = CUBE.copy()
    soup[0, 0] = [-0.0, -0.0, -0.0]
    mesh = read_mesh(write(tmp_path, "cube.stl", binary_stl(soup)))
    assert mesh.triangles.dtype == np.float32 and mesh.triangles.flags.c_contiguous
    assert mesh.unit is None and mesh.warnings == () and mesh.body_names == ()
    assert mesh.body_of_triangle is None
    np.testing.assert_array_equal(mesh.triangles, CUBE.astype(np.float32))
    assert not np.signbit(mesh.triangles).any()
    assert volume(mesh.triangles) == pytest.approx(1.0)


def test_binary_stl_whose_header_begins_with_solid(tmp_path):
    mesh = read_mesh(write(tmp_path, "cube.stl", binary_stl(CUBE, header=b"solid cube exported")))
    np.testing.assert_array_equal(mesh.triangles, CUBE.astype(np.float32))


def test_binary_stl_with_header_solid_and_trailing_bytes(tmp_path):
    data = binary_stl(CUBE, header=b"solid cube", trailing=b"\0\0\x01")
    mesh = read_mesh(write(tmp_path, "cube.stl", data))
    assert len(mesh.triangles) == 12
    assert mesh.warnings == ("ignored 3 bytes after the last of the 12 triangles",)


def test_binary_stl_trailing_bytes(tmp_path):
    mesh = read_mesh(write(tmp_path, "cube.stl", binary_stl(CUBE, trailing=b"x")))
    np.testing.assert_array_equal(mesh.triangles, CUBE.astype(np.float32))
    assert mesh.warnings == ("ignored 1 byte after the last of the 12 triangles",)


@pytest.mark.parametrize("count", [0, 5])
def test_binary_stl_count_that_disagrees_with_the_size(tmp_path, count):
    mesh = read_mesh(write(tmp_path, "cube.stl", binary_stl(CUBE, count=count)))
    np.testing.assert_array_equal(mesh.triangles, CUBE.astype(np.float32))
    assert mesh.warnings == (f"binary STL header says {count} triangles; read 12 from the file size",)


def test_binary_stl_count_zero_and_trailing_bytes(tmp_path):
    mesh = read_mesh(write(tmp_path, "cube.stl", binary_stl(CUBE, count=0, trailing=b"ab")))
    assert len(mesh.triangles) == 12
    assert "says 0 triangles; read 12" in mesh.warnings[0] and "2 trailing bytes" in mesh.warnings[0]


def test_binary_stl_truncated(tmp_path):
    data = binary_stl(CUBE)[:-20]
    path = write(tmp_path, "cube.stl", data)
    with pytest.raises(MeshtumbleError) as info:
        read_mesh(path)
    assert str(info.value) == (
        f"{path}: not a valid STL: truncated: header announces 12 triangles (684 bytes) but the file has 664"
    )


def test_binary_stl_too_short(tmp_path):
    with pytest.raises(MeshtumbleError, match=r"too short for an STL \(10 bytes\)"):
        read_mesh(write(tmp_path, "x.stl", b"\0" * 10))
    with pytest.raises(MeshtumbleError, match=r"too short for an STL \(0 bytes\)"):
        read_mesh(write(tmp_path, "empty.stl", b""))


def test_binary_stl_empty(tmp_path):
    mesh = read_mesh(write(tmp_path, "none.stl", binary_stl(np.zeros((0, 3, 3)))))
    assert mesh.triangles.shape == (0, 3, 3) and mesh.warnings == ()


def test_write_binary_stl_round_trips_corners_normals_and_header(tmp_path):
    from meshtumble.core.mesh import unit_face_normals
    from meshtumble.readers.stl import write_binary_stl

    normals = unit_face_normals(CUBE_VERTICES, CUBE_FACES)
    path = tmp_path / "w.stl"
    with open(path, "wb") as stream:
        write_binary_stl(stream, CUBE, normals, b"x" * 100)  # a long header is cut at 80 bytes
    data = path.read_bytes()
    assert len(data) == 84 + 50 * 12 and data[:80] == b"x" * 80
    records = np.frombuffer(data, dtype=STL_RECORD, offset=84)
    np.testing.assert_array_equal(records["normal"], normals.astype(np.float32))
    np.testing.assert_array_equal(read_mesh(path).triangles, CUBE.astype(np.float32))
    with open(path, "wb") as stream:
        write_binary_stl(stream, CUBE)  # no normals, no header: zeros and spaces
    data = path.read_bytes()
    assert data[:80] == b" " * 80 and not np.frombuffer(data, dtype=STL_RECORD, offset=84)["normal"].any()
