"""The bodies of a sweep: the part's principal frame, and samples of it under uncertain densities
or moments (``--density-spread``, ``--moments-spread``).

Sample 0 is always the part as analyzed; samples 1… are drawn (numpy's PCG64, ``seed``):

- density spread s: each part's density times 1 + s·N(0, 1), independently (an assembly's parts;
  point masses kept), the totals recombined (:func:`meshtumble.core.assembly.combine`) and their
  principal frame found again. A one-material part only scales: its moment *ratios*, hence every
  verdict, do not change (Euler's equations are homogeneous in I), only E and |L|;
- moments spread s: each principal moment times 1 + s·N(0, 1), independently, in the part's
  principal axes (re-sorted ascending, the frame kept right-handed); draws that are not a real
  body's moments (a moment ≤ 0, or I1 + I2 < I3) are drawn again.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import MeshtumbleError

__all__ = ["MAX_SPREAD", "Samples", "parse_spread", "samples_of"]

#: largest relative spread accepted (a standard deviation), as a fraction
MAX_SPREAD = 0.25


def parse_spread(text: str | None, option: str) -> float:
    """``'2%'`` or ``'0.02'`` as the fraction 0.02; refused in one line naming ``option``."""
    if text is None:
        return 0.0
    raw = text.strip()
    try:
        value = float(raw[:-1]) / 100.0 if raw.endswith("%") else float(raw)
    except ValueError:
        raise MeshtumbleError(f"{option} {text!r}: expected a relative spread such as 2% or 0.02") from None
    if not (np.isfinite(value) and 0.0 <= value <= MAX_SPREAD):
        raise MeshtumbleError(f"{option} {text!r}: must be between 0 and {MAX_SPREAD:.0%}")
    return value


@dataclass(frozen=True)
class Samples:
    """``moments`` (S, 3) ascending, kg·m²; ``axes`` (S, 3, 3) principal axes as rows (part
    coordinates, right-handed); ``density_factor`` (S, P) each part's density factor (1 for sample 0)."""

    moments: np.ndarray
    axes: np.ndarray
    density_factor: np.ndarray


def _frame(tensor: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    from ..core.inertia import principal_frame

    return principal_frame(tensor)


def samples_of(analysis, count: int, density_spread: float, moments_spread: float, seed: int = 0) -> Samples:
    """``count`` samples of ``analysis`` (a :class:`meshtumble.massprops.Analysis`), sample 0 the part itself."""
    if count < 1:
        raise MeshtumbleError(f"--samples {count}: must be at least 1")
    p = analysis.properties
    rng = np.random.default_rng(seed)
    components = analysis.components or (p,)
    n_parts = len(components)
    moments = np.empty((count, 3))
    axes = np.empty((count, 3, 3))
    factors = np.ones((count, n_parts))
    moments[0], axes[0] = p.principal_moments, p.principal_axes
    for s in range(1, count):
        tensor, base_moments, base_axes = p.inertia_centroid, p.principal_moments, p.principal_axes
        if density_spread > 0:
            factors[s] = np.maximum(1e-6, 1.0 + density_spread * rng.standard_normal(n_parts))
            tensor = _recombined(analysis, components, factors[s])
            base_moments, base_axes = _frame(tensor)
        m = base_moments
        if moments_spread > 0:
            for _ in range(1000):
                m = base_moments * (1.0 + moments_spread * rng.standard_normal(3))
                ms = np.sort(m)
                if ms[0] > 0 and ms[0] + ms[1] >= ms[2]:
                    break
            else:  # pragma: no cover - needs a spread near MAX_SPREAD on a flat part
                raise MeshtumbleError("--moments-spread: too wide to draw a real body's moments")
        order = np.argsort(m, kind="stable")
        frame = base_axes[order]
        if np.linalg.det(frame) < 0:
            frame[1] = -frame[1]
        moments[s], axes[s] = m[order], frame
    return Samples(moments, axes, factors)


def _recombined(analysis, components, factors: np.ndarray) -> np.ndarray:
    """The tensor about the centre of gravity with each part's density scaled by ``factors``."""
    from ..core.assembly import combine

    points = analysis.assembly.point_masses if analysis.assembly is not None else ()
    totals = combine(
        [c.mass * f for c, f in zip(components, factors)],
        [c.centroid for c in components],
        [c.inertia_centroid * f for c, f in zip(components, factors)],
        [m.mass for m in points],
        [m.at for m in points],
    )
    return totals.inertia_centroid
