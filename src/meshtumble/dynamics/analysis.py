"""The torque-free analysis of a run, apart from its integration: the principal axis L(0) is
nearest, whether the motion is stable about it, the flip interval and flip times, the symmetric
verdicts (free precession, its rate).

Inputs are the simulated moments (ascending, kg·m², symmetrised), the initial ω (principal axes,
rad/s), the exact solution of that start (:class:`meshtumble.core.rigidbody.TorqueFreeSolution`)
and the samples; docs/stability.md §3 and §4. No printing, no I/O.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..names import PRINCIPAL_NAMES

__all__ = ["TorqueFreeAnalysis", "analyze", "lists_flips", "nearest_axis_index", "sign_changes"]


@dataclass(frozen=True)
class TorqueFreeAnalysis:
    """The verdicts of :func:`analyze`; the fields of the same names of ``Simulation``."""

    nearest_axis: str
    stable: bool
    flip_interval: float | None
    flip_times: np.ndarray = field(repr=False)
    precession_rate: float | None = None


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
    if symmetry == "asymmetric":
        nearest = nearest_axis_index(moments, omega0)
        nearest_name = PRINCIPAL_NAMES[nearest]
        circulated = int(solution.circulated_axis[0])
        stable = nearest != 1 and (circulated == nearest or solution.regime[0] == "stationary")
        interval = float(solution.half_period[0])
        flip_interval = None if stable or not np.isfinite(interval) else interval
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
    if stable:
        flip_times = np.empty(0)
    elif exact and nearest == 1:
        flip_times = solution.intermediate_axis_zeros(t.max(), t.min())[0]
    else:
        flip_times = sign_changes(t, omega[:, nearest])
    return TorqueFreeAnalysis(nearest_name, bool(stable), flip_interval, flip_times, precession)


def sign_changes(t: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Linearly interpolated times (s) where ``values`` (N,) changes sign between samples ``t`` (N,)."""
    order = np.argsort(t, kind="stable")
    t, values = t[order], values[order]
    crossing = np.flatnonzero(np.signbit(values[:-1]) != np.signbit(values[1:]))
    v0, v1 = values[crossing], values[crossing + 1]
    return t[crossing] + (t[crossing + 1] - t[crossing]) * v0 / (v0 - v1)
