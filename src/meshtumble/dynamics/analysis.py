"""The torque-free analysis of a run, apart from its integration: which axis the motion encircles
(from energy and momentum), how far it is from the separatrix, its polhode period and cone, the
principal axis L(0) is nearest, the tennis-racket flips, the symmetric verdicts (free precession).

Torque-free motion is decided by ``D = L²/(2E)`` (Landau & Lifshitz §37): the polhode circles the
max axis when ``D > I2``, the min axis when ``D < I2``; ``D = I2`` is the separatrix. The margin
``(D − I2)/I2 = (L² − 2E·I2)/(2E·I2)`` is formed from ``I3 ω3² (I3 − I2) − I1 ω1² (I2 − I1)``
(two non-negative terms, no cancellation beyond theirs) and is independent of the spin's scale.
A flip — the tennis-racket flip — is a sign change of ω along the intermediate axis when the
spin started nearest it (L(0) closest to it) and the polhode circles the min or max axis: the
intermediate axis then turns over relative to L every 2K/λ.

Inputs are the simulated moments (ascending, kg·m², symmetrised), the initial ω (principal axes,
rad/s), the exact solution of that start (:class:`meshtumble.core.rigidbody.TorqueFreeSolution`)
and the samples; docs/stability.md §3 and §4. No printing, no I/O.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..names import PRINCIPAL_NAMES

__all__ = [
    "TorqueFreeAnalysis",
    "analyze",
    "encircled_code",
    "lists_flips",
    "nearest_axis_index",
    "separatrix_margin",
    "sign_changes",
]


@dataclass(frozen=True)
class TorqueFreeAnalysis:
    """The verdicts of :func:`analyze`; the fields of the same names of ``Simulation``."""

    nearest_axis: str
    stable: bool
    flip_interval: float | None
    flip_times: np.ndarray = field(repr=False)
    precession_rate: float | None = None
    encircled_axis: str | None = None
    separatrix_margin: float | None = None
    polhode_period: float | None = None
    cone_half_angle: float | None = None
    cone_half_angle_min: float | None = None


def separatrix_margin(moments: np.ndarray, omega0: np.ndarray) -> np.ndarray:
    """``(D − I2)/I2``, ``D = L²/(2E)``, of ascending moments (..., 3) kg·m² and ω (..., 3) rad/s
    (dimensionless, signed: > 0 the max axis is encircled, < 0 the min axis; NaN at zero spin).

    ω is scaled to unit largest component first: the margin does not depend on the spin's scale,
    and no square under- or overflows.
    """
    moments = np.asarray(moments, dtype=float)
    omega0 = np.asarray(omega0, dtype=float)
    top = np.max(np.abs(omega0), axis=-1, keepdims=True)
    w = np.divide(omega0, top, out=np.zeros_like(omega0), where=top > 0)
    i1, i2, i3 = np.moveaxis(moments, -1, 0)
    w1, w2, w3 = np.moveaxis(w, -1, 0)
    gap = i3 * w3 * w3 * (i3 - i2) - i1 * w1 * w1 * (i2 - i1)
    two_e = i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(two_e > 0, gap / (two_e * i2), np.nan)


def encircled_code(moments: np.ndarray, omega0: np.ndarray, margin: np.ndarray) -> np.ndarray:
    """The axis the polhode circles: 0 (min), 2 (max) or −1 (none: the separatrix, zero spin, a
    sphere, a steady spin in the plane of two equal moments or about a symmetry axis), per body
    (moments (..., 3) ascending kg·m², ω (..., 3) rad/s, margin (...) from :func:`separatrix_margin`)."""
    moments = np.asarray(moments, dtype=float)
    w1, w2, w3 = np.moveaxis(np.asarray(omega0, dtype=float), -1, 0)
    code = np.where(margin > 0, 2, np.where(margin < 0, 0, -1))
    low, high = moments[..., 0] == moments[..., 1], moments[..., 1] == moments[..., 2]
    about_symmetry_axis = (low & (w1 == 0) & (w2 == 0)) | (high & (w2 == 0) & (w3 == 0))
    return np.where(about_symmetry_axis | (low & high), -1, code)


def nearest_axis_index(moments: np.ndarray, omega0: np.ndarray) -> int:
    """Index (0, 1, 2: min, intermediate, max) of the principal axis L(0) = I ω(0) is nearest (max if L = 0)."""
    l0 = moments * omega0
    return int(np.argmax(np.abs(l0))) if np.any(l0) else 2


def lists_flips(moments: np.ndarray, omega0: np.ndarray, symmetry: str) -> bool:
    """Whether the exact flip times are listed: an asymmetric part with L(0) ≠ 0 nearest the intermediate axis."""
    return symmetry == "asymmetric" and bool(np.any(moments * omega0)) and nearest_axis_index(moments, omega0) == 1


def analyze(
    moments: np.ndarray,
    omega0: np.ndarray,
    symmetry: str,
    symmetry_axis: int | None,
    solution,
    t: np.ndarray,
    omega: np.ndarray,
    exact: bool,
) -> TorqueFreeAnalysis:
    """The torque-free verdicts of a run.

    Parameters
    ----------
    moments : ndarray, shape (3,)
        Ascending principal moments as simulated, kg·m².
    omega0 : ndarray, shape (3,)
        ω(0) in principal axes, rad/s.
    symmetry : {"asymmetric", "axisymmetric", "spherical"}
    symmetry_axis : int or None
        For an axisymmetric part, the index of the moment that differs.
    solution : TorqueFreeSolution
        The exact solution from ``omega0`` (one body).
    t : ndarray, shape (N,)
        Sample times, s.
    omega : ndarray, shape (N, 3)
        Sampled ω in principal axes, rad/s.
    exact : bool
        The samples are the exact solution: flip times are then listed exactly, not interpolated.

    Returns
    -------
    TorqueFreeAnalysis
    """
    l0 = moments * omega0
    precession = None
    margin = float(separatrix_margin(moments, omega0))
    code = int(encircled_code(moments, omega0, np.asarray(margin)))
    encircled = None if code < 0 else PRINCIPAL_NAMES[code]
    nearest = nearest_axis_index(moments, omega0)
    flips = False
    if symmetry == "asymmetric":
        nearest_name = PRINCIPAL_NAMES[nearest]
        stable = (encircled is not None and code == nearest) or not np.isfinite(margin)  # or at rest
        flips = nearest == 1 and encircled is not None  # the tennis-racket flip (module docstring)
        interval = float(solution.half_period[0])
        flip_interval = interval if flips and np.isfinite(interval) else None
    else:  # free precession (or none): neutrally stable, nothing flips
        stable, flip_interval = True, None
        if symmetry == "spherical":
            nearest_name, precession = "any", 0.0
        else:
            s = symmetry_axis
            plane = [1, 2] if s == 0 else [0, 1]
            across = float(np.linalg.norm(l0[plane]))
            nearest_name = "symmetry axis" if abs(l0[s]) >= across else "equal-moment plane"
            i_s, i_p = moments[s], moments[plane[0]]
            precession = float((i_s - i_p) / i_p * omega0[s]) + 0.0  # + 0.0: no −0.0
    if not flips:
        flip_times = np.empty(0)
    elif exact:
        flip_times = solution.intermediate_axis_zeros(t.max(), t.min())[0]
    else:
        flip_times = sign_changes(t, omega[:, 1])
    low, high = (float(x) for x in solution.cone_half_angles[0])
    period = float(solution.omega_period[0])
    moving = encircled is not None and high > 0 and np.isfinite(period)
    return TorqueFreeAnalysis(
        nearest_name,
        bool(stable),
        flip_interval,
        flip_times,
        precession,
        encircled_axis=encircled,
        separatrix_margin=margin if np.isfinite(margin) else None,
        polhode_period=period if moving else None,
        cone_half_angle=high if encircled is not None else None,
        cone_half_angle_min=low if encircled is not None else None,
    )


def sign_changes(t: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Linearly interpolated times (s) where ``values`` (N,) changes sign between samples ``t`` (N,)."""
    order = np.argsort(t, kind="stable")
    t, values = t[order], values[order]
    crossing = np.flatnonzero(np.signbit(values[:-1]) != np.signbit(values[1:]))
    v0, v1 = values[crossing], values[crossing + 1]
    return t[crossing] + (t[crossing + 1] - t[crossing]) * v0 / (v0 - v1)
