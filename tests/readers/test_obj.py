"""Tests of meshtumble.readers.obj: Wavefront OBJ (text built in the test)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from meshfiles import CUBE, CUBE_FACES, CUBE_VERTICES, OBJ_CUBE, write

from meshtumble.errors import MeshtumbleError
from meshtumble.readers import obj, read_mesh

# ------------------------------------------------------------------------------------------
# OBJ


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
    # the g group lies inside the object "first": it belongs to it (issue 20), so one body in all
    assert mesh.body_names == () and mesh.body_of_triangle is None


def test_obj_line_continuation_and_short_faces(tmp_path):
    text = "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nv 0 0 1\r\nf 1 3 \\\r\n 2\r\nf 1 2\r\nf 1// 2// 4//\r\n"
    mesh = read_mesh(write(tmp_path, "c.obj", text.encode()))
    np.testing.assert_array_equal(mesh.triangles, CUBE_VERTICES[[[0, 3, 1], [0, 1, 4]]])
    assert mesh.warnings == ("ignored 1 face of fewer than 3 corners",)


def test_obj_keeps_float64_digits_and_vertex_colors(tmp_path):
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
            mesh = obj._assemble(path, parse(path, data))
        except MeshtumbleError as exc:
            return str(exc)
        return mesh

    fast, lines = outcome(obj._by_tokens), outcome(obj._by_lines)
    if isinstance(lines, str):
        assert isinstance(fast, str)
        return
    assert not isinstance(fast, str), fast
    np.testing.assert_array_equal(fast.triangles, lines.triangles)
    assert fast.body_names == lines.body_names and fast.warnings == lines.warnings
    if fast.body_of_triangle is not None:
        np.testing.assert_array_equal(fast.body_of_triangle, lines.body_of_triangle)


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
