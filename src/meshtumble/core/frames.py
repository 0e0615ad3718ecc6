"""Rigid frames of robot descriptions: rotations from URDF's and MJCF's orientation attributes and
4×4 poses (pure numpy, radians, metres).

A pose ``T`` (4, 4) maps coordinates in a child frame to its parent's: ``p_parent = R p + t``.
"""

from __future__ import annotations

import numpy as np

from . import quaternion


def about_axis(axis: int, angle: float) -> np.ndarray:
    """(3, 3) rotation by ``angle`` (rad) about coordinate axis 0, 1 or 2 (right-handed)."""
    c, s = np.cos(angle), np.sin(angle)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    r = np.eye(3)
    r[i, i], r[i, j], r[j, i], r[j, j] = c, -s, s, c
    return r


def from_rpy(rpy) -> np.ndarray:
    """URDF's ``rpy``: roll about x, pitch about y, yaw about z, fixed axes: ``R = Rz(y) Ry(p) Rx(r)``."""
    roll, pitch, yaw = (float(v) for v in rpy)
    return about_axis(2, yaw) @ about_axis(1, pitch) @ about_axis(0, roll)


def from_euler(angles, sequence: str = "xyz") -> np.ndarray:
    """MJCF's ``euler`` under ``<compiler eulerseq>``: lower-case letters rotate about the moving
    (intrinsic) axes, upper-case about the fixed ones, in the order written."""
    r = np.eye(3)
    for letter, angle in zip(sequence, angles):
        step = about_axis("xyz".index(letter.lower()), float(angle))
        r = r @ step if letter.islower() else step @ r
    return r


def from_quaternion(q) -> np.ndarray:
    """(w, x, y, z), normalised here (MJCF normalises what it reads)."""
    q = np.asarray(q, dtype=float)
    return quaternion.to_rotation_matrix(q / np.linalg.norm(q))


def from_axis_angle(axis, angle: float) -> np.ndarray:
    """Rotation by ``angle`` (rad) about ``axis`` (normalised here)."""
    a = np.asarray(axis, dtype=float)
    return quaternion.to_rotation_matrix(
        quaternion.from_axis_angle(a / np.linalg.norm(a), np.asarray(angle, dtype=float))
    )


def from_xyaxes(values) -> np.ndarray:
    """MJCF's ``xyaxes``: the frame's x axis and (orthogonalised) y axis; z = x × y."""
    x = np.asarray(values[:3], dtype=float)
    y = np.asarray(values[3:6], dtype=float)
    x = x / np.linalg.norm(x)
    y = y - x * float(x @ y)
    y = y / np.linalg.norm(y)
    return np.column_stack([x, y, np.cross(x, y)])


def from_zaxis(values) -> np.ndarray:
    """MJCF's ``zaxis``: the minimal rotation that carries (0, 0, 1) onto ``values``."""
    z = np.asarray(values, dtype=float)
    z = z / np.linalg.norm(z)
    axis = np.cross([0.0, 0.0, 1.0], z)
    sine = float(np.linalg.norm(axis))
    if sine < 1e-15:
        return np.eye(3) if z[2] > 0 else about_axis(0, np.pi)
    return from_axis_angle(axis, float(np.arctan2(sine, z[2])))


def pose(rotation: np.ndarray | None = None, translation=None) -> np.ndarray:
    """(4, 4) pose of ``rotation`` (default identity) and ``translation`` (default zero)."""
    t = np.eye(4)
    if rotation is not None:
        t[:3, :3] = rotation
    if translation is not None:
        t[:3, 3] = np.asarray(translation, dtype=float)
    return t


def to_rpy(rotation: np.ndarray) -> np.ndarray:
    """URDF's ``rpy`` (3,), rad, of a rotation: the inverse of :func:`from_rpy` (pitch in
    [−π/2, π/2]; at ±π/2 the roll is taken as zero and the yaw carries the rest)."""
    r = np.asarray(rotation, dtype=float)
    pitch = float(np.arctan2(-r[2, 0], np.hypot(r[0, 0], r[1, 0])))
    if np.hypot(r[0, 0], r[1, 0]) < 1e-12:
        return np.array([0.0, pitch, float(np.arctan2(-r[0, 1], r[1, 1]))])
    return np.array([float(np.arctan2(r[2, 1], r[2, 2])), pitch, float(np.arctan2(r[1, 0], r[0, 0]))])
