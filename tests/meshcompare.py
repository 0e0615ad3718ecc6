"""Compare meshes as geometry, never as bytes: a dependency (manifold3d, trimesh) may reorder
triangles, rotate their corners or renumber vertices from one release to the next."""

from __future__ import annotations

import numpy as np


def canonical_triangles(triangles: np.ndarray) -> np.ndarray:
    """The triangles (n, 3, 3) in a canonical order that keeps each one's winding.

    Each triangle's corners are rotated cyclically (orientation kept) so that its
    lexicographically smallest corner comes first; the triangles are then sorted
    lexicographically. Two soups describing the same oriented surface become equal arrays.
    """
    t = np.asarray(triangles, dtype=np.float64).reshape(-1, 3, 3)
    # the lexicographically smallest corner (x, then y, then z) of every triangle
    first = np.zeros(len(t), dtype=np.int64)
    for k in (1, 2):
        a, b = t[np.arange(len(t)), first], t[:, k]
        smaller = (b[:, 0] < a[:, 0]) | (
            (b[:, 0] == a[:, 0]) & ((b[:, 1] < a[:, 1]) | ((b[:, 1] == a[:, 1]) & (b[:, 2] < a[:, 2])))
        )
        first = np.where(smaller, k, first)
    rotation = (first[:, None] + np.arange(3)[None, :]) % 3
    rotated = t[np.arange(len(t))[:, None], rotation]
    flat = rotated.reshape(len(t), 9)
    order = np.lexsort(flat.T[::-1])
    return rotated[order]


def assert_same_surface(actual: np.ndarray, desired: np.ndarray, atol: float) -> None:
    """Both soups hold the same oriented triangles, up to order and cyclic corner order, within
    ``atol`` per coordinate."""
    a, d = canonical_triangles(actual), canonical_triangles(desired)
    assert a.shape == d.shape, f"{a.shape[0]} triangles against {d.shape[0]}"
    np.testing.assert_allclose(a, d, rtol=0, atol=atol)


def assert_same_solid(actual: np.ndarray, desired: np.ndarray, atol: float, rtol: float = 1e-12) -> None:
    """Two triangulations of one solid: the same set of corner points (within ``atol``) and the
    same volume, centroid and second moments (to ``rtol``). A polyhedron's integrals do not
    depend on how its planar faces are cut into triangles, so a dependency that re-triangulates
    (manifold3d 4 cuts the T-handle's caps unlike 3) passes while any change of shape fails.

    Between two float32 files (STL) give ``rtol`` ≈ 1e-6: the rounding of each coordinate
    (2⁻²⁴ relative) makes the planar quads slightly non-planar, so that two cuts of the same
    quad differ by ~1e-8 of the volume (measured 2.7e-8 on the T-handle)."""
    from meshtumble.core.triangles import mass_properties

    points = [np.unique(np.asarray(s, dtype=np.float64).reshape(-1, 3), axis=0) for s in (actual, desired)]
    assert points[0].shape == points[1].shape, f"{len(points[0])} corner points against {len(points[1])}"
    np.testing.assert_allclose(points[0], points[1], rtol=0, atol=atol)
    a, d = (mass_properties(np.asarray(s, dtype=np.float64), 1.0) for s in (actual, desired))
    scale = np.abs(d.inertia_origin).max()
    assert abs(a.volume / d.volume - 1) <= rtol
    np.testing.assert_allclose(a.centroid, d.centroid, rtol=0, atol=rtol * np.abs(d.centroid).max())
    np.testing.assert_allclose(a.inertia_origin, d.inertia_origin, rtol=0, atol=rtol * scale)
