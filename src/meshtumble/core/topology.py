"""Edges of an indexed triangle mesh: which do not pair up, consistent orientation, non-manifold
edges, and the holes that stay open. The tolerance weld across them (vertex merging, T-junction
splitting) is :mod:`meshtumble.core.weld`.

Conventions as in :mod:`meshtumble.core.mesh`: ``vertices (V, 3)``, ``faces (F, 3)`` int64,
counter-clockwise seen from outside. A directed edge ``u→v`` of one face is *balanced* when some
face has ``v→u``; a closed, consistently wound surface has every directed edge balanced.

No I/O, no printing; the decisions about what to refuse are the caller's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .components import connected_components
from .mesh import bounding_box
from .weld import T_JUNCTION_TOLERANCE, split_t_junctions

#: relative tolerance of the integral closure tests (vector-area residual, origin dependence)
CLOSURE_TOLERANCE = 1e-6

#: above this many unbalanced edges the surface is reported open without looking for T-junctions
MAX_T_JUNCTION_EDGES = 200_000

# random vertex weights below 2**26: a vertex's signed sum of neighbour weights is an integer far
# below 2**53, so float64 bincount sums it exactly
_WEIGHT_BITS = 26


def directed_edges(faces: np.ndarray) -> np.ndarray:
    """The three directed edges a→b, b→c, c→a of every face: (3F, 2) int64."""
    faces = np.asarray(faces, dtype=np.int64)
    return np.stack([faces.ravel(), faces[:, [1, 2, 0]].ravel()], axis=1)


def cancel_directed_edges(edges: np.ndarray, n_vertices: int) -> np.ndarray:
    """The directed edges left over when each u→v cancels one v→u.

    Parameters
    ----------
    edges : (E, 2) int array, directed edges (start, end)
    n_vertices : int

    Returns
    -------
    (E', 2) int64 array; an edge used k more times one way than the other appears k times.
    Self-edges u→u (from degenerate faces) cancel.
    """
    edges = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    start, end = edges[:, 0], edges[:, 1]
    key = np.minimum(start, end) * np.int64(n_vertices) + np.maximum(start, end)
    sign = np.sign(end - start)
    keys, inverse = np.unique(key, return_inverse=True)
    net = np.bincount(inverse, weights=sign, minlength=len(keys)).astype(np.int64)
    left = np.flatnonzero(net)
    low, high = keys[left] // n_vertices, keys[left] % n_vertices
    forward = net[left] > 0
    kept = np.stack([np.where(forward, low, high), np.where(forward, high, low)], axis=1)
    return np.repeat(kept, np.abs(net[left]), axis=0)


def unbalanced_vertices(faces: np.ndarray, n_vertices: int, seed: int = 0) -> np.ndarray:
    """Mask (V,) of the vertices that some unbalanced directed edge touches (w.h.p. exactly those).

    With a random integer weight r per vertex, vertex u sums +r_v over its edges u→v and −r_w over
    its edges w→u; per face (a, b, c) that is r_b − r_c at a, r_c − r_a at b, r_a − r_b at c. Every
    pair u→v, v→u cancels, so a vertex all of whose edges are balanced sums to exactly 0 (the sums
    are integers far below 2⁵³: float64 adds them exactly); one with an unbalanced edge sums to a
    nonzero integer combination of random weights, zero with probability about 2⁻²⁶, and both ends
    of an unbalanced edge are missed with probability about 2⁻⁵². One gather and one ``bincount``:
    O(F), no sort. ``not mask.any()`` is the closed-and-consistently-wound test.
    """
    faces = np.asarray(faces)
    r = np.random.default_rng(seed).integers(1, 1 << _WEIGHT_BITS, n_vertices).astype(np.float64)
    corner = r[faces]  # (F, 3)
    around = np.empty_like(corner)
    np.subtract(corner[:, 1], corner[:, 2], out=around[:, 0])
    np.subtract(corner[:, 2], corner[:, 0], out=around[:, 1])
    np.subtract(corner[:, 0], corner[:, 1], out=around[:, 2])
    del corner
    return np.bincount(faces.ravel(), weights=around.ravel(), minlength=n_vertices) != 0


def faces_at(faces: np.ndarray, flagged: np.ndarray) -> np.ndarray:
    """Indices of the faces with at least two corners at ``flagged`` vertices (V,) bool: the only
    faces that can hold an edge between two of them (an unbalanced edge, say)."""
    return np.flatnonzero(flagged[faces].sum(axis=1) >= 2)


def unbalanced_edges(faces: np.ndarray, n_vertices: int, flagged: np.ndarray | None = None) -> np.ndarray:
    """The directed edges (E, 2) of ``faces`` left when each u→v cancels one v→u.

    Exact, and fast when few edges are unbalanced: only the edges between two vertices of
    :func:`unbalanced_vertices` (``flagged``, computed if not given; any superset will do) are
    sorted, since an unbalanced edge has both its ends flagged.
    """
    if flagged is None:
        flagged = unbalanced_vertices(faces, n_vertices)
    faces = np.asarray(faces, dtype=np.int64)
    edges = directed_edges(faces[faces_at(faces, flagged)])
    return cancel_directed_edges(edges[flagged[edges[:, 0]] & flagged[edges[:, 1]]], n_vertices)


def undirected_keys(faces: np.ndarray, n_vertices: int) -> tuple[np.ndarray, np.ndarray]:
    """Key (3F,) of each face edge as an unordered pair, and whether it runs low→high."""
    edges = directed_edges(faces)
    low, high = np.minimum(edges[:, 0], edges[:, 1]), np.maximum(edges[:, 0], edges[:, 1])
    return low * np.int64(n_vertices) + high, edges[:, 0] < edges[:, 1]


def non_manifold_edges(faces: np.ndarray, n_vertices: int) -> int:
    """Number of distinct edges run low→high by more than one face.

    In a balanced surface an edge shared by exactly two faces is run once each way, so this
    counts the edges shared by more than two faces (two solids touching along an edge, a
    duplicated face). One sort of the 3F/2 low→high edges.
    """
    faces = np.asarray(faces, dtype=np.int64)
    parts = []
    for a, b in ((0, 1), (1, 2), (2, 0)):
        start, end = faces[:, a], faces[:, b]
        forward = start < end
        parts.append(start[forward] * np.int64(n_vertices) + end[forward])
    keys = np.concatenate(parts)
    keys.sort()
    repeated = keys[1:] == keys[:-1]
    if not repeated.any():
        return 0
    return int(np.count_nonzero(repeated & np.concatenate([[True], ~repeated[:-1]])))


def pinched_bodies(faces: np.ndarray, labels: np.ndarray, count: int, n_vertices: int) -> int:
    """Bodies of a closed, balanced surface whose Euler characteristic no closed manifold has.

    With every edge shared by two faces, E = 3F/2 and χ = V − F/2; a closed orientable surface
    has χ = 2 − 2g: even and at most 2. Two solids sharing just a vertex make one body with
    χ = 3, so a larger or odd χ means solids pinched together at vertices. (Edges shared by
    more than two faces are :func:`non_manifold_edges`.) Faces naming a vertex twice are left out.
    """
    faces = np.asarray(faces)
    proper = (faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2]) & (faces[:, 2] != faces[:, 0])
    if count == 1:  # no per-face labels needed: which vertices the proper faces use
        used = np.zeros(n_vertices, dtype=bool)
        used[(faces if proper.all() else faces[proper]).ravel()] = True
        vertices_per_body = np.array([np.count_nonzero(used)])
        faces_per_body = np.array([np.count_nonzero(proper)])
    else:
        faces, labels = faces[proper], np.asarray(labels)[proper]
        body_of_vertex = np.full(n_vertices, -1, dtype=np.int64)
        body_of_vertex[faces.ravel()] = np.repeat(labels, 3)
        vertices_per_body = np.bincount(body_of_vertex[body_of_vertex >= 0], minlength=count)
        faces_per_body = np.bincount(labels, minlength=count)
    doubled_chi = 2 * vertices_per_body - faces_per_body  # 2χ
    return int(np.count_nonzero((doubled_chi > 4) | (doubled_chi % 4 != 0)))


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
    from scipy import sparse
    from scipy.sparse import csgraph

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
    n_surfaces, surface = connected_components(n_faces, face_a, face_b)
    # a spanning forest in one breadth-first search, from a node joined to each surface's first face
    roots = np.full(n_surfaces, -1, dtype=np.int64)
    roots[surface[::-1]] = np.arange(n_faces - 1, -1, -1)
    top = n_faces
    rows = np.concatenate([face_a, face_b, np.full(n_surfaces, top)])
    cols = np.concatenate([face_b, face_a, roots])
    graph = sparse.csr_matrix((np.ones(len(rows)), (rows, cols)), shape=(n_faces + 1, n_faces + 1))
    _reached, predecessors = csgraph.breadth_first_order(graph, top, directed=True)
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
    widest : float, length
        The largest extent (bounding-box diagonal) of a loop: a hole's size, a slit's length.
    nearest_rims : float, length
        The smallest distance between vertices of two different loops (the width of a crack
        between two pieces); ``inf`` for a single loop.
    rim_gap : (float, float), length
        For a single loop that is a crack (a slit whose two rims lie closer than
        :data:`CRACK_WIDTH` times its edges' length): the smallest and largest distance from a
        rim vertex to the nearest vertex of the other rim (one not joined to it by a boundary
        edge), the widths that a weld tolerance must exceed to close it; ``(inf, inf)``
        otherwise.
    """

    edges: int
    loops: int
    widest: float
    nearest_rims: float
    rim_gap: tuple[float, float] = (float("inf"), float("inf"))


def openings(vertices: np.ndarray, edges: np.ndarray) -> Openings:
    """Describe the boundary ``edges`` (E, 2) of an open surface: count, loops, sizes."""
    from scipy.spatial import cKDTree

    edges = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    if len(edges) == 0:
        return Openings(0, 0, 0.0, float("inf"))
    ends, local = np.unique(edges, return_inverse=True)
    local = local.reshape(-1, 2)
    n = len(ends)
    n_loops, loop = connected_components(n, local[:, 0], local[:, 1])
    points = vertices[ends]
    low = np.full((n_loops, 3), np.inf)
    high = np.full((n_loops, 3), -np.inf)
    np.minimum.at(low, loop, points)
    np.maximum.at(high, loop, points)
    widest = float(np.linalg.norm(high - low, axis=1).max())
    if n_loops == 1:
        return Openings(len(edges), 1, widest, float("inf"), _rim_gap(points, local))
    # the nearest vertex of another loop: a few neighbours, all points where none is found
    distance, index = cKDTree(points).query(points, k=min(n, 16))
    other = loop[index] != loop[:, None]
    nearest = float(np.where(other, distance, np.inf).min())
    if not np.isfinite(nearest):
        nearest = min(
            float(np.sqrt(((points[loop != k][:, None] - points[loop == k][None]) ** 2).sum(-1)).min())
            for k in range(n_loops)
        )
    return Openings(len(edges), int(n_loops), widest, nearest)


#: a boundary vertex whose nearest vertex across the loop (not joined to it by a boundary edge)
#: lies closer than this fraction of its boundary edges is on a crack's rim, not a hole's
CRACK_WIDTH = 0.1


def _rim_gap(points: np.ndarray, local: np.ndarray) -> tuple[float, float]:
    """:attr:`Openings.rim_gap` of one loop: ``points`` (n, 3) its vertices, ``local`` (E, 2) its
    edges (indices into ``points``)."""
    from scipy.spatial import cKDTree

    n = len(points)
    if n < 4:
        return (float("inf"), float("inf"))
    lengths = np.linalg.norm(points[local[:, 0]] - points[local[:, 1]], axis=1)
    shortest = np.full(n, np.inf)  # the shortest boundary edge at each vertex
    np.minimum.at(shortest, local[:, 0], lengths)
    np.minimum.at(shortest, local[:, 1], lengths)
    distance, index = cKDTree(points).query(points, k=min(n, 8))
    index = np.minimum(index, n - 1)  # (a neighbour not found is n, at distance inf)
    joined = np.minimum(local[:, 0], local[:, 1]) * np.int64(n) + np.maximum(local[:, 0], local[:, 1])
    me = np.broadcast_to(np.arange(n)[:, None], index.shape)
    adjacent = np.isin(np.minimum(me, index) * np.int64(n) + np.maximum(me, index), joined)
    across = np.where(adjacent | (index == me), np.inf, distance).min(axis=1)
    crack = across < CRACK_WIDTH * shortest
    if not crack.any():
        return (float("inf"), float("inf"))
    return (float(across[crack].min()), float(across[crack].max()))


@dataclass(frozen=True)
class Closure:
    """Outcome of :func:`closure_from_sums`.

    Attributes
    ----------
    closed : bool
        Edges pair up (directly or across T-junctions) and both integral residuals are below
        :data:`CLOSURE_TOLERANCE`.
    unpaired_edges : int
        Directed edges with no partner after splitting at T-junctions (0 when closed).
    t_junction_edges : int
        Edges that needed splitting at T-junctions (0 for a conforming mesh).
    vector_area_residual : float
        |Σ nᵢ Aᵢ| / Σ Aᵢ, dimensionless; 0 for a closed surface.
    origin_dependence : float
        Largest relative change of the volume when the integration origin moves anywhere in the
        bounding box: |Σ nᵢ Aᵢ| · R / (3 |V|), dimensionless (R: farthest box corner from the
        reference point). For zero volume: 0 if Σ nᵢ Aᵢ = 0, else ``inf``.
    """

    closed: bool
    unpaired_edges: int
    t_junction_edges: int
    vector_area_residual: float
    origin_dependence: float


def closure_from_sums(
    vertices: np.ndarray,
    faces: np.ndarray,
    area: float,
    vector_area: np.ndarray,
    volume: float,
    reference: np.ndarray,
    tolerance: float = CLOSURE_TOLERANCE,
    *,
    balanced: bool | None = None,
    bounds: tuple[np.ndarray, np.ndarray] | None = None,
    loose: np.ndarray | None = None,
) -> Closure:
    """Decide whether an indexed surface is closed, accepting T-junctions.

    Two tests, both required:

    * combinatorial — every directed edge is cancelled by an opposite one, after cutting edges
      at vertices lying on them (so a T-junction, where one long edge meets two short ones, is
      fine). Fast path: :func:`unbalanced_vertices`; only if that finds some are edges sorted.
    * integral — the vector area Σ nᵢAᵢ vanishes, and so the volume does not depend on the
      integration origin (V(o) = V(0) − o·Σ nᵢAᵢ / 3, the two residuals are one test in two
      scales). Alone it would accept an open tube (its two holes cancel); together with the
      edge test it catches mistakes in the T-junction cutting.

    Parameters
    ----------
    vertices : (V, 3) float array, length
    faces : (F, 3) int array
    area : float
        Σ Aᵢ, length² (e.g. from ``core.triangles.face_integrals``).
    vector_area : (3,) float array
        Σ nᵢ Aᵢ, length².
    volume : float
        Signed enclosed volume, length³.
    reference : (3,) float array
        The origin used for ``volume`` (the bounding-box centre).
    tolerance : float
        Relative tolerance of the integral test.
    balanced : bool, optional
        Whether every directed edge is balanced, if already known.
    bounds : ((3,), (3,)) float arrays, optional
        The :func:`bounding_box` of ``vertices``, if already known.
    loose : (E, 2) int array, optional
        The :func:`unbalanced_edges`, if already known.
    """
    vector_norm = float(np.linalg.norm(vector_area))
    residual = vector_norm / area if area > 0 else float("inf")
    low, high = bounding_box(vertices) if bounds is None else bounds
    reach = float(np.linalg.norm(np.maximum(high - reference, reference - low)))
    origin_dependence: float
    if volume:
        origin_dependence = vector_norm * reach / (3.0 * abs(volume))
    else:  # no volume to compare with (refused elsewhere); only a nonzero Σ nA counts here
        origin_dependence = 0.0 if vector_norm == 0 else float("inf")
    integral_ok = bool(residual <= tolerance and origin_dependence <= tolerance)

    n_vertices = len(vertices)
    if balanced is None:
        balanced = not bool(unbalanced_vertices(faces, n_vertices).any())
    if balanced:
        return Closure(integral_ok, 0, 0, residual, origin_dependence)
    if loose is None:
        loose = unbalanced_edges(faces, n_vertices)
    if len(loose) > MAX_T_JUNCTION_EDGES:
        return Closure(False, len(loose), 0, residual, origin_dependence)
    diagonal = float(np.linalg.norm(high - low))
    pieces = split_t_junctions(vertices, loose, T_JUNCTION_TOLERANCE * diagonal)
    left = cancel_directed_edges(pieces, n_vertices)
    t_junction_edges = len(loose) if len(left) == 0 else 0
    return Closure(integral_ok and len(left) == 0, len(left), t_junction_edges, residual, origin_dependence)
