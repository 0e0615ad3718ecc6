"""Scalar-first unit quaternions on numpy arrays, vectorised over leading axes.

Convention: ``q = (q0, q1, q2, q3) = (w, x, y, z)``, scalar first, Hamilton product,
active rotation ``v' = q ⊗ (0, v) ⊗ q*``. An attitude quaternion maps body-frame vectors to
the inertial frame, and its body-rate kinematics is ``q' = ½ q ⊗ (0, ω)``.
scipy's ``Rotation.as_quat()`` (and Rerun) are scalar LAST: convert at that edge only.

Every function accepts arrays of shape ``(..., 4)`` (and ``(..., 3)`` for vectors) and
broadcasts the leading axes.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "conjugate",
    "from_axis_angle",
    "from_rotation_matrix",
    "from_rotation_vector",
    "identity",
    "multiply",
    "normalize",
    "rotate",
    "slerp",
    "to_rotation_matrix",
]


def identity(shape: tuple[int, ...] = ()) -> np.ndarray:
    """Identity quaternions of shape ``shape + (4,)``."""
    q = np.zeros(tuple(shape) + (4,))
    q[..., 0] = 1.0
    return q


def multiply(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Hamilton product ``p ⊗ q``.

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Scalar-first quaternions; leading axes broadcast.

    Returns
    -------
    ndarray, shape (..., 4)
        The rotation ``q`` followed by ``p`` when both are unit quaternions.
    """
    p = np.asarray(p, dtype=float)
    q = np.asarray(q, dtype=float)
    p0, p1, p2, p3 = np.moveaxis(p, -1, 0)
    q0, q1, q2, q3 = np.moveaxis(q, -1, 0)
    return np.stack(
        (
            p0 * q0 - p1 * q1 - p2 * q2 - p3 * q3,
            p0 * q1 + p1 * q0 + p2 * q3 - p3 * q2,
            p0 * q2 - p1 * q3 + p2 * q0 + p3 * q1,
            p0 * q3 + p1 * q2 - p2 * q1 + p3 * q0,
        ),
        axis=-1,
    )


def conjugate(q: np.ndarray) -> np.ndarray:
    """Conjugate ``(q0, -q1, -q2, -q3)``, the inverse of a unit quaternion. Shape (..., 4)."""
    q = np.asarray(q, dtype=float)
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def normalize(q: np.ndarray) -> np.ndarray:
    """``q / |q|`` along the last axis. Shape (..., 4)."""
    q = np.asarray(q, dtype=float)
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def to_rotation_matrix(q: np.ndarray) -> np.ndarray:
    """Rotation matrix of a unit quaternion.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Scalar-first unit quaternion (not renormalised here).

    Returns
    -------
    ndarray, shape (..., 3, 3)
        ``R`` with ``R @ v == rotate(q, v)``.
    """
    q = np.asarray(q, dtype=float)
    w, x, y, z = np.moveaxis(q, -1, 0)
    xx, yy, zz = x * x, y * y, z * z
    xy, xz, yz = x * y, x * z, y * z
    wx, wy, wz = w * x, w * y, w * z
    rows = (
        (1 - 2 * (yy + zz), 2 * (xy - wz), 2 * (xz + wy)),
        (2 * (xy + wz), 1 - 2 * (xx + zz), 2 * (yz - wx)),
        (2 * (xz - wy), 2 * (yz + wx), 1 - 2 * (xx + yy)),
    )
    return np.stack([np.stack(row, axis=-1) for row in rows], axis=-2)


def from_rotation_matrix(matrix: np.ndarray) -> np.ndarray:
    """Unit quaternion of a proper rotation matrix (Shepperd's method, no loss near 180°).

    Parameters
    ----------
    matrix : array_like, shape (..., 3, 3)
        Proper orthogonal matrices.

    Returns
    -------
    ndarray, shape (..., 4)
        Scalar-first unit quaternion with a non-negative scalar part where possible
        (``q`` and ``-q`` are the same rotation).
    """
    m = np.asarray(matrix, dtype=float)
    trace = m[..., 0, 0] + m[..., 1, 1] + m[..., 2, 2]
    # Four candidate (unnormalised) quaternions, each accurate when its leading term is large.
    candidates = np.stack(
        (
            np.stack(
                (1 + trace, m[..., 2, 1] - m[..., 1, 2], m[..., 0, 2] - m[..., 2, 0], m[..., 1, 0] - m[..., 0, 1]),
                axis=-1,
            ),
            np.stack(
                (
                    m[..., 2, 1] - m[..., 1, 2],
                    1 + 2 * m[..., 0, 0] - trace,
                    m[..., 0, 1] + m[..., 1, 0],
                    m[..., 0, 2] + m[..., 2, 0],
                ),
                axis=-1,
            ),
            np.stack(
                (
                    m[..., 0, 2] - m[..., 2, 0],
                    m[..., 0, 1] + m[..., 1, 0],
                    1 + 2 * m[..., 1, 1] - trace,
                    m[..., 1, 2] + m[..., 2, 1],
                ),
                axis=-1,
            ),
            np.stack(
                (
                    m[..., 1, 0] - m[..., 0, 1],
                    m[..., 0, 2] + m[..., 2, 0],
                    m[..., 1, 2] + m[..., 2, 1],
                    1 + 2 * m[..., 2, 2] - trace,
                ),
                axis=-1,
            ),
        ),
        axis=-2,
    )
    leading = np.stack((trace, m[..., 0, 0], m[..., 1, 1], m[..., 2, 2]), axis=-1)
    best = np.argmax(leading, axis=-1)
    q = np.take_along_axis(candidates, best[..., None, None], axis=-2)[..., 0, :]
    q = normalize(q)
    return np.where(q[..., :1] < 0, -q, q)


def from_axis_angle(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """Quaternion of a rotation by ``angle`` (rad) about ``axis`` (normalised here).

    Parameters
    ----------
    axis : array_like, shape (..., 3)
        Rotation axis, any non-zero length.
    angle : array_like, shape (...)
        Right-handed rotation angle in radians.

    Returns
    -------
    ndarray, shape (..., 4)
    """
    axis = np.asarray(axis, dtype=float)
    angle = np.asarray(angle, dtype=float)
    unit = axis / np.linalg.norm(axis, axis=-1, keepdims=True)
    half = 0.5 * angle[..., None]
    return np.concatenate((np.cos(half), np.sin(half) * unit), axis=-1)


def from_rotation_vector(rotation_vector: np.ndarray) -> np.ndarray:
    """Quaternion ``exp(½ (0, v))`` of the rotation vector ``v`` (axis × angle, rad).

    Exact and NaN-free at ``v = 0`` (identity).

    Parameters
    ----------
    rotation_vector : array_like, shape (..., 3)

    Returns
    -------
    ndarray, shape (..., 4)
    """
    v = np.asarray(rotation_vector, dtype=float)
    angle = np.linalg.norm(v, axis=-1, keepdims=True)
    half = 0.5 * angle
    # sin(θ/2)/θ, written with sinc so it stays exact at θ = 0.
    scale = 0.5 * np.sinc(half / np.pi)
    return np.concatenate((np.cos(half), scale * v), axis=-1)


def rotate(q: np.ndarray, vectors: np.ndarray) -> np.ndarray:
    """Apply the rotation of unit quaternion ``q`` to ``vectors``: ``q ⊗ (0, v) ⊗ q*``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
    vectors : array_like, shape (..., 3)
        Leading axes broadcast against those of ``q``.

    Returns
    -------
    ndarray, shape (..., 3)
    """
    q = np.asarray(q, dtype=float)
    v = np.asarray(vectors, dtype=float)
    w = q[..., :1]
    u = q[..., 1:]
    # v' = v + 2 w (u × v) + 2 u × (u × v), valid for unit q.
    uv = np.cross(u, v)
    return v + 2.0 * (w * uv + np.cross(u, uv))


def slerp(q0: np.ndarray, q1: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Spherical linear interpolation from ``q0`` to ``q1`` at fractions ``s``, the shorter way.

    ``q1`` is taken on ``q0``'s side (its sign flipped where their dot product is negative), so the
    rotation turns by the smaller angle. The weights ``sin((1 − s) θ)/sin θ`` and ``sin(s θ)/sin θ``
    are written with ``sinc``, and the angle θ between the two as 4-vectors is
    ``2 atan2(|q0 − q1|, |q0 + q1|)``: exact down to θ = 0 (equal rotations), with no cut-off to a
    linear blend.

    Parameters
    ----------
    q0, q1 : array_like, shape (..., 4)
        Unit quaternions (scalar first); leading axes broadcast.
    s : array_like, shape (...)
        Fractions, 0 at ``q0`` and 1 at ``q1``; broadcast against the leading axes.

    Returns
    -------
    ndarray, shape (..., 4)
        Unit quaternions.
    """
    q0 = np.asarray(q0, dtype=float)
    q1 = np.asarray(q1, dtype=float)
    s = np.asarray(s, dtype=float)[..., None]
    q1 = np.where(np.sum(q0 * q1, axis=-1, keepdims=True) < 0, -q1, q1)
    apart, together = np.linalg.norm(q0 - q1, axis=-1, keepdims=True), np.linalg.norm(q0 + q1, axis=-1, keepdims=True)
    theta = 2.0 * np.arctan2(apart, together)  # the angle between q0 and q1 as 4-vectors, in [0, π/2]
    base = np.sinc(theta / np.pi)
    out = ((1.0 - s) * np.sinc((1.0 - s) * theta / np.pi) * q0 + s * np.sinc(s * theta / np.pi) * q1) / base
    return out / np.linalg.norm(out, axis=-1, keepdims=True)
