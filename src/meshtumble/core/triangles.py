"""Mass properties of closed triangle soups (``(n, 3, 3)`` float arrays), in the style of trimesh's
``triangles.py``: arrays in, a frozen dataclass out.

Each triangle (a, b, c) and a reference point p span a signed tetrahedron; summing the exact
polynomial integrals of the tetrahedra over a closed, outward-wound surface gives the integrals over
the enclosed solid (the divergence theorem in its simplest form; Tonon 2004, "Explicit exact formulas
for the 3-D tetrahedron inertia tensor in terms of its vertex coordinates", J. Math. Stat. 1). The
reference point is a point of the part, so a part placed far from the origin loses no digits:
:func:`face_integrals` takes it from the caller (``geometry`` passes the bounding-box centre) and
:func:`mass_properties` uses the first corner of the first triangle.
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
        return {k: (v.tolist() if isinstance(v, np.ndarray) else float(v)) for k, v in asdict(self).items()}


#: faces per step of :func:`face_integrals`: its dozen (3, n) float64 temporaries fit the L2 cache
FACE_CHUNK = 1 << 13


@dataclass(frozen=True, eq=False)
class SurfaceIntegrals:
    """Integrals over the solid bounded by a closed surface, about a reference point.

    Attributes
    ----------
    reference : ndarray, shape (3,)
        The point the moments are taken about (L).
    area : float
        L².
    volume : float
        L³ (negative if the surface is wound inwards).
    first : ndarray, shape (3,)
        ``∫ r dV`` with r measured from ``reference``, L⁴.
    second : ndarray, shape (3, 3)
        ``∫ r rᵀ dV``, L⁵.
    """

    reference: np.ndarray
    area: float
    volume: float
    first: np.ndarray
    second: np.ndarray

    def reversed(self) -> SurfaceIntegrals:
        """The same surface wound the other way: every volume integral changes sign (exactly)."""
        return SurfaceIntegrals(self.reference, self.area, -self.volume, -self.first, -self.second)


@dataclass(frozen=True, eq=False)
class FacePass:
    """Everything :func:`face_integrals` sums in its one pass over the faces.

    Attributes
    ----------
    integrals : SurfaceIntegrals
    vector_area : ndarray, shape (3,)
        ``Σ nᵢ Aᵢ`` (L²); zero for a closed surface.
    tetra_volumes : ndarray (n,) or None
        Six times the signed volume of each tetrahedron (reference, a, b, c), L³, if asked for.
    zero_area : ndarray (n,) bool or None
        Faces whose ``(b − a) × (c − a)`` is exactly zero, if asked for.
    """

    integrals: SurfaceIntegrals
    vector_area: np.ndarray
    tetra_volumes: np.ndarray | None = None
    zero_area: np.ndarray | None = None


def face_integrals(
    corners: np.ndarray,
    reference: np.ndarray,
    *,
    faces: np.ndarray | None = None,
    scale: float = 1.0,
    tetra_volumes: bool = False,
    zero_area: bool = False,
    chunk: int = FACE_CHUNK,
) -> FacePass:
    """Area, vector area, volume, first and second moments of a triangle surface, in one pass.

    Parameters
    ----------
    corners : ndarray
        A soup ``(n, 3, 3)`` (any float dtype, e.g. the float32 of an STL file), or vertices
        ``(V, 3)`` when ``faces`` is given.
    reference : ndarray, shape (3,)
        Point the moments are taken about, in the scaled unit.
    faces : ndarray (n, 3) int, optional
        Index into ``corners`` (an indexed mesh).
    scale : float
        Factor applied to the coordinates (float64) first, e.g. mm → m. The scaled corners are
        bitwise those of ``vertices.astype(float64) * scale``.
    tetra_volumes, zero_area : bool
        Also return the per-face arrays of :class:`FacePass`.

    Notes
    -----
    Per chunk of faces, in float64 and cache-sized: ``d = (b − a) × (c − a)`` from the corners
    as given (so an exactly degenerate face has ``d = 0`` exactly), then with ``a, b, c``
    relative to ``reference`` and ``s = a + b + c``: ``det = a · d`` (six times the tetrahedron's
    signed volume), ``∫ dV = Σ det / 6``, ``∫ r dV = Σ s det / 24``,
    ``∫ r rᵀ dV = Σ (a aᵀ + b bᵀ + c cᵀ + s sᵀ) det / 120`` (Tonon 2004), the last one a single
    (3, 4n) × (4n, 3) product. A zero-area face adds exactly nothing to any integral.
    """
    corners = np.asarray(corners)
    reference = np.asarray(reference, dtype=np.float64)
    n = len(faces) if faces is not None else len(corners)
    det_all = np.empty(n) if tetra_volumes else None
    zero_all = np.empty(n, dtype=bool) if zero_area else None
    area, volume = 0.0, 0.0
    vector, first, second = np.zeros(3), np.zeros(3), np.zeros((3, 3))
    shifted = reference[:, None, None]
    buffers = None
    for start in range(0, n, chunk):
        stop = min(n, start + chunk)
        m = stop - start
        if buffers is None or m != buffers[0].shape[-1]:
            buffers = (
                np.empty((3, 4, m)),
                np.empty((2, 5, m)),
                np.empty((3, m)),
                np.empty((3, m)),
                np.empty(m),
                np.empty((3, 4, m)),
            )
        rows, edges, d, tmp, det, weighted = buffers
        tri = corners[start:stop] if faces is None else np.take(corners, faces[start:stop], axis=0)
        corner_rows = rows[:, :3]  # (xyz, corner, face)
        np.copyto(corner_rows, tri.transpose(2, 1, 0))
        if scale != 1.0:
            corner_rows *= scale
        a, b, c, s = rows[:, 0], rows[:, 1], rows[:, 2], rows[:, 3]
        e1, e2 = edges[0], edges[1]  # rows x, y, z, x, y: the rolled rows are slices
        np.subtract(b, a, out=e1[:3])
        np.subtract(c, a, out=e2[:3])
        edges[:, 3:] = edges[:, :2]
        np.multiply(e1[1:4], e2[2:5], out=d)
        np.multiply(e1[2:5], e2[1:4], out=tmp)
        d -= tmp
        if zero_all is not None:
            np.logical_not(np.any(d, axis=0), out=zero_all[start:stop])
        vector += d.sum(axis=1)
        np.multiply(d, d, out=tmp)
        norms = np.add(tmp[0], tmp[1], out=det)
        norms += tmp[2]
        area += float(np.sqrt(norms, out=norms).sum())
        corner_rows -= shifted
        np.add(a, b, out=s)
        s += c
        np.einsum("in,in->n", a, d, out=det)
        if det_all is not None:
            det_all[start:stop] = det
        volume += float(det.sum())
        first += s @ det
        np.multiply(rows, det, out=weighted)
        second += weighted.reshape(3, 4 * m) @ rows.reshape(3, 4 * m).T
    integrals = SurfaceIntegrals(
        reference=reference.copy(),
        area=0.5 * area,
        volume=volume / 6.0,
        first=first / 24.0,
        second=second / 120.0,
    )
    return FacePass(integrals, 0.5 * vector, det_all, zero_all)


def summed_integrals(parts: list[SurfaceIntegrals] | tuple[SurfaceIntegrals, ...]) -> SurfaceIntegrals:
    """The integrals of several surfaces taken together, about the first one's reference point.

    Each is shifted exactly: with ``δ = rᵢ − r₀`` (its reference relative to the common one),
    ``∫ r dV`` gains ``V δ`` and ``∫ r rᵀ dV`` gains ``F δᵀ + δ Fᵀ + V δ δᵀ`` (``F`` its first moment).

    Parameters
    ----------
    parts : sequence of SurfaceIntegrals
        At least one, in the same length unit.

    Returns
    -------
    SurfaceIntegrals
    """
    reference = np.asarray(parts[0].reference, dtype=float)
    area, volume, first, second = 0.0, 0.0, np.zeros(3), np.zeros((3, 3))
    for p in parts:
        delta = np.asarray(p.reference, dtype=float) - reference
        area += p.area
        volume += p.volume
        first += p.first + p.volume * delta
        second += p.second + np.outer(p.first, delta) + np.outer(delta, p.first) + p.volume * np.outer(delta, delta)
    return SurfaceIntegrals(reference=reference.copy(), area=area, volume=volume, first=first, second=second)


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
    return properties_from_integrals(face_integrals(triangles, reference).integrals, density)


def properties_from_integrals(integrals: SurfaceIntegrals, density: float = 1.0) -> MassProperties:
    """:class:`MassProperties` from the :class:`SurfaceIntegrals` of a closed surface (metres)."""
    volume = integrals.volume
    offset = integrals.first / volume  # centroid relative to the reference point
    second_centroid = integrals.second - volume * np.outer(offset, offset)
    return properties_from_totals(
        mass=density * volume,
        volume=volume,
        area=integrals.area,
        centroid=integrals.reference + offset,
        inertia_centroid=inertia_from_second_moments(density * second_centroid),
        density=density,
    )


def properties_from_totals(
    mass: float,
    volume: float,
    area: float,
    centroid: np.ndarray,
    inertia_centroid: np.ndarray,
    density: float | None = None,
) -> MassProperties:
    """:class:`MassProperties` from totals: the principal frame, Inventor's labelling, radii of gyration.

    Parameters
    ----------
    mass : float
        kg.
    volume : float
        m³.
    area : float
        m².
    centroid : ndarray, shape (3,)
        m.
    inertia_centroid : ndarray, shape (3, 3)
        About the centroid, kg·m², tensor convention.
    density : float, optional
        kg/m³; default ``mass / volume`` (the mean density of an assembly).
    """
    moments, axes = principal_frame(inertia_centroid)
    inventor_moments, inventor_axes = inventor_principal(moments, axes)
    return MassProperties(
        density=float(mass / volume if density is None else density),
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
