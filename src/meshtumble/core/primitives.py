"""Closed-form solids and the moments of placed solids (pure numpy, SI).

A solid of uniform unit density is held as :class:`SolidMoments`: its volume, its centroid and
its second central moment ``C = ∫ (r − c)(r − c)ᵀ dV``. The inertia tensor at density ρ is
``ρ (tr(C) E − C)`` (tensor convention, ``Ixy = −∫ x y dm``). Moments are what transform simply:
a scale ``S`` (any diagonal, mirror included) gives ``|det S| S C S``, a rotation ``R`` gives
``R C Rᵀ``, and solids placed in one frame add with the parallel-axis shift of ``C``.

The primitives are those of URDF and MJCF, centred at their own origin, the axis of the round
ones along z: a box of full edge lengths, a cylinder and a capsule of radius and cylinder length
(the capsule's two hemispherical caps beyond it), a sphere and an ellipsoid of radii.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .triangles import SurfaceIntegrals


@dataclass(frozen=True, eq=False)
class SolidMoments:
    """A solid of unit density: volume, centroid and second central moment.

    Attributes
    ----------
    volume : float
        m³ (positive).
    centroid : ndarray, shape (3,)
        m.
    second : ndarray, shape (3, 3)
        ``∫ (r − c)(r − c)ᵀ dV``, m⁵, symmetric.
    """

    volume: float
    centroid: np.ndarray
    second: np.ndarray

    def inertia(self, density: float) -> np.ndarray:
        """(3, 3) tensor about the centroid at ``density`` (kg/m³), kg·m², tensor convention."""
        return density * (np.trace(self.second) * np.eye(3) - self.second)


def _centred(volume: float, diagonal) -> SolidMoments:
    return SolidMoments(float(volume), np.zeros(3), np.diag(np.asarray(diagonal, dtype=float) * volume))


def box(size) -> SolidMoments:
    """A box of full edge lengths ``size`` (3,), m: ``C = V/12 diag(a², b², c²)``."""
    a, b, c = (float(v) for v in size)
    return _centred(a * b * c, (a * a / 12.0, b * b / 12.0, c * c / 12.0))


def cylinder(radius: float, length: float) -> SolidMoments:
    """A solid cylinder along z: ``V = π r² L``, ``C = V diag(r²/4, r²/4, L²/12)``."""
    r, h = float(radius), float(length)
    return _centred(math.pi * r * r * h, (r * r / 4.0, r * r / 4.0, h * h / 12.0))


def sphere(radius: float) -> SolidMoments:
    """A solid sphere: ``V = 4/3 π r³``, ``C = V r²/5 E``."""
    return ellipsoid((radius, radius, radius))


def ellipsoid(radii) -> SolidMoments:
    """A solid ellipsoid of semi-axes ``radii`` along x, y, z: ``V = 4/3 π abc``, ``C = V/5 diag(a², b², c²)``."""
    a, b, c = (float(v) for v in radii)
    return _centred(4.0 / 3.0 * math.pi * a * b * c, (a * a / 5.0, b * b / 5.0, c * c / 5.0))


def capsule(radius: float, length: float) -> SolidMoments:
    """A cylinder of ``radius`` and ``length`` along z capped by two hemispheres.

    With ``Vc = π r² L`` and ``Vs = 4/3 π r³`` (the two caps): ``Cxx = Vc r²/4 + Vs r²/5`` and
    ``Czz = Vc L²/12 + Vs (L²/4 + 3 r L/8 + r²/5)`` (each cap's centroid lies ``3r/8`` beyond
    its flat face, at ``L/2`` from the centre).
    """
    r, h = float(radius), float(length)
    vc, vs = math.pi * r * r * h, 4.0 / 3.0 * math.pi * r**3
    across = vc * r * r / 4.0 + vs * r * r / 5.0
    along = vc * h * h / 12.0 + vs * (h * h / 4.0 + 3.0 * r * h / 8.0 + r * r / 5.0)
    volume = vc + vs
    return SolidMoments(volume, np.zeros(3), np.diag([across, across, along]))


def from_integrals(integrals: SurfaceIntegrals) -> SolidMoments:
    """The moments of a closed surface's solid from its :class:`SurfaceIntegrals` (m), wound outwards."""
    volume = float(integrals.volume)
    offset = integrals.first / volume
    second = integrals.second - volume * np.outer(offset, offset)
    return SolidMoments(volume, integrals.reference + offset, 0.5 * (second + second.T))


def scaled(solid: SolidMoments, scale) -> SolidMoments:
    """``solid`` with every coordinate multiplied by ``scale`` (3,) about the origin (a negative
    entry mirrors it): volume ``|det S| V``, centroid ``S c``, ``C' = |det S| S C S``."""
    s = np.asarray(scale, dtype=float).reshape(3)
    det = abs(float(np.prod(s)))
    return SolidMoments(solid.volume * det, solid.centroid * s, det * (s[:, None] * solid.second * s[None, :]))


def placed(solid: SolidMoments, rotation: np.ndarray, translation) -> SolidMoments:
    """``solid`` moved by ``x ↦ R x + t``: centroid ``R c + t``, ``C' = R C Rᵀ``."""
    r = np.asarray(rotation, dtype=float)
    second = r @ solid.second @ r.T
    return SolidMoments(
        solid.volume, r @ solid.centroid + np.asarray(translation, dtype=float), 0.5 * (second + second.T)
    )


def combined(solids: list[SolidMoments] | tuple[SolidMoments, ...]) -> SolidMoments:
    """Several solids in one frame taken as one (their volumes add, overlaps counted twice):
    ``c = Σ Vᵢ cᵢ / V``, ``C = Σ (Cᵢ + Vᵢ dᵢ dᵢᵀ)`` with ``dᵢ = cᵢ − c``."""
    volumes = np.array([s.volume for s in solids], dtype=float)
    centroids = np.array([s.centroid for s in solids], dtype=float).reshape(-1, 3)
    volume = float(volumes.sum())
    centroid = volumes @ centroids / volume
    d = centroids - centroid
    second = sum((s.second for s in solids), np.zeros((3, 3))) + np.einsum("i,ij,ik->jk", volumes, d, d)
    return SolidMoments(volume, centroid, 0.5 * (second + second.T))


def relative_frobenius(computed: np.ndarray, reference: np.ndarray) -> float:
    """``‖computed − reference‖_F / ‖reference‖_F`` (inf when the reference is zero and they differ)."""
    difference = float(np.linalg.norm(np.asarray(computed, float) - np.asarray(reference, float)))
    size = float(np.linalg.norm(np.asarray(reference, float)))
    if size == 0.0:
        return 0.0 if difference == 0.0 else math.inf
    return difference / size
