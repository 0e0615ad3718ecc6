"""A run's start: the checked principal frame (:func:`check_frame`) and the article's initial
condition (:func:`initial_omega`). No printing, no file I/O."""

from __future__ import annotations

import numpy as np

from ..core import rigidbody
from ..errors import MeshtumbleError
from ..names import AXES, DEFAULT_AXIS, DEFAULT_PERTURB, DEFAULT_SPIN, PRINCIPAL_NAMES

__all__ = ["check_frame", "initial_omega"]


def check_frame(principal_moments, principal_axes) -> tuple[np.ndarray, np.ndarray]:
    """Ascending positive moments (3,) kg·m² and right-handed orthonormal axes (3, 3) as rows, or a refusal."""
    moments = rigidbody.check_moments(principal_moments, ascending=True, single=True, error=MeshtumbleError)
    axes = np.asarray(principal_axes, dtype=float)
    if axes.shape != (3, 3) or not np.allclose(axes @ axes.T, np.eye(3), atol=1e-9):
        raise MeshtumbleError("principal axes must be a 3x3 matrix of orthonormal rows")
    if np.linalg.det(axes) < 0:
        raise MeshtumbleError("principal axes must be right-handed (det = +1)")
    return moments, axes


def initial_omega(
    principal_moments,
    principal_axes,
    axis: str = DEFAULT_AXIS,
    spin: float = DEFAULT_SPIN,
    perturb: float = DEFAULT_PERTURB,
) -> np.ndarray:
    """The article's initial condition: ``spin`` about one axis, ``perturb`` about the others.

    Parameters
    ----------
    principal_moments : array_like, shape (3,)
        Ascending principal moments, kg·m².
    principal_axes : array_like, shape (3, 3)
        Unit principal axes as rows, in part coordinates, right-handed.
    axis : {"min", "intermediate", "max", "x", "y", "z"}
        Principal axis (the other two get ``perturb``) or part axis (the other two part axes
        get ``perturb``).
    spin, perturb : float
        rad/s. The article uses 4 and 0.1 (the defaults, those of ``meshtumble.options.RunOptions``).

    Returns
    -------
    ndarray, shape (3,)
        ω0 in PART axes, rad/s.
    """
    _, axes = check_frame(principal_moments, principal_axes)
    if axis not in AXES:
        raise MeshtumbleError(f"unknown axis {axis!r} (choose from {', '.join(AXES)})")
    index = AXES.index(axis) % 3
    omega = np.full(3, float(perturb))
    omega[index] = float(spin)
    return _aligned(axes).T @ omega if axis in PRINCIPAL_NAMES else omega


def _aligned(axes: np.ndarray) -> np.ndarray:
    """``axes`` (rows), or the signed permutation of the part axes they are within 1e-12 of: a
    part whose principal axes are its own gets the rates it was given (4, not 3.9999999999999996),
    the ~1e-16 of the eigenvectors' round-off not rotated into them."""
    snapped = np.round(axes)
    if np.max(np.abs(axes - snapped)) < 1e-12 and np.array_equal(np.abs(snapped).sum(axis=1), np.ones(3)):
        if np.array_equal(np.abs(snapped).sum(axis=0), np.ones(3)):
            return snapped
    return axes
