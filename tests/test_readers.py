"""Tests of meshtumble.readers: the registry and each format's reader (bytes built in the test)."""

from __future__ import annotations

import json
import logging
import struct
import time
import tracemalloc
import warnings
import zipfile
from pathlib import Path
from unittest import mock

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from meshtumble import readers
from meshtumble.errors import MeshtumbleError
from meshtumble.readers import READERS, STL_RECORD, MeshData, read_mesh, register

DATA = Path(__file__).resolve().parent / "data" / "readers"

# the unit cube [0, 1]³, counter-clockwise seen from outside
CUBE_VERTICES = np.array(
    [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], float
)
CUBE_FACES = np.array(
    [
        [0, 2, 1],
        [0, 3, 2],
        [4, 5, 6],
        [4, 6, 7],
        [0, 1, 5],
        [0, 5, 4],
        [2, 3, 7],
        [2, 7, 6],
        [1, 2, 6],
        [1, 6, 5],
        [3, 0, 4],
        [3, 4, 7],
    ]
)
CUBE = CUBE_VERTICES[CUBE_FACES]


def volume(triangles: np.ndarray) -> float:
    """Signed volume enclosed by a triangle soup (n, 3, 3)."""
    t = np.asarray(triangles, dtype=np.float64)
    return float(np.einsum("ij,ij->i", t[:, 0], np.cross(t[:, 1], t[:, 2])).sum() / 6.0)


def binary_stl(
    triangles: np.ndarray, count: int | None = None, header: bytes = b"meshtumble test", trailing: bytes = b""
) -> bytes:
    records = np.zeros(len(triangles), dtype=STL_RECORD)
    records["corners"] = triangles
    n = len(triangles) if count is None else count
    return header.ljust(80, b" ")[:80] + struct.pack("<I", n) + records.tobytes() + trailing


def ascii_stl(
    blocks: list[tuple[str, np.ndarray]],
    fmt: str = "{:.17g}",
    newline: str = "\n",
    indent: str = "  ",
    endsolid: bool = True,
) -> bytes:
    lines = []
    for name, triangles in blocks:
        lines.append(f"solid {name}".rstrip())
        for t in triangles:
            lines.append(f"{indent}facet normal 0 0 1")
            lines.append(f"{indent * 2}outer loop")
            for v in t:
                lines.append(f"{indent * 3}vertex " + " ".join(fmt.format(c) for c in v))
            lines.append(f"{indent * 2}endloop")
            lines.append(f"{indent}endfacet")
        if endsolid:
            lines.append(f"endsolid {name}".rstrip())
    return (newline.join(lines) + newline).encode()


def write(tmp_path: Path, name: str, data: bytes) -> Path:
    path = tmp_path / name
    path.write_bytes(data)
    return path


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

    saved = dict(READERS)
    try:
        register(["XYZ", ".Abc"], reader)
        assert READERS[".xyz"] is reader and READERS[".abc"] is reader
        assert read_mesh(write(tmp_path, "p.ABC", b"")).unit == "mm"
    finally:
        READERS.clear()
        READERS.update(saved)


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


# ------------------------------------------------------------------------------------------
# ASCII STL


def test_ascii_stl_keeps_float64_digits(tmp_path):
    soup = CUBE.copy()
    soup[0, 0] = [1.00000001, -2.5e-12, 123456.789012345]
    mesh = read_mesh(write(tmp_path, "cube.stl", ascii_stl([("cube", soup)])))
    assert mesh.triangles.dtype == np.float64 and mesh.triangles.flags.c_contiguous
    np.testing.assert_array_equal(mesh.triangles, soup)  # exact: every digit kept
    assert mesh.triangles[0, 0, 0] == 1.00000001 and float(np.float32(1.00000001)) != 1.00000001
    assert mesh.body_names == () and mesh.body_of_triangle is None and mesh.unit is None


def test_ascii_stl_numbers_are_correctly_rounded(tmp_path):
    # the fast path (Clinger) and the strtod fallback must both give Python's float()
    rng = np.random.default_rng(7)
    values = rng.standard_normal(36 * 9) * 10.0 ** rng.integers(-30, 30, 36 * 9)
    formats = ["{:.17g}", "{:.6e}", "{:.9E}", "{:+.3f}", "{:.15g}", "{:g}"]
    texts = [formats[i % len(formats)].format(v) for i, v in enumerate(values)]
    texts[:6] = ["-0.0", ".5", "5.", "1e5", "-7E-03", "123456789012345678"]
    soup = np.array([float(t) for t in texts]).reshape(-1, 3, 3)
    lines = ["solid x"]
    for t in range(len(soup)):
        lines += ["facet normal 0 0 0", "outer loop"]
        lines += ["vertex " + " ".join(texts[9 * t + 3 * v : 9 * t + 3 * v + 3]) for v in range(3)]
        lines += ["endloop", "endfacet"]
    mesh = read_mesh(write(tmp_path, "n.stl", "\n".join(lines).encode()))
    np.testing.assert_array_equal(mesh.triangles, soup + 0.0)


@pytest.mark.parametrize("piece", [1 << 20, 100, 1])
def test_ascii_stl_several_solids_are_named_bodies(tmp_path, piece):
    data = ascii_stl([("Part One", CUBE), ("second", CUBE[:4] + 5.0), ("third", CUBE + 9.0)])
    data = data.replace(b"endsolid second\n", b"")  # endsolid is optional
    with mock.patch.object(readers, "_PIECE", piece):
        mesh = read_mesh(write(tmp_path, "two.stl", data))
    assert mesh.body_names == ("Part One", "second", "third")
    np.testing.assert_array_equal(mesh.body_of_triangle, [0] * 12 + [1] * 4 + [2] * 12)
    np.testing.assert_array_equal(mesh.triangles, np.concatenate([CUBE, CUBE[:4] + 5.0, CUBE + 9.0]))


@pytest.mark.parametrize("piece", [1 << 20, 100])
def test_ascii_stl_errors_are_the_same_in_pieces(tmp_path, piece):
    data = ascii_stl([("a", CUBE), ("b", CUBE)]).replace(b"vertex 0 1 1", b"vertex 0 1 one")
    with mock.patch.object(readers, "_PIECE", piece):
        message = _malformed(tmp_path, data)
    line = data.split(b"one")[0].count(b"\n") + 1
    assert f"at line {line}: 'one' is not a number (for vertex" in message
    facets_outside = ascii_stl([("a", CUBE)]) + ascii_stl([("", CUBE)]).split(b"\n", 1)[1]
    with mock.patch.object(readers, "_PIECE", piece):
        assert "facet outside a 'solid'" in _malformed(tmp_path, facets_outside)


def test_ascii_stl_crlf_tabs_upper_case_and_no_endsolid(tmp_path):
    plain = read_mesh(write(tmp_path, "a.stl", ascii_stl([("cube", CUBE)]))).triangles
    data = ascii_stl([("CUBE", CUBE)], newline="\r\n", indent="\t", endsolid=False).upper()
    mesh = read_mesh(write(tmp_path, "b.stl", data))
    np.testing.assert_array_equal(mesh.triangles, plain)
    data = ascii_stl([("c", CUBE)], newline="\r", indent=" \t ")
    np.testing.assert_array_equal(read_mesh(write(tmp_path, "c.stl", data)).triangles, plain)


def test_ascii_stl_without_solid_line_and_all_on_one_line(tmp_path):
    data = ascii_stl([("cube", CUBE)]).decode()
    body = data.split("\n", 1)[1].rsplit("endsolid", 1)[0]
    plain = read_mesh(write(tmp_path, "a.stl", data.encode())).triangles
    np.testing.assert_array_equal(read_mesh(write(tmp_path, "b.stl", body.encode())).triangles, plain)
    one_line = " ".join(data.split())
    np.testing.assert_array_equal(read_mesh(write(tmp_path, "c.stl", one_line.encode())).triangles, plain)


def test_ascii_stl_and_obj_with_a_byte_order_mark(tmp_path):
    stl = b"\xef\xbb\xbf" + ascii_stl([("cube", CUBE)])
    np.testing.assert_array_equal(read_mesh(write(tmp_path, "bom.stl", stl)).triangles, CUBE)
    obj = "\ufeff" + OBJ_CUBE + "\n" + "\n".join(f"f {a + 1} {b + 1} {c + 1}" for a, b, c in CUBE_FACES)
    np.testing.assert_array_equal(read_mesh(write(tmp_path, "bom.obj", obj.encode())).triangles, CUBE)


def test_ascii_stl_empty_solid(tmp_path):
    mesh = read_mesh(write(tmp_path, "e.stl", b"solid empty\nendsolid empty\n"))
    assert mesh.triangles.shape == (0, 3, 3)


def test_ascii_stl_normals_are_not_parsed(tmp_path):
    data = ascii_stl([("cube", CUBE)]).replace(b"normal 0 0 1", b"normal -1.#IND00e+000 1.#QNAN 0")
    np.testing.assert_array_equal(read_mesh(write(tmp_path, "n.stl", data)).triangles, CUBE)


def _malformed(tmp_path, data: bytes) -> str:
    path = write(tmp_path, "bad.stl", data)
    with pytest.raises(MeshtumbleError) as info:
        read_mesh(path)
    message = str(info.value)
    assert message.startswith(f"{path}: ") and "\n" not in message
    return message


def test_ascii_stl_four_vertices(tmp_path):
    lines = ascii_stl([("cube", CUBE[:2])]).decode().splitlines()
    lines.insert(6, "      vertex 9 9 9")  # the first facet (line 2) gets a 4th vertex
    message = _malformed(tmp_path, "\n".join(lines).encode())
    assert "facet with 4 vertices at line 2" in message


def test_ascii_stl_not_a_number(tmp_path):
    data = ascii_stl([("cube", CUBE)]).replace(b"vertex 1 0 0", b"vertex 1 zero 0", 1)
    message = _malformed(tmp_path, data)
    line = data.split(b"zero")[0].count(b"\n") + 1
    assert f"at line {line}: 'zero' is not a number (for vertex" in message


@pytest.mark.parametrize("token", ["1-2", "1_000", "0x1p3", "1e", "1.2.3", "--1", "1,5", "nan(1)"])
def test_ascii_stl_number_glued_to_garbage(tmp_path, token):
    data = ascii_stl([("cube", CUBE)]).replace(b"vertex 1 0 0", f"vertex {token} 0 0".encode(), 1)
    assert f"{token!r} is not a number" in _malformed(tmp_path, data)


def test_ascii_stl_nan_and_inf_are_numbers(tmp_path):
    data = ascii_stl([("cube", CUBE)]).replace(b"vertex 1 0 0", b"vertex NaN -inf +Infinity", 1)
    mesh = read_mesh(write(tmp_path, "n.stl", data))
    assert np.isnan(mesh.triangles).sum() == 1 and np.isinf(mesh.triangles).sum() == 2


@pytest.mark.parametrize(
    "edit, expected",
    [
        ((b"endloop", b"endlop"), "expected 'endloop' after the third vertex, found 'endlop'"),
        ((b"outer loop", b"outer"), "expected 'loop' after 'outer'"),
        ((b"facet normal 0 0 1", b"facet normal 0 0"), "expected 'outer' after the facet normal, found 'loop'"),
        ((b"vertex 1 0 0", b"vertex 1 0 endloop"), "line 6: 'endloop' is not a number (for vertex 3's z)"),
        ((b"endfacet\nendsolid", b"endfacet\nendsolid cube\nendsolid"), "'endsolid' without a 'solid'"),
    ],
)
def test_ascii_stl_malformed(tmp_path, edit, expected):
    data = ascii_stl([("cube", CUBE)], indent="")
    assert edit[0] in data
    assert expected in _malformed(tmp_path, data.replace(edit[0], edit[1], 1))


def test_ascii_stl_truncated_inside_a_facet(tmp_path):
    data = ascii_stl([("cube", CUBE)])
    assert "file ends inside a facet" in _malformed(tmp_path, data[: len(data) // 2].rsplit(b"\n", 2)[0])


def test_ascii_stl_with_a_binary_byte(tmp_path):
    data = ascii_stl([("cube", CUBE)]).replace(b"endloop", b"end\0loop", 1)
    assert "binary byte 0x00 at line 7" in _malformed(tmp_path, data)


def test_text_that_is_not_an_stl(tmp_path):
    message = _malformed(tmp_path, b"hello world, this is some text\n" * 10)
    assert message.endswith("not an STL: text without 'solid' or 'facet' keywords")


# ---- hypothesis: random dialects give the same triangles; garbage gives MeshtumbleError

_KEYWORDS = ["solid", "facet", "normal", "outer", "loop", "vertex", "endloop", "endfacet", "endsolid"]


@st.composite
def dialects(draw):
    n = draw(st.integers(0, 4))
    soup = draw(st.lists(st.floats(-1e6, 1e6, allow_nan=False), min_size=9 * n, max_size=9 * n))
    soup = np.array(soup, dtype=np.float64).reshape(n, 3, 3)
    spaces = st.text(alphabet=" \t", min_size=1, max_size=3)
    newline = draw(st.sampled_from(["\n", "\r\n", "\r"]))
    fmt = draw(st.sampled_from(["{!r}", "{:.17e}", "{:.17E}"]))
    words = []

    def kw(word):
        return "".join(c.upper() if draw(st.booleans()) else c for c in word)

    def line(*parts):
        words.append(draw(spaces) * draw(st.booleans()) + draw(spaces).join(parts) + draw(spaces) * draw(st.booleans()))

    line(kw("solid"), "part")
    for t in soup:
        line(kw("facet"), kw("normal"), "0", "0", "1")
        line(kw("outer"), kw("loop"))
        for v in t:
            line(kw("vertex"), *[fmt.format(float(c)) for c in v])
        line(kw("endloop"))
        line(kw("endfacet"))
    if draw(st.booleans()):
        line(kw("endsolid"), "part")
    blank_lines = draw(st.integers(0, 2))
    return (newline * blank_lines + newline.join(words) + newline * draw(st.integers(0, 2))).encode(), soup


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(dialects())
def test_hypothesis_ascii_dialects_give_the_same_triangles(tmp_path, case):
    data, soup = case
    mesh = read_mesh(write(tmp_path, "h.stl", data))
    np.testing.assert_array_equal(mesh.triangles, soup + 0.0)
    careful = readers._parse_ascii_stl_careful(Path("h.stl"), data)
    np.testing.assert_array_equal(careful.triangles, mesh.triangles)
    with mock.patch.object(readers, "_PIECE", 50):  # many pieces, as in a big file
        np.testing.assert_array_equal(readers._parse_ascii_stl(Path("h.stl"), data).triangles, mesh.triangles)


@st.composite
def garbage(draw):
    good = ascii_stl([("cube", CUBE[:2])], fmt="{:g}")
    tokens = st.one_of(
        st.sampled_from(_KEYWORDS + [k.upper() for k in _KEYWORDS]),
        st.sampled_from(["1", "-2.5", "1e5", "nan", "inf", "+3", ".", "-", "e", "1-2", "0x10", "1.2.3"]),
        st.text(min_size=1, max_size=6),
        st.sampled_from(["\n", "\r\n", "\t", " ", "\0", "\x7f"]),
    )
    kind = draw(st.integers(0, 2))
    if kind == 0:  # a good file with edits
        data = bytearray(good)
        for _ in range(draw(st.integers(1, 4))):
            at = draw(st.integers(0, len(data)))
            cut = draw(st.integers(0, 8))
            data[at : at + cut] = draw(tokens).encode("utf-8", "surrogatepass")
        return bytes(data)
    if kind == 1:  # a stream of tokens
        return b"solid " + " ".join(draw(st.lists(tokens, max_size=60))).encode("utf-8", "surrogatepass")
    return draw(st.binary(max_size=400))


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(garbage())
def test_hypothesis_garbage_raises_only_meshtumble_error(tmp_path, data):
    path = write(tmp_path, "g.stl", data)
    try:
        mesh = read_mesh(path)
    except MeshtumbleError as exc:
        assert "\n" not in str(exc) and str(exc).startswith(f"{path}: ")
        return
    assert mesh.triangles.ndim == 3 and mesh.triangles.shape[1:] == (3, 3)
    assert mesh.triangles.flags.c_contiguous
    if mesh.triangles.dtype == np.float64:  # ASCII: the careful parser agrees with the fast one
        careful = readers._parse_ascii_stl_careful(path, data)
        np.testing.assert_array_equal(careful.triangles, mesh.triangles)
        assert careful.body_names == mesh.body_names
        with mock.patch.object(readers, "_PIECE", 60):  # cut into many pieces: the same
            pieces = readers._parse_ascii_stl(path, data)
        np.testing.assert_array_equal(pieces.triangles, mesh.triangles)
        assert pieces.body_names == mesh.body_names


# ------------------------------------------------------------------------------------------
# OBJ

OBJ_CUBE = "\n".join(f"v {x:g} {y:g} {z:g}" for x, y, z in CUBE_VERTICES)


def test_obj_negative_indices_match_positive_ones(tmp_path):
    positive = OBJ_CUBE + "\n" + "\n".join(f"f {a + 1} {b + 1} {c + 1}" for a, b, c in CUBE_FACES)
    # negative: relative to the vertices read so far; more vertices follow (trimesh gets this wrong)
    negative = OBJ_CUBE + "\n" + "\n".join(f"f {a - 8} {b - 8} {c - 8}" for a, b, c in CUBE_FACES)
    negative += "\nv 9 9 9\nv 8 8 8\n"
    a = read_mesh(write(tmp_path, "p.obj", positive.encode()))
    b = read_mesh(write(tmp_path, "n.obj", negative.encode()))
    np.testing.assert_array_equal(a.triangles, CUBE)
    np.testing.assert_array_equal(b.triangles, a.triangles)
    assert a.triangles.dtype == np.float64 and a.unit is None


def test_obj_relative_indices_between_vertex_blocks(tmp_path):
    text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 0 0 5\nv 5 0 5\nv 0 5 5\nf -3 -2 -1\nf 1 -2 -1\n"
    mesh = read_mesh(write(tmp_path, "r.obj", text.encode()))
    np.testing.assert_array_equal(
        mesh.triangles,
        [
            [[0, 0, 0], [1, 0, 0], [0, 1, 0]],
            [[0, 0, 5], [5, 0, 5], [0, 5, 5]],
            [[0, 0, 0], [5, 0, 5], [0, 5, 5]],
        ],
    )


def test_obj_corner_forms_polygons_and_bodies(tmp_path):
    text = (
        "\n".join(
            [
                "# a quad and a pentagon, in two objects",
                "mtllib x.mtl",
                "v 0 0 0",
                "v 1 0 0",
                "v 1 1 0",
                "v 0 1 0",
                "v 0.5 1.5 0 1.0",
                "vt 0 0",
                "vn 0 0 1",
                "o first",
                "usemtl a",
                "s off",
                "f 1/1/1 2/1/1 3/1/1 4/1/1",
                "g second part",
                "f 1//1 2//1 3//1 5//1 4//1",
                "o first",
                "f 1/1 2/1 3/1",
            ]
        )
        + "\r\n"
    )
    mesh = read_mesh(write(tmp_path, "q.obj", text.encode()))
    v = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 1.5, 0]], float)
    expected = v[[[0, 1, 2], [0, 2, 3], [0, 1, 2], [0, 2, 4], [0, 4, 3], [0, 1, 2]]]
    np.testing.assert_array_equal(mesh.triangles, expected)
    assert mesh.body_names == ("first", "second part")
    np.testing.assert_array_equal(mesh.body_of_triangle, [0, 0, 1, 1, 1, 0])


def test_obj_line_continuation_and_short_faces(tmp_path):
    text = "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nv 0 0 1\r\nf 1 3 \\\r\n 2\r\nf 1 2\r\nf 1// 2// 4//\r\n"
    mesh = read_mesh(write(tmp_path, "c.obj", text.encode()))
    np.testing.assert_array_equal(mesh.triangles, CUBE_VERTICES[[[0, 3, 1], [0, 1, 4]]])
    assert mesh.warnings == ("ignored 1 face of fewer than 3 corners",)


def test_obj_keeps_float64_digits_and_vertex_colours(tmp_path):
    text = "v 1.00000001 0 0 0.5 0.5 0.5\nv 0 1 0 1 1 1\nv 0 0 1 0 0 0\nf 1 2 3\n"
    mesh = read_mesh(write(tmp_path, "c.obj", text.encode()))
    assert mesh.triangles[0, 0, 0] == 1.00000001


@pytest.mark.parametrize(
    "text, expected",
    [
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "line 4: vertex index 4 out of range"),
        ("v 0 0 0\nv 1 0 0\nf -3 -2 -1\nv 0 1 0\n", "line 3: vertex index -3 out of range (2 vertices"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "line 4: vertex index 0 out of range"),
        ("v 0 0 0\nv 1 x 0\nv 0 1 0\nf 1 2 3\n", "line 2: 'x' is not a number"),
        ("v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n", "line 2: a vertex with 2 coordinates"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 a 3\n", "line 4: face corner 'a' is not a vertex index"),
    ],
)
def test_obj_malformed(tmp_path, text, expected):
    path = write(tmp_path, "bad.obj", text.encode())
    with pytest.raises(MeshtumbleError) as info:
        read_mesh(path)
    assert str(info.value).startswith(f"{path}: malformed OBJ at ")
    assert expected in str(info.value)


# ------------------------------------------------------------------------------------------
# 3MF

NS = "http://schemas.microsoft.com/3dmanufacturing/core/2015/02"
RELS = (
    '<?xml version="1.0" encoding="UTF-8"?><Relationships xmlns="http://schemas.openxmlformats.org/'
    'package/2006/relationships"><Relationship Target="/3D/3dmodel.model" Id="rel0" '
    'Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/></Relationships>'
)


def mesh_xml(vertices, faces) -> str:
    v = "".join(f'<vertex x="{float(x)!r}" y="{float(y)!r}" z="{float(z)!r}"/>' for x, y, z in vertices)
    t = "".join(f'<triangle v1="{a}" v2="{b}" v3="{c}"/>' for a, b, c in faces)
    return f"<mesh><vertices>{v}</vertices><triangles>{t}</triangles></mesh>"


def three_mf(tmp_path, model: str, name="part.3mf") -> Path:
    path = tmp_path / name
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as archive:
        archive.writestr("[Content_Types].xml", '<?xml version="1.0"?><Types/>')
        archive.writestr("_rels/.rels", RELS)
        archive.writestr("3D/3dmodel.model", model)
    return path


def test_3mf_unit_transforms_and_names(tmp_path):
    cube = mesh_xml(CUBE_VERTICES, CUBE_FACES)
    # item 1: the cube (object 1) through a component (object 2) translated by (10, 0, 0),
    # the item scaled by 2; item 2: the cube, rotated 90° about z then moved up by 5
    model = (
        f'<?xml version="1.0" encoding="UTF-8"?><model unit="inch" xml:lang="en-US" xmlns="{NS}">'
        f'<resources><object id="1" name="cube" type="model">{cube}</object>'
        '<object id="2" name="assembly" type="model"><components>'
        '<component objectid="1" transform="1 0 0 0 1 0 0 0 1 10 0 0"/></components></object>'
        '<object id="3" type="support">' + mesh_xml(CUBE_VERTICES, CUBE_FACES) + "</object>"
        "</resources><build>"
        '<item objectid="2" transform="2 0 0 0 2 0 0 0 2 0 0 0"/>'
        '<item objectid="1" transform="0 1 0 -1 0 0 0 0 1 0 0 5"/>'
        '<item objectid="3"/>'
        "</build></model>"
    )
    mesh = read_mesh(three_mf(tmp_path, model))
    assert mesh.unit == "in"
    assert mesh.body_names == ("assembly", "cube")
    first = mesh.triangles[mesh.body_of_triangle == 0]
    second = mesh.triangles[mesh.body_of_triangle == 1]
    np.testing.assert_allclose(first, (CUBE + [10, 0, 0]) * 2)
    assert volume(first) == pytest.approx(8.0)
    rotated = CUBE @ np.array([[0, 1, 0], [-1, 0, 0], [0, 0, 1]]) + [0, 0, 5]  # row vectors
    np.testing.assert_allclose(second, rotated)
    np.testing.assert_allclose(second[0, 0], [0, 0, 5])
    np.testing.assert_allclose(second[0, 1], [-1, 1, 5])  # (1, 1, 0) -> (-1, 1, 0) + 5 z
    assert volume(second) == pytest.approx(1.0)
    assert mesh.warnings == ("ignored 1 build item of type 'support' (not part of the solid)",)


@pytest.mark.parametrize(
    "unit, key",
    [(None, "mm"), ("micron", "um"), ("centimeter", "cm"), ("foot", "ft"), ("meter", "m"), ("millimeter", "mm")],
)
def test_3mf_units(tmp_path, unit, key):
    attribute = f' unit="{unit}"' if unit else ""
    model = (
        f'<model{attribute} xmlns="{NS}"><resources><object id="1" type="model">'
        f"{mesh_xml(CUBE_VERTICES, CUBE_FACES)}</object></resources>"
        '<build><item objectid="1"/></build></model>'
    )
    mesh = read_mesh(three_mf(tmp_path, model))
    assert mesh.unit == key and volume(mesh.triangles) == pytest.approx(1.0)
    assert mesh.body_names == ()


def test_3mf_mirror_keeps_the_solid_outward(tmp_path):
    model = (
        f'<model xmlns="{NS}"><resources><object id="1" type="model">'
        f"{mesh_xml(CUBE_VERTICES, CUBE_FACES)}</object></resources>"
        '<build><item objectid="1" transform="-1 0 0 0 1 0 0 0 1 0 0 0"/></build></model>'
    )
    assert volume(read_mesh(three_mf(tmp_path, model)).triangles) == pytest.approx(1.0)


@pytest.mark.parametrize(
    "model, expected",
    [
        (f'<model unit="furlong" xmlns="{NS}"><resources/><build/></model>', "unknown 3MF unit 'furlong'"),
        (f'<model xmlns="{NS}"><resources/><build><item objectid="9"/></build></model>', "refers to object '9'"),
        (
            f'<model xmlns="{NS}"><resources><object id="1">'
            + mesh_xml(CUBE_VERTICES, [[0, 1, 99]])
            + '</object></resources><build><item objectid="1"/></build></model>',
            "index out of range",
        ),
        (
            f'<model xmlns="{NS}"><resources><object id="1">'
            + mesh_xml(CUBE_VERTICES, CUBE_FACES)
            + '</object></resources><build><item objectid="1" transform="1 0 0"/></build></model>',
            "malformed 3MF transform",
        ),
        (
            f'<model xmlns="{NS}"><resources><object id="1"><components><component objectid="1"/>'
            '</components></object></resources><build><item objectid="1"/></build></model>',
            "nest deeper than 32",
        ),
        ('<model xmlns="x"><resources>', "cannot read as 3MF"),
    ],
)
def test_3mf_malformed(tmp_path, model, expected):
    path = three_mf(tmp_path, model)
    with pytest.raises(MeshtumbleError) as info:
        read_mesh(path)
    assert str(info.value).startswith(f"{path}: ") and "\n" not in str(info.value)
    assert expected in str(info.value)


def test_3mf_not_a_zip(tmp_path):
    path = write(tmp_path, "x.3mf", b"not a zip at all")
    with pytest.raises(MeshtumbleError, match="not a 3MF \\(zip\\) package"):
        read_mesh(path)


def _refused(path) -> None:
    with pytest.raises(MeshtumbleError):
        read_mesh(path)


def _peak_memory_of(call) -> int:
    tracemalloc.start()
    try:
        call()
    finally:
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
    return peak


def test_3mf_zip_bomb_by_ratio_is_refused_quickly_with_bounded_memory(tmp_path):
    path = tmp_path / "bomb.3mf"
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED, compresslevel=9) as archive:
        archive.writestr("_rels/.rels", RELS)
        with archive.open("3D/3dmodel.model", "w", force_zip64=True) as member:
            block = b" " * (1 << 20)
            member.write(f'<model xmlns="{NS}"><resources>'.encode())
            for _ in range(64):  # 64 MiB of spaces: deflate shrinks it ~1000 times
                member.write(block)
            member.write(b"</resources><build/></model>")
    assert path.stat().st_size < 200_000
    started = time.perf_counter()
    with pytest.raises(MeshtumbleError) as info:
        _peak = _peak_memory_of(lambda: read_mesh(path))
    assert time.perf_counter() - started < 1.0
    assert "refused: zip member '3D/3dmodel.model' would expand" in str(info.value)
    assert "zip bomb" in str(info.value)
    assert _peak_memory_of(lambda: _refused(path)) < 5_000_000


def test_3mf_zip_bomb_by_declared_size_is_refused(tmp_path):
    # a package whose central directory declares 3 GiB for a member: refused from the directory
    path = three_mf(tmp_path, f'<model xmlns="{NS}"><resources/><build/></model>')
    data = bytearray(path.read_bytes())
    entry = data.rfind(b"PK\x01\x02")
    name_length = struct.unpack_from("<H", data, entry + 28)[0]
    assert data[entry + 46 : entry + 46 + name_length] == b"3D/3dmodel.model"
    struct.pack_into("<I", data, entry + 24, 3 << 30)  # uncompressed size
    struct.pack_into("<I", data, entry + 20, 3 << 20)  # compressed size: ratio 1024 -> total wins?
    struct.pack_into("<I", data, entry + 20, 4 << 20)  # ratio 768: below the ratio bound
    path.write_bytes(bytes(data))
    started = time.perf_counter()
    with pytest.raises(MeshtumbleError) as info:
        read_mesh(path)
    assert time.perf_counter() - started < 1.0
    assert "refused: the zip members would expand to 3.0 GiB (more than 2 GiB; a zip bomb?)" in str(info.value)


def test_3mf_members_are_read_no_further_than_declared(tmp_path):
    # a member that lies about its size (declares less than it holds) is not expanded past it
    path = three_mf(tmp_path, f'<model xmlns="{NS}"><resources/><build/></model>' + " " * 100_000)
    data = bytearray(path.read_bytes())
    entry = data.rfind(b"PK\x01\x02")
    struct.pack_into("<I", data, entry + 24, 1000)
    path.write_bytes(bytes(data))
    with pytest.raises(MeshtumbleError) as info:
        read_mesh(path)
    assert "cannot read as 3MF: Bad CRC-32" in str(info.value)


# ------------------------------------------------------------------------------------------
# glTF / GLB, PLY, OFF (through trimesh)


def test_glb_scaled_node_volume_scales_by_s_cubed(tmp_path):
    import trimesh

    box = trimesh.creation.box([1.0, 2.0, 3.0])
    scene = trimesh.Scene()
    s = 2.5
    transform = trimesh.transformations.translation_matrix([3, 0, 0]) @ np.diag([s, s, s, 1.0])
    scene.add_geometry(box, node_name="scaled", geom_name="box", transform=transform)
    scene.add_geometry(box, node_name="plain", geom_name="box2")
    path = tmp_path / "scene.glb"
    scene.export(path)
    mesh = read_mesh(path)
    assert mesh.unit == "m"
    assert set(mesh.body_names) == {"scaled", "plain"}
    scaled = mesh.triangles[mesh.body_of_triangle == mesh.body_names.index("scaled")]
    plain = mesh.triangles[mesh.body_of_triangle == mesh.body_names.index("plain")]
    assert volume(plain) == pytest.approx(6.0)
    assert volume(scaled) == pytest.approx(6.0 * s**3)
    np.testing.assert_allclose(scaled.reshape(-1, 3).mean(axis=0), [3, 0, 0], atol=1e-9)


def test_glb_mirrored_node_still_faces_out(tmp_path):
    import trimesh

    scene = trimesh.Scene()
    scene.add_geometry(trimesh.creation.box([1, 1, 1]), node_name="m", transform=np.diag([-1.0, 1, 1, 1]))
    path = tmp_path / "mirror.glb"
    scene.export(path)
    assert volume(read_mesh(path).triangles) == pytest.approx(1.0)


def _glb(document: dict, binary: bytes) -> bytes:
    text = json.dumps(document).encode()
    text += b" " * (-len(text) % 4)
    binary += b"\0" * (-len(binary) % 4)
    body = struct.pack("<I4s", len(text), b"JSON") + text + struct.pack("<I4s", len(binary), b"BIN\0") + binary
    return struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body


def test_glb_non_triangle_primitives_are_ignored_with_a_warning(tmp_path, capsys, caplog):
    positions = CUBE_VERTICES.astype("<f4").tobytes()
    indices = CUBE_FACES.astype("<u2").tobytes()
    lines = np.array([0, 1, 1, 2], "<u2").tobytes()
    binary = positions + indices + lines
    document = {
        "asset": {"version": "2.0"},
        "buffers": [{"byteLength": len(binary)}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": len(positions)},
            {"buffer": 0, "byteOffset": len(positions), "byteLength": len(indices)},
            {"buffer": 0, "byteOffset": len(positions) + len(indices), "byteLength": len(lines)},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 8, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 1]},
            {"bufferView": 1, "componentType": 5123, "count": 36, "type": "SCALAR"},
            {"bufferView": 2, "componentType": 5123, "count": 4, "type": "SCALAR"},
        ],
        "meshes": [
            {"name": "cube", "primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]},
            {
                "name": "wire",
                "primitives": [
                    {"attributes": {"POSITION": 0}, "indices": 2, "mode": 1},
                    {"attributes": {"POSITION": 0}, "mode": 0},
                ],
            },
        ],
        "nodes": [{"name": "solid", "mesh": 0}, {"name": "edges", "mesh": 1, "scale": [2, 2, 2]}],
        "scenes": [{"nodes": [0, 1]}],
        "scene": 0,
    }
    path = write(tmp_path, "mixed.glb", _glb(document, binary))
    with caplog.at_level(logging.DEBUG):
        mesh = read_mesh(path)
    np.testing.assert_allclose(mesh.triangles, CUBE)
    assert mesh.unit == "m" and mesh.body_names == ()
    assert mesh.warnings == ("ignored 2 primitives that are not triangles (1 lines, 1 points)",)
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err == ""
    assert not [r for r in caplog.records if r.name.startswith("trimesh")]


@pytest.mark.parametrize(
    "name, data, expected",
    [
        ("bad.glb", b"glTF\x02\0\0\0garbage", "cannot read as GLB: "),
        ("bad.ply", b"ply\nformat ascii 1.0\nelement vertex 3\nend_header\n1 2\n", "cannot read as PLY"),
        ("bad.off", b"OFF\n3 1 0\n0 0 0\n1 0\n", "cannot read as OFF"),
        (
            "bad.gltf",
            b'{"asset": {"version": "2.0"}, "buffers": [{"uri": "gone.bin", "byteLength": 8}]}',
            "the file 'gone.bin' it refers to is missing",
        ),
    ],
)
def test_trimesh_failures_are_one_line_and_quiet(tmp_path, capsys, caplog, name, data, expected):
    path = write(tmp_path, name, data)
    with caplog.at_level(logging.DEBUG), warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(MeshtumbleError) as info:
            read_mesh(path)
    assert str(info.value).startswith(f"{path}: ") and "\n" not in str(info.value)
    assert expected in str(info.value)
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err == ""
    assert not [r for r in caplog.records if r.name.startswith("trimesh")]


def test_ply_and_off(tmp_path):
    ply = (
        "ply\nformat ascii 1.0\nelement vertex 8\nproperty double x\nproperty double y\n"
        "property double z\nelement face 12\nproperty list uchar int vertex_indices\nend_header\n"
        + "".join(f"{x:g} {y:g} {z:g}\n" for x, y, z in CUBE_VERTICES)
        + "".join(f"3 {a} {b} {c}\n" for a, b, c in CUBE_FACES)
    )
    off = (
        "OFF\n8 12 0\n"
        + "".join(f"{x:g} {y:g} {z:g}\n" for x, y, z in CUBE_VERTICES)
        + "".join(f"3 {a} {b} {c}\n" for a, b, c in CUBE_FACES)
    )
    for name, text in (("cube.PLY", ply), ("cube.off", off)):
        mesh = read_mesh(write(tmp_path, name, text.encode()))
        assert mesh.unit is None and mesh.triangles.dtype == np.float64
        np.testing.assert_array_equal(mesh.triangles, CUBE)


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
            ("Pyramid",) * 3 + ("Pyramid_labeled_1", "Pyramid_labeled_2", "Pyramid_labeled_3") + ("Composed Part",) * 3,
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


@st.composite
def obj_texts(draw):
    """Random OBJ text: vertices, faces of 3-5 corners in every corner form, absolute or
    relative indices, o/g groups, comments, blank lines, indentation, CRLF."""
    lines, vertices, groups = [], 0, ["part a", "b", "c"]
    spaces = st.sampled_from([" ", "  ", "\t", " \t"])
    for _ in range(draw(st.integers(0, 30))):
        kind = draw(st.sampled_from(["v", "v", "f", "f", "f", "g", "o", "#", "vt", "vn", ""]))
        indent = draw(st.sampled_from(["", "", " ", "\t"]))
        s = draw(spaces)
        if kind == "v":
            xyz = draw(st.lists(st.floats(-1e3, 1e3, allow_nan=False), min_size=3, max_size=3))
            lines.append(indent + "v" + s + s.join(repr(c) for c in xyz))
            vertices += 1
        elif kind == "f" and vertices:
            k = draw(st.integers(1, 5))
            corners = []
            for _ in range(k):
                i = draw(st.integers(1, vertices))
                index = str(i) if draw(st.booleans()) else str(i - vertices - 1)
                form = draw(st.sampled_from(["{}", "{}/1", "{}//2", "{}/3/4"]))
                corners.append(form.format(index))
            lines.append(indent + "f" + s + s.join(corners))
        elif kind in ("g", "o"):
            lines.append(indent + kind + s + draw(st.sampled_from(groups)))
        elif kind == "#":
            lines.append("# v 1 2 3")
        elif kind in ("vt", "vn"):
            lines.append(f"{kind} 0 0 1")
        else:
            lines.append(draw(spaces) * draw(st.booleans()))
    newline = draw(st.sampled_from(["\n", "\r\n"]))
    return newline.join(lines) + newline * draw(st.booleans())


@settings(max_examples=200, deadline=None)
@given(obj_texts())
def test_hypothesis_obj_vectorised_parser_agrees_with_the_line_parser(text):
    data = text.encode()
    path = Path("h.obj")

    def outcome(parse):
        try:
            mesh = readers._obj_assemble(path, *parse(path, data))
        except MeshtumbleError as exc:
            return str(exc)
        return mesh

    fast, lines = outcome(readers._obj_by_tokens), outcome(readers._obj_by_lines)
    if isinstance(lines, str):
        assert isinstance(fast, str)
        return
    assert not isinstance(fast, str), fast
    np.testing.assert_array_equal(fast.triangles, lines.triangles)
    assert fast.body_names == lines.body_names and fast.warnings == lines.warnings
    if fast.body_of_triangle is not None:
        np.testing.assert_array_equal(fast.body_of_triangle, lines.body_of_triangle)


def test_3mf_component_in_another_model_part(tmp_path):
    # production extension: a component whose object lives in another model part (p:path)
    production = "http://schemas.microsoft.com/3dmanufacturing/production/2015/06"
    other = (
        f'<model unit="centimeter" xmlns="{NS}"><resources><object id="1" name="leaf" type="model">'
        f"{mesh_xml(CUBE_VERTICES, CUBE_FACES)}</object></resources><build/></model>"
    )
    root = (
        f'<model unit="millimeter" xmlns="{NS}" xmlns:p="{production}"><resources>'
        '<object id="7" name="holder" type="model"><components>'
        '<component objectid="1" p:path="/3D/Objects/other.model" transform="3 0 0 0 3 0 0 0 3 0 0 0"/>'
        '</components></object></resources><build><item objectid="7"/></build></model>'
    )
    path = three_mf(tmp_path, root)
    with zipfile.ZipFile(path, "a") as archive:
        archive.writestr("3D/Objects/other.model", other)
    mesh = read_mesh(path)
    assert mesh.unit == "mm"  # the root part's unit
    assert volume(mesh.triangles) == pytest.approx(27.0)


def test_ascii_stl_with_float64_repr_digits_is_exact_and_checked(tmp_path):
    """17-significant-digit numbers (what repr and %.16e write) are beyond the fast path: each must
    still equal Python's own float() of its text (correctly rounded, the reference), in a file large
    enough for the block parser; a malformed one among them is refused with its line."""
    rng = np.random.default_rng(3)
    corners = rng.normal(0.0, 50.0, size=(3000, 3, 3))
    texts = [[[f"{v:.16e}" for v in corner] for corner in triangle] for triangle in corners]
    lines = ["solid exact"]
    for triangle in texts:
        lines += ["facet normal 0 0 0", "outer loop"] + [f"vertex {' '.join(c)}" for c in triangle]
        lines += ["endloop", "endfacet"]
    path = tmp_path / "exact.stl"
    path.write_text("\n".join(lines + ["endsolid exact", ""]))
    expected = np.array([[[float(t) for t in c] for c in triangle] for triangle in texts])
    assert np.array_equal(read_mesh(path).triangles, expected)
    lines[5] = lines[5].replace("e+", "x+", 1) if "e+" in lines[5] else lines[5].replace("e-", "x-", 1)
    path.write_text("\n".join(lines + ["endsolid exact", ""]))
    with pytest.raises(MeshtumbleError, match="line 6"):
        read_mesh(path)


def test_obj_comments_after_statements_are_ignored_and_line_numbers_kept(tmp_path):
    """`f 1 3 2 # bottom` (exporters write such comments) reads as `f 1 3 2`; an error further
    down still names its own line."""
    body = [
        "v 0 0 0",
        "v 1 0 0 # x",
        "v 0 1 0",
        "v 0 0 1",
        "# a whole-line comment",
        "f 1 3 2 # bottom",
        "f 1 2 4",
        "f 2 3 4  #",
        "f 3 1 4",
    ]
    plain = [line.split("#")[0] for line in body]
    (tmp_path / "commented.obj").write_text("\n".join(body) + "\n")
    (tmp_path / "plain.obj").write_text("\n".join(plain) + "\n")
    assert np.array_equal(read_mesh(tmp_path / "commented.obj").triangles, read_mesh(tmp_path / "plain.obj").triangles)
    (tmp_path / "bad.obj").write_text("\n".join(body + ["f 1 2 x # broken"]) + "\n")
    with pytest.raises(MeshtumbleError, match="line 10"):
        read_mesh(tmp_path / "bad.obj")
