"""Invariants against closed forms, the Euler equations against I ω' = I ω × ω, and the one check
of moments and batches."""

import numpy as np
import pytest

from meshtumble.core import quaternion as quat
from meshtumble.core import rigidbody as rb


def test_energy_and_momentum_closed_forms():
    moments = np.array([1.0, 2.0, 4.0])
    omega = np.array([[1.0, 0.0, 0.0], [0.0, 3.0, 0.0], [1.0, 1.0, 1.0]])
    np.testing.assert_allclose(rb.energy(moments, omega), [0.5, 9.0, 3.5], rtol=1e-15)
    np.testing.assert_allclose(rb.angular_momentum_norm(moments, omega), [1.0, 6.0, np.sqrt(21.0)], rtol=1e-15)
    # a quarter turn about z takes L = (1, 0, 0) part-frame to (0, 1, 0) inertial
    q = quat.from_rotation_vector(np.array([0.0, 0.0, np.pi / 2]))
    np.testing.assert_allclose(rb.inertial_angular_momentum(moments, omega[0], q), [0.0, 1.0, 0.0], atol=1e-15)


def test_euler_rates_are_the_gyroscopic_term():
    rng = np.random.default_rng(5)
    moments, omega = rng.uniform(0.1, 2.0, (8, 3)), rng.normal(size=(8, 3))
    expected = np.cross(moments * omega, omega) / moments  # I ω' = (I ω) × ω
    np.testing.assert_allclose(rb.euler_rates(moments, omega), expected, rtol=1e-12, atol=1e-15)


def test_check_moments_is_the_one_refusal():
    np.testing.assert_array_equal(rb.check_moments([1, 2, 3], ascending=True, single=True), [1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="finite and positive"):
        rb.check_moments([[1.0, 2.0, 3.0], [1.0, 0.0, 3.0]])
    with pytest.raises(ValueError, match="finite and positive"):
        rb.check_moments([1.0, np.inf, 3.0])
    with pytest.raises(KeyError, match="ascending"):
        rb.check_moments([3.0, 2.0, 1.0], ascending=True, error=KeyError)
    with pytest.raises(ValueError, match="3 positive numbers"):
        rb.check_moments([[1.0, 2.0, 3.0]], single=True)
    rb.check_moments([3.0, 2.0, 1.0])  # any order unless asked


def test_as_bodies_broadcasts_one_or_many():
    moments, omega0, q0, batched = rb.as_bodies([1.0, 2.0, 3.0], [[1.0, 0, 0], [0, 1.0, 0]])
    assert batched and moments.shape == omega0.shape == (2, 3) and q0.shape == (2, 4)
    np.testing.assert_array_equal(q0, [[1.0, 0, 0, 0]] * 2)
    q0[0, 0] = 5.0  # a copy: the caller's identity is not touched
    _, _, q_single, batched = rb.as_bodies([1.0, 2.0, 3.0], [1.0, 0, 0], [0.0, 1.0, 0, 0])
    assert not batched and q_single.shape == (1, 4)
    for bad in (([1.0, 2.0], [1.0, 0]), ([1.0, 2.0, 3.0], [np.nan, 0, 0]), ([1.0, -2.0, 3.0], [1.0, 0, 0])):
        with pytest.raises(ValueError):
            rb.as_bodies(*bad)
    with pytest.raises(ValueError, match="q0"):
        rb.as_bodies([[1.0, 2.0, 3.0]] * 3, [1.0, 0, 0], [[1.0, 0, 0, 0]] * 2)
