"""Tests of meshtumble.readers: the registry (suffix -> reader) and read_mesh on real files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from meshfiles import CUBE, DATA, binary_stl, volume, write

from meshtumble.errors import MeshtumbleError
from meshtumble.readers import READERS, MeshData, Reader, read_mesh

# ------------------------------------------------------------------------------------------
# registry


def test_registry_knows_the_formats():
    for suffix in (".stl", ".obj", ".3mf", ".glb", ".gltf", ".ply", ".off"):
        assert suffix in READERS


def test_unknown_suffix_lists_the_known_ones(tmp_path):
    path = write(tmp_path, "part.xyz", b"1 2 3\n")
    with pytest.raises(MeshtumbleError) as info:
        read_mesh(path)
    message = str(info.value)
    assert message.startswith(f"{path}: unknown mesh format '.xyz'")
    assert ".stl" in message and ".obj" in message and "\n" not in message


def test_missing_file_and_directory(tmp_path):
    with pytest.raises(MeshtumbleError, match="no such file"):
        read_mesh(tmp_path / "absent.stl")
    (tmp_path / "folder.stl").mkdir()
    with pytest.raises(MeshtumbleError, match="is a directory"):
        read_mesh(tmp_path / "folder.stl")


def test_suffix_is_case_insensitive(tmp_path):
    path = write(tmp_path, "PART.STL", binary_stl(CUBE))
    mesh = read_mesh(path)
    assert mesh.triangles.shape == (12, 3, 3)


def test_register_a_reader(tmp_path):
    def reader(path: Path) -> MeshData:
        return MeshData(np.zeros((1, 3, 3)), "mm")

    entry = Reader(reader)
    try:
        READERS.register("XYZ", entry)
        READERS.register(".Abc", entry)
        assert READERS[".xyz"] is entry and READERS[".ABC"] is entry and READERS["abc"] is entry
        assert read_mesh(write(tmp_path, "p.ABC", b"")).unit == "mm"
        with pytest.raises(ValueError, match="registered already"):
            READERS.register(".xyz", entry)
    finally:
        READERS.unregister(".xyz")
        READERS.unregister(".abc")
    assert ".xyz" not in READERS and ".abc" not in READERS


def test_a_registered_format_is_read_by_load_part_with_no_other_change(tmp_path):
    """The package docstring's example: a format added with READERS.register alone reaches load_part,
    with its declared unit and its named bodies."""
    from meshtumble.geometry import load_part

    def read_tri(path):  # one corner "x y z" per line, three lines a triangle, in metres
        corners = np.loadtxt(path, dtype=np.float64).reshape(-1, 3, 3)
        body = np.repeat([0, 1], 12)
        return MeshData(corners, unit="m", body_names=("near", "far"), body_of_triangle=body)

    soup = np.concatenate([CUBE, CUBE + [3.0, 0.0, 0.0]]) * 0.01  # two 10 mm cubes
    path = tmp_path / "two.tri"
    np.savetxt(path, soup.reshape(-1, 3))
    try:
        READERS.register(".tri", Reader(read_tri))
        part = load_part(path)
    finally:
        READERS.unregister(".tri")
    assert (part.units, part.units_source, part.bodies) == ("m", "file", 2)
    assert part.integrals.volume == pytest.approx(2e-6, rel=1e-12)
    with pytest.raises(MeshtumbleError, match=r"unknown mesh format '\.tri'"):
        read_mesh(path)  # unregistered again


# ------------------------------------------------------------------------------------------
# real files (tests/data/readers/SOURCES.tsv); expected counts and volumes are trimesh's


@pytest.mark.parametrize(
    "name, triangles, expected_volume, unit, bodies, dtype",
    [
        ("unit_cube.STL", 12, 1.0, None, (), np.float32),
        ("multibody.stl", 32, 0.003697747280473593, None, ("bodyB", "bodyA"), np.float64),
        ("HalfDonut.stl", 288, 2.3431489967633614, None, (), np.float32),  # trimesh fails on it
        ("Moon_Chinese.stl", 116, 0.888722627460825, None, (), np.float64),
        ("negative_indices.obj", 12, 8.0, None, (), np.float64),
        ("cube.glb", 12, 7.9999999205274825, "m", (), np.float64),
        ("featuretype.3MF", 2208, 11.63602947586413, "in", (), np.float64),
        (
            "pyramids.3mf",
            3276,
            195037.70388861024,
            "mm",
            # each build item by its partnumber (unique), not its object's name (three items of one object)
            ("Pyramid", "Pyramid_1", "Pyramid_2", "Pyramid_labeled_1", "Pyramid_labeled_2", "Pyramid_labeled_3")
            + ("Composed Part", "Composed Part_1", "Composed Part_2"),
            np.float64,
        ),
    ],
)
def test_real_files(name, triangles, expected_volume, unit, bodies, dtype):
    mesh = read_mesh(DATA / name)
    assert mesh.triangles.shape == (triangles, 3, 3) and mesh.triangles.dtype == dtype
    assert volume(mesh.triangles) == pytest.approx(expected_volume, rel=1e-9)
    assert mesh.unit == unit and mesh.body_names == bodies
    if name == "HalfDonut.stl":
        assert mesh.warnings == ("ignored 1 byte after the last of the 288 triangles",)


def test_real_files_agree_with_trimesh():
    import trimesh

    for name in ("multibody.stl", "Moon_Chinese.stl", "negative_indices.obj", "featuretype.3MF"):
        mine = read_mesh(DATA / name).triangles
        theirs = trimesh.load(str(DATA / name), process=False, force="mesh")
        assert len(mine) == len(theirs.faces)
        assert volume(mine) == pytest.approx(volume(theirs.triangles), rel=1e-9)
