"""Closed-form mass properties of the exact (untessellated) built-in solids.

These are the independent reference against which tessellated meshes are judged.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .inertia import parallel_axis
from .triangles import inertia_from_second_moments


@dataclass(frozen=True)
class ExactSolid:
    """Exact volume integrals of a solid (SI): volume m³, area m², centroid m, ``∫ r rᵀ dV`` m⁵."""

    volume: float
    area: float
    centroid: np.ndarray
    second_moments_origin: np.ndarray

    def inertia_centroid(self, density: float) -> np.ndarray:
        """Inertia tensor about the centroid, part axes, tensor convention, kg·m²."""
        origin = inertia_from_second_moments(density * self.second_moments_origin)
        return parallel_axis(origin, -density * self.volume, self.centroid)


#: the article's T-handle (docs/mass-properties.md §5), m: both the mesh builder and the exact solid default to it
T_HANDLE_DIAMETER, T_HANDLE_STEM_LENGTH, T_HANDLE_BAR_LENGTH = 0.010, 0.050, 0.100


def t_handle_exact(
    diameter: float = T_HANDLE_DIAMETER,
    stem_length: float = T_HANDLE_STEM_LENGTH,
    bar_length: float = T_HANDLE_BAR_LENGTH,
) -> ExactSolid:
    """The exact T-handle: a crossbar along z (|z| ≤ bar_length/2) ∪ a stem along +x (0 ≤ x ≤ stem_length).

    Both cylinders have radius r = diameter/2 and axes through the origin. Their overlap H, for
    r ≤ stem_length and r ≤ bar_length/2, is half a Steinmetz bicylinder,
    ``{x ≥ 0, x² + y² ≤ r², y² + z² ≤ r²}``; its integrals follow from slicing at fixed y, where
    the section is ``0 ≤ x ≤ s``, ``|z| ≤ s`` with ``s = √(r² − y²)``:
    V = 8r³/3, ∫x dV = 3πr⁴/8, ∫x² dV = ∫z² dV = 32r⁵/45, ∫y² dV = 8r⁵/15, products zero.

    Area: both lateral surfaces lose 4r² inside the other cylinder, and the stem's end at x = 0
    lies inside the crossbar: A = 2πr(L_bar + L_stem) + 3πr² − 8r².

    Parameters
    ----------
    diameter, stem_length, bar_length : float
        m.
    """
    r, lx, lz = diameter / 2.0, stem_length, bar_length
    if not (0 < r <= lx and r <= lz / 2):
        raise ValueError("closed form needs radius <= stem_length and radius <= bar_length / 2")
    disk = np.pi * r**2
    bar_v, stem_v, overlap_v = disk * lz, disk * lx, 8.0 * r**3 / 3.0
    volume = bar_v + stem_v - overlap_v
    first_x = disk * lx**2 / 2.0 - 3.0 * np.pi * r**4 / 8.0
    radial = np.pi * r**4 / 4.0  # ∫y² over a unit length of cylinder cross-section
    sxx = radial * lz + disk * lx**3 / 3.0 - 32.0 * r**5 / 45.0
    syy = radial * lz + radial * lx - 8.0 * r**5 / 15.0
    szz = disk * lz**3 / 12.0 + radial * lx - 32.0 * r**5 / 45.0
    area = 2 * np.pi * r * (lz + lx) + 3 * disk - 8 * r**2
    return ExactSolid(
        volume=volume,
        area=area,
        centroid=np.array([first_x / volume, 0.0, 0.0]),
        second_moments_origin=np.diag([sxx, syy, szz]),
    )


def cylinder_exact(diameter: float, length: float) -> ExactSolid:
    """The exact solid cylinder of radius r = diameter/2 along z, centred on the origin (|z| ≤ length/2).

    V = π r² L, A = 2π r L + 2π r², centroid 0; ∫x² dV = ∫y² dV = π r⁴ L / 4, ∫z² dV = π r² L³ / 12,
    products zero. About the centroid: I_z = m r²/2, I_x = I_y = m (3 r² + L²)/12.

    Parameters
    ----------
    diameter, length : float
        m, positive.
    """
    r, lz = diameter / 2.0, length
    if not (r > 0 and lz > 0):
        raise ValueError("closed form needs a positive diameter and length")
    radial = np.pi * r**4 * lz / 4.0
    return ExactSolid(
        volume=np.pi * r**2 * lz,
        area=2 * np.pi * r * lz + 2 * np.pi * r**2,
        centroid=np.zeros(3),
        second_moments_origin=np.diag([radial, radial, np.pi * r**2 * lz**3 / 12.0]),
    )
