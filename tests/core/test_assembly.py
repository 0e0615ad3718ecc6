"""core.assembly: totals of placed bodies, the tensor about a point, in a frame, about a line —
against closed forms written out here (boxes, point masses, rods)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from meshtumble.core.assembly import combine, in_frame, inertia_about, moment_about_line, reference
from meshtumble.core.inertia import rotation_from_deg

ANGLES = st.tuples(*[st.floats(-180.0, 180.0)] * 3)
POINTS = st.tuples(*[st.floats(-2.0, 2.0)] * 3)


def box_tensor(mass, a, b, c):
    """A box's tensor about its centroid, its own axes: m/12 diag(b²+c², a²+c², a²+b²)."""
    return mass / 12.0 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])


def test_point_masses_alone():
    # 2 kg at (1, 0, 0), 3 kg at (0, 2, 0), 1 kg at (1, 1, 1): about the origin
    # I = Σ m (|r|² E − r rᵀ) written out by hand
    masses = [2.0, 3.0, 1.0]
    at = [[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [1.0, 1.0, 1.0]]
    origin = np.array(
        [
            [0 + 3 * 4 + 1 * 2, 0 - 1, 0 - 1],
            [0 - 1, 2 * 1 + 0 + 1 * 2, 0 - 1],
            [0 - 1, 0 - 1, 2 * 1 + 3 * 4 + 1 * 2],
        ],
        dtype=float,
    )
    totals = combine([], np.empty((0, 3)), np.empty((0, 3, 3)), masses, at)
    assert totals.mass == 6.0
    centroid = np.array([3.0, 7.0, 1.0]) / 6.0
    np.testing.assert_allclose(totals.centroid, centroid, rtol=1e-15)
    # back to the origin by the parallel-axis theorem: the hand tensor
    about_origin = inertia_about(totals.inertia_centroid, totals.mass, totals.centroid, np.zeros(3))
    np.testing.assert_allclose(about_origin, origin, rtol=1e-14, atol=1e-14)


def test_two_boxes_by_hand():
    # box A: 1 kg, 2 × 1 × 1 m at the origin; box B: 3 kg, 1 × 1 × 1 m centred at (2, 2, 0)
    a, b = box_tensor(1.0, 2, 1, 1), box_tensor(3.0, 1, 1, 1)
    totals = combine([1.0, 3.0], [[0, 0, 0], [2, 2, 0]], [a, b])
    assert totals.mass == 4.0
    np.testing.assert_allclose(totals.centroid, [1.5, 1.5, 0.0])
    # offsets from the total centroid: A (−1.5, −1.5, 0), B (0.5, 0.5, 0)
    # Steiner: A 1·(4.5 E − [[2.25, 2.25, 0], [2.25, 2.25, 0], [0, 0, 0]]), B 3·(0.5 E − [[.25,.25,0],...])
    steiner = np.array([[2.25 + 0.75, -2.25 - 0.75, 0], [-2.25 - 0.75, 2.25 + 0.75, 0], [0, 0, 4.5 + 1.5]])
    np.testing.assert_allclose(totals.inertia_centroid, a + b + steiner, rtol=1e-14)


def test_point_mass_inertia_matches_the_formula():
    from meshtumble.core.inertia import point_mass_inertia

    r = np.array([1.0, -2.0, 3.0])
    expected = 2.5 * (14.0 * np.eye(3) - np.outer(r, r))
    np.testing.assert_allclose(point_mass_inertia(2.5, r), expected)
    batch = point_mass_inertia(np.array([2.5, 1.0]), np.array([r, [0.0, 0.0, 1.0]]))
    np.testing.assert_allclose(batch[1], np.diag([1.0, 1.0, 0.0]))


def test_moment_about_a_line_of_a_rod():
    # a thin rod of mass m, length L along x, centred at the origin: m L²/12 about its centre
    # perpendicular; m L²/3 about the perpendicular through an end; 0 along itself
    m, length = 2.0, 3.0
    rod = np.diag([0.0, m * length**2 / 12, m * length**2 / 12])
    centre = np.zeros(3)
    assert moment_about_line(rod, m, centre, [0, 0, 0], [0, 0, 5]) == pytest.approx(m * length**2 / 12)
    assert moment_about_line(rod, m, centre, [length / 2, 0, 0], [0, 1, 0]) == pytest.approx(m * length**2 / 3)
    assert moment_about_line(rod, m, centre, [7, 0, 0], [-1, 0, 0]) == pytest.approx(0.0, abs=1e-15)


@settings(max_examples=60, deadline=None)
@given(angles=ANGLES, about=POINTS, line=POINTS, direction=POINTS)
def test_reference_is_parallel_axis_consistent(angles, about, line, direction):
    if np.linalg.norm(direction) < 1e-3:
        direction = (1.0, 0.0, 0.0)
    inertia, mass, centroid = box_tensor(2.0, 1.0, 2.0, 3.0), 2.0, np.array([0.3, -0.2, 0.5])
    r = reference(inertia, mass, centroid, about=about, frame_deg=angles, axis_point=line, axis_direction=direction)
    rot = rotation_from_deg(angles)
    np.testing.assert_allclose(r.frame_axes, rot)
    # about the point: the centroid tensor shifted by m(|d|²E − d dᵀ), d = c − p
    d = centroid - np.asarray(about)
    np.testing.assert_allclose(r.inertia_about_point, inertia + mass * (d @ d * np.eye(3) - np.outer(d, d)))
    # in the frame: components along its axes (the columns of R)
    shown = r.shown(r.inertia_about_point)
    for i in range(3):
        for j in range(3):
            assert shown[i, j] == pytest.approx(rot[:, i] @ r.inertia_about_point @ rot[:, j], abs=1e-12)
    # the moment about the line: the perpendicular distance² of the centroid from it, plus the
    # centroid tensor's moment about the parallel line through the centroid
    u = np.asarray(direction) / np.linalg.norm(direction)
    offset = centroid - np.asarray(line)
    perpendicular = offset - (offset @ u) * u
    assert r.axis_moment == pytest.approx(u @ inertia @ u + mass * perpendicular @ perpendicular, rel=1e-12)
    np.testing.assert_allclose(r.axis_direction, u)


def test_in_frame_of_the_principal_axes_is_diagonal():
    tensor = np.array([[2.0, -0.5, 0.0], [-0.5, 3.0, 0.2], [0.0, 0.2, 1.0]])
    moments, vectors = np.linalg.eigh(tensor)
    np.testing.assert_allclose(in_frame(tensor, vectors), np.diag(moments), atol=1e-14)


@settings(max_examples=60, deadline=None)
@given(angles=ANGLES, shift=POINTS)
def test_combine_moves_with_the_assembly(angles, shift):
    masses = [1.0, 2.0, 0.5]
    centroids = np.array([[0.0, 0.0, 0.0], [1.0, 0.5, -0.2], [-0.3, 0.8, 0.4]])
    tensors = [box_tensor(m, 1.0, 0.5 + k, 0.3) for k, m in enumerate(masses)]
    before = combine(masses, centroids, tensors, [0.2], [[0.5, 0.5, 0.5]])
    rot, t = rotation_from_deg(angles), np.asarray(shift)
    after = combine(
        masses, centroids @ rot.T + t, [rot @ x @ rot.T for x in tensors], [0.2], [rot @ [0.5, 0.5, 0.5] + t]
    )
    assert after.mass == pytest.approx(before.mass)
    np.testing.assert_allclose(after.centroid, rot @ before.centroid + t, atol=1e-12)
    np.testing.assert_allclose(after.inertia_centroid, rot @ before.inertia_centroid @ rot.T, atol=1e-12)
