"""Mass properties of closed triangle soups (``(n, 3, 3)`` float arrays), in the style of trimesh's
``triangles.py``: arrays in, a frozen dataclass out.

Each triangle (a, b, c) and a reference point p span a signed tetrahedron; summing the exact
polynomial integrals of the tetrahedra over a closed, outward-wound surface gives the integrals over
the enclosed solid (the divergence theorem in its simplest form; Tonon 2004, "Explicit exact formulas
for the 3-D tetrahedron inertia tensor in terms of its vertex coordinates", J. Math. Stat. 1). The
reference point is the mean vertex, so a part placed far from the origin loses no digits.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from .inertia import (
    inventor_principal,
    parallel_axis,
    principal_frame,
    rotation_to_principal_deg,
)


@dataclass(frozen=True)
class MassProperties:
    """Mass properties of a homogeneous solid, SI units, part coordinates.

    Products of inertia use the tensor convention: ``Ixy = -∫ x y dm``.

    Attributes
    ----------
    density : float
        kg/m³.
    volume : float
        m³.
    area : float
        Surface area, m².
    mass : float
        kg.
    centroid : ndarray, shape (3,)
        Centre of gravity, m.
    inertia_centroid : ndarray, shape (3, 3)
        Inertia tensor about the centroid, part axes, kg·m².
    inertia_origin : ndarray, shape (3, 3)
        Inertia tensor about the part origin, part axes, kg·m².
    principal_moments : ndarray, shape (3,)
        Principal moments about the centroid, ascending, kg·m².
    principal_axes : ndarray, shape (3, 3)
        Rows are the unit principal axes (in the order of ``principal_moments``) in part
        coordinates; they form a right-handed frame (determinant +1).
    radii_of_gyration : ndarray, shape (3,)
        ``sqrt(principal_moments / mass)``, m.
    inventor_moments : ndarray, shape (3,)
        Principal moments I1, I2, I3 labelled as Inventor does: I1 about the principal axis
        nearest the part x axis, I2 nearest y, I3 nearest z. kg·m².
    rotation_to_principal_deg : ndarray, shape (3,)
        Angles (Rx, Ry, Rz), degrees, that carry the part axes onto the principal axes of
        ``inventor_moments``: rotate by Rx about x, then Ry about the fixed y, then Rz about the
        fixed z (R = Rz·Ry·Rx, extrinsic x-y-z).
    """

    density: float
    volume: float
    area: float
    mass: float
    centroid: np.ndarray
    inertia_centroid: np.ndarray
    inertia_origin: np.ndarray
    principal_moments: np.ndarray
    principal_axes: np.ndarray
    radii_of_gyration: np.ndarray
    inventor_moments: np.ndarray
    rotation_to_principal_deg: np.ndarray

    def to_dict(self) -> dict:
        """Plain Python types (lists and floats), ready for JSON."""
        return {
            k: (v.tolist() if isinstance(v, np.ndarray) else float(v))
            for k, v in asdict(self).items()
        }


def _cross_components(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Cross products of column vectors stored as component rows: (3, n) × (3, n) → (3, n)."""
    return np.stack(
        (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
    )


def _integrals(a: np.ndarray, b: np.ndarray, c: np.ndarray):
    """Area, volume, first and second volume moments from vertex component rows.

    ``a``, ``b``, ``c`` are (3, n) arrays: the first, second and third vertex of each triangle,
    relative to the reference point, one row per coordinate (long contiguous rows; BLAS sums).
    """
    ab = _cross_components(b - a, c - a)
    area = 0.5 * float(np.sqrt(np.einsum("in,in->n", ab, ab)).sum())
    det = np.einsum("in,in->n", a, _cross_components(b, c))  # 6 × each signed tetrahedron's volume
    s = a + b + c
    volume = float(det.sum()) / 6.0
    first = s @ det / 24.0
    second = sum((v * det) @ v.T for v in (a, b, c, s)) / 120.0
    return area, volume, first, second


def surface_integrals(triangles: np.ndarray, reference: np.ndarray):
    """Area, volume, first and second moments of the solid bounded by ``triangles``.

    Parameters
    ----------
    triangles : ndarray, shape (n, 3, 3)
        Closed, outward-wound surface; vertex coordinates in any length unit L.
    reference : ndarray, shape (3,)
        Point the moments are taken about (L).

    Returns
    -------
    area : float
        L².
    volume : float
        L³ (negative if the surface is wound inwards).
    first : ndarray, shape (3,)
        ``∫ r dV`` with r measured from ``reference``, L⁴.
    second : ndarray, shape (3, 3)
        ``∫ r rᵀ dV``, L⁵.
    """
    soup = np.moveaxis(np.asarray(triangles, dtype=np.float64), 0, -1)
    return _integrals(*np.subtract(soup, np.asarray(reference)[None, :, None], order="C"))


def mesh_surface_integrals(vertices: np.ndarray, faces: np.ndarray, reference: np.ndarray):
    """:func:`surface_integrals` of an indexed mesh: ``vertices`` (V, 3), ``faces`` (n, 3) int.

    Same results as ``surface_integrals(vertices[faces], reference)`` without building the
    (n, 3, 3) soup.
    """
    rows = np.ascontiguousarray((np.asarray(vertices, dtype=np.float64) - reference).T)
    return _integrals(*(rows[:, faces[:, k]] for k in range(3)))


def inertia_from_second_moments(second: np.ndarray) -> np.ndarray:
    """Inertia tensor (tensor convention) from ``S = ∫ r rᵀ dm``: ``I = tr(S)·E − S``."""
    return np.trace(second) * np.eye(3) - second


def mass_properties(triangles: np.ndarray, density: float = 1.0) -> MassProperties:
    """Mass properties of the homogeneous solid bounded by ``triangles``.

    Parameters
    ----------
    triangles : ndarray, shape (n, 3, 3)
        A closed surface wound outwards (positive volume), metres. Several disjoint closed
        bodies are summed.
    density : float
        kg/m³.

    Returns
    -------
    MassProperties
    """
    triangles = np.asarray(triangles, dtype=np.float64)
    reference = triangles[0, 0].copy()  # any point of the part keeps the integrals part-sized
    return _assemble(*surface_integrals(triangles, reference), reference, density)


def mesh_mass_properties(vertices: np.ndarray, faces: np.ndarray, density: float = 1.0) -> MassProperties:
    """:func:`mass_properties` of an indexed mesh: ``vertices`` (V, 3) m, ``faces`` (n, 3) int."""
    vertices = np.asarray(vertices, dtype=np.float64)
    reference = vertices[faces[0, 0]].copy()
    return _assemble(*mesh_surface_integrals(vertices, faces, reference), reference, density)


def _assemble(area, volume, first, second, reference, density) -> MassProperties:
    offset = first / volume  # centroid relative to the reference point
    second_centroid = second - volume * np.outer(offset, offset)
    mass = density * volume
    centroid = reference + offset
    inertia_centroid = inertia_from_second_moments(density * second_centroid)
    moments, axes = principal_frame(inertia_centroid)
    inventor_moments, inventor_axes = inventor_principal(moments, axes)
    return MassProperties(
        density=float(density),
        volume=volume,
        area=area,
        mass=mass,
        centroid=centroid,
        inertia_centroid=inertia_centroid,
        inertia_origin=parallel_axis(inertia_centroid, mass, centroid),
        principal_moments=moments,
        principal_axes=axes,
        radii_of_gyration=np.sqrt(np.clip(moments, 0.0, None) / mass),
        inventor_moments=inventor_moments,
        rotation_to_principal_deg=rotation_to_principal_deg(inventor_axes),
    )
