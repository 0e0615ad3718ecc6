"""Tests of meshtumble.readers.stl_ascii: the ASCII STL dialects, errors, numbers (bytes built in the test)."""

from __future__ import annotations

from pathlib import Path
from unittest import mock

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from meshfiles import CUBE, CUBE_FACES, OBJ_CUBE, ascii_stl, write

from meshtumble.errors import MeshtumbleError
from meshtumble.readers import read_mesh, stl_ascii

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
    with mock.patch.object(stl_ascii, "_PIECE", piece):
        mesh = read_mesh(write(tmp_path, "two.stl", data))
    assert mesh.body_names == ("Part One", "second", "third")
    np.testing.assert_array_equal(mesh.body_of_triangle, [0] * 12 + [1] * 4 + [2] * 12)
    np.testing.assert_array_equal(mesh.triangles, np.concatenate([CUBE, CUBE[:4] + 5.0, CUBE + 9.0]))


@pytest.mark.parametrize("piece", [1 << 20, 100])
def test_ascii_stl_errors_are_the_same_in_pieces(tmp_path, piece):
    data = ascii_stl([("a", CUBE), ("b", CUBE)]).replace(b"vertex 0 1 1", b"vertex 0 1 one")
    with mock.patch.object(stl_ascii, "_PIECE", piece):
        message = _malformed(tmp_path, data)
    line = data.split(b"one")[0].count(b"\n") + 1
    assert f"at line {line}: 'one' is not a number (for vertex" in message
    facets_outside = ascii_stl([("a", CUBE)]) + ascii_stl([("", CUBE)]).split(b"\n", 1)[1]
    with mock.patch.object(stl_ascii, "_PIECE", piece):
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
    careful = stl_ascii._parse_careful(Path("h.stl"), data)
    np.testing.assert_array_equal(careful.triangles, mesh.triangles)
    with mock.patch.object(stl_ascii, "_PIECE", 50):  # many pieces, as in a big file
        np.testing.assert_array_equal(stl_ascii.parse_ascii_stl(Path("h.stl"), data).triangles, mesh.triangles)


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
        careful = stl_ascii._parse_careful(path, data)
        np.testing.assert_array_equal(careful.triangles, mesh.triangles)
        assert careful.body_names == mesh.body_names
        with mock.patch.object(stl_ascii, "_PIECE", 60):  # cut into many pieces: the same
            pieces = stl_ascii.parse_ascii_stl(path, data)
        np.testing.assert_array_equal(pieces.triangles, mesh.triangles)
        assert pieces.body_names == mesh.body_names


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
