"""The verdicts of many torque-free starts at once: nearest axis, stability, flip interval, flips.

Pure numerics (numpy in, arrays out, no I/O). The verdicts are those of ``meshtumble simulate``
(:func:`meshtumble.dynamics.analysis.analyze`, docs/stability.md §3 and §4), computed for a batch of
bodies from the vectorised exact solution (:class:`meshtumble.core.rigidbody.TorqueFreeSolution`)
without sampling the motion:

- nearest axis: the principal axis L(0) = I ω(0) is nearest (max if L = 0);
- stable: nearest is not the intermediate axis and L circulates it (or the motion is stationary);
- flip interval: 2K/λ, the time between sign changes of ω along the nearest axis (NaN if stable);
- flips: those sign changes in [0, duration]. In the working frame of the solution ω is
  (a1 cn u, ±a2 sn u, a3 dn u), u = λt + u0: ω along the intermediate axis vanishes at u = 2Kn, along
  the extreme axis L does not circulate at u = K + 2Kn. With am u0 = θ, tan θ = √(J2 ω2² |J3 − J2|) /
  √(J1 ω1² |J3 − J1|) (J3 the circulated moment; non-negative terms, no cancellation), the first
  zero lies F(θ | k²) or 2K − F (sn), K − F or K + F (cn) ahead in u, as |ω2| falls or grows (its
  sign times that of ω2' from Euler's equations); F is Carlson's form with k'² as an argument, exact
  near the separatrix. The count is then floor((λD − d)/2K) + 1, the exact solution's own
  (:meth:`~meshtumble.core.rigidbody.TorqueFreeSolution.intermediate_axis_zeros`).

Symmetric bodies (moments equal within ``symmetry_tol``, as :func:`meshtumble.core.inertia.classify_symmetry`)
get simulate's symmetric verdict: free precession, stable, no flips; their nearest "axis" is the
symmetry axis, the equal-moment plane, or any (a sphere).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import special

from ..core.rigidbody import TorqueFreeSolution, euler_rates

__all__ = ["NEAREST_NAMES", "Verdicts", "fibonacci_directions", "symmetry_codes", "verdicts"]

#: codes of ``Verdicts.nearest``: the principal axes (ascending), then the symmetric verdicts
NEAREST_NAMES = ("min", "intermediate", "max", "symmetry axis", "equal-moment plane", "any")

#: the golden angle, rad: successive points of the Fibonacci lattice turn by it
GOLDEN_ANGLE = np.pi * (3.0 - np.sqrt(5.0))


def fibonacci_directions(n: int, start: int = 0, stop: int | None = None) -> np.ndarray:
    """Points ``start..stop`` of the Fibonacci lattice of ``n`` points on the unit sphere.

    Point i has z = 1 − (2i + 1)/n and longitude i·(golden angle): equal areas (4π/n) per point
    to O(1/n), no clustering at the poles. Every k-th point of it is again spread evenly.

    Returns
    -------
    ndarray, shape (stop − start, 3)
        Unit vectors.
    """
    stop = n if stop is None else stop
    i = np.arange(start, stop, dtype=np.float64)
    z = 1.0 - (2.0 * i + 1.0) / n
    r = np.sqrt(np.maximum(0.0, 1.0 - z * z))
    phi = GOLDEN_ANGLE * i
    return np.stack((r * np.cos(phi), r * np.sin(phi), z), axis=-1)


@dataclass(frozen=True)
class Verdicts:
    """Per body: ``nearest`` (int8, a code of :data:`NEAREST_NAMES`), ``stable`` (bool),
    ``flip_interval`` (float64, s; NaN when stable or not periodic), ``flips`` (int32)."""

    nearest: np.ndarray
    stable: np.ndarray
    flip_interval: np.ndarray
    flips: np.ndarray


def symmetry_codes(moments: np.ndarray, rtol: float) -> tuple[np.ndarray, np.ndarray]:
    """Per body (ascending moments, (B, 3)): 0 asymmetric, 1 axisymmetric, 2 spherical, and the
    symmetry axis (0 or 2; −1 if none), as :func:`meshtumble.core.inertia.classify_symmetry`."""
    i1, i2, i3 = moments.T
    spherical = i3 - i1 <= rtol * i3
    low = i2 - i1 <= rtol * i2
    high = i3 - i2 <= rtol * i3
    both = low & high
    closer_low = (i2 - i1) / i2 <= (i3 - i2) / i3
    low, high = np.where(both, closer_low, low), np.where(both, ~closer_low, high)
    kind = np.where(spherical, 2, np.where(low | high, 1, 0)).astype(np.int8)
    axis = np.where(kind == 1, np.where(low, 2, 0), -1).astype(np.int8)
    return kind, axis


def _symmetrized(moments: np.ndarray, kind: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """The equal moments replaced by their mean, as simulate does before any method runs."""
    out = moments.copy()
    sphere = kind == 2
    out[sphere] = moments[sphere].mean(axis=1, keepdims=True)
    low = (kind == 1) & (axis == 2)
    out[low, :2] = moments[low, :2].mean(axis=1, keepdims=True)
    high = (kind == 1) & (axis == 0)
    out[high, 1:] = moments[high, 1:].mean(axis=1, keepdims=True)
    return out


def verdicts(moments, omega0, duration: float, symmetry_tol: float = 1e-6) -> Verdicts:
    """The verdicts of torque-free motions from ``omega0`` over ``[0, duration]`` (module docstring).

    Parameters
    ----------
    moments : array_like, shape (3,) or (B, 3)
        Ascending principal moments, kg·m², positive.
    omega0 : array_like, shape (B, 3)
        Initial ω in principal axes, rad/s.
    duration : float
        s, ≥ 0.
    symmetry_tol : float
        Relative tolerance of equal moments (``--symmetry-tol``).

    Returns
    -------
    Verdicts
    """
    omega0 = np.asarray(omega0, dtype=float)
    moments = np.broadcast_to(np.asarray(moments, dtype=float), omega0.shape)
    kind, axis = symmetry_codes(moments, symmetry_tol)
    moments = _symmetrized(moments, kind, axis)
    n = omega0.shape[0]
    l0 = np.abs(moments * omega0)
    nearest = np.where(l0.max(axis=1) > 0, np.argmax(l0, axis=1), 2).astype(np.int8)

    solution = TorqueFreeSolution(moments, omega0)
    regime = solution.regime
    circulated = solution.circulated_axis
    stable = (nearest != 1) & ((circulated == nearest) | (regime == "stationary"))
    interval = solution.half_period
    flip_interval = np.where(~stable & np.isfinite(interval), interval, np.nan)

    flips = np.zeros(n, dtype=np.int32)
    counted = np.flatnonzero(~stable & (regime == "circulating") & (kind == 0))
    if counted.size:
        flips[counted] = _flip_counts(
            moments[counted],
            omega0[counted],
            nearest[counted],
            circulated[counted],
            solution.rate[counted],
            solution.elliptic_k[counted],
            solution.complementary_modulus_squared[counted],
            duration,
        )

    symmetric = kind != 0
    if np.any(symmetric):
        stable = stable | symmetric
        flip_interval = np.where(symmetric, np.nan, flip_interval)
        s = axis.astype(np.intp)
        rows = np.arange(n)
        along = l0[rows, np.maximum(s, 0)]
        plane = np.sqrt(np.maximum(0.0, (l0 * l0).sum(axis=1) - along * along))
        code = np.where(kind == 2, 5, np.where(along >= plane, 3, 4))
        nearest = np.where(symmetric, code, nearest).astype(np.int8)
    return Verdicts(nearest, stable, flip_interval, flips)


def _flip_counts(moments, omega0, nearest, circulated, lam, big_k, mc, duration):
    """Sign changes of ω along the nearest axis in [0, duration] of circulating unstable bodies."""
    rows = np.arange(moments.shape[0])
    c = circulated.astype(np.intp)
    o = 2 - c  # the extreme axis L does not circulate
    j1, j2, j3 = moments[rows, o], moments[:, 1], moments[rows, c]
    w1, w2 = omega0[rows, o], omega0[:, 1]
    x1 = j1 * w1 * w1 * np.abs(j3 - j1)
    x2 = j2 * w2 * w2 * np.abs(j3 - j2)
    theta = np.arctan2(np.sqrt(x2), np.sqrt(x1))
    s, co = np.sin(theta), np.cos(theta)
    f = s * special.elliprf(co * co, co * co + mc * s * s, 1.0)  # F(θ | 1 − k'²)
    growing = w2 * euler_rates(moments, omega0)[:, 1] > 0  # |sn| grows, |cn| falls
    ahead = np.where(
        nearest == 1,
        np.where(growing, 2.0 * big_k - f, f),
        np.where(growing, big_k - f, big_k + f),
    )
    count = np.floor((lam * duration - ahead) / (2.0 * big_k)) + 1.0
    return np.where(lam * duration >= ahead, count, 0.0).astype(np.int32)
