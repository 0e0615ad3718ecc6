"""Invariants of a rigid body in its principal frame, the torque-free Euler equations, and the one
check of principal moments and of a batch of bodies (one body or B of them) every solver uses.

SI throughout: principal moments in kg·m², ω in rad/s (part frame, principal axes), attitudes as
scalar-first unit quaternions mapping part-frame vectors to the inertial frame
(:mod:`meshtumble.core.quaternion`).
"""

from __future__ import annotations

import numpy as np

from .. import quaternion as quat

__all__ = [
    "angular_momentum_norm",
    "as_bodies",
    "check_moments",
    "energy",
    "euler_rates",
    "inertial_angular_momentum",
]


def check_moments(moments, *, ascending: bool = False, single: bool = False, error: type[Exception] = ValueError):
    """Principal moments as a float array, refused unless finite and positive (the one check).

    Parameters
    ----------
    moments : array_like, shape (3,) or (B, 3)
        Principal moments, kg·m².
    ascending : bool
        Also refuse moments that are not in ascending order.
    single : bool
        Refuse anything but shape (3,) (one body).
    error : exception type
        Raised with a one-line message (the dynamics stage passes ``MeshtumbleError``).

    Returns
    -------
    ndarray, shape of ``moments``
    """
    moments = np.asarray(moments, dtype=float)
    if single and moments.shape != (3,):
        raise error(f"principal moments must be 3 positive numbers, got {moments}")
    if not np.all(np.isfinite(moments)) or np.any(moments <= 0):
        raise error(f"principal moments must be finite and positive, got {moments}")
    if ascending and np.any(np.diff(moments, axis=-1) < 0):
        raise error(f"principal moments must be ascending, got {moments}")
    return moments


def as_bodies(moments, omega0, q0=None) -> tuple[np.ndarray, np.ndarray, np.ndarray, bool]:
    """One body or a batch of B, as batches: the shape handling of every solver.

    Parameters
    ----------
    moments : array_like, shape (3,) or (B, 3)
        Principal moments, kg·m², finite and positive (:func:`check_moments`).
    omega0 : array_like, shape (3,) or (B, 3)
        Angular velocity at t = 0, rad/s, finite.
    q0 : array_like, shape (4,) or (B, 4), optional
        Attitude at t = 0, scalar first; identity by default (not normalised here).

    Returns
    -------
    moments, omega0 : ndarray, shape (B, 3)
    q0 : ndarray, shape (B, 4)
        A writable copy.
    batched : bool
        Whether any input had a batch axis (the solvers then return one too).
    """
    moments = np.asarray(moments, dtype=float)
    omega0 = np.asarray(omega0, dtype=float)
    batched = moments.ndim == 2 or omega0.ndim == 2 or (q0 is not None and np.ndim(q0) == 2)
    shape = np.broadcast_shapes(moments.shape, omega0.shape)
    if shape[-1] != 3 or len(shape) > 2:
        raise ValueError(f"moments and omega0 must have shape (3,) or (B, 3), got {shape}")
    moments = check_moments(np.broadcast_to(moments, shape).reshape(-1, 3))
    omega0 = np.broadcast_to(omega0, shape).reshape(-1, 3)
    if not np.all(np.isfinite(omega0)):
        raise ValueError("omega0 must be finite")
    q0 = quat.identity((moments.shape[0],)) if q0 is None else np.asarray(q0, dtype=float)
    if q0.shape[-1:] != (4,) or q0.ndim > 2 or (q0.ndim == 2 and q0.shape[0] not in (1, moments.shape[0])):
        raise ValueError("q0 must have shape (4,) or (B, 4) matching the bodies")
    return moments, omega0, np.broadcast_to(q0, (moments.shape[0], 4)).copy(), batched


def energy(moments: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """Rotational kinetic energy ``E = ½ Σ Iᵢ ωᵢ²`` in J.

    Parameters
    ----------
    moments : array_like, shape (..., 3)
        Principal moments, kg·m².
    omega : array_like, shape (..., 3)
        Body angular velocity in the principal frame, rad/s.

    Returns
    -------
    ndarray, shape (...)
    """
    moments = np.asarray(moments, dtype=float)
    omega = np.asarray(omega, dtype=float)
    return 0.5 * np.sum(moments * omega * omega, axis=-1)


def angular_momentum_norm(moments: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """``|L| = |I ω|`` in kg·m²/s. Shapes as in :func:`energy`."""
    moments = np.asarray(moments, dtype=float)
    return np.linalg.norm(moments * np.asarray(omega, dtype=float), axis=-1)


def inertial_angular_momentum(moments: np.ndarray, omega: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Angular momentum in the inertial frame, ``R(q) I ω`` in kg·m²/s.

    Parameters
    ----------
    moments : array_like, shape (..., 3)
    omega : array_like, shape (..., 3)
    q : array_like, shape (..., 4)
        Body-to-inertial attitude, scalar first.

    Returns
    -------
    ndarray, shape (..., 3)
        Constant in time for a torque-free body; the test that catches wrong kinematics.
    """
    moments = np.asarray(moments, dtype=float)
    return quat.rotate(q, moments * np.asarray(omega, dtype=float))


def euler_rates(moments: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """Torque-free Euler equations ``ω' = I⁻¹ (I ω × ω)`` in the principal frame, rad/s².

    ``I1 ω1' = (I2 − I3) ω2 ω3`` and cyclic (Landau & Lifshitz §36, eq. 36.5).

    Parameters
    ----------
    moments : array_like, shape (..., 3)
    omega : array_like, shape (..., 3)

    Returns
    -------
    ndarray, shape (..., 3)
    """
    i1, i2, i3 = np.moveaxis(np.asarray(moments, dtype=float), -1, 0)
    w1, w2, w3 = np.moveaxis(np.asarray(omega, dtype=float), -1, 0)
    return np.stack(((i2 - i3) / i1 * w2 * w3, (i3 - i1) / i2 * w3 * w1, (i1 - i2) / i3 * w1 * w2), axis=-1)
