"""Scalar-first quaternion helpers: algebra, matrices, and agreement with scipy (scalar last)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.spatial.transform import Rotation

from meshtumble.core import quaternion as quat

finite = st.floats(-10, 10, allow_nan=False, allow_infinity=False)
vectors = arrays(float, 3, elements=finite)


def unit_quaternions(draw_vector):
    q = np.asarray(draw_vector, dtype=float)
    return q / np.linalg.norm(q)


quaternions = arrays(float, 4, elements=finite).filter(lambda q: np.linalg.norm(q) > 1e-3).map(unit_quaternions)


def to_scipy(q):
    """Scalar-first to scipy's scalar-last."""
    return Rotation.from_quat(np.roll(q, -1, axis=-1))


@settings(max_examples=200, deadline=None)
@given(quaternions, vectors)
def test_rotate_matches_matrix_and_scipy(q, v):
    expected = to_scipy(q).apply(v)
    np.testing.assert_allclose(quat.rotate(q, v), expected, atol=1e-12)
    np.testing.assert_allclose(quat.to_rotation_matrix(q) @ v, expected, atol=1e-12)


@settings(max_examples=200, deadline=None)
@given(quaternions, quaternions, vectors)
def test_product_composes_rotations(p, q, v):
    composed = quat.rotate(quat.multiply(p, q), v)
    np.testing.assert_allclose(composed, quat.rotate(p, quat.rotate(q, v)), atol=1e-11)


@settings(max_examples=200, deadline=None)
@given(quaternions)
def test_matrix_round_trip_and_conjugate(q):
    back = quat.from_rotation_matrix(quat.to_rotation_matrix(q))
    # q and -q are the same rotation
    assert min(np.abs(back - q).max(), np.abs(back + q).max()) < 1e-12
    np.testing.assert_allclose(quat.multiply(q, quat.conjugate(q)), [1, 0, 0, 0], atol=1e-14)


def test_from_rotation_matrix_near_half_turns():
    for axis in np.eye(3):
        for angle in (np.pi, np.pi - 1e-9, -np.pi + 1e-12):
            q = quat.from_axis_angle(axis, angle)
            back = quat.from_rotation_matrix(quat.to_rotation_matrix(q))
            assert min(np.abs(back - q).max(), np.abs(back + q).max()) < 1e-12


def test_axis_angle_and_rotation_vector():
    q = quat.from_axis_angle([0, 0, 2.0], np.pi / 2)
    np.testing.assert_allclose(quat.rotate(q, [1.0, 0, 0]), [0, 1, 0], atol=1e-15)
    np.testing.assert_allclose(quat.from_rotation_vector([0, 0, np.pi / 2]), q, atol=1e-15)
    np.testing.assert_array_equal(quat.from_rotation_vector(np.zeros(3)), [1, 0, 0, 0])
    tiny = quat.from_rotation_vector([1e-300, 0, 0])
    assert np.all(np.isfinite(tiny)) and tiny[0] == 1.0


def test_vectorised_over_leading_axes():
    rng = np.random.default_rng(1)
    q = quat.normalize(rng.normal(size=(5, 7, 4)))
    v = rng.normal(size=(7, 3))
    out = quat.rotate(q, v)
    assert out.shape == (5, 7, 3)
    np.testing.assert_allclose(out[2, 3], quat.rotate(q[2, 3], v[3]), atol=1e-15)
    assert quat.to_rotation_matrix(q).shape == (5, 7, 3, 3)
    assert quat.multiply(q, q[0]).shape == (5, 7, 4)
    np.testing.assert_allclose(
        quat.from_rotation_matrix(quat.to_rotation_matrix(q)) * np.sign(q[..., :1]), q, atol=1e-12
    )


@pytest.mark.parametrize("axis", range(3))
def test_body_rate_kinematics_sign(axis):
    """q' = ½ q ⊗ (0, ω) with q(t) = exp(t ω/2): a body-frame rate turns the body about its axis."""
    omega = np.zeros(3)
    omega[axis] = 0.7
    dt = 1e-6
    q = quat.from_axis_angle([0.3, -0.2, 0.9], 0.4)
    numeric = (quat.multiply(q, quat.from_rotation_vector(omega * dt)) - q) / dt
    analytic = 0.5 * quat.multiply(q, np.concatenate(([0.0], omega)))
    np.testing.assert_allclose(numeric, analytic, atol=1e-6)
