"""Holes of an open surface found from its edges and closed (``--fill-holes``): each hole's rim,
its size, and a fan of triangles about the rim's centre that closes it (docs/open-meshes.md §4).

A hole's rim is a loop of boundary edges: directed edges u→v of the faces that no v→u cancels
(:func:`meshtumble.core.topology.unbalanced_edges`), grouped by the vertices they share. Each rim
edge u→v gets the triangle (v, u, c), c the rim's centre (its edges' midpoints weighted by their
lengths): the patch runs every rim edge the other way, so the surface with its patches has every
edge matched, whatever the rim's shape (a rim that visits a vertex twice included). Pure numpy,
SI in and out; no I/O.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .components import connected_components
from .topology import unbalanced_edges

__all__ = ["Holes", "Patched", "find_holes", "patch_holes", "patch_volumes"]


@dataclass(frozen=True, eq=False)
class Holes:
    """The holes of a surface.

    Attributes
    ----------
    edges : (E, 2) int64 array
        The boundary edges u→v, as the faces run them.
    loop : (E,) int64 array
        The hole (0 .. count − 1) of each edge.
    sizes : (count,) float64 array, L
        The diagonal of each rim's bounding box.
    centres : (count, 3) float64 array, L
        Each rim's centre: its edges' midpoints, weighted by their lengths.
    """

    edges: np.ndarray
    loop: np.ndarray
    sizes: np.ndarray
    centres: np.ndarray

    @property
    def count(self) -> int:
        """The number of holes."""
        return len(self.sizes)


@dataclass(frozen=True, eq=False)
class Patched:
    """A surface with its holes closed.

    Attributes
    ----------
    vertices : (V + count, 3) float64 array, L
        The surface's, then the holes' centres.
    faces : (F + E, 3) int64 array
        The surface's, then the patches' (one per rim edge, wound against it).
    patch_loop : (E,) int64 array
        The hole each patch triangle closes.
    area : float
        The patches' area, L².
    """

    vertices: np.ndarray
    faces: np.ndarray
    patch_loop: np.ndarray
    area: float


def find_holes(vertices: np.ndarray, faces: np.ndarray) -> Holes:
    """The holes of the surface ``faces`` (F, 3) on ``vertices`` (V, 3), from its unmatched edges.

    Returns
    -------
    Holes
        No holes (``count == 0``) for a closed surface.
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    edges = unbalanced_edges(np.asarray(faces, dtype=np.int64), len(vertices))
    if not len(edges):
        return Holes(edges, np.zeros(0, dtype=np.int64), np.zeros(0), np.zeros((0, 3)))
    ends, local = np.unique(edges, return_inverse=True)
    local = local.reshape(-1, 2)
    count, label = connected_components(len(ends), local[:, 0], local[:, 1])
    loop = label[local[:, 0]].astype(np.int64)
    points = vertices[ends]
    low = np.full((count, 3), np.inf)
    high = np.full((count, 3), -np.inf)
    np.minimum.at(low, label, points)
    np.maximum.at(high, label, points)
    tails, heads = vertices[edges[:, 0]], vertices[edges[:, 1]]
    length = np.linalg.norm(heads - tails, axis=1)
    weight = np.bincount(loop, weights=length, minlength=count)
    middle = 0.5 * (tails + heads) * length[:, None]
    sums = np.stack([np.bincount(loop, weights=middle[:, k], minlength=count) for k in range(3)], axis=1)
    centres = sums.astype(np.float64) / np.where(weight > 0, weight, 1.0)[:, None]
    return Holes(edges, loop, np.linalg.norm(high - low, axis=1), centres)


def patch_holes(vertices: np.ndarray, faces: np.ndarray, holes: Holes) -> Patched:
    """The surface with every hole of ``holes`` closed by a fan about its centre.

    Parameters
    ----------
    vertices : (V, 3) float array, L
    faces : (F, 3) int array
    holes : Holes
        Of this surface (:func:`find_holes`).

    Returns
    -------
    Patched
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    apex = len(vertices) + holes.loop
    patches = np.stack([holes.edges[:, 1], holes.edges[:, 0], apex], axis=1)
    joined = np.concatenate([vertices, holes.centres])
    a, b, c = (joined[patches[:, k]] for k in range(3))
    area = 0.5 * float(np.linalg.norm(np.cross(b - a, c - a), axis=1).sum())
    return Patched(joined, np.concatenate([np.asarray(faces, dtype=np.int64), patches]), holes.loop, area)


def patch_volumes(patched: Patched, count: int, apex: np.ndarray) -> np.ndarray:
    """The signed volume (L³) of the cone from ``apex`` (3,) to each hole's patch: what the patch
    adds to the solid's volume, taken about that point.

    Returns
    -------
    (count,) float64 array
    """
    patches = patched.faces[len(patched.faces) - len(patched.patch_loop) :]
    a, b, c = (patched.vertices[patches[:, k]] - apex for k in range(3))
    det = np.einsum("ij,ij->i", a, np.cross(b, c)) / 6.0
    return np.bincount(patched.patch_loop, weights=det, minlength=count)
