"""Triangle meshes as numpy arrays: welding, bodies, degenerate faces, and the closed-surface test.

Conventions: a *soup* is an ``(n, 3, 3)`` array of triangle corners (triangle, corner, xyz); an
*indexed mesh* is ``vertices (V, 3)`` with ``faces (F, 3)`` int64 indices into it. Corners are
counter-clockwise seen from outside, so a correctly wound closed surface has positive volume.
Lengths are in whatever unit the caller uses (metres inside meshtumble); areas and volumes follow.

No I/O, no printing. Functions raise ``ValueError`` only on programming errors (wrong shapes); the
decisions about what to refuse are the caller's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import sparse
from scipy.sparse import csgraph

#: relative tolerance of the integral closure tests (vector-area residual, origin dependence)
CLOSURE_TOLERANCE = 1e-6

#: a T-junction vertex may lie this far (relative to the mesh's bounding-box diagonal) off the edge
T_JUNCTION_TOLERANCE = 1e-6

#: above this many unbalanced edges the surface is reported open without looking for T-junctions
MAX_T_JUNCTION_EDGES = 200_000

# corners hashed per step (fits the L2 cache)
_HASH_CHUNK = 1 << 17

# modulus of the randomised edge-balance test: a prime, so that the test polynomial has few roots
_BALANCE_PRIME = 2_147_483_647


# --------------------------------------------------------------------------------------------
# welding


def _mix64(h: np.ndarray, scratch: np.ndarray) -> None:
    """splitmix64 finaliser, in place on the uint64 array ``h`` (wrapping arithmetic)."""
    for shift, multiplier in ((30, 0xBF58476D1CE4E5B9), (27, 0x94D049BB133111EB)):
        np.right_shift(h, np.uint64(shift), out=scratch)
        h ^= scratch
        h *= np.uint64(multiplier)
    np.right_shift(h, np.uint64(31), out=scratch)
    h ^= scratch


def _point_hashes(words: np.ndarray, scratch: np.ndarray) -> np.ndarray:
    """64-bit hash (P,) of each row of ``words`` (P, 3) uint32 or uint64 (bits of x, y, z).

    Only the high bits are used (the low ones hold the corner index in the sort key), so each
    step ends in a multiplication, which carries every input bit upwards.
    """
    if words.dtype == np.uint32 and words.flags.c_contiguous:
        # float32: x and y are read together as one (unaligned) 64-bit word per 12-byte row;
        # in chunks that stay in cache through the eight steps
        n = len(words)
        xy = np.ndarray((n,), dtype=np.uint64, buffer=words, strides=(12,))
        h = np.empty(n, dtype=np.uint64)
        for first in range(0, n, _HASH_CHUNK):
            last = min(n, first + _HASH_CHUNK)
            out, tmp = h[first:last], scratch[first:last]
            np.multiply(xy[first:last], np.uint64(0x9E3779B97F4A7C15), out=out)
            np.multiply(words[first:last, 2], np.uint64(0xC2B2AE3D27D4EB4F), out=tmp)
            out ^= tmp
            np.right_shift(out, np.uint64(29), out=tmp)
            out ^= tmp
            out *= np.uint64(0xBF58476D1CE4E5B9)
            np.right_shift(out, np.uint64(32), out=tmp)
            out ^= tmp
            out *= np.uint64(0x94D049BB133111EB)
        return h
    h = words[:, 0].astype(np.uint64)
    if words.dtype == np.uint32:
        h <<= np.uint64(32)
        scratch[:] = words[:, 1]
        h |= scratch
        rest = (2,)
    else:
        rest = (1, 2)
    for column in rest:
        _mix64(h, scratch)
        scratch[:] = words[:, column]
        h ^= scratch
    _mix64(h, scratch)
    return h


@dataclass(frozen=True, eq=False)
class Weld:
    """An indexed mesh welded from a soup, with its corners grouped by vertex.

    Attributes
    ----------
    vertices : (V, 3) array, the soup's dtype
        The distinct corner positions, in order of first appearance in the soup (except the
        rare points split off a hash collision, which come last).
    faces : (F, 3) int64 array
        ``vertices[faces]`` reproduces the soup (up to the sign of zero).
    corners : (3F,) int64 array
        Corner numbers ``3 f + k`` grouped by vertex: those of vertex ``v`` are
        ``corners[starts[v]:starts[v + 1]]``, ascending. (The transpose of ``faces``.)
    starts : (V + 1,) int64 array
    """

    vertices: np.ndarray
    faces: np.ndarray
    corners: np.ndarray
    starts: np.ndarray


def weld(soup: np.ndarray, overwrite_input: bool = False, *, signed_zeros: bool = True) -> Weld:
    """Merge bit-identical corners of a triangle soup into an indexed mesh (a :class:`Weld`).

    Parameters
    ----------
    soup : (n, 3, 3) float32 or float64 array
        Triangle corners. Must be finite; ``-0.0`` and ``0.0`` are treated as equal.
    overwrite_input : bool
        Allow turning ``-0.0`` into ``0.0`` in ``soup`` itself (saves a copy when ``soup`` is
        C-contiguous).

    Returns
    -------
    Weld
        The distinct corner positions in order of first appearance, the faces indexing them,
        and the corners grouped by vertex (for :func:`face_components`).

    ``signed_zeros=False`` promises that ``soup`` holds no ``-0.0`` (as :func:`read_stl`'s output),
    skipping the pass that normalises them; with ``overwrite_input`` the soup is then not written.

    Notes
    -----
    Exact equality of the float bit patterns, no tolerance: CAD exporters write a shared vertex
    with the same bits every time. Each corner gets a 64-bit hash; its high bits and the corner's
    index are packed into one uint64 and sorted with ``np.sort`` (a SIMD sort, several times
    faster than ``argsort``, and no random scatter), which groups equal hashes. The groups are
    numbered by their first corner (a sort of one key per group), and a second sort of
    (vertex, corner) keys gives the corners by vertex; writing each corner's vertex back in that
    order touches memory almost sequentially, since a vertex's corners lie close together in a
    coherent file. Every corner is then compared with its vertex; the rare groups that mix
    different points (truncated-hash collisions) are split exactly by their coordinates.
    """
    soup = np.asarray(soup)
    if soup.ndim != 3 or soup.shape[1:] != (3, 3):
        raise ValueError(f"soup must have shape (n, 3, 3), got {soup.shape}")
    if soup.dtype not in (np.float32, np.float64):
        soup = soup.astype(np.float64)
        overwrite_input = True
    n_points = 3 * soup.shape[0]
    zero = soup.dtype.type(0.0)
    if overwrite_input and soup.flags.c_contiguous:
        points = soup.reshape(n_points, 3)
        if signed_zeros:
            points += zero  # -0.0 + 0.0 == +0.0: equal points get equal bits
    elif signed_zeros or not soup.flags.c_contiguous:
        points = np.add(soup, zero).reshape(n_points, 3)
    else:
        points = soup.reshape(n_points, 3)
    if n_points == 0:
        empty = np.empty(0, dtype=np.int64)
        return Weld(points, empty.reshape(0, 3), empty, np.zeros(1, dtype=np.int64))
    words = points.view(np.uint32 if points.dtype == np.float32 else np.uint64)

    index_bits = max(1, int(n_points - 1).bit_length())
    if index_bits > 31:  # more than 2**31 corners: no room to pack two indices in 64 bits
        return _weld_by_argsort(points, words)
    scratch = np.empty(n_points, dtype=np.uint64)
    keys = _point_hashes(words, scratch)
    shift = np.uint64(index_bits)
    index_mask = np.uint64((1 << index_bits) - 1)
    keys &= ~index_mask
    for first in range(0, n_points, _HASH_CHUNK):
        last = min(n_points, first + _HASH_CHUNK)
        keys[first:last] |= np.arange(first, last, dtype=np.uint64)
    keys.sort()
    order = np.bitwise_and(keys, index_mask, out=scratch)  # corners, grouped by hash
    keys >>= shift
    starts_group = np.empty(n_points, dtype=bool)
    starts_group[0] = True
    np.not_equal(keys[1:], keys[:-1], out=starts_group[1:])
    del keys
    group_start = np.flatnonzero(starts_group)
    del starts_group
    n_groups = len(group_start)
    sizes = np.diff(group_start, append=n_points)
    # number the groups by their first (= smallest) corner: one sort of (first, group) keys
    first = order[group_start]
    del group_start
    first <<= shift
    first |= np.arange(n_groups, dtype=np.uint64)
    first.sort()
    group_of_vertex = (first & index_mask).view(np.int64)
    first >>= shift
    vertices = points[first.view(np.int64)]
    del first
    vertex_of_group = np.empty(n_groups, dtype=np.uint64)
    vertex_of_group[group_of_vertex] = np.arange(n_groups, dtype=np.uint64)
    # (vertex << bits | corner), sorted: the corners grouped by vertex
    pairs = np.repeat(vertex_of_group, sizes)
    del vertex_of_group
    pairs <<= shift
    pairs |= order
    del order, scratch
    pairs.sort()
    starts = np.zeros(n_groups + 1, dtype=np.int64)
    np.cumsum(sizes[group_of_vertex], out=starts[1:])
    del sizes, group_of_vertex
    labels = np.empty(n_points, dtype=np.int64)
    corners = np.bitwise_and(pairs, index_mask).view(np.int64)
    pairs >>= shift
    labels[corners] = pairs.view(np.int64)
    del pairs

    colliding = _mismatched_labels(points, vertices, labels)
    if len(colliding):
        vertices, labels = _split_collisions(points, vertices, labels, colliding)
        corners, starts = vertex_corners(labels, len(vertices))
    return Weld(vertices, labels.reshape(-1, 3), corners, starts)


def _weld_by_argsort(points: np.ndarray, words: np.ndarray) -> Weld:
    """The weld for more than 2**31 corners: indices sorted by the full hash (slow, exact)."""
    n_points = len(points)
    keys = _point_hashes(words, np.empty(n_points, dtype=np.uint64))
    order = np.argsort(keys, kind="stable")
    keys = keys[order]
    starts_group = np.empty(n_points, dtype=bool)
    starts_group[0] = True
    np.not_equal(keys[1:], keys[:-1], out=starts_group[1:])
    labels = np.empty(n_points, dtype=np.int64)
    labels[order] = np.cumsum(starts_group) - 1
    vertices = points[order[starts_group]]
    colliding = _mismatched_labels(points, vertices, labels)
    if len(colliding):
        vertices, labels = _split_collisions(points, vertices, labels, colliding)
    corners, starts = vertex_corners(labels, len(vertices))
    return Weld(vertices, labels.reshape(-1, 3), corners, starts)


def vertex_corners(labels: np.ndarray, n_vertices: int) -> tuple[np.ndarray, np.ndarray]:
    """Corners grouped by vertex: ``corners`` (P,) and ``starts`` (V + 1,), as in :class:`Weld`.

    ``labels`` (P,) is the vertex of each corner (``faces.ravel()``).
    """
    labels = np.asarray(labels, dtype=np.int64).ravel()
    n_points = len(labels)
    starts = np.zeros(n_vertices + 1, dtype=np.int64)
    if n_points == 0:
        return np.empty(0, dtype=np.int64), starts
    np.cumsum(np.bincount(labels, minlength=n_vertices), out=starts[1:])
    bits = max(1, int(n_points - 1).bit_length())
    if bits + max(1, int(n_vertices - 1).bit_length()) > 64:
        return np.argsort(labels, kind="stable"), starts
    keys = labels.astype(np.uint64)
    keys <<= np.uint64(bits)
    keys |= np.arange(n_points, dtype=np.uint64)
    keys.sort()
    keys &= np.uint64((1 << bits) - 1)
    return keys.view(np.int64), starts


def _rows(array: np.ndarray) -> np.ndarray:
    """View a C-contiguous (P, 3) array as (P,) opaque rows, for fast gathers and comparisons."""
    return np.ascontiguousarray(array).view(np.dtype((np.void, 3 * array.itemsize))).ravel()


def _mismatched_labels(
    points: np.ndarray, vertices: np.ndarray, labels: np.ndarray, chunk: int = 1 << 16
) -> np.ndarray:
    """Labels whose vertex differs from some point given that label (hash collisions)."""
    if points.dtype == np.float32 and points.flags.c_contiguous and vertices.flags.c_contiguous:
        # a float32 point is one 64-bit word (x, y) and one 32-bit word (z)
        def words(array):
            xy = np.ndarray((len(array),), dtype=np.uint64, buffer=array, strides=(12,))
            return xy, array.view(np.uint32)[:, 2]

        (point_xy, point_z), (vertex_xy, vertex_z) = words(points), words(vertices)
        vertex_xy, vertex_z = vertex_xy.copy(), vertex_z.copy()
        bad = []
        for first in range(0, len(labels), chunk):
            label = labels[first : first + chunk]
            differ = vertex_xy[label] != point_xy[first : first + chunk]
            differ |= vertex_z[label] != point_z[first : first + chunk]
            if differ.any():
                bad.append(label[differ])
        return np.unique(np.concatenate(bad)) if bad else np.empty(0, dtype=np.int64)
    point_rows, vertex_rows = _rows(points), _rows(vertices)
    bad = [
        labels[first : first + chunk][
            vertex_rows[labels[first : first + chunk]] != point_rows[first : first + chunk]
        ]
        for first in range(0, len(labels), chunk)
    ]
    return np.unique(np.concatenate(bad))


def _split_collisions(points, vertices, labels, colliding):
    """Give each distinct point of a colliding hash group its own label (new ones appended)."""
    in_collision = np.zeros(len(vertices), dtype=bool)
    in_collision[colliding] = True
    members = np.flatnonzero(in_collision[labels])
    distinct, first, inverse = np.unique(
        points[members], axis=0, return_index=True, return_inverse=True
    )
    old_label = labels[members[first]]
    # the first distinct point of each old label keeps it; the others get fresh labels
    by_label = np.argsort(old_label, kind="stable")
    keeps = np.ones(len(distinct), dtype=bool)
    keeps[by_label[1:]] = old_label[by_label[1:]] != old_label[by_label[:-1]]
    new_label = old_label.copy()
    new_label[~keeps] = len(vertices) + np.arange(np.count_nonzero(~keeps))
    vertices = np.concatenate([vertices, distinct[~keeps]])
    vertices[old_label[keeps]] = distinct[keeps]
    labels = labels.copy()
    labels[members] = new_label[inverse.ravel()]
    return vertices, labels


# --------------------------------------------------------------------------------------------
# per-face quantities


def doubled_area_vectors(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """``(b − a) × (c − a)`` of every face: the normal times twice the area, (F, 3) float64.

    For drawing (shading, vertex normals). The mass-property pass computes the same products
    chunk by chunk inside ``core.triangles.face_integrals``.
    """
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    a = v[f[:, 0]]
    return np.cross(v[f[:, 1]] - a, v[f[:, 2]] - a)


def part_radius(vertices: np.ndarray) -> float:
    """Largest distance of a vertex from the origin; 1 for an empty or point mesh (a drawing scale)."""
    if len(vertices) == 0:
        return 1.0
    radius = float(np.sqrt((vertices**2).sum(axis=1).max()))
    return radius if radius > 0 else 1.0


def repeated_vertex_faces(faces: np.ndarray) -> np.ndarray:
    """Mask (F,) of faces naming one vertex twice (their area is zero)."""
    repeated = faces[:, 0] == faces[:, 1]
    repeated |= faces[:, 1] == faces[:, 2]
    repeated |= faces[:, 2] == faces[:, 0]
    return repeated


# --------------------------------------------------------------------------------------------
# bodies


def face_components(
    faces: np.ndarray,
    n_vertices: int,
    corners: np.ndarray | None = None,
    starts: np.ndarray | None = None,
) -> tuple[int, np.ndarray]:
    """Connected components of faces that share a vertex (the *bodies*).

    Parameters
    ----------
    faces : (F, 3) int array
    n_vertices : int
        ``V``, one more than the largest index.
    corners, starts : optional
        The corners grouped by vertex (:attr:`Weld.corners`, :attr:`Weld.starts`, or
        :func:`vertex_corners`); computed here if not given.

    Returns
    -------
    count : int
    labels : (F,) int32 array, body number of each face, 0 .. count-1

    Notes
    -----
    Each face adds its directed cycle a→b→c→a to a graph on the vertices, whose CSR is the corners
    grouped by vertex (the weld's second sort; nothing is sorted here) with each corner's next
    vertex. Every edge lies on a directed cycle, so the vertices reachable from one vertex are
    exactly its connected component: one breadth-first search settles the common case of a single
    body. Otherwise csgraph's weak search runs on a graph with a node per face and per vertex
    (the face rows are ``faces`` itself; it builds the transpose). csgraph's strong search is not
    used: in scipy 1.17 it never returns on a CSR with repeated entries (duplicated faces,
    inconsistent winding, repeated vertices in a face).
    """
    faces = np.asarray(faces)
    n_faces = len(faces)
    if n_faces == 0:
        return 0, np.empty(0, dtype=np.int32)
    if corners is None or starts is None:
        corners, starts = vertex_corners(faces, n_vertices)
    if max(n_vertices, 3 * n_faces) < 2**31:
        following = np.empty((n_faces, 3), dtype=np.int32)
        following[:, 0] = faces[:, 1]
        following[:, 1] = faces[:, 2]
        following[:, 2] = faces[:, 0]
        indices = np.take(following.ravel(), corners)
        del following
        cycles = sparse.csr_matrix(
            (np.broadcast_to(np.float64(1.0), indices.shape), indices, starts.astype(np.int32)),
            shape=(n_vertices, n_vertices),
        )
        reached = csgraph.breadth_first_order(
            cycles, int(faces[0, 0]), directed=True, return_predecessors=False
        )
        del cycles, indices
        if len(reached) == np.count_nonzero(np.diff(starts)):
            return 1, np.zeros(n_faces, dtype=np.int32)

    n_nodes = n_faces + n_vertices
    index_type = np.int32 if n_nodes < 2**31 and 3 * n_faces < 2**31 else np.int64
    indices = faces.astype(index_type).ravel()
    indices += index_type(n_faces)
    indptr = np.empty(n_nodes + 1, dtype=index_type)
    indptr[: n_faces + 1] = np.arange(0, 3 * n_faces + 1, 3, dtype=index_type)
    indptr[n_faces + 1 :] = 3 * n_faces
    graph = sparse.csr_matrix(
        (np.broadcast_to(np.float64(1.0), indices.shape), indices, indptr),
        shape=(n_nodes, n_nodes),
    )
    _, node_labels = csgraph.connected_components(graph, directed=True, connection="weak")
    del graph, indices, indptr
    # number the face components densely (a vertex used by no face is a component of its own)
    face_labels = node_labels[:n_faces]
    used = np.zeros(node_labels.max() + 1, dtype=np.int32)
    used[face_labels] = 1
    renumber = np.cumsum(used, dtype=np.int32) - 1
    return int(used.sum()), renumber[face_labels]


def body_sums(labels: np.ndarray, count: int, values: np.ndarray) -> np.ndarray:
    """Sum of ``values`` (F,) per body: shape (count,)."""
    return np.bincount(labels, weights=values, minlength=count)


# --------------------------------------------------------------------------------------------
# the closed-surface test


def edges_balanced(faces: np.ndarray, n_vertices: int, seed: int = 0) -> bool:
    """Whether every directed edge u→v is matched by one v→u (a closed, consistently wound surface).

    A randomised test in O(F) without sorting: with a random value g per vertex, the sum over
    directed edges of the antisymmetric φ(u, v) = g_u g_v (g_v − g_u) (mod a prime p) vanishes
    when the edges pair up; per face it is (g_a − g_b)(g_b − g_c)(g_c − g_a). If some edge is
    unmatched the sum is a nonzero cubic in g and vanishes with probability ≤ 3/p ≈ 1.4e-9
    (Schwartz–Zippel). ``False`` means: look with :func:`unbalanced_edges`.
    """
    if len(faces) == 0:
        return True
    g = np.random.default_rng(seed).integers(0, _BALANCE_PRIME, n_vertices, dtype=np.int64)
    p = np.int64(_BALANCE_PRIME)
    corner = g[faces]
    term = corner[:, 0] - corner[:, 1]
    term *= corner[:, 1] - corner[:, 2]
    term %= p
    term *= corner[:, 2] - corner[:, 0]
    term %= p
    return int(term.sum() % p) == 0  # F·p < 2**63 for F < 4e9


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


def unbalanced_edges(faces: np.ndarray, n_vertices: int) -> np.ndarray:
    """Directed edges of ``faces`` without an opposite partner: (E, 2) int64.

    Empty for a closed, consistently wound surface; T-junctions and holes both leave edges here.
    ``len(unbalanced_edges(...))`` is the count of unpaired edges of an open surface (a face wound
    against its neighbours counts twice per edge).
    """
    return cancel_directed_edges(directed_edges(faces), n_vertices)


def split_t_junctions(
    vertices: np.ndarray, edges: np.ndarray, tolerance: float
) -> np.ndarray:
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
    from scipy.spatial import cKDTree

    if len(edges) == 0:
        return np.empty((0, 2), dtype=np.int64)
    ends = np.unique(edges)
    tree = cKDTree(vertices[ends])
    a = vertices[edges[:, 0]]
    b = vertices[edges[:, 1]]
    half = 0.5 * np.linalg.norm(b - a, axis=1)
    candidates = tree.query_ball_point(0.5 * (a + b), half + tolerance)
    lengths = np.fromiter((len(c) for c in candidates), dtype=np.int64, count=len(edges))
    edge_of = np.repeat(np.arange(len(edges)), lengths)
    if len(edge_of) == 0:
        return np.asarray(edges, dtype=np.int64)
    point = ends[np.concatenate([np.asarray(c, dtype=np.int64) for c in candidates if c])]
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


def bounding_box(vertices: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Lowest and highest corner (3,), (3,) of the vertices (V, 3); zeros if there are none."""
    if len(vertices) == 0:
        return np.zeros(3), np.zeros(3)
    # per column: a reduction along axis 0 of a (V, 3) array is several times slower
    low = np.array([vertices[:, k].min() for k in range(3)])
    high = np.array([vertices[:, k].max() for k in range(3)])
    return low, high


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
      fine). Fast path: :func:`edges_balanced`; only if that fails are edges sorted.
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
        :func:`edges_balanced`, if already known.
    bounds : ((3,), (3,)) float arrays, optional
        The :func:`bounding_box` of ``vertices``, if already known.
    loose : (E, 2) int array, optional
        The :func:`unbalanced_edges`, if already known.
    """
    vector_area = float(np.linalg.norm(vector_area))
    residual = vector_area / area if area > 0 else float("inf")
    low, high = bounding_box(vertices) if bounds is None else bounds
    reach = float(np.linalg.norm(np.maximum(high - reference, reference - low)))
    if volume:
        origin_dependence = vector_area * reach / (3.0 * abs(volume))
    else:  # no volume to compare with (refused elsewhere); only a nonzero Σ nA counts here
        origin_dependence = 0.0 if vector_area == 0 else float("inf")
    integral_ok = residual <= tolerance and origin_dependence <= tolerance

    n_vertices = len(vertices)
    if balanced is None:
        balanced = edges_balanced(faces, n_vertices)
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
    return Closure(
        integral_ok and len(left) == 0, len(left), t_junction_edges, residual, origin_dependence
    )


# --------------------------------------------------------------------------------------------
# nesting of bodies (cavities)


def winding_numbers(points: np.ndarray, triangles: np.ndarray, chunk: int = 1 << 18) -> np.ndarray:
    """Winding number (P,) of each point with respect to a closed surface given as (F, 3, 3).

    Sum of signed solid angles (Van Oosterom & Strackee 1983) over 4π: ≈ ±1 inside, ≈ 0 outside.
    """
    points = np.atleast_2d(points)
    total = np.zeros(len(points))
    step = max(1, chunk // max(1, len(points)))
    for first in range(0, len(triangles), step):
        tri = triangles[first : first + step]
        r = tri[None, :, :, :] - points[:, None, None, :]  # (P, f, 3, 3)
        length = np.linalg.norm(r, axis=-1)
        a, b, c = r[:, :, 0], r[:, :, 1], r[:, :, 2]
        la, lb, lc = length[:, :, 0], length[:, :, 1], length[:, :, 2]
        numerator = np.einsum("pfi,pfi->pf", a, np.cross(b, c))
        denominator = (
            la * lb * lc
            + np.einsum("pfi,pfi->pf", a, b) * lc
            + np.einsum("pfi,pfi->pf", b, c) * la
            + np.einsum("pfi,pfi->pf", c, a) * lb
        )
        total += 2.0 * np.arctan2(numerator, denominator).sum(axis=1)
    return total / (4.0 * np.pi)


def nesting_depths(
    vertices: np.ndarray,
    faces: np.ndarray,
    labels: np.ndarray,
    count: int,
    samples_per_body: int = 8,
) -> np.ndarray:
    """For each body, how many other bodies enclose it entirely: (count,) int.

    A body is inside another when its bounding box is, and all of up to ``samples_per_body`` of its
    vertices have winding number ≈ 1 about the other (whatever the other's winding). A cavity of a
    hollow part has odd depth; bodies that merely intersect have depth 0.
    """
    depths = np.zeros(count, dtype=np.int64)
    if count < 2:
        return depths
    order = np.argsort(labels, kind="stable")
    bounds = np.searchsorted(labels[order], np.arange(count + 1))
    face_sets = [order[bounds[k] : bounds[k + 1]] for k in range(count)]
    body_vertices = [np.unique(faces[s]) for s in face_sets]
    low = np.array([vertices[v].min(0) for v in body_vertices])
    high = np.array([vertices[v].max(0) for v in body_vertices])
    for outer in range(count):
        inside_box = np.flatnonzero(
            np.all(low >= low[outer], axis=1) & np.all(high <= high[outer], axis=1)
        )
        inside_box = inside_box[inside_box != outer]
        if len(inside_box) == 0:
            continue
        triangles = vertices[faces[face_sets[outer]]]
        for inner in inside_box:
            candidates = body_vertices[inner]
            picks = candidates[np.linspace(0, len(candidates) - 1, samples_per_body).astype(int)]
            w = np.abs(winding_numbers(vertices[picks], triangles))
            if np.all(np.abs(w - 1.0) < 0.25):
                depths[inner] += 1
    return depths
