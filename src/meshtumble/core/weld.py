"""The tolerance weld that closes a triangle soup's cracks: points at most a distance apart joined
into groups (:func:`close_groups`, :func:`merge_within`), and edges split at the vertices lying on
them (:func:`split_t_junctions`).

Euclidean distances, so nothing depends on where the part sits; the unbalanced edges these close
are found by :mod:`meshtumble.core.topology`. No I/O, no printing.
"""

from __future__ import annotations

import numpy as np

from .components import connected_components

__all__ = ["T_JUNCTION_TOLERANCE", "close_groups", "coincident", "merge_within", "split_t_junctions"]

#: a T-junction vertex may lie this far (relative to the mesh's bounding-box diagonal) off the edge
T_JUNCTION_TOLERANCE = 1e-6


#: above this many points :func:`close_groups` uses a k-d tree instead of its cell lookups
_CELL_POINTS = 200_000

# the 62 cell offsets in [-2, 2]³ that come after (0, 0, 0) lexicographically
_OFFSETS = np.array(
    [(i, j, k) for i in range(-2, 3) for j in range(-2, 3) for k in range(-2, 3) if (i, j, k) > (0, 0, 0)],
    dtype=np.int64,
)


def _cell_hash(cells: np.ndarray) -> np.ndarray:
    """A 64-bit hash (C,) of integer cell triples (C, 3) (wrapping multiply-xor)."""
    h = cells[:, 0].astype(np.uint64) * np.uint64(0x9E3779B97F4A7C15)
    h ^= cells[:, 1].astype(np.uint64) * np.uint64(0xC2B2AE3D27D4EB4F)
    h ^= h >> np.uint64(29)
    h ^= cells[:, 2].astype(np.uint64) * np.uint64(0x165667B19E3779F9)
    h *= np.uint64(0xBF58476D1CE4E5B9)
    h ^= h >> np.uint64(32)
    return h


def close_groups(points: np.ndarray, tolerance: float) -> np.ndarray:
    """Group (P,) of each point when every two points at most ``tolerance`` apart are joined.

    The connected components of the graph "at most ``tolerance`` apart" (Euclidean, so the groups
    do not depend on where the points sit), without listing all pairs of a dense cluster:

    1. points sharing a cubic cell of side ``tolerance / 2`` (diagonal 0.87 ``tolerance``) are
       all within ``tolerance`` of each other, so each cell is joined at once;
    2. two cells can hold a close pair only if their indices differ by at most 2 on every axis:
       each occupied cell looks up its 62 forward neighbours (hashed cell indices, sorted, found
       by ``searchsorted``), and the members of occupied neighbours are compared exactly.

    Beyond :data:`_CELL_POINTS` points a k-d tree lists the pairs instead.

    Parameters
    ----------
    points : (P, 3) float array, length
    tolerance : float, length, > 0

    Returns
    -------
    (P,) int64 array: equal numbers for joined points, ``0 .. groups - 1``.
    """
    points = np.asarray(points, dtype=np.float64)
    n = len(points)
    if n < 2:
        return np.zeros(n, dtype=np.int64)
    if n > _CELL_POINTS:
        from scipy.spatial import cKDTree

        pairs = cKDTree(points).query_pairs(tolerance, output_type="ndarray")
        return connected_components(n, pairs[:, 0], pairs[:, 1])[1].astype(np.int64)
    cell_index = np.floor((points - points.min(axis=0)) / (0.5 * tolerance)).astype(np.int64)
    cells, cell_of = np.unique(cell_index, axis=0, return_inverse=True)
    cell_of = cell_of.ravel()
    n_cells = len(cells)
    hashes = _cell_hash(cells)
    by_hash = np.argsort(hashes)
    sorted_hashes = hashes[by_hash]
    a_list, b_list = [], []
    for offset in _OFFSETS:
        wanted = cells + offset
        at = np.minimum(np.searchsorted(sorted_hashes, _cell_hash(wanted)), n_cells - 1)
        b = by_hash[at]
        hit = np.all(cells[b] == wanted, axis=1)
        a_list.append(np.flatnonzero(hit))
        b_list.append(b[hit])
    a, b = np.concatenate(a_list), np.concatenate(b_list)
    # members of each neighbouring cell pair, compared exactly
    members = np.argsort(cell_of, kind="stable")
    starts = np.searchsorted(cell_of[members], np.arange(n_cells + 1))
    sizes = np.diff(starts)
    count = sizes[a] * sizes[b]
    pair_of = np.repeat(np.arange(len(a)), count)
    rank = np.arange(int(count.sum())) - np.repeat(np.cumsum(count) - count, count)
    i = members[starts[a[pair_of]] + rank // sizes[b[pair_of]]]
    j = members[starts[b[pair_of]] + rank % sizes[b[pair_of]]]
    gap = points[i] - points[j]
    close = np.einsum("ij,ij->i", gap, gap) <= tolerance * tolerance
    joined = np.unique(pair_of[close])
    return connected_components(n_cells, a[joined], b[joined])[1][cell_of].astype(np.int64)


def coincident(points: np.ndarray, tolerance: float) -> int:
    """How many pairs of ``points`` (P, 3) lie within ``tolerance`` of each other, found cheaply
    (a sort of cell hashes, no tree): 0 when all are farther apart.

    Distinct vertices of a closed surface that coincide so are where the surface touches itself
    (solids meeting at a vertex or along an edge, written as separate vertices). Points are binned
    in cubic cells of side ``tolerance`` in two grids offset by half a cell; neighbours in a cell
    are compared exactly. A pair closer than ``tolerance / 2`` on every axis shares a cell in one
    grid unless it straddles a cell face along one axis in the first grid and along another in
    the second (likely only for pairs nearly ``tolerance`` apart): the count is a lower bound, exact
    for points that meet within round-off.
    """
    points = np.asarray(points, dtype=np.float64)
    if len(points) < 2 or not tolerance > 0:
        return 0
    found: set[tuple[int, int]] = set()
    for shift in (0.0, 0.5):
        with np.errstate(invalid="ignore", over="ignore"):
            scaled = np.floor(points / tolerance + shift)
        if not np.isfinite(scaled).all() or np.abs(scaled).max() >= 2.0**62:
            return 0  # cells beyond int64: a tolerance too fine for these coordinates to meet within
        hashes = _cell_hash(scaled.astype(np.int64))
        order = np.argsort(hashes, kind="stable")
        same = np.flatnonzero(hashes[order][1:] == hashes[order][:-1])
        a, b = order[same], order[same + 1]
        gap = points[a] - points[b]
        close = np.einsum("ij,ij->i", gap, gap) <= tolerance * tolerance
        found.update(zip(np.minimum(a, b)[close].tolist(), np.maximum(a, b)[close].tolist()))
    return len(found)


def merge_within(vertices: np.ndarray, candidates: np.ndarray, tolerance: float) -> np.ndarray | None:
    """Vertex map (V,) that merges the ``candidates`` lying within ``tolerance`` of each other.

    Pairs at most ``tolerance`` apart (Euclidean: no hashing cells to straddle,
    :func:`close_groups`) are joined, and each connected group maps to its lowest-numbered vertex,
    so the result does not depend on where the part sits. ``None`` when nothing merges.

    Parameters
    ----------
    vertices : (V, 3) float array, length
    candidates : (C,) int array
        Vertices that may merge (the ends of unbalanced edges: a vertex whose edges all pair up
        closes nothing by merging).
    tolerance : float, length
    """
    candidates = np.unique(np.asarray(candidates, dtype=np.int64))
    if len(candidates) < 2 or not tolerance > 0:
        return None
    group = close_groups(vertices[candidates], tolerance)
    if group.max() == len(candidates) - 1:
        return None
    lowest = np.full(group.max() + 1, np.iinfo(np.int64).max)
    np.minimum.at(lowest, group, candidates)
    mapping = np.arange(len(vertices), dtype=np.int64)
    mapping[candidates] = lowest[group]
    return mapping


#: edges × points up to which :func:`split_t_junctions` measures every distance (no k-d tree)
_ALL_DISTANCES = 1 << 20


def _near_edges(points: np.ndarray, centres: np.ndarray, radii: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The (edge, point) pairs, edge ascending then point, of the ``points`` (N, 3) lying within
    ``radii`` (E,) of ``centres`` (E, 3), or a few more: a superset for an exact test to decide.

    Few edges (:data:`_ALL_DISTANCES`): every distance is measured, against radii widened by
    1e-9 of themselves (so rounding never loses a point a k-d tree would find); more: a k-d tree.
    """
    if len(centres) * len(points) <= _ALL_DISTANCES:
        gap = centres[:, None, :] - points[None, :, :]
        within = np.einsum("epi,epi->ep", gap, gap) <= np.square(radii * (1.0 + 1e-9))[:, None]
        edge_of, point = np.nonzero(within)
        return edge_of.astype(np.int64), point.astype(np.int64)
    from scipy.spatial import cKDTree

    candidates = cKDTree(points).query_ball_point(centres, radii)
    lengths = np.fromiter((len(c) for c in candidates), dtype=np.int64, count=len(centres))
    edge_of = np.repeat(np.arange(len(centres)), lengths)
    if len(edge_of) == 0:
        return edge_of, edge_of
    return edge_of, np.concatenate([np.asarray(c, dtype=np.int64) for c in candidates if c])


def split_t_junctions(vertices: np.ndarray, edges: np.ndarray, tolerance: float) -> np.ndarray:
    """Split each directed edge at the edge endpoints that lie on it (T-junction vertices).

    Parameters
    ----------
    vertices : (V, 3) float array
    edges : (E, 2) int array, directed edges (typically :func:`unbalanced_edges`)
    tolerance : float
        Largest distance (length) from a vertex to the edge for it to count as lying on it.

    Returns
    -------
    (E', 2) int64 array of directed sub-edges. At a T-junction the long edge A→B on one side is
    cut into A→M, M→B, which then cancel the short edges B→M, M→A of the other side.
    """
    if len(edges) == 0:
        return np.empty((0, 2), dtype=np.int64)
    ends = np.unique(edges)
    a = vertices[edges[:, 0]]
    b = vertices[edges[:, 1]]
    edge_of, point = _near_edges(vertices[ends], 0.5 * (a + b), 0.5 * np.linalg.norm(b - a, axis=1) + tolerance)
    if len(edge_of) == 0:
        return np.asarray(edges, dtype=np.int64)
    point = ends[point]
    direction = b[edge_of] - a[edge_of]
    length2 = np.einsum("ij,ij->i", direction, direction)
    offset = vertices[point] - a[edge_of]
    t = np.einsum("ij,ij->i", offset, direction) / np.where(length2 > 0, length2, 1.0)
    distance2 = np.einsum("ij,ij->i", offset, offset) - t * t * length2
    interior = (
        (point != edges[edge_of, 0])
        & (point != edges[edge_of, 1])
        & (t > 0.0)
        & (t < 1.0)
        & (distance2 <= tolerance * tolerance)
    )
    edge_of, point, t = edge_of[interior], point[interior], t[interior]
    # the chain of each edge: start (t=0), interior points by t, end (t=1)
    n = len(edges)
    chain_edge = np.concatenate([np.arange(n), edge_of, np.arange(n)])
    chain_t = np.concatenate([np.zeros(n), t, np.ones(n)])
    chain_point = np.concatenate([edges[:, 0], point, edges[:, 1]])
    order = np.lexsort((chain_t, chain_edge))
    chain_edge, chain_point = chain_edge[order], chain_point[order]
    same_edge = chain_edge[1:] == chain_edge[:-1]
    return np.stack([chain_point[:-1][same_edge], chain_point[1:][same_edge]], axis=1)
