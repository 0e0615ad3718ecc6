"""Tests of meshtumble.geometry.load: load_part on built-in shapes and mesh files, its refusals, fuzzed files."""

import builtins
import errno
import json
import os
import struct
import tempfile
from pathlib import Path

import numpy as np
import pytest
import trimesh
from cubes import cube_soup
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from meshcompare import assert_same_solid
from partfiles import (
    ascii_stl,
    refusal,
    signed_volume,
    stl_bytes,
    write,
    write_obj,
)

from meshtumble.core import triangles
from meshtumble.errors import MeshtumbleError
from meshtumble.geometry import Part, load, load_objects, load_part, part_from_soup
from meshtumble.shapes import build_t_handle

REPO = Path(__file__).resolve().parents[2]


COMMITTED_STL = REPO / "shapes" / "t_handle.stl"


def test_t_handle_is_one_clean_closed_body():
    part = build_t_handle()
    assert isinstance(part, Part)
    assert (part.name, part.source, part.units) == ("t-handle", "built-in", "mm")
    assert part.bodies == 1 and part.inverted_fixed == 0 and part.degenerate == 0
    assert part.closed and part.warnings == ()
    assert part.vertices.dtype == np.float64 and part.faces.dtype == np.int64
    assert part.triangles.shape == (len(part.faces), 3, 3)
    low, high = part.vertices.min(0), part.vertices.max(0)
    np.testing.assert_allclose(low, [-0.005, -0.005, -0.05], atol=1e-12)
    np.testing.assert_allclose(high, [0.05, 0.005, 0.05], atol=1e-12)


def test_t_handle_moments_within_1e_4_of_the_exact_solid():
    props = triangles.mass_properties(build_t_handle().triangles, density=4510.0)
    exact = np.array([0.2994311, 0.4084842, 0.1155443]) * 1e-4  # kg·m², docs/mass-properties.md §5
    moments = np.diag(props.inertia_centroid)
    assert np.all(np.abs(moments / exact - 1) < 1e-4)
    assert props.volume == pytest.approx(11447.6391e-9, rel=1e-4)
    assert props.centroid[0] == pytest.approx(8.511664e-3, rel=1e-4)


def test_t_handle_dimensions_are_parameters():
    part = build_t_handle(diameter=0.02, stem_length=0.03, bar_length=0.2, segments=64)
    np.testing.assert_allclose(part.vertices.max(0), [0.03, 0.01, 0.1], atol=1e-12)
    assert load_part("T-Handle", segments=64).faces.shape == part.faces.shape


def test_committed_stl_matches_a_fresh_build():
    fresh = build_t_handle()
    committed = load_part(COMMITTED_STL, units="mm")
    # the same solid (manifold3d 4 orders and cuts the triangles unlike 3): the same corners to
    # float32, and the integrals of the committed file equal those of the build rounded as it was
    assert_same_solid(committed.triangles, fresh.triangles.astype(np.float32), atol=1e-9, rtol=1e-6)
    assert COMMITTED_STL.stat().st_size < 2_000_000


def test_binary_stl_round_trip_and_units(tmp_path):
    soup = cube_soup(size=2.0)
    path = write(tmp_path / "cube.stl", soup)
    for unit, metres in [("mm", 1e-3), ("cm", 1e-2), ("m", 1.0), ("in", 0.0254), ("ft", 0.3048)]:
        part = load_part(path, units=unit)
        assert part.units == unit and part.name == "cube" and part.source == str(path)
        np.testing.assert_allclose(np.ptp(part.vertices, axis=0), 2.0 * metres, rtol=1e-12)


def test_unknown_unit_is_refused(tmp_path):
    with pytest.raises(MeshtumbleError, match="unknown length unit"):
        load_part(write(tmp_path / "cube.stl", cube_soup()), units="furlong")


def test_binary_stl_whose_header_begins_with_solid(tmp_path):
    path = write(tmp_path / "cube.stl", cube_soup(), header=b"solid cube".ljust(80, b" "))
    assert len(load_part(path).faces) == 12


def test_ascii_stl(tmp_path):
    path = tmp_path / "cube.stl"
    path.write_text(ascii_stl(cube_soup(size=3.0)))
    part = load_part(path, units="m")
    assert len(part.faces) == 12
    np.testing.assert_allclose(np.ptp(part.vertices, axis=0), 3.0)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_coordinates_are_refused(tmp_path, bad):
    soup = cube_soup()
    soup[3, 1, 2] = bad
    assert "NaN or infinity" in refusal(write(tmp_path / "bad.stl", soup))


def test_non_finite_ascii_coordinates_are_refused(tmp_path):
    path = tmp_path / "bad.stl"
    path.write_text(ascii_stl(cube_soup()).replace("vertex 0.0", "vertex nan", 1))
    assert "NaN or infinity" in refusal(path)


def test_empty_stl_is_refused(tmp_path):
    assert "no triangles" in refusal(write(tmp_path / "empty.stl", np.empty((0, 3, 3))))
    (tmp_path / "zero.stl").write_bytes(b"")
    assert "too short" in refusal(tmp_path / "zero.stl")
    (tmp_path / "hollow.stl").write_text("solid empty\nendsolid empty\n")
    assert "no triangles" in refusal(tmp_path / "hollow.stl")


def test_truncated_stl_is_refused(tmp_path):
    data = stl_bytes(cube_soup())
    (tmp_path / "cut.stl").write_bytes(data[:-7])
    assert "truncated" in refusal(tmp_path / "cut.stl")


def test_garbage_is_refused(tmp_path):
    (tmp_path / "junk.stl").write_bytes(os.urandom(1000))
    assert "not a valid STL" in refusal(tmp_path / "junk.stl")
    (tmp_path / "junk.obj").write_text("this is not a mesh\n")
    refusal(tmp_path / "junk.obj")
    (tmp_path / "junk.ply").write_bytes(b"ply\nformat binary_little_endian 1.0\nelement vertex 99\n")
    refusal(tmp_path / "junk.ply")


def test_malformed_ascii_is_refused(tmp_path):
    path = tmp_path / "bad.stl"
    path.write_text(ascii_stl(cube_soup()).replace("vertex 0.0", "vertex zero", 1))
    assert "malformed ASCII STL" in refusal(path)
    path.write_text("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nendloop\nendfacet\n")
    assert "malformed ASCII STL" in refusal(path)


def test_directory_missing_file_and_unknown_extension_are_refused(tmp_path):
    assert "directory" in refusal(tmp_path)
    assert "no such file" in refusal(tmp_path / "nothing.stl")
    assert "no such file" in refusal("no-such-shape")
    (tmp_path / "part.xyz").write_text("solid x")
    assert "unknown mesh format '.xyz'" in refusal(tmp_path / "part.xyz")


def test_unreadable_file_is_refused(tmp_path, monkeypatch):
    path = write(tmp_path / "locked.stl", cube_soup())
    # root reads a mode-0 file anyway, so opening this one path is also denied the way the
    # kernel denies it to anyone else
    real_open = builtins.open

    def denying_open(file, *args, **kwargs):
        if isinstance(file, (str, os.PathLike)) and Path(file) == path:
            raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), os.fspath(file))
        return real_open(file, *args, **kwargs)

    monkeypatch.setattr(builtins, "open", denying_open)
    path.chmod(0)
    try:
        message = refusal(path)
    finally:
        path.chmod(0o644)
    assert "cannot read: Permission denied" in message


VALID = stl_bytes(np.concatenate([cube_soup(), cube_soup(offset=(2, 0, 0))[:, ::-1]]))


def load_bytes(data: bytes):
    with tempfile.TemporaryDirectory() as directory:
        path = Path(directory) / "fuzz.stl"
        path.write_bytes(data)
        try:
            part = load_part(path, units="m")
        except MeshtumbleError as exc:
            assert str(exc).startswith(f"{path}: ") and "\n" not in str(exc)
            return None
    assert part.closed and len(part.faces) > 0 and np.isfinite(part.vertices).all()
    return part


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.binary(max_size=600))
def test_arbitrary_bytes_give_a_part_or_a_refusal(data):
    load_bytes(data)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    st.lists(st.tuples(st.integers(0, len(VALID) - 1), st.integers(0, 255)), max_size=8),
    st.integers(0, len(VALID) + 40),
    st.booleans(),
)
def test_mutated_stl_gives_a_part_or_a_refusal(edits, length, as_ascii_header):
    data = bytearray(VALID)
    for position, value in edits:
        data[position] = value
    if as_ascii_header:
        data[:5] = b"solid"
    data = bytes(data[:length]) + b"\0" * max(0, length - len(data))
    load_bytes(data)


@settings(max_examples=100, deadline=None)
@given(st.lists(st.integers(0, 2000), max_size=6), st.sampled_from(["nan", "1e999", "x", "-0"]))
def test_mutated_ascii_stl_gives_a_part_or_a_refusal(cuts, word):
    text = ascii_stl(cube_soup())
    for cut in cuts:
        cut = min(cut, len(text))
        text = text[:cut] + word + text[cut:]
    load_bytes(text.encode())


@pytest.mark.parametrize("extension", ["obj", "ply", "off", "glb", "3mf"])
def test_trimesh_formats_round_trip_a_box(tmp_path, extension):
    # networkx and lxml (3MF) are declared dependencies: a missing reader fails here, loudly
    box = trimesh.creation.box(extents=(1.0, 2.0, 3.0))
    path = tmp_path / f"box.{extension}"
    box.export(path)
    part = load_part(path, units="cm")
    assert part.closed and part.bodies == 1 and part.inverted_fixed == 0
    np.testing.assert_allclose(np.sort(np.ptp(part.vertices, axis=0)), [0.01, 0.02, 0.03], rtol=1e-6)
    assert signed_volume(part) == pytest.approx(6e-6, rel=1e-6)


def test_scene_transforms_are_applied(tmp_path):
    scene = trimesh.Scene()
    scene.add_geometry(trimesh.creation.box(), transform=trimesh.transformations.translation_matrix([5, 0, 0]))
    scene.add_geometry(trimesh.creation.box(), node_name="second")
    path = tmp_path / "two.glb"
    scene.export(path)
    part = load_part(path, units="m")
    assert part.bodies == 2
    assert part.vertices[:, 0].max() == pytest.approx(5.5)


def test_gltf_is_in_metres_by_its_specification(tmp_path):
    path = tmp_path / "box.glb"
    trimesh.creation.box(extents=(0.1, 0.2, 0.3)).export(path)
    part = load_part(path)
    assert part.units == "m" and part.units_source == "file"
    assert part.integrals.volume == pytest.approx(0.006, rel=1e-6)  # glTF stores float32
    forced = load_part(path, units="mm")
    assert forced.units_source == "option" and "declares its lengths in m" in " ".join(forced.warnings)


def test_a_draco_compressed_gltf_is_refused_for_what_it_is(tmp_path):
    """Draco-compressed meshes (KHR_draco_mesh_compression) are not decoded: refused, not read as
    empty triangles ("encloses no volume" before)."""
    path = tmp_path / "box.glb"
    trimesh.creation.box().export(path)
    data = bytearray(path.read_bytes())
    length = struct.unpack_from("<I", data, 12)[0]
    document = json.loads(data[20 : 20 + length])
    document["extensionsUsed"] = ["KHR_draco_mesh_compression"]
    text = json.dumps(document).encode()
    text += b" " * (-len(text) % 4)
    rest = data[20 + length :]
    glb = b"glTF" + struct.pack("<II", 2, 20 + len(text) + len(rest)) + struct.pack("<I4s", len(text), b"JSON")
    path.write_bytes(glb + text + rest)
    message = refusal(path)
    assert "compressed (KHR_draco_mesh_compression)" in message and "cannot decode" in message


def test_a_loop_of_symbolic_links_is_called_what_it_is(tmp_path):
    (tmp_path / "a.stl").symlink_to(tmp_path / "b.stl")
    (tmp_path / "b.stl").symlink_to(tmp_path / "a.stl")
    assert "too many levels of symbolic links" in refusal(tmp_path / "a.stl")
    (tmp_path / "gone.stl").symlink_to(tmp_path / "nowhere.stl")
    assert "broken symbolic link" in refusal(tmp_path / "gone.stl")
    assert "no such file (and not a built-in shape" in refusal(tmp_path / "absent.stl")


def test_finite_but_astronomical_coordinates_are_refused_as_too_large(tmp_path):
    path = write_obj(tmp_path / "huge.obj", cube_soup(size=1e300))
    message = refusal(path, units="mm")
    assert "too large for a part" in message and "1e+297 m" in message and "NaN" not in message


def test_a_file_too_big_for_the_memory_is_refused_before_it_is_read(tmp_path, monkeypatch):
    """The estimate (6 bytes per byte of file) is checked against the available memory first:
    with 1 MB available, a 200 kB file is refused and nothing is read."""
    from meshtumble import limits

    path = write(tmp_path / "big.stl", np.repeat(cube_soup(), 400, axis=0))  # 4800 triangles, 240 kB
    monkeypatch.setattr(limits, "available_memory", lambda: 1_000_000)
    monkeypatch.setattr(load, "read_mesh", lambda p: pytest.fail("read before the memory check"))
    message = refusal(path)
    assert "needs about 0.001441 GB, more than 50% of the 0.001 GB available" in message  # 6 × 240084 B


def test_the_default_unit_is_defined_once():
    from meshtumble import geometry, units

    assert geometry.DEFAULT_UNITS is units.DEFAULT_UNITS == "mm"


# ------------------------------------------------------------------------------------------
# load_objects: a scene file's named objects, each checked on its own; part_from_soup


def test_load_objects_gives_each_named_object_checked_with_its_placement(tmp_path):
    soup = np.concatenate([cube_soup(size=1.0), cube_soup(offset=(4, 0, 0), size=2.0)])
    ascii_blocks = (
        ascii_stl(soup[:12]).replace("solid test", "solid small", 1).replace("endsolid test", "endsolid small")
    )
    ascii_blocks += ascii_stl(soup[12:]).replace("solid test", "solid big", 1).replace("endsolid test", "endsolid big")
    path = tmp_path / "two.stl"
    path.write_text(ascii_blocks)
    (small_name, small_at, small), (big_name, big_at, big) = load_objects(path, "cm")
    np.testing.assert_array_equal(big_at, np.eye(4))
    assert (small_name, big_name) == ("small", "big")
    np.testing.assert_array_equal(small_at, np.eye(4))  # STL places nothing
    assert small.integrals.volume == pytest.approx(1e-6) and big.integrals.volume == pytest.approx(8e-6)
    assert small.units == "cm" and small.units_source == "option" and big.name == "big"
    np.testing.assert_allclose(big.vertices.min(axis=0), [0.04, 0, 0])
    whole = load_part(path, "cm")
    assert whole.integrals.volume == pytest.approx(small.integrals.volume + big.integrals.volume)


def test_load_objects_of_a_file_of_one_object(tmp_path):
    path = write(tmp_path / "cube.stl", cube_soup())
    ((name, placement, part),) = load_objects(path)
    assert name == "cube" and part.source == str(path)
    np.testing.assert_array_equal(placement, np.eye(4))
    np.testing.assert_array_equal(part.vertices, load_part(path).vertices)


def test_load_objects_translation_in_metres(tmp_path):
    scene = trimesh.Scene()
    move = np.eye(4)
    move[:3, 3] = [1.5, 0, 0]
    scene.add_geometry(trimesh.creation.box([1, 1, 1]), node_name="moved", geom_name="a", transform=move)
    scene.add_geometry(trimesh.creation.box([1, 1, 1]), node_name="still", geom_name="b")
    path = tmp_path / "two.glb"
    scene.export(path)
    placements = {name: placement for name, placement, _ in load_objects(path)}
    np.testing.assert_allclose(placements["moved"], move, atol=1e-12)  # glTF: metres already
    np.testing.assert_allclose(placements["still"], np.eye(4), atol=1e-12)


def test_load_objects_refuses_an_open_object_naming_it(tmp_path):
    soup = np.concatenate([cube_soup(), cube_soup(offset=(3, 0, 0))[:-1]])
    text = ascii_stl(soup[:12]).replace("test", "closed") + ascii_stl(soup[12:]).replace("test", "open")
    path = tmp_path / "open.stl"
    path.write_text(text)
    with pytest.raises(MeshtumbleError) as info:
        load_objects(path)
    assert str(info.value).startswith(f"{path} (object 'open'): ") and "\n" not in str(info.value)


def test_part_from_soup_is_load_parts_work(tmp_path):
    soup = cube_soup(size=3.0)
    path = write(tmp_path / "cube.stl", soup)
    loaded = load_part(path, "in")
    made = part_from_soup(soup.astype(np.float32), name="cube", source=str(path), units="in", units_source="option")
    np.testing.assert_array_equal(made.vertices, loaded.vertices)
    np.testing.assert_array_equal(made.faces, loaded.faces)
    assert made.integrals.volume == loaded.integrals.volume and made.units == "in"
    with pytest.raises(MeshtumbleError, match=r"^here: contains no triangles$"):
        part_from_soup(np.empty((0, 3, 3)), name="x", source="here", units="mm", units_source="default")
