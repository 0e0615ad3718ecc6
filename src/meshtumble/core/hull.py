"""The convex hull of a point set as an outward-wound closed triangle surface (``--hull``).

What MuJoCo's mesh ``inertia="convex"`` integrates: the smallest convex solid holding every
vertex, whatever the surface (open, crossing, inside out). Pure numeric (numpy, scipy's Qhull);
no I/O.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Hull", "convex_hull"]


@dataclass(frozen=True, eq=False)
class Hull:
    """A convex hull as an indexed closed surface.

    Attributes
    ----------
    vertices : (V, 3) float64 array, L
        The hull's corners (a subset of the input points).
    faces : (F, 3) int64 array
        Triangles, counter-clockwise seen from outside.
    """

    vertices: np.ndarray
    faces: np.ndarray


def convex_hull(points: np.ndarray) -> Hull | None:
    """The convex hull of ``points``, or None when they span no volume (all on one plane).

    Parameters
    ----------
    points : (n, 3) float array, L

    Returns
    -------
    Hull or None
        Outward-wound triangles (Qhull's facets, each wound to face away from the hull's centre:
        the hull is convex, so its centroid of vertices lies inside it).
    """
    from scipy.spatial import ConvexHull, QhullError

    points = np.unique(np.asarray(points, dtype=np.float64).reshape(-1, 3), axis=0)
    if len(points) < 4:
        return None
    try:
        hull = ConvexHull(points)
    except QhullError:  # coplanar (or collinear, or coincident) points: no volume
        return None
    used, faces = np.unique(hull.simplices, return_inverse=True)
    faces = faces.reshape(-1, 3).astype(np.int64)
    vertices = points[used]
    centre = vertices.mean(axis=0)
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    inward = np.einsum("ij,ij->i", np.cross(b - a, c - a), a - centre) < 0
    faces[inward] = faces[inward][:, [0, 2, 1]]
    return Hull(vertices, faces)
