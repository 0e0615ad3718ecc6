"""meshtumble.recording.log: the vertex normals the part's mesh is shaded with are unit and point outwards."""

from __future__ import annotations

import numpy as np
import pytest
from rrdfiles import box

from meshtumble.recording.log import vertex_normals


def normals_by_hand(vertices, faces):
    """A box's vertex normals counted by hand: each corner touches three faces, whose outward
    normals are ±x, ±y, ±z (the corner's signs); each triangle of a face there adds its area."""
    half = np.abs(vertices).max(axis=0)
    normals = np.zeros((len(vertices), 3))
    for face in faces:
        corners = vertices[face]
        (axis,) = [k for k in range(3) if np.all(corners[:, k] == corners[0, k])]  # the constant coordinate
        others = [k for k in range(3) if k != axis]
        area = 0.5 * (2 * half[others[0]]) * (2 * half[others[1]])  # half of the face's rectangle
        for v in face:
            normals[v, axis] += area * np.sign(vertices[v, axis])
    return normals / np.linalg.norm(normals, axis=1)[:, None]


@pytest.mark.parametrize("size", [(2.0, 2.0, 2.0), (0.1, 0.05, 0.02)])
def test_vertex_normals_of_a_box_are_unit_and_point_outwards(size):
    vertices, faces = box(size)
    normals = vertex_normals(vertices, faces)
    assert normals.shape == (8, 3) and normals.dtype == np.float32
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1, rtol=1e-6)
    np.testing.assert_array_equal(np.sign(normals), np.sign(vertices))  # outwards along every axis
    assert np.all(np.einsum("ij,ij->i", normals, vertices) > 0)
    np.testing.assert_allclose(normals, normals_by_hand(vertices, faces), rtol=1e-6)


def test_a_cube_corner_on_both_triangles_of_its_faces_is_the_diagonal():
    """A corner that both triangles of each of its faces share weighs the three faces alike: (±1, ±1, ±1)/√3."""
    vertices, faces = box((2.0, 2.0, 2.0))
    counts = np.zeros((8, 3), int)
    for face in faces:
        axis = next(k for k in range(3) if np.all(vertices[face, k] == vertices[face[0], k]))
        counts[face, axis] += 1
    (diagonal,) = np.nonzero((counts == 2).all(axis=1))[0][:1]
    np.testing.assert_allclose(
        vertex_normals(vertices, faces)[diagonal], np.sign(vertices[diagonal]) / np.sqrt(3), rtol=1e-6
    )


def test_a_vertex_of_no_face_gets_a_zero_normal():
    vertices, faces = box((2.0, 2.0, 2.0))
    normals = vertex_normals(np.vstack([vertices, [[5.0, 5.0, 5.0]]]), faces)
    np.testing.assert_array_equal(normals[8], [0.0, 0.0, 0.0])
    np.testing.assert_allclose(np.linalg.norm(normals[:8], axis=1), 1, rtol=1e-6)
