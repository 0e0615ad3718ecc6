"""Principal frames and Inventor-style rotation angles."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from meshtumble.core.inertia import (
    inventor_principal,
    principal_frame,
    rotation_from_deg,
    rotation_to_principal_deg,
)


def rotation(angles):
    """R = Rz·Ry·Rx for angles (rx, ry, rz) in radians (written out independently of the code)."""
    rx, ry, rz = angles
    cx, sx, cy, sy, cz, sz = np.cos(rx), np.sin(rx), np.cos(ry), np.sin(ry), np.cos(rz), np.sin(rz)
    return (
        np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
        @ np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
        @ np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    )


@settings(max_examples=100, deadline=None)
@given(moments=st.tuples(*[st.floats(0.1, 10.0)] * 3), ang=st.tuples(*[st.floats(-np.pi, np.pi)] * 3))
def test_principal_frame_is_right_handed_and_diagonalises(moments, ang):
    r = rotation(ang)
    inertia = r @ np.diag(moments) @ r.T
    values, axes = principal_frame(inertia)
    assert np.all(np.diff(values) >= 0)
    np.testing.assert_allclose(values, np.sort(moments), rtol=1e-10, atol=1e-12)
    assert np.linalg.det(axes) == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_allclose(axes @ axes.T, np.eye(3), atol=1e-12)
    np.testing.assert_allclose(axes.T @ np.diag(values) @ axes, inertia, atol=1e-10 * max(moments))


def test_equal_moments_pick_axes_nearest_the_part_axes():
    # a cylinder along z: Ixx = Iyy; any in-plane pair is principal, choose x and y themselves
    values, axes = principal_frame(np.diag([2.0, 2.0, 1.0]))
    np.testing.assert_allclose(values, [1.0, 2.0, 2.0])
    np.testing.assert_allclose(np.abs(axes), [[0, 0, 1], [1, 0, 0], [0, 1, 0]], atol=1e-15)
    assert np.linalg.det(axes) == pytest.approx(1.0)
    values, axes = principal_frame(np.diag([1.0, 3.0, 3.0]))
    np.testing.assert_allclose(np.abs(axes), np.eye(3), atol=1e-15)
    _, axes = principal_frame(np.eye(3) * 5.0)  # a sphere
    np.testing.assert_allclose(axes, np.eye(3))


@pytest.mark.parametrize("deg", [(10.0, 20.0, 30.0), (-25.0, 5.0, 40.0), (0.0, 0.0, 0.0), (30.0, -15.0, -5.0)])
def test_rotation_to_principal_recovers_the_rotation(deg):
    r = rotation(np.radians(deg))
    moments = np.array([0.3, 0.4, 0.1])  # I1 about x, I2 about y, I3 about z before rotating
    values, axes = principal_frame(r @ np.diag(moments) @ r.T)
    i123, inventor_axes = inventor_principal(values, axes)
    np.testing.assert_allclose(i123, moments, rtol=1e-12)
    np.testing.assert_allclose(inventor_axes, r.T, atol=1e-12)
    np.testing.assert_allclose(rotation_to_principal_deg(inventor_axes), deg, atol=1e-10)


def test_t_handle_like_tensor_shows_no_rotation():
    values, axes = principal_frame(np.diag([0.299, 0.408, 0.116]))
    np.testing.assert_allclose(values, [0.116, 0.299, 0.408])
    i123, inventor_axes = inventor_principal(values, axes)
    np.testing.assert_allclose(i123, [0.299, 0.408, 0.116])
    np.testing.assert_allclose(rotation_to_principal_deg(inventor_axes), 0.0, atol=1e-12)


@settings(max_examples=100, deadline=None)
@given(ang=st.tuples(st.floats(-179.0, 179.0), st.floats(-89.0, 89.0), st.floats(-179.0, 179.0)))
def test_rotation_from_deg_is_rz_ry_rx_and_inverts_rotation_to_principal(ang):
    r = rotation_from_deg(ang)
    np.testing.assert_allclose(r, rotation(np.radians(ang)), atol=1e-15)
    assert np.linalg.det(r) == pytest.approx(1.0)
    # rotation_to_principal_deg takes axes as rows: the columns of R
    np.testing.assert_allclose(rotation_to_principal_deg(r.T), ang, atol=1e-9)


def test_rotation_from_deg_by_hand():
    # 90° about z carries x onto y; 90° about x carries y onto z
    np.testing.assert_allclose(rotation_from_deg([0, 0, 90]) @ [1, 0, 0], [0, 1, 0], atol=1e-15)
    np.testing.assert_allclose(rotation_from_deg([90, 0, 0]) @ [0, 1, 0], [0, 0, 1], atol=1e-15)
    # Rx first, then Rz about the fixed z: x stays x under Rx, then goes to y
    np.testing.assert_allclose(rotation_from_deg([90, 0, 90]) @ [1, 0, 0], [0, 1, 0], atol=1e-15)


@pytest.mark.parametrize("turns", [1, 7, 2e15])
def test_rotation_from_deg_reduces_whole_turns_exactly(turns):
    """7.2e17° is exactly 2e15 turns: no rotation (converting to radians first gave a 44 % wrong
    tensor, found by a hostile try-out); 30° plus whole turns is 30°."""
    from meshtumble.core.inertia import rotation_from_deg

    np.testing.assert_array_equal(rotation_from_deg([360.0 * turns, 0.0, 0.0]), np.eye(3))
    np.testing.assert_allclose(
        rotation_from_deg([0.0, 0.0, 30.0 + 360.0 * turns if turns < 1e15 else 30.0]),
        rotation_from_deg([0.0, 0.0, 30.0]),
        atol=1e-13,
    )
