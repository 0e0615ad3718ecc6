"""Edges of an indexed triangle mesh: which do not pair up, welding across them within a
tolerance, consistent orientation, non-manifold edges, and the holes that stay open.

Conventions as in :mod:`meshtumble.core.mesh`: ``vertices (V, 3)``, ``faces (F, 3)`` int64,
counter-clockwise seen from outside. A directed edge ``u→v`` of one face is *balanced* when some
face has ``v→u``; a closed, consistently wound surface has every directed edge balanced.

No I/O, no printing; the decisions about what to refuse are the caller's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import sparse
from scipy.sparse import csgraph

from .mesh import cancel_directed_edges, directed_edges

#: default weld tolerance, relative to the bounding-box diagonal of the part
WELD_TOLERANCE = 1e-10

# random vertex weights below 2**20: a vertex's signed sum of neighbour weights is an integer far
# below 2**53, so float64 bincount sums it exactly
_WEIGHT_BITS = 20


def unbalanced_vertices(faces: np.ndarray, n_vertices: int, seed: int = 0) -> np.ndarray:
    """Mask (V,) of the vertices that some unbalanced directed edge touches (a superset, w.h.p. exact).

    With a random integer weight r per vertex, vertex u sums +r_v over its edges u→v and −r_w over
    its edges w→u. Every pair u→v, v→u cancels, so a vertex all of whose edges are balanced sums
    to exactly 0; one with an unbalanced edge sums to a nonzero integer combination of random
    weights, zero with probability below 2⁻²⁰ for each of two independent draws. O(F), no sort.
    """
    faces = np.asarray(faces, dtype=np.int64)
    following = faces[:, [1, 2, 0]].ravel()
    starts = faces.ravel()
    flagged = np.zeros(n_vertices, dtype=bool)
    rng = np.random.default_rng(seed)
    for _ in range(2):
        r = rng.integers(1, 1 << _WEIGHT_BITS, n_vertices).astype(np.float64)
        sums = np.bincount(starts, weights=r[following], minlength=n_vertices)
        sums -= np.bincount(following, weights=r[starts], minlength=n_vertices)
        flagged |= sums != 0
    return flagged


def unbalanced_edges(faces: np.ndarray, n_vertices: int, flagged: np.ndarray | None = None) -> np.ndarray:
    """The directed edges (E, 2) of ``faces`` left when each u→v cancels one v→u.

    Exact, and fast when few edges are unbalanced: only the edges between two vertices of
    :func:`unbalanced_vertices` (``flagged``, computed if not given) are sorted, since an
    unbalanced edge has both its ends flagged.
    """
    if flagged is None:
        flagged = unbalanced_vertices(faces, n_vertices)
    edges = directed_edges(faces)
    edges = edges[flagged[edges[:, 0]] & flagged[edges[:, 1]]]
    return cancel_directed_edges(edges, n_vertices)


def merge_within(vertices: np.ndarray, candidates: np.ndarray, tolerance: float) -> np.ndarray | None:
    """Vertex map (V,) that merges the ``candidates`` lying within ``tolerance`` of each other.

    Pairs closer than ``tolerance`` (Euclidean, a k-d tree: no hashing cells to straddle) are
    joined, and each connected group maps to its lowest-numbered vertex, so the result does not
    depend on where the part sits. ``None`` when nothing merges.

    Parameters
    ----------
    vertices : (V, 3) float array, length
    candidates : (C,) int array
        Vertices that may merge (the ends of unbalanced edges: a vertex whose edges all pair up
        closes nothing by merging).
    tolerance : float, length
    """
    from scipy.spatial import cKDTree

    candidates = np.unique(np.asarray(candidates, dtype=np.int64))
    if len(candidates) < 2 or not tolerance > 0:
        return None
    pairs = cKDTree(vertices[candidates]).query_pairs(tolerance, output_type="ndarray")
    if len(pairs) == 0:
        return None
    n = len(candidates)
    graph = sparse.coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    _, group = csgraph.connected_components(graph, directed=False)
    lowest = np.full(group.max() + 1, np.iinfo(np.int64).max)
    np.minimum.at(lowest, group, candidates)
    mapping = np.arange(len(vertices), dtype=np.int64)
    mapping[candidates] = lowest[group]
    return mapping


def undirected_keys(faces: np.ndarray, n_vertices: int) -> tuple[np.ndarray, np.ndarray]:
    """Key (3F,) of each face edge as an unordered pair, and whether it runs low→high."""
    edges = directed_edges(faces)
    low, high = np.minimum(edges[:, 0], edges[:, 1]), np.maximum(edges[:, 0], edges[:, 1])
    return low * np.int64(n_vertices) + high, edges[:, 0] < edges[:, 1]


def non_manifold_edges(faces: np.ndarray, n_vertices: int) -> int:
    """Number of distinct edges shared by more than two faces (or twice in the same direction).

    Counts repeated directed edges u→v with u < v: in a balanced surface each edge shared by
    exactly two faces appears once that way.
    """
    keys, forward = undirected_keys(faces, n_vertices)
    keys = np.sort(keys[forward])
    repeated = keys[1:] == keys[:-1]
    if not repeated.any():
        return 0
    return int(np.count_nonzero(repeated & np.concatenate([[True], ~repeated[:-1]])))


@dataclass(frozen=True)
class Orientation:
    """Outcome of :func:`orient_consistently`.

    Attributes
    ----------
    faces : (F, 3) int64 array
        The faces, some with two corners swapped.
    flipped : int
        Faces whose winding was reversed.
    surfaces : int
        Orientable pieces (faces joined across edges shared by exactly two faces) that needed flips.
    """

    faces: np.ndarray
    flipped: int
    surfaces: int


def orient_consistently(faces: np.ndarray, n_vertices: int) -> Orientation:
    """Make neighbouring faces agree in winding, per connected surface.

    Two faces sharing an edge (an edge shared by exactly two faces) agree when they run it in
    opposite directions. Each surface is walked breadth-first from one face; a face's parity
    (flip or not, relative to that face) follows from its tree parent's by pointer doubling. In
    each surface the parity class with more faces keeps its winding ("trust the file"), the other
    is flipped. A non-orientable surface (Möbius) keeps some disagreement: the caller finds it in
    the edges that still do not balance.
    """
    faces = np.asarray(faces, dtype=np.int64)
    n_faces = len(faces)
    keys, forward = undirected_keys(faces, n_vertices)
    order = np.argsort(keys, kind="stable")
    keys_sorted = keys[order]
    starts = np.flatnonzero(np.concatenate([[True], keys_sorted[1:] != keys_sorted[:-1]]))
    counts = np.diff(np.append(starts, len(keys)))
    pair_starts = starts[counts == 2]
    first, second = order[pair_starts], order[pair_starts + 1]
    face_a, face_b = first // 3, second // 3  # face_a < face_b: the sort is stable
    # two faces agree when they run their shared edge in opposite directions
    disagree = (forward[first] == forward[second]).astype(np.int8)
    pair_key = face_a * np.int64(n_faces + 1) + face_b
    pair_key, unique = np.unique(pair_key, return_index=True)  # faces sharing two edges: once
    face_a, face_b, disagree = face_a[unique], face_b[unique], disagree[unique]
    keep = face_a != face_b
    face_a, face_b, disagree, pair_key = face_a[keep], face_b[keep], disagree[keep], pair_key[keep]
    n_surfaces, surface = csgraph.connected_components(
        sparse.coo_matrix((np.ones(len(face_a)), (face_a, face_b)), shape=(n_faces, n_faces)),
        directed=False,
    )
    # a spanning forest in one breadth-first search, from a node joined to each surface's first face
    roots = np.full(n_surfaces, -1, dtype=np.int64)
    roots[surface[::-1]] = np.arange(n_faces - 1, -1, -1)
    top = n_faces
    rows = np.concatenate([face_a, face_b, np.full(n_surfaces, top)])
    cols = np.concatenate([face_b, face_a, roots])
    graph = sparse.csr_matrix((np.ones(len(rows)), (rows, cols)), shape=(n_faces + 1, n_faces + 1))
    reached, predecessors = csgraph.breadth_first_order(graph, top, directed=True)
    parent = predecessors[:n_faces].astype(np.int64)
    is_root = parent == top
    parent[is_root] = np.flatnonzero(is_root)
    parity = np.zeros(n_faces, dtype=np.int8)
    child = np.flatnonzero(~is_root)
    low, high = np.minimum(child, parent[child]), np.maximum(child, parent[child])
    parity[child] = disagree[np.searchsorted(pair_key, low * np.int64(n_faces + 1) + high)]
    # pointer doubling: parity relative to the root of each face's surface
    jump = parent
    while True:
        moved = jump != jump[jump]
        if not moved.any():
            break
        parity ^= np.where(moved, parity[jump], 0).astype(np.int8)
        jump = jump[jump]
    # majority keeps its winding
    ones = np.bincount(surface, weights=parity, minlength=n_surfaces)
    sizes = np.bincount(surface, minlength=n_surfaces)
    invert_class = ones > sizes / 2.0
    flip = parity.astype(bool) ^ invert_class[surface]
    flipped = int(np.count_nonzero(flip))
    if flipped == 0:
        return Orientation(faces, 0, 0)
    out = faces.copy()
    out[flip] = out[flip][:, [0, 2, 1]]
    return Orientation(out, flipped, int(len(np.unique(surface[flip]))))


@dataclass(frozen=True)
class Openings:
    """The holes and cracks of an open surface (:func:`openings`).

    Attributes
    ----------
    edges : int
        Boundary (unpaired) directed edges.
    loops : int
        Connected chains of boundary edges (holes or cracks).
    widest_gap : float, length
        The widest opening: for each loop, how far its vertices lie from the nearest vertex of
        another loop (the width of a crack) but at most the loop's own extent (a hole's size);
        the largest of these.
    """

    edges: int
    loops: int
    widest_gap: float


def openings(vertices: np.ndarray, edges: np.ndarray) -> Openings:
    """Describe the boundary ``edges`` (E, 2) of an open surface: count, loops, widest gap."""
    from scipy.spatial import cKDTree

    edges = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    if len(edges) == 0:
        return Openings(0, 0, 0.0)
    ends, local = np.unique(edges, return_inverse=True)
    local = local.reshape(-1, 2)
    n = len(ends)
    graph = sparse.coo_matrix((np.ones(len(local)), (local[:, 0], local[:, 1])), shape=(n, n))
    n_loops, loop = csgraph.connected_components(graph, directed=False)
    points = vertices[ends]
    extent = np.zeros(n_loops)
    low = np.full((n_loops, 3), np.inf)
    high = np.full((n_loops, 3), -np.inf)
    np.minimum.at(low, loop, points)
    np.maximum.at(high, loop, points)
    extent = np.linalg.norm(high - low, axis=1)
    if n_loops == 1:
        return Openings(len(edges), 1, float(extent[0]))
    # nearest vertex of another loop: query a few neighbours, widen where all share the loop
    tree = cKDTree(points)
    across = np.full(n, np.inf)
    k = min(n, 16)
    distance, index = tree.query(points, k=k)
    other = loop[index] != loop[:, None]
    has = other.any(axis=1)
    across[has] = np.where(other, distance, np.inf)[has].min(axis=1)
    for i in np.flatnonzero(~has):  # rare: a loop with more than k vertices clustered here
        mask = loop != loop[i]
        across[i] = np.sqrt(((points[mask] - points[i]) ** 2).sum(axis=1)).min()
    width = np.zeros(n_loops)
    np.maximum.at(width, loop, across)
    return Openings(len(edges), int(n_loops), float(np.minimum(width, extent).max()))
