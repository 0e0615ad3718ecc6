"""Tests of the geometry stage: the T-handle, loading, the checks, writing."""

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

from meshtumble import geometry
from meshtumble.core import triangles
from meshtumble.errors import MeshtumbleError
from meshtumble.geometry import Part, build_t_handle, load, load_part, surface_integrals, write_stl

REPO = Path(__file__).resolve().parents[1]
COMMITTED_STL = REPO / "shapes" / "t_handle.stl"


def t_junction_cube_soup():
    """The unit cube with its top face cut at its edge midpoints: the sides meet it in T-junctions."""
    sides = [t for t in cube_soup() if not np.all(t[:, 2] == 1.0)]
    c = np.array([[0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], dtype=float)
    m = 0.5 * (c + np.roll(c, -1, axis=0))
    top = [
        (c[0], m[0], m[3]),
        (c[1], m[1], m[0]),
        (c[2], m[2], m[1]),
        (c[3], m[3], m[2]),
        (m[0], m[1], m[2]),
        (m[0], m[2], m[3]),
    ]
    return np.concatenate([np.array(sides), np.array(top)])


def stl_bytes(soup, header=b"test" + b" " * 76):
    soup = np.asarray(soup, dtype=np.float32)
    records = np.zeros(len(soup), dtype=geometry.STL_RECORD)
    records["corners"] = soup
    return header + struct.pack("<I", len(soup)) + records.tobytes()


def write(path, soup, **kwargs):
    path.write_bytes(stl_bytes(soup, **kwargs))
    return path


def ascii_stl(soup):
    lines = ["solid test"]
    for t in soup:
        lines += ["facet normal 0 0 0", " outer loop"]
        lines += [f"  vertex {x!r} {y!r} {z!r}" for x, y, z in t.tolist()]
        lines += [" endloop", "endfacet"]
    return "\n".join(lines + ["endsolid test", ""])


def refusal(spec, **kwargs) -> str:
    with pytest.raises(MeshtumbleError) as info:
        load_part(spec, **kwargs)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(f"{spec}: ")
    return message


# --- the T-handle ------------------------------------------------------------------------------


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
    exact = np.array([0.2994311, 0.4084842, 0.1155443]) * 1e-4  # kg·m², physics.md §1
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


# --- good inputs --------------------------------------------------------------------------------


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


def test_write_stl_round_trip_refuses_to_overwrite(tmp_path):
    part = build_t_handle(segments=32)
    path = write_stl(tmp_path / "t.stl", part)
    again = load_part(path, units=part.units)
    np.testing.assert_allclose(again.triangles, part.triangles, atol=1e-9)
    with pytest.raises(MeshtumbleError, match="exists"):
        write_stl(path, part)
    write_stl(path, build_t_handle(segments=16), overwrite=True)
    assert len(load_part(path).faces) < len(part.faces)
    assert [p.name for p in tmp_path.iterdir()] == ["t.stl"]  # no temporary left behind


def test_t_junction_mesh_is_accepted(tmp_path):
    part = load_part(write(tmp_path / "tj.stl", t_junction_cube_soup()), units="m")
    assert part.closed and part.bodies == 1
    assert any("T-junction" in w for w in part.warnings)
    assert signed_volume(part) == pytest.approx(1.0)


def test_inverted_body_is_fixed(tmp_path):
    part = load_part(write(tmp_path / "inv.stl", cube_soup()[:, ::-1]), units="m")
    assert part.inverted_fixed == 1
    assert part.warnings[0] == "reversed the winding of 1 of 1 body"
    assert signed_volume(part) == pytest.approx(1.0)


def test_mixed_winding_bodies_are_fixed_per_body(tmp_path):
    soup = np.concatenate([cube_soup(), cube_soup(offset=(3, 0, 0), size=2)[:, ::-1]])
    part = load_part(write(tmp_path / "two.stl", soup), units="m")
    assert part.bodies == 2 and part.inverted_fixed == 1
    assert "reversed the winding of 1 of 2 bodies" in part.warnings
    assert signed_volume(part) == pytest.approx(9.0)


def test_cavity_of_a_hollow_part_stays_a_void(tmp_path):
    soup = np.concatenate([cube_soup(size=3), cube_soup(offset=(1, 1, 1))[:, ::-1]])
    part = load_part(write(tmp_path / "hollow.stl", soup), units="m")
    assert part.bodies == 2 and part.inverted_fixed == 0
    assert signed_volume(part) == pytest.approx(26.0)
    # the whole file wound inside out: both bodies reversed, still a hollow cube
    inside_out = load_part(write(tmp_path / "hollow_inv.stl", soup[:, ::-1]), units="m")
    assert inside_out.inverted_fixed == 2
    assert signed_volume(inside_out) == pytest.approx(26.0)


def test_degenerate_triangles_are_ignored_and_counted(tmp_path):
    flat = np.array([[[0, 0, 0], [1, 0, 0], [0.5, 0, 0]], [[0, 0, 0], [0, 0, 0], [0, 1, 0]]])
    part = load_part(write(tmp_path / "deg.stl", np.concatenate([cube_soup(), flat])), units="m")
    assert part.degenerate == 2 and len(part.faces) == 12
    assert "ignored 2 zero-area triangles" in part.warnings


def signed_volume(part):
    return triangles.face_integrals(part.vertices, np.zeros(3), faces=part.faces).integrals.volume


# --- refusals -----------------------------------------------------------------------------------


def test_open_mesh_is_refused_saying_how_open(tmp_path):
    path = write(tmp_path / "open.stl", cube_soup()[1:])
    message = refusal(path)
    # the missing triangle of a unit cube (in mm): its 3 edges, one hole as wide as its hypotenuse
    assert "not closed" in message and "3 boundary edges in 1 hole" in message
    assert "the widest spanning 1.41 mm" in message
    part = load_part(path, allow_open=True)
    assert not part.closed and "not closed" in part.warnings[0]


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


def test_zero_volume_is_refused(tmp_path):
    sheet = np.array([[[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 0, 0], [0, 1, 0], [1, 0, 0]]])
    assert "encloses no volume" in refusal(write(tmp_path / "sheet.stl", sheet))


def test_directory_missing_file_and_unknown_extension_are_refused(tmp_path):
    assert "directory" in refusal(tmp_path)
    assert "no such file" in refusal(tmp_path / "nothing.stl")
    assert "no such file" in refusal("no-such-shape")
    (tmp_path / "part.step").write_text("ISO-10303-21;")
    assert "unknown mesh format '.step'" in refusal(tmp_path / "part.step")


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


# --- fuzzing the STL reader ---------------------------------------------------------------------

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


# --- other formats through trimesh -------------------------------------------------------------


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


# --- the integrals handed over by load_part -----------------------------------------------------


@pytest.mark.parametrize(
    "soup, expected_volume",
    [
        (cube_soup(size=2.0), 8.0),
        (cube_soup()[:, ::-1], 1.0),  # all bodies reversed: the integrals are negated
        (np.concatenate([cube_soup(), cube_soup(offset=(3, 0, 0), size=2)[:, ::-1]]), 9.0),  # mixed
        (np.concatenate([cube_soup(size=3), cube_soup(offset=(1, 1, 1))[:, ::-1]]), 26.0),  # cavity
    ],
)
def test_handed_over_integrals_match_a_fresh_computation(tmp_path, soup, expected_volume):

    part = load_part(write(tmp_path / "p.stl", soup), units="m")
    fresh = surface_integrals(part.vertices, part.faces)  # computed afresh from vertices and faces
    assert fresh is not part.integrals
    assert part.integrals.volume == pytest.approx(expected_volume, rel=1e-12)
    for key in ("reference", "first", "second"):
        np.testing.assert_allclose(getattr(part.integrals, key), getattr(fresh, key), rtol=1e-12, atol=1e-12)
    assert part.integrals.area == pytest.approx(fresh.area, rel=1e-13)
    soup_props = triangles.mass_properties(part.triangles, 2700.0)
    from meshtumble.massprops import analyze
    from meshtumble.materials import Material

    props = analyze(part, Material("x", 2700.0, "test")).properties
    np.testing.assert_allclose(
        props.inertia_centroid,
        soup_props.inertia_centroid,
        rtol=0,
        atol=1e-11 * np.abs(soup_props.inertia_centroid).max(),
    )
    np.testing.assert_allclose(props.centroid, soup_props.centroid, rtol=0, atol=1e-12)


# --- what real exporters write (issue 7) ----------------------------------------------------------


def write_obj(path, soup):
    """An OBJ with one vertex per corner (nothing shared), coordinates at float64's full digits."""
    lines = [f"v {x!r} {y!r} {z!r}" for x, y, z in np.asarray(soup, float).reshape(-1, 3).tolist()]
    lines += [f"f {3 * k + 1} {3 * k + 2} {3 * k + 3}" for k in range(len(soup))]
    path.write_text("\n".join(lines) + "\n")
    return path


def noisy_cube_soup(offset=(0.0, 0.0, 0.0)):
    """A 10 mm cube in which every corner at 0 is written as ±1e-16 or 1e-33 in some triangles."""
    soup = cube_soup(size=10.0)
    rng = np.random.default_rng(7)
    noise = rng.choice([0.0, 1e-16, -1e-16, 1e-33], size=soup.shape)
    return np.where(soup == 0.0, noise, soup) + np.asarray(offset)


def test_noise_at_zero_is_welded_and_the_result_does_not_depend_on_position(tmp_path):
    part = load_part(write_obj(tmp_path / "noisy.obj", noisy_cube_soup()), units="mm")
    assert part.closed and part.bodies == 1
    assert any("welded" in w and "--weld-tol" in w for w in part.warnings)
    assert part.integrals.volume == pytest.approx(1e-6, rel=1e-12)  # 10 mm cube, closed form
    far = load_part(write_obj(tmp_path / "far.obj", noisy_cube_soup((1234.5, -987.25, 3e4))), units="mm")
    a = triangles.properties_from_integrals(part.integrals, 1000.0)
    b = triangles.properties_from_integrals(far.integrals, 1000.0)
    assert b.volume == pytest.approx(a.volume, rel=1e-9)
    np.testing.assert_allclose(b.inertia_centroid, a.inertia_centroid, rtol=0, atol=1e-9 * a.inertia_centroid.max())
    # the exact weld alone would have refused it: a tolerance of 0 leaves the cracks open
    assert "not closed" in refusal(tmp_path / "noisy.obj", units="mm", weld_tol=0.0)


def test_a_crack_wider_than_the_tolerance_is_refused_with_its_width(tmp_path):
    """A 10 mm cube cut at z = 5 mm into two open boxes 1 µm apart: two rims, 1 µm between them."""
    bottom_box = cube_soup(size=10.0) * [1, 1, 0.5]
    top_box = cube_soup(size=10.0) * [1, 1, 0.5] + [0, 0, 5.001]
    keep_bottom = ~np.all(bottom_box[:, :, 2] == 5.0, axis=1)  # the lower box without its top
    keep_top = ~np.all(top_box[:, :, 2] == 5.001, axis=1)  # the upper box without its bottom
    path = write_obj(tmp_path / "cracked.obj", np.concatenate([bottom_box[keep_bottom], top_box[keep_top]]))
    message = refusal(path, units="mm")
    assert "not closed: 8 boundary edges in 2 holes or cracks" in message
    assert "the widest spanning 14.1 mm, the nearest rims 0.001 mm apart" in message
    part = load_part(path, units="mm", weld_tol=1e-3)  # 1e-3 of its 17.3 mm diagonal: 0.017 mm
    # the upper rim welded onto the lower one: one box from z = 0 to 10.001 mm
    assert part.closed and part.integrals.volume == pytest.approx(1000.1e-9, rel=1e-9)


def test_inconsistent_winding_is_fixed_and_counted(tmp_path):
    soup = cube_soup(size=10.0)
    soup[[1, 4, 9]] = soup[[1, 4, 9]][:, ::-1]
    part = load_part(write(tmp_path / "mixed.stl", soup), units="mm")
    assert "flipped 3 of 12 faces in 1 surface" in " ".join(part.warnings)
    assert part.integrals.volume == pytest.approx(1e-6, rel=1e-12)


def test_a_two_sided_sheet_encloses_no_volume(tmp_path):
    sheet = np.array([[[0, 0, 0], [10, 0, 0], [10, 10, 0]], [[0, 0, 0], [10, 10, 0], [0, 10, 0]]], float)
    soup = np.concatenate([sheet, sheet[:, ::-1]])
    assert "encloses no volume" in refusal(write(tmp_path / "sheet.stl", soup))


def test_non_manifold_edge_is_accepted_and_warned(tmp_path):
    soup = np.concatenate([cube_soup(size=10.0), cube_soup(offset=(10.0, 10.0, 0.0), size=10.0)])
    part = load_part(write(tmp_path / "touching.stl", soup), units="mm")
    assert part.closed and "1 non-manifold edge " in " ".join(part.warnings)
    assert part.integrals.volume == pytest.approx(2e-6, rel=1e-12)


def test_a_solid_inside_a_solid_wound_alike_overlaps_and_union_merges_it(tmp_path):
    outer, inner = cube_soup(size=10.0), cube_soup(offset=(2, 2, 2), size=6.0)
    path = write(tmp_path / "overlap.stl", np.concatenate([outer, inner]))
    part = load_part(path, units="mm")
    assert "overlapping solids" in " ".join(part.warnings) and "--union" in " ".join(part.warnings)
    assert part.integrals.volume == pytest.approx((1000 + 216) * 1e-9, rel=1e-12)  # counted twice
    united = load_part(path, units="mm", union=True)
    assert united.integrals.volume == pytest.approx(1000e-9, rel=1e-9)
    assert united.bodies == 1 and "united 2 bodies" in " ".join(united.warnings)
    # the same file with the inner cube wound inwards: a cavity, and --union keeps it
    cavity = write(tmp_path / "hollow.stl", np.concatenate([outer, inner[:, ::-1]]))
    assert load_part(cavity, units="mm", union=True).integrals.volume == pytest.approx(784e-9, rel=1e-12)


def test_union_of_crossing_solids_counts_their_common_volume_once(tmp_path):
    a, b = cube_soup(size=10.0), cube_soup(offset=(5, 0, 0), size=10.0)
    path = write(tmp_path / "crossing.stl", np.concatenate([a, b]))
    assert load_part(path, units="mm").integrals.volume == pytest.approx(2000e-9, rel=1e-12)
    assert load_part(path, units="mm", union=True).integrals.volume == pytest.approx(1500e-9, rel=1e-9)


def test_a_part_implausibly_small_in_the_default_unit_is_warned(tmp_path):
    path = write(tmp_path / "sensor.stl", cube_soup(size=0.076))  # a 76 mm sensor written in metres
    part = load_part(path)
    assert part.units_source == "default" and "pass --units m" in " ".join(part.warnings)
    explicit = load_part(path, units="m")
    assert explicit.units_source == "option" and not any("--units" in w for w in explicit.warnings)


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
    from meshtumble import options

    path = write(tmp_path / "big.stl", np.repeat(cube_soup(), 400, axis=0))  # 4800 triangles, 240 kB
    monkeypatch.setattr(options, "available_memory", lambda: 1_000_000)
    monkeypatch.setattr(load, "read_mesh", lambda p: pytest.fail("read before the memory check"))
    message = refusal(path)
    assert "needs about 0.001441 GB, more than 50% of the 0.001 GB available" in message  # 6 × 240084 B


def test_solids_touching_at_a_vertex_are_not_silently_one_body(tmp_path):
    """A 4 mm cube in the corner of a 10 mm cube, sharing that corner vertex: the weld makes them
    one body (χ = V − F/2 = 3, which no closed manifold has), so their overlap cannot be judged:
    the volume counted (1064 mm³) comes with a warning saying so, never silently."""
    soup = np.concatenate([cube_soup(size=10.0), cube_soup(size=4.0)])
    part = load_part(write(tmp_path / "corner.stl", soup), units="mm")
    assert part.integrals.volume == pytest.approx(1064e-9, rel=1e-12)
    assert any("solids touch at an edge or a vertex" in w for w in part.warnings)
    # a lone cube, a torus-like genus, a hollow part: no such warning
    assert not any("touch" in w for w in load_part(write(tmp_path / "c.stl", cube_soup()), units="mm").warnings)


def test_an_inside_out_copy_beside_a_body_is_reversed_not_called_empty(tmp_path):
    """Two disjoint equal cubes, the second inside out: together they sum to zero volume, but each
    encloses 1000 mm³; the second is reversed (2000 mm³), not refused as 'encloses no volume'."""
    soup = np.concatenate([cube_soup(size=10.0), cube_soup(offset=(20, 0, 0), size=10.0)[:, ::-1]])
    part = load_part(write(tmp_path / "pair.stl", soup), units="mm")
    assert part.integrals.volume == pytest.approx(2000e-9, rel=1e-12)
    assert "reversed the winding of 1 of 2 bodies" in part.warnings


def test_a_triangle_written_twice_is_ignored_not_called_a_hole(tmp_path):
    """A 10 mm cube with one triangle repeated (same corners, same way round): the copy is
    dropped with a warning and the cube is 1000 mm³; a triangle repeated the other way round
    cancels itself and needs nothing."""
    soup = cube_soup(size=10.0)
    part = load_part(write(tmp_path / "twice.stl", np.concatenate([soup, soup[3:4]])), units="mm")
    assert part.integrals.volume == pytest.approx(1000e-9, rel=1e-12)
    assert "ignored 1 repeated triangle (the same corners, the same way round, as another)" in part.warnings
    assert not any("zero-area" in w for w in part.warnings)
    rolled = np.concatenate([soup, soup[3:4][:, [1, 2, 0]]])  # the same triangle from another corner
    assert load_part(write(tmp_path / "rolled.stl", rolled), units="mm").integrals.volume == pytest.approx(
        1e-6, rel=1e-12
    )
