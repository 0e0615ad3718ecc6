"""Tests of meshtumble.core.winding: the winding number against its closed form on a closed
surface, libigl's fast winding number against the exact solid-angle sum, the reach of fans, and
the octree's moments against the closed forms of a box and a ball."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st

from meshtumble.core.winding import cube_moments, fast_winding, reach_boxes, region_moments, solid_angle_winding


def test_the_winding_number_of_a_closed_sphere_is_one_inside_and_zero_outside():
    # closed form: an integer, 1 inside a surface wound counter-clockwise seen from outside
    sphere = trimesh.creation.icosphere(subdivisions=2)
    points = np.random.default_rng(3).uniform(-1.5, 1.5, (500, 3))
    r = np.linalg.norm(points, axis=1)
    w = solid_angle_winding(sphere.vertices[sphere.faces], points)
    assert np.abs(w[r < 0.9] - 1).max() < 1e-12
    assert np.abs(w[r > 1.01]).max() < 1e-12
    reversed_ = solid_angle_winding(sphere.vertices[sphere.faces[:, ::-1]], points[r < 0.9])
    assert np.abs(reversed_ + 1).max() < 1e-12  # wound inside out: −1


def test_the_fast_winding_number_follows_the_exact_sum_on_an_open_surface():
    # the reference is the exact solid-angle sum (Van Oosterom and Strackee), O(n q)
    sphere = trimesh.creation.icosphere(subdivisions=3)
    keep = sphere.triangles_center[:, 2] < 0.6  # a wide hole at the top: w is smooth, not an integer
    faces = sphere.faces[keep]
    points = np.random.default_rng(4).uniform(-1.3, 1.3, (3000, 3))
    exact = solid_angle_winding(sphere.vertices[faces], points)
    fast = fast_winding(sphere.vertices, faces)(points)
    assert np.abs(fast - exact).max() < 5e-3
    assert ((exact > 0.05) & (exact < 0.95)).sum() > 100  # the test sees fractional winding numbers


@settings(max_examples=40, deadline=None)
@given(
    st.integers(1, 4),
    st.integers(0, 2**32 - 1),
)
def test_outside_the_reach_boxes_fans_subtend_less_than_half_the_sphere(count, seed):
    rng = np.random.default_rng(seed)
    fans = rng.uniform(-1, 1, (count, 6, 3, 3)) * rng.uniform(0.01, 1, (count, 1, 1, 1))
    fans += rng.uniform(-2, 2, (count, 1, 1, 3))
    doubled = np.linalg.norm(np.cross(fans[..., 1, :] - fans[..., 0, :], fans[..., 2, :] - fans[..., 0, :]), axis=-1)
    areas = 0.5 * doubled.sum(axis=1)
    low, high = fans.min(axis=(1, 2)), fans.max(axis=(1, 2))
    reach = reach_boxes(low, high, areas)
    points = rng.uniform(-8, 8, (4000, 3))
    outside = ~((points[:, None, :] >= reach[None, :, 0]) & (points[:, None, :] <= reach[None, :, 1])).all(2).any(1)
    w = solid_angle_winding(fans.reshape(-1, 3, 3), points[outside])
    assert np.abs(w).max(initial=0.0) < 0.5


def test_cube_moments_add_up_to_a_box():
    # closed form of a box a×b×c about a corner: volume abc, first abc/2·(a, b, c), second
    # abc·(a_i a_j / 4) off the diagonal and abc·a_i² / 3 on it
    edge = 0.25
    grid = np.stack(np.meshgrid(np.arange(4), np.arange(8), np.arange(2), indexing="ij"), -1).reshape(-1, 3) * edge
    volume, first, second = cube_moments(grid, edge, np.ones(len(grid)), np.zeros(3))
    size = np.array([1.0, 2.0, 0.5])
    assert volume == pytest.approx(size.prod(), rel=1e-14)
    np.testing.assert_allclose(first, size.prod() * size / 2, rtol=1e-14)
    expected = size.prod() * (np.outer(size, size) / 4 + np.diag(size**2) / 12)
    np.testing.assert_allclose(second, expected, rtol=1e-13)


@pytest.mark.parametrize("radius", [0.3, 1.0, 2.7])
def test_the_octree_measures_a_ball_within_its_own_bound(radius):
    """The indicator of a ball: its volume, centre and second moment (closed forms) lie within
    the octree's unresolved volume."""
    centre = np.array([0.1, -0.2, 0.3]) * radius
    box = np.stack([centre - radius, centre + radius])

    def ball(points):
        return (np.linalg.norm(points - centre, axis=1) <= radius).astype(np.int8)

    cells = region_moments(ball, *box, box[None], np.zeros((0, 2, 3)), np.zeros(3), max_samples=400_000)
    exact = 4 / 3 * np.pi * radius**3
    assert 0 < cells.mixed_volume < 0.2 * exact  # a shell of cubes down to 1/64 of the diameter
    assert abs(cells.volume - exact) <= cells.mixed_volume
    np.testing.assert_allclose(cells.first / cells.volume, centre, atol=cells.mixed_volume / exact * radius)
    about_centre = cells.second - np.outer(cells.first, cells.first) / cells.volume
    expected = exact * radius**2 / 5  # ∫ x² dV of a ball about its centre
    bound = 2 * cells.mixed_volume / exact * expected  # a cube's share is at most its volume times r²
    np.testing.assert_allclose(about_centre, np.eye(3) * expected, rtol=0, atol=bound)
    assert cells.samples <= 400_000 * 1.1


def test_nothing_outside_the_reach_is_sampled():
    calls = []

    def counted(points):
        calls.append(points)
        return np.zeros(len(points), dtype=np.int8)

    reach = np.array([[[0.0, 0.0, 0.0], [0.1, 0.1, 0.1]]])
    cells = region_moments(counted, np.zeros(3), np.ones(3), reach, reach, np.zeros(3))
    assert cells.volume == 0.0 and cells.mixed_volume == 0.0
    sampled = np.concatenate(calls)
    assert (sampled <= 0.1 + 1 / 8).all()  # only cubes touching the reach box
