"""The quaternion convention the video's frames rely on (moved from tests/test_video.py)."""

from __future__ import annotations

import numpy as np

from meshtumble.core.quaternion import to_rotation_matrix


def test_rotation_matrix_of_a_quarter_turn_about_z():
    """The frames rotate the mesh by ``core.quaternion.to_rotation_matrix``: part to inertial."""
    angle = np.pi / 2
    q = np.array([[np.cos(angle / 2), 0.0, 0.0, np.sin(angle / 2)]])
    R = to_rotation_matrix(q)[0]
    np.testing.assert_allclose(R @ [1, 0, 0], [0, 1, 0], atol=1e-12)


def _scalar_first(rotation):
    x, y, z, w = rotation.as_quat().T
    return np.stack([w, x, y, z], axis=-1)


def test_the_one_slerp_against_scipys():
    """``core.quaternion.slerp`` against scipy's ``Slerp`` (an independent implementation), over
    pairs of random rotations, either sign of the second one (the shorter way either way)."""
    from scipy.spatial.transform import Rotation, Slerp

    from meshtumble.core.quaternion import slerp

    rng = np.random.default_rng(24)
    starts, ends = Rotation.random(50, random_state=rng), Rotation.random(50, random_state=rng)
    fractions = rng.uniform(0, 1, 50)
    expected = np.array(
        [_scalar_first(Slerp([0, 1], Rotation.concatenate([a, b]))(s)) for a, b, s in zip(starts, ends, fractions)]
    )
    for sign in (1.0, -1.0):
        ours = slerp(_scalar_first(starts), sign * _scalar_first(ends), fractions)
        ours = ours * np.sign(np.sum(ours * expected, axis=1))[:, None]  # q and −q are one rotation
        np.testing.assert_allclose(ours, expected, atol=1e-12)


def test_slerp_is_exact_at_its_ends_and_for_equal_or_nearly_equal_rotations():
    from meshtumble.core.quaternion import from_axis_angle, slerp

    q0 = from_axis_angle(np.array([0.0, 0.0, 1.0]), np.array(0.3))
    q1 = from_axis_angle(np.array([0.0, 0.0, 1.0]), np.array(0.9))
    np.testing.assert_allclose(slerp(q0, q1, np.array([0.0, 1.0])), [q0, q1], atol=1e-15)
    np.testing.assert_allclose(
        slerp(q0, q1, 0.5), from_axis_angle(np.array([0.0, 0.0, 1.0]), np.array(0.6)), atol=1e-15
    )
    same = slerp(q0, q0, np.array([0.0, 0.25, 1.0]))  # θ = 0: no NaN, no cut-off
    assert np.all(np.isfinite(same))
    np.testing.assert_allclose(same, np.tile(q0, (3, 1)), rtol=0, atol=3e-16)
    tiny = from_axis_angle(np.array([1.0, 0.0, 0.0]), np.array(1e-12))
    halfway = slerp(np.array([1.0, 0.0, 0.0, 0.0]), tiny, 0.5)
    np.testing.assert_allclose(halfway, from_axis_angle(np.array([1.0, 0.0, 0.0]), np.array(5e-13)), rtol=0, atol=1e-20)
