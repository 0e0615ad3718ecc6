"""Triangle meshes as numpy arrays: welding, bodies, degenerate faces, extents.

Edges and the closed-surface test are in :mod:`meshtumble.core.topology`, which body lies in
which in :mod:`meshtumble.core.nesting`.

Conventions: a *soup* is an ``(n, 3, 3)`` array of triangle corners (triangle, corner, xyz); an
*indexed mesh* is ``vertices (V, 3)`` with ``faces (F, 3)`` int64 indices into it. Corners are
counter-clockwise seen from outside, so a correctly wound closed surface has positive volume.
Lengths are in whatever unit the caller uses (metres inside meshtumble); areas and volumes follow.

No I/O, no printing. Functions raise ``ValueError`` only on programming errors (wrong shapes); the
decisions about what to refuse are the caller's.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from .components import SMALL_GRAPH, connected_components, face_vertex_components, reaches_every_vertex

# corners hashed per step (fits the L2 cache)
_HASH_CHUNK = 1 << 17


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
        rest: tuple[int, ...] = (2,)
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


def weld(soup: np.ndarray, overwrite_input: bool = False, *, signed_zeros: bool = True) -> Weld:  # noqa: PLR0915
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
        labels[first : first + chunk][vertex_rows[labels[first : first + chunk]] != point_rows[first : first + chunk]]
        for first in range(0, len(labels), chunk)
    ]
    return np.unique(np.concatenate(bad))


def _split_collisions(points, vertices, labels, colliding):
    """Give each distinct point of a colliding hash group its own label (new ones appended)."""
    in_collision = np.zeros(len(vertices), dtype=bool)
    in_collision[colliding] = True
    members = np.flatnonzero(in_collision[labels])
    distinct, first, inverse = np.unique(points[members], axis=0, return_index=True, return_inverse=True)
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


def unit_face_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Unit normals (F, 3) float64 of ``faces`` (F, 3) int on ``vertices`` (V, 3), by the right-hand
    rule on their corners; zero for a face of no area (shading, an STL file's facet normals)."""
    return unit_rows(doubled_area_vectors(vertices, faces))


def unit_rows(vectors: np.ndarray) -> np.ndarray:
    """Each row of ``vectors`` (n, 3) divided by its length; a zero row stays zero."""
    lengths = np.linalg.norm(vectors, axis=1, keepdims=True)
    return np.divide(vectors, lengths, out=np.zeros_like(vectors), where=lengths > 0)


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
    The components of a graph with a node per face and per vertex, each face joined to its three
    vertices. A small graph (:data:`~meshtumble.core.components.SMALL_GRAPH`) is settled in numpy
    (:func:`~meshtumble.core.components.connected_components`: no scipy to import). A larger one:
    each face adds its directed cycle a→b→c→a to a graph on the vertices, whose CSR is the corners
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
    n_nodes = n_faces + n_vertices
    if n_nodes + 3 * n_faces <= SMALL_GRAPH:  # in numpy: no scipy to import for a small part
        node_labels = connected_components(
            n_nodes, np.repeat(np.arange(n_faces), 3), faces.ravel().astype(np.int64) + n_faces
        )[1]
    else:
        if corners is None or starts is None:
            corners, starts = vertex_corners(faces, n_vertices)
        if reaches_every_vertex(faces, n_vertices, corners, starts):
            return 1, np.zeros(n_faces, dtype=np.int32)
        node_labels = face_vertex_components(faces, n_vertices)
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
# extent


def bounding_box(vertices: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Lowest and highest corner (3,), (3,) of the vertices (V, 3); zeros if there are none."""
    if len(vertices) == 0:
        return np.zeros(3), np.zeros(3)
    # per column: a reduction along axis 0 of a (V, 3) array is several times slower
    low = np.array([vertices[:, k].min() for k in range(3)])
    high = np.array([vertices[:, k].max() for k in range(3)])
    return low, high


# --------------------------------------------------------------------------------------------
# placing


def placed_corners(triangles: np.ndarray, placement: np.ndarray) -> np.ndarray:
    """``triangles`` (n, 3, 3) moved by ``placement`` (4, 4, on column vectors); wound the other way
    round when it mirrors (a negative determinant), so that they still face outwards."""
    rotation, translation = placement[:3, :3], placement[:3, 3]
    if np.array_equal(placement, np.eye(4)):
        return triangles
    points = triangles.reshape(-1, 3)
    # one (3n, 3) × (3, 3) product, not n small ones (40 s against 1 s for 1000 placements of 28k triangles)
    moved = points + translation if np.array_equal(rotation, np.eye(3)) else points @ rotation.T + translation
    moved = moved.reshape(triangles.shape)
    if np.linalg.det(rotation) < 0:
        moved = moved[:, ::-1]
    return np.ascontiguousarray(moved)


def copies_extremes(vertices: np.ndarray, placements: np.ndarray) -> np.ndarray:
    """Points (N, 3) with the extremes, in every direction, of the copies of ``vertices`` (V, 3) at
    ``placements`` (k, 4, 4): the vertices of their convex hull at each placement (the hull has the
    same extremes as the points, so extents and spans along any axis are exact)."""
    hull = vertices[_hull_indices(vertices.tobytes(), len(vertices))]
    return np.concatenate([hull @ p[:3, :3].T + p[:3, 3] for p in placements])


@functools.lru_cache(maxsize=8)
def _hull_indices(data: bytes, n: int) -> np.ndarray:
    """Indices of the convex hull's vertices among ``n`` points (float64 bytes); all of them when
    the points are flat or too few for a hull."""
    from scipy.spatial import ConvexHull, QhullError

    points = np.frombuffer(data, dtype=np.float64).reshape(n, 3)
    try:
        return ConvexHull(points).vertices
    except (QhullError, ValueError):
        return np.arange(n)
