"""Edges that do not pair up, orientation, non-manifold edges, openings (the weld: test_weld.py).

References: brute force (every pair of points, every directed edge counted with ``np.unique``) and
closed-form geometry of cubes.
"""

import numpy as np
import pytest
from cubes import CUBE_FACES, CUBE_VERTICES
from hypothesis import given, settings
from hypothesis import strategies as st

from meshtumble.core import mesh, topology


def brute_unbalanced(faces, n):
    """Every directed edge counted: the ones left after cancelling u→v against v→u."""
    return topology.cancel_directed_edges(topology.directed_edges(faces), n)


def as_set(edges):
    return sorted(map(tuple, np.asarray(edges).tolist()))


def test_a_closed_cube_has_no_unbalanced_vertex():
    assert not topology.unbalanced_vertices(CUBE_FACES, 8).any()
    assert len(topology.unbalanced_edges(CUBE_FACES, 8)) == 0


def test_a_missing_face_flags_exactly_its_corners():
    faces = CUBE_FACES[1:]
    assert np.flatnonzero(topology.unbalanced_vertices(faces, 8)).tolist() == sorted(CUBE_FACES[0])
    assert as_set(topology.unbalanced_edges(faces, 8)) == as_set(brute_unbalanced(faces, 8))


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.tuples(st.integers(0, 11), st.sampled_from(["drop", "flip", "dup", "rename"])), max_size=6),
    st.integers(0, 2**31),
)
def test_unbalanced_edges_match_counting_every_edge(edits, seed):
    faces = CUBE_FACES.copy()
    for face, edit in edits:
        if edit == "drop":
            faces = np.delete(faces, face % len(faces), axis=0) if len(faces) > 1 else faces
        elif edit == "flip":
            faces[face % len(faces)] = faces[face % len(faces)][[0, 2, 1]]
        elif edit == "dup":
            faces = np.vstack([faces, faces[face % len(faces)]])
        else:
            faces[face % len(faces), 0] = (faces[face % len(faces), 0] + 1) % 8
    got = topology.unbalanced_edges(faces, 8, topology.unbalanced_vertices(faces, 8, seed=seed))
    assert as_set(got) == as_set(brute_unbalanced(faces, 8))


@pytest.mark.parametrize("flipped", [[0], [1, 4, 7], list(range(7))])
def test_orientation_is_made_consistent_keeping_the_majority(flipped):
    faces = CUBE_FACES.copy()
    faces[flipped] = faces[flipped][:, [0, 2, 1]]
    result = topology.orient_consistently(faces, 8)
    assert result.flipped == min(len(flipped), 12 - len(flipped))
    assert len(brute_unbalanced(result.faces, 8)) == 0
    volume = (
        mesh.body_sums(
            np.zeros(12, int),
            1,
            np.einsum(
                "ij,ij->i",
                CUBE_VERTICES[result.faces[:, 0]],
                np.cross(CUBE_VERTICES[result.faces[:, 1]], CUBE_VERTICES[result.faces[:, 2]]),
            ),
        )[0]
        / 6
    )
    assert volume == pytest.approx(1.0 if len(flipped) < 6 else -1.0)


def test_two_cubes_sharing_an_edge_have_one_non_manifold_edge():
    second = CUBE_VERTICES + [1.0, 1.0, 0.0]  # touches the first along the edge x = y = 1
    vertices = np.vstack([CUBE_VERTICES, second])
    faces = np.vstack([CUBE_FACES, CUBE_FACES + 8])
    welded = mesh.weld(vertices[faces])
    assert topology.non_manifold_edges(welded.faces, len(welded.vertices)) == 1
    assert topology.non_manifold_edges(CUBE_FACES, 8) == 0
    assert len(brute_unbalanced(welded.faces, len(welded.vertices))) == 0


def test_openings_of_a_hole_and_of_a_crack():
    hole = topology.openings(CUBE_VERTICES, brute_unbalanced(CUBE_FACES[1:], 8))
    assert (hole.edges, hole.loops) == (3, 1) and hole.widest == pytest.approx(np.sqrt(2))
    assert hole.nearest_rims == np.inf
    # a cube cut at z = 0.5 into two open boxes 1e-4 apart: two rims, the gap between them
    gap = 1e-4
    lower = CUBE_VERTICES * [1, 1, 0.5]
    upper = CUBE_VERTICES * [1, 1, 0.5] + [0, 0, 0.5 + gap]
    bottom = CUBE_FACES[[0, 1, 4, 5, 6, 7, 8, 9, 10, 11]]  # without the top
    top = CUBE_FACES[[2, 3, 4, 5, 6, 7, 8, 9, 10, 11]]  # without the bottom
    vertices = np.vstack([lower, upper])
    faces = np.vstack([bottom, top + 8])
    crack = topology.openings(vertices, brute_unbalanced(faces, 16))
    assert crack.loops == 2 and crack.nearest_rims == pytest.approx(gap)
    assert crack.widest == pytest.approx(np.sqrt(2))
