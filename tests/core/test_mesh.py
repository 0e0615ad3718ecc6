"""Tests of meshtumble.core.mesh (welding, bodies, degenerate faces) with the closed-surface test of
meshtumble.core.topology and the winding numbers of meshtumble.core.nesting on the same meshes."""

import numpy as np
import pytest
from cubes import CUBE_FACES, CUBE_VERTICES, cube_soup
from partfiles import t_junction_cube_soup

from meshtumble.core import mesh, nesting, topology
from meshtumble.core.triangles import face_integrals


def analyze(soup):
    """Weld, integrate and test for closure as ``geometry`` does."""
    welded = mesh.weld(np.asarray(soup, dtype=np.float64))
    vertices, faces = welded.vertices, welded.faces
    reference = 0.5 * (vertices.min(0) + vertices.max(0))
    sums = face_integrals(vertices, reference, faces=faces)
    closure = topology.closure_from_sums(
        vertices, faces, sums.integrals.area, sums.vector_area, sums.integrals.volume, reference
    )
    return vertices, faces, closure


# --- welding ---------------------------------------------------------------------------------


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_weld_reproduces_the_soup_with_distinct_vertices(dtype):
    rng = np.random.default_rng(1)
    points = rng.normal(size=(50, 3)).astype(dtype)
    soup = points[rng.integers(0, 50, size=(400, 3))]
    welded = mesh.weld(soup)
    vertices, faces = welded.vertices, welded.faces
    assert vertices.dtype == dtype and faces.dtype == np.int64 and faces.shape == (400, 3)
    np.testing.assert_array_equal(vertices[faces], soup)
    assert len(vertices) == len(np.unique(soup.reshape(-1, 3), axis=0))


def test_weld_merges_negative_zero():
    soup = np.array([[[0.0, 0, 0], [1, 0, 0], [0, 1, 0]], [[-0.0, 0, 0], [0, 1, 0], [1, 0, 0]]])
    welded = mesh.weld(soup)
    vertices, faces = welded.vertices, welded.faces
    assert len(vertices) == 3
    assert faces[0, 0] == faces[1, 0]


def test_weld_does_not_touch_its_input_unless_allowed():
    soup = np.array([[[-0.0, 0, 0], [1, 0, 0], [0, 1, 0]]])
    mesh.weld(soup)
    assert np.signbit(soup[0, 0, 0])
    mesh.weld(soup, overwrite_input=True)
    assert not np.signbit(soup[0, 0, 0])


def test_weld_is_exact_under_hash_collisions(monkeypatch):
    """With a hash that keeps only 4 bits, nearly every group collides: the result stays exact."""
    real = mesh._point_hashes

    def poor_hash(words, scratch):
        return real(words, scratch) & np.uint64(0xF000000000000000)

    monkeypatch.setattr(mesh, "_point_hashes", poor_hash)
    rng = np.random.default_rng(2)
    points = rng.normal(size=(300, 3)).astype(np.float32)
    soup = points[rng.integers(0, 300, size=(1000, 3))]
    welded = mesh.weld(soup)
    vertices, faces = welded.vertices, welded.faces
    np.testing.assert_array_equal(vertices[faces], soup)
    assert len(vertices) == len(np.unique(soup.reshape(-1, 3), axis=0))


def test_weld_of_an_empty_soup():
    welded = mesh.weld(np.empty((0, 3, 3)))
    vertices, faces = welded.vertices, welded.faces
    assert vertices.shape == (0, 3) and faces.shape == (0, 3)


# --- bodies, degenerate faces, volumes --------------------------------------------------------


def test_components_count_separate_bodies():
    soup = np.concatenate([cube_soup(), cube_soup(offset=(3, 0, 0)), cube_soup(offset=(0, 5, 0))])
    welded = mesh.weld(soup)
    vertices, faces = welded.vertices, welded.faces
    count, labels = mesh.face_components(faces, len(vertices))
    assert count == 3
    assert labels.shape == (36,)
    assert [len(set(labels[12 * k : 12 * k + 12])) for k in range(3)] == [1, 1, 1]
    assert len(set(labels)) == 3


def test_components_with_repeated_vertices_in_a_face():
    """Repeated edges once sent scipy's strong-component search into an endless loop."""
    faces = np.array([[0, 1, 2], [0, 0, 3], [4, 5, 5], [6, 6, 6], [0, 1, 2], [7, 8, 9], [8, 7, 9]])
    count, labels = mesh.face_components(faces, 11)
    assert count == 4
    assert labels[0] == labels[1] == labels[4] and labels[5] == labels[6]
    assert len({labels[0], labels[2], labels[3], labels[5]}) == 4


def test_degenerate_faces_repeated_vertex_or_collinear():
    """The zero-area faces ``geometry`` drops: a repeated vertex, or corners exactly collinear."""
    vertices = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0]])
    faces = np.array([[0, 1, 3], [0, 1, 2], [0, 0, 3]])
    zero_area = face_integrals(vertices, np.zeros(3), faces=faces, zero_area=True).zero_area
    np.testing.assert_array_equal(mesh.repeated_vertex_faces(faces) | zero_area, [False, True, True])


def test_signed_volume_of_the_cube_per_body_and_inverted():
    soup = np.concatenate([cube_soup(), cube_soup(offset=(3, 0, 0), size=2)[:, ::-1]])
    welded = mesh.weld(soup)
    vertices, faces = welded.vertices, welded.faces
    volumes = face_integrals(vertices, np.zeros(3), faces=faces, tetra_volumes=True).tetra_volumes / 6
    count, labels = mesh.face_components(faces, len(vertices))
    per_body = mesh.body_sums(labels, count, volumes)
    np.testing.assert_allclose(sorted(per_body), [-8.0, 1.0])


def test_doubled_area_vectors_point_outwards_with_twice_the_area():
    doubled = mesh.doubled_area_vectors(CUBE_VERTICES, CUBE_FACES)
    centres = CUBE_VERTICES[CUBE_FACES].mean(axis=1) - 0.5
    np.testing.assert_array_equal(np.linalg.norm(doubled, axis=1), 1.0)  # each half face: area ½
    assert np.all(np.einsum("fi,fi->f", doubled, centres) > 0)
    np.testing.assert_array_equal(doubled.sum(axis=0), 0.0)


# --- closed-surface test -----------------------------------------------------------------------


def test_closed_cube_passes_the_fast_test():
    vertices, faces, closure = analyze(cube_soup())
    assert not topology.unbalanced_vertices(faces, len(vertices)).any()
    assert closure.closed and closure.unpaired_edges == 0 and closure.t_junction_edges == 0
    assert closure.vector_area_residual < 1e-15


def test_cube_with_a_missing_face_is_open_and_says_how_open():
    vertices, faces, closure = analyze(cube_soup()[1:])
    assert topology.unbalanced_vertices(faces, len(vertices)).any()
    assert len(topology.unbalanced_edges(faces, len(vertices))) == 3
    assert not closure.closed
    assert closure.unpaired_edges == 3
    assert closure.vector_area_residual == pytest.approx(0.5 / 5.5)


def test_t_junction_cube_is_closed():
    soup = t_junction_cube_soup()
    vertices, faces, closure = analyze(soup)
    assert topology.unbalanced_vertices(faces, len(vertices)).any()  # edges are not shared vertex to vertex
    assert closure.closed
    assert closure.t_junction_edges > 0 and closure.unpaired_edges == 0
    assert closure.vector_area_residual < 1e-15 and closure.origin_dependence < 1e-15


def test_t_junction_cube_with_a_hole_is_open():
    soup = t_junction_cube_soup()
    _vertices, _faces, closure = analyze(soup[:-1])  # drop one triangle of the top's diamond
    assert not closure.closed and closure.unpaired_edges == 3


def test_open_tube_is_refused_although_its_vector_area_vanishes():
    """An uncapped prism: its two holes cancel in Σ nA, but its edges do not pair."""
    n = 16
    angle = 2 * np.pi * np.arange(n) / n
    ring = np.stack([np.cos(angle), np.sin(angle), np.zeros(n)], axis=1)
    low, high = ring, ring + [0, 0, 2.0]
    soup = []
    for i in range(n):
        j = (i + 1) % n
        soup += [(low[i], low[j], high[j]), (low[i], high[j], high[i])]
    _vertices, _faces, closure = analyze(np.array(soup))
    assert closure.vector_area_residual < 1e-12
    assert not closure.closed and closure.unpaired_edges == 2 * n


def test_flipped_face_inside_a_body_is_not_closed():
    soup = cube_soup()
    soup[0] = soup[0][::-1]
    _, _, closure = analyze(soup)
    assert not closure.closed and closure.unpaired_edges == 6


# --- nesting ------------------------------------------------------------------------------------


def test_winding_numbers_inside_and_outside():
    w = nesting.winding_numbers(np.array([[0.5, 0.5, 0.5], [2.0, 0.5, 0.5]]), cube_soup())
    np.testing.assert_allclose(w, [1.0, 0.0], atol=1e-12)


def test_nesting_depth_of_a_cavity():
    soup = np.concatenate([cube_soup(size=3), cube_soup(offset=(1, 1, 1))[:, ::-1], cube_soup(offset=(5, 0, 0))])
    welded = mesh.weld(soup)
    vertices, faces = welded.vertices, welded.faces
    count, labels = mesh.face_components(faces, len(vertices))
    volumes = (
        mesh.body_sums(
            labels,
            count,
            np.einsum("ij,ij->i", vertices[faces[:, 0]], np.cross(vertices[faces[:, 1]], vertices[faces[:, 2]])),
        )
        / 6
    )
    depths = nesting.body_nesting(vertices, faces, labels, count, volumes).depth
    by_face = depths[labels]
    assert by_face[0] == 0 and by_face[12] == 1 and by_face[24] == 0


# --- the weld's bookkeeping and the body search's two paths ------------------------------------


def test_weld_numbers_vertices_by_first_appearance_and_groups_corners():
    rng = np.random.default_rng(3)
    points = rng.normal(size=(200, 3)).astype(np.float32)
    soup = points[rng.integers(0, 200, size=(700, 3))]
    welded = mesh.weld(soup)
    flat = welded.faces.ravel()
    np.testing.assert_array_equal(welded.vertices[welded.faces], soup)
    _, first_corner = np.unique(flat, return_index=True)
    assert np.all(np.diff(first_corner) > 0)  # vertex v first appears before vertex v + 1
    assert welded.starts[0] == 0 and welded.starts[-1] == len(flat)
    for v in range(len(welded.vertices)):
        group = welded.corners[welded.starts[v] : welded.starts[v + 1]]
        np.testing.assert_array_equal(group, np.flatnonzero(flat == v))
    corners, starts = mesh.vertex_corners(flat, len(welded.vertices))
    np.testing.assert_array_equal(corners, welded.corners)
    np.testing.assert_array_equal(starts, welded.starts)


def test_weld_bookkeeping_stays_exact_under_hash_collisions(monkeypatch):
    real = mesh._point_hashes
    monkeypatch.setattr(mesh, "_point_hashes", lambda w, s: real(w, s) & np.uint64(0xF << 60))
    rng = np.random.default_rng(4)
    soup = rng.normal(size=(100, 3)).astype(np.float32)[rng.integers(0, 100, size=(300, 3))]
    welded = mesh.weld(soup)
    np.testing.assert_array_equal(welded.vertices[welded.faces], soup)
    flat = welded.faces.ravel()
    for v in range(len(welded.vertices)):
        group = welded.corners[welded.starts[v] : welded.starts[v + 1]]
        np.testing.assert_array_equal(group, np.flatnonzero(flat == v))


def test_one_body_and_many_bodies_agree_with_or_without_the_weld():
    one = mesh.weld(cube_soup())
    assert mesh.face_components(one.faces, len(one.vertices), one.corners, one.starts)[0] == 1
    soup = np.concatenate([cube_soup(offset=(3 * k, 0, 0)) for k in range(5)])
    many = mesh.weld(soup)
    count, labels = mesh.face_components(many.faces, len(many.vertices), many.corners, many.starts)
    assert count == 5
    assert [len(set(labels[12 * k : 12 * k + 12])) for k in range(5)] == [1] * 5
    again = mesh.face_components(many.faces, len(many.vertices))
    assert again[0] == 5 and np.array_equal(again[1], labels)


def test_components_of_a_duplicated_body_with_unused_vertices():
    """Repeated directed edges (the same cube twice) and vertices no face uses."""
    faces = np.concatenate([CUBE_FACES, CUBE_FACES, CUBE_FACES + 10])
    count, labels = mesh.face_components(faces, 20)
    assert count == 2 and len(set(labels[:24])) == 1 and labels[24] != labels[0]


def test_closure_from_sums_matches_per_face_cross_products():
    """The sums of ``face_integrals`` and those of plain per-face cross products agree."""
    soup = cube_soup()[1:]
    vertices, faces, expected = analyze(soup)
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    doubled = np.cross(b - a, c - a)
    reference = 0.5 * (vertices.min(0) + vertices.max(0))
    volume = np.einsum("fi,fi->f", a - reference, doubled).sum() / 6
    area = 0.5 * np.linalg.norm(doubled, axis=1).sum()
    got = topology.closure_from_sums(vertices, faces, area, 0.5 * doubled.sum(axis=0), volume, reference)
    assert got == expected
