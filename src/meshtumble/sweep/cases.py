"""The verdicts of many torque-free starts at once: the axis the polhode circles, the separatrix
margin, nearest axis, stability, polhode period, flip interval, flips.

Pure numerics (numpy in, arrays out, no I/O). The verdicts are those of ``meshtumble simulate``
(:func:`meshtumble.dynamics.analysis.analyze`, docs/stability.md §3 and §4), computed for a batch of
bodies from the vectorised exact solution (:class:`meshtumble.core.rigidbody.TorqueFreeSolution`)
without sampling the motion:

- encircled axis and margin: from D = L²/(2E) against I_mid
  (:func:`~meshtumble.dynamics.analysis.separatrix_margin`, the same function as simulate's), so
  the regions of a map of directions are bounded by the separatrices;
- nearest axis: the principal axis L(0) = I ω(0) is nearest (max if L = 0);
- stable: the polhode circles the nearest axis (or the body is at rest);
- flip interval: 2K/λ, for a start nearest the intermediate axis whose polhode circles the min or
  max axis (the tennis-racket flip: ω along the intermediate axis changes sign); NaN otherwise;
- flips: those sign changes in [0, duration]. In the working frame of the solution ω is
  (a1 cn u, ±a2 sn u, a3 dn u), u = λt + u0: ω along the intermediate axis vanishes at u = 2Kn.
  With am u0 = θ, tan θ = √(J2 ω2² |J3 − J2|) / √(J1 ω1² |J3 − J1|) (J3 the circulated moment;
  non-negative terms, no cancellation), the first zero lies F(θ | k²) or 2K − F ahead in u, as
  |ω2| falls or grows (its sign times that of ω2' from Euler's equations); F is Carlson's form
  with k'² as an argument, exact near the separatrix. The count is then floor((λD − d)/2K) + 1,
  the exact solution's own (:meth:`~meshtumble.core.rigidbody.TorqueFreeSolution.intermediate_axis_zeros`).

The motion is evaluated at unit spin: the verdicts do not depend on the spin's scale (Euler's
equations are homogeneous in ω; times scale as 1/|ω|), so a spin of 1e-200 or 1e9 rad/s neither
under- nor overflows. Symmetric bodies (moments equal within ``symmetry_tol``, by
:func:`meshtumble.core.inertia.classify_symmetry`) get simulate's symmetric verdict: free
precession, stable, no flips; their nearest "axis" is the symmetry axis, the equal-moment plane,
or any (a sphere).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import special

from ..core.inertia import classify_symmetry, symmetrized_moments
from ..core.rigidbody import TorqueFreeSolution, euler_rates
from ..dynamics.analysis import encircled_code, separatrix_margin

__all__ = ["ENCIRCLED_NAMES", "NEAREST_NAMES", "Verdicts", "fibonacci_directions", "symmetry_codes", "verdicts"]

#: names of ``Verdicts.encircled``'s codes 0 and 2 (−1: none)
ENCIRCLED_NAMES = {0: "min", 2: "max"}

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
    ``flip_interval`` (float64, s; NaN unless the start flips), ``flips`` (int64), ``encircled``
    (int8: 0 min, 2 max, −1 none), ``margin`` (float64, (D − I_mid)/I_mid; NaN at rest) and
    ``period`` (float64, the polhode period 4K/λ, s; NaN when ω is constant)."""

    nearest: np.ndarray
    stable: np.ndarray
    flip_interval: np.ndarray
    flips: np.ndarray
    encircled: np.ndarray
    margin: np.ndarray
    period: np.ndarray


def symmetry_codes(moments: np.ndarray, rtol: float) -> tuple[np.ndarray, np.ndarray]:
    """Per body (ascending moments, (B, 3)): 0 asymmetric, 1 axisymmetric, 2 spherical, and the
    symmetry axis (0 or 2; −1 if none), by :func:`meshtumble.core.inertia.classify_symmetry`
    (called once per distinct body: a sweep's chunk has one)."""
    moments = np.asarray(moments, dtype=float)
    unique, back = np.unique(moments, axis=0, return_inverse=True)
    codes = {"asymmetric": 0, "axisymmetric": 1, "spherical": 2}
    found = [classify_symmetry(row, rtol) for row in unique]
    kind = np.array([codes[name] for name, _ in found], dtype=np.int8)
    axis = np.array([-1 if a is None else a for _, a in found], dtype=np.int8)
    return kind[back.ravel()], axis[back.ravel()]


def _symmetrized(moments: np.ndarray, kind: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """The equal moments replaced by their mean, as simulate does before any method runs."""
    names = ("asymmetric", "axisymmetric", "spherical")
    out = np.empty_like(moments)
    for code in range(3):
        for a in (-1, 0, 2):
            rows = (kind == code) & (axis == a)
            if np.any(rows):
                out[rows] = [symmetrized_moments(m, names[code], None if a < 0 else a) for m in moments[rows]]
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
    # unit spin (module docstring); scaled by the largest component first so that no square underflows
    top = np.max(np.abs(omega0), axis=1, keepdims=True)
    scaled = np.divide(omega0, top, out=np.zeros_like(omega0), where=top > 0)
    size = np.linalg.norm(scaled, axis=1, keepdims=True)
    unit = np.divide(scaled, size, out=np.zeros_like(scaled), where=size > 0)
    spin = (top * size)[:, 0]  # |ω0|, rad/s (inf only beyond the floats)
    l0 = np.abs(moments * unit)
    nearest = np.where(l0.max(axis=1) > 0, np.argmax(l0, axis=1), 2).astype(np.int8)
    margin = separatrix_margin(moments, unit)
    encircled = encircled_code(moments, unit, margin).astype(np.int8)

    solution = TorqueFreeSolution(moments, unit)
    at_rest = ~np.isfinite(margin)
    stable = (encircled == nearest) | at_rest
    flipping = (kind == 0) & (nearest == 1) & (encircled >= 0) & (solution.regime == "circulating")
    with np.errstate(divide="ignore", invalid="ignore"):
        interval = solution.half_period / spin
        period = np.where(np.isfinite(solution.omega_period) & (encircled >= 0), solution.omega_period / spin, np.nan)
    flip_interval = np.where(flipping & np.isfinite(interval), interval, np.nan)

    flips = np.zeros(n, dtype=np.int64)
    counted = np.flatnonzero(flipping)
    if counted.size:
        flips[counted] = _flip_counts(
            moments[counted],
            unit[counted],
            solution.rate[counted] * spin[counted],
            solution.elliptic_k[counted],
            solution.complementary_modulus_squared[counted],
            duration,
        )

    symmetric = kind != 0
    if np.any(symmetric):
        stable = stable | symmetric
        s = axis.astype(np.intp)
        rows = np.arange(n)
        along = l0[rows, np.maximum(s, 0)]
        plane = np.sqrt(np.maximum(0.0, (l0 * l0).sum(axis=1) - along * along))
        code = np.where(kind == 2, 5, np.where(along >= plane, 3, 4))
        nearest = np.where(symmetric, code, nearest).astype(np.int8)
    return Verdicts(nearest, stable, flip_interval, flips, encircled, margin, period)


#: most flips a count holds (int64), and so the most ``spin × duration × rate`` a sweep may ask
MAX_FLIPS = 2**62


def _flip_counts(moments, unit, lam, big_k, mc, duration):
    """Sign changes of ω along the intermediate axis in [0, duration] of flipping bodies (unit ω0,
    ``lam`` the rate λ at the true spin, 1/s); counts beyond :data:`MAX_FLIPS` are refused."""
    rows = np.arange(moments.shape[0])
    c = np.where(np.asarray(separatrix_margin(moments, unit)) > 0, 2, 0)
    o = 2 - c  # the extreme axis L does not circulate
    j1, j2, j3 = moments[rows, o], moments[:, 1], moments[rows, c]
    w1, w2 = unit[rows, o], unit[:, 1]
    x1 = j1 * w1 * w1 * np.abs(j3 - j1)
    x2 = j2 * w2 * w2 * np.abs(j3 - j2)
    theta = np.arctan2(np.sqrt(x2), np.sqrt(x1))
    s, co = np.sin(theta), np.cos(theta)
    f = s * special.elliprf(co * co, co * co + mc * s * s, 1.0)  # F(θ | 1 − k'²)
    growing = w2 * euler_rates(moments, unit)[:, 1] > 0  # |sn| grows, |cn| falls
    ahead = np.where(growing, 2.0 * big_k - f, f)
    count = np.floor((lam * duration - ahead) / (2.0 * big_k)) + 1.0
    count = np.where(lam * duration >= ahead, count, 0.0)
    if np.any(count > MAX_FLIPS):
        raise ValueError(f"more than {MAX_FLIPS:.3g} flips in one start: too many to count")
    return count.astype(np.int64)
