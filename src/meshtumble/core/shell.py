"""Mass properties of a thin-walled surface (``--shell THICKNESS``): area moments of triangle
soups ``(n, 3, 3)``, exact per triangle, and the leading-order bound of the thin-shell model.

A wall of thickness t centred on a surface S weighs ρ·t·A and has second moments
``t ∫_S r rᵀ dA`` in the thin-shell limit (docs/open-meshes.md §2). The area moments of a
triangle (a, b, c) relative to a reference point, with ``s = a + b + c`` and A its area, are

* ``∫ dA = A``, ``∫ r dA = A s / 3``,
* ``∫ r rᵀ dA = A (a aᵀ + b bᵀ + c cᵀ + s sᵀ) / 12``,

exact (the quadratic moments of a triangle in closed form). :func:`shell_bound` is the
leading-order difference between ρ·t·A and the mass of the solid wall of thickness t centred on
the polyhedral surface, from its bent edges and the angle defect of its vertices
(docs/open-meshes.md §2.2). Pure numpy, SI in and out; no I/O.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .triangles import SurfaceIntegrals

__all__ = ["AreaMoments", "ShellBound", "area_moments", "shell_bound", "shell_integrals"]


@dataclass(frozen=True, eq=False)
class AreaMoments:
    """Moments of a surface's area about a reference point.

    Attributes
    ----------
    reference : ndarray, shape (3,)
        The point the moments are taken about, L.
    area : float
        ``∫ dA``, L².
    first : ndarray, shape (3,)
        ``∫ r dA``, L³.
    second : ndarray, shape (3, 3)
        ``∫ r rᵀ dA``, L⁴.
    """

    reference: np.ndarray
    area: float
    first: np.ndarray
    second: np.ndarray


@dataclass(frozen=True)
class ShellBound:
    """The leading-order difference between ρ·t·A and a solid wall's mass, relative.

    Attributes
    ----------
    edges : float
        From the bent edges: ``Σ (t²/4) ℓ (tan(θ/2) − θ/2) / (t A)``, θ the angle between the
        normals of the edge's two faces.
    vertices : float
        From the curvature at the vertices: ``(t³/12) Σ |δ| / (t A)``, δ a vertex's angle defect
        (2π less its corners' angles; interior vertices only).
    reach : float
        The largest ``t tan(θ/2) / h`` over the bent edges, h the lower of the two faces'
        heights over the edge: where it reaches 1 the wall's overlap at one bend spans half a
        face, and the walls of neighbouring bends meet (the surface is not thin at this t), so
        the bound does not hold.
    """

    edges: float
    vertices: float
    reach: float = 0.0

    @property
    def total(self) -> float:
        """``edges + vertices``: the bound the part reports as ``error_bound_rel``."""
        return self.edges + self.vertices


def area_moments(triangles: np.ndarray, reference: np.ndarray) -> AreaMoments:
    """Area, first and second area moments of a triangle soup, exact per triangle.

    Parameters
    ----------
    triangles : (n, 3, 3) float array, L
        Corners; orientation does not matter (areas are unsigned).
    reference : (3,) float array, L
        The point the moments are taken about (a point of the part, so no digits are lost).

    Returns
    -------
    AreaMoments
    """
    corners = np.asarray(triangles, dtype=np.float64) - np.asarray(reference, dtype=np.float64)
    a, b, c = corners[:, 0], corners[:, 1], corners[:, 2]
    areas = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    s = a + b + c
    first = (areas[:, None] * s).sum(axis=0) / 3.0
    stacked = np.concatenate([a, b, c, s]) * np.sqrt(np.tile(areas, 4))[:, None]
    second = stacked.T @ stacked / 12.0
    return AreaMoments(np.asarray(reference, dtype=np.float64), float(areas.sum()), first, 0.5 * (second + second.T))


def shell_integrals(triangles: np.ndarray, reference: np.ndarray, thickness: float) -> SurfaceIntegrals:
    """The integrals of a wall of ``thickness`` on the surface, in the thin-shell limit.

    Parameters
    ----------
    triangles : (n, 3, 3) float array, m
    reference : (3,) float array, m
    thickness : float, m

    Returns
    -------
    SurfaceIntegrals
        ``area`` the surface's (m²), ``volume`` t·A (m³: the wall's material), ``first`` t ∫ r dA
        (m⁴), ``second`` t ∫ r rᵀ dA (m⁵): what the solid's integrals are to the mass properties.
    """
    moments = area_moments(triangles, reference)
    t = float(thickness)
    return SurfaceIntegrals(moments.reference, moments.area, t * moments.area, t * moments.first, t * moments.second)


def shell_bound(vertices: np.ndarray, faces: np.ndarray, thickness: float) -> ShellBound:
    """The leading-order relative difference between ρ·t·A and the solid wall (docs/open-meshes.md §2.2).

    Parameters
    ----------
    vertices : (V, 3) float array, m
    faces : (F, 3) int array
        Edges shared by exactly two faces count as bent edges (the normals' angle taken with
        the two faces' windings made to agree along the edge); boundary and non-manifold edges
        add nothing, interior vertices (all of whose edges are shared by two faces) their defect.
    thickness : float, m

    Returns
    -------
    ShellBound
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    t = float(thickness)
    cross = np.cross(vertices[faces[:, 1]] - vertices[faces[:, 0]], vertices[faces[:, 2]] - vertices[faces[:, 0]])
    doubled = np.linalg.norm(cross, axis=1)
    proper = doubled > 0  # a zero-area face has no normal and adds no area
    faces, cross, doubled = faces[proper], cross[proper], doubled[proper]
    area = 0.5 * float(doubled.sum())
    if not area > 0:
        return ShellBound(0.0, 0.0)
    normals = cross / doubled[:, None]
    tails = faces.ravel()
    heads = np.roll(faces, -1, axis=1).ravel()
    owner = np.repeat(np.arange(len(faces)), 3)
    low, high = np.minimum(tails, heads), np.maximum(tails, heads)
    keys = low * len(vertices) + high
    order = np.argsort(keys, kind="stable")
    _, first, counts = np.unique(keys[order], return_index=True, return_counts=True)
    pairs = first[counts == 2]
    one, two = order[pairs], order[pairs + 1]
    # faces wound alike run a shared edge in opposite directions; the same direction: one is reversed
    agree = np.where(tails[one] == heads[two], 1.0, -1.0)
    cosine = np.clip(np.einsum("ij,ij->i", normals[owner[one]], normals[owner[two]]) * agree, -1.0, 1.0)
    theta = np.arccos(cosine)
    length = np.linalg.norm(vertices[high[one]] - vertices[low[one]], axis=1)
    bent = float((length * (np.tan(theta / 2) - theta / 2)).sum())
    heights = np.minimum(doubled[owner[one]], doubled[owner[two]]) / np.where(length > 0, length, 1.0)
    with np.errstate(over="ignore", invalid="ignore"):
        reach = float(np.max(t * np.tan(theta / 2) / heights, initial=0.0))
    defect = _angle_defects(vertices, faces, np.unique(np.concatenate([low, high])[_boundary_mask(counts, order)]))
    curved = float(np.abs(defect).sum())
    with np.errstate(over="ignore"):  # a wall far too thick: an infinite bound, refused by the caller
        return ShellBound(
            float(np.float64(t) / 4 * bent / area) if bent else 0.0,
            float(np.float64(t) ** 2 / 12 * curved / area) if curved else 0.0,
            reach,
        )


def _boundary_mask(counts: np.ndarray, order: np.ndarray) -> np.ndarray:
    """Mask over the (2E,) stacked edge ends (low ends, then high) of edges not shared by exactly two faces."""
    per_key = np.repeat(counts != 2, counts)  # in sorted order
    mask = np.empty(len(order), dtype=bool)
    mask[order] = per_key
    return np.concatenate([mask, mask])


def _angle_defects(vertices: np.ndarray, faces: np.ndarray, rim: np.ndarray) -> np.ndarray:
    """(k,) 2π less the sum of the corner angles at each used vertex not in ``rim`` (rad)."""
    angles = np.zeros(len(vertices))
    for k in range(3):
        here, after, before = faces[:, k], faces[:, (k + 1) % 3], faces[:, (k + 2) % 3]
        u = vertices[after] - vertices[here]
        v = vertices[before] - vertices[here]
        angle = np.arctan2(np.linalg.norm(np.cross(u, v), axis=1), np.einsum("ij,ij->i", u, v))
        np.add.at(angles, here, angle)
    interior = np.zeros(len(vertices), dtype=bool)
    interior[faces.ravel()] = True
    interior[rim] = False
    return 2 * np.pi - angles[interior]
