"""The crossing search of :func:`meshtumble.core.crossings.find_crossings`, compiled (numba): the
box hierarchy traversed against itself and every candidate pair decided in one pass.

The same hierarchy as :func:`meshtumble.core.boxpairs.overlapping_pairs` (boxes in Morton order,
a complete binary tree padded with empty boxes) and the same decisions as
:func:`~meshtumble.core.crossings.classify_pairs` and
:func:`~meshtumble.core.crossings.classify_neighbours`, with every orientation sign certified by
the float filter of :func:`~meshtumble.core.predicates.orient3d` (Shewchuk's bound). A pair with a
sign the filter cannot certify — in particular every sign that is truly zero, so every pair that
only touches — is not decided here but handed back as *unsure*, and the exact numpy path decides
it. So the outcome is exactly that of the numpy path; only the work is compiled.

numba is imported with this module (about 0.3 s), which :mod:`meshtumble.core.crossings` does only
for meshes large enough to pay for it. No I/O, no printing.
"""

from __future__ import annotations

import numba
import numpy as np

from .predicates import ORIENT2D_BOUND, ORIENT3D_BOUND, TINY

#: outcomes of the kernel: those of :mod:`meshtumble.core.crossings`, and "the filter is unsure"
APART, CROSS, UNSURE = 0, 2, 3
#: a sign the filter cannot certify
_UNSURE_SIGN = 2
#: faces per leaf of the hierarchy (compared pairwise)
BUCKET = 16
#: bits of each coordinate in the Morton code (3 × 21 = 63 bits)
MORTON_BITS = 21


@numba.njit(cache=True, inline="always")
def _orient(a, b, c, d) -> int:  # pragma: no cover - compiled
    """The sign of det[b − a, c − a, d − a] for points (3-tuples), certified, or 2 when unsure."""
    ux, uy, uz = b[0] - a[0], b[1] - a[1], b[2] - a[2]
    vx, vy, vz = c[0] - a[0], c[1] - a[1], c[2] - a[2]
    wx, wy, wz = d[0] - a[0], d[1] - a[1], d[2] - a[2]
    det = ux * (vy * wz - vz * wy) + uy * (vz * wx - vx * wz) + uz * (vx * wy - vy * wx)
    permanent = (
        abs(ux) * (abs(vy) * abs(wz) + abs(vz) * abs(wy))
        + abs(uy) * (abs(vz) * abs(wx) + abs(vx) * abs(wz))
        + abs(uz) * (abs(vx) * abs(wy) + abs(vy) * abs(wx))
    )
    if not (abs(det) > ORIENT3D_BOUND * permanent) or permanent < TINY:
        return _UNSURE_SIGN
    return 1 if det > 0 else -1


@numba.njit(cache=True, inline="always")
def _lone(s0, s1, s2) -> int:  # pragma: no cover - compiled
    """The corner whose (non-zero) sign differs from the two others'; −1 when all agree."""
    if s0 == s1 and s1 == s2:
        return -1
    if s1 == s2:
        return 0
    return 1 if s0 == s2 else 2


@numba.njit(cache=True, inline="always")
def _lone_corner(plane, a, t):  # pragma: no cover - compiled
    """The corner of triangle ``t`` alone on its side of the plane of a face (``plane`` of
    :func:`_plane`, its corner ``a``), and whether it lies below; −1 when all lie on one side,
    −2 when a sign is unsure."""
    s0, s1, s2 = _side(plane, a, t[0]), _side(plane, a, t[1]), _side(plane, a, t[2])
    if s0 == _UNSURE_SIGN or s1 == _UNSURE_SIGN or s2 == _UNSURE_SIGN:
        return -2, False
    lone = _lone(s0, s1, s2)
    return lone, lone >= 0 and (s0 if lone == 0 else s1 if lone == 1 else s2) < 0


@numba.njit(cache=True)
def _apart_pair(p, q, plane_p, plane_q) -> int:  # pragma: no cover - compiled
    """:data:`APART`, :data:`CROSS` or :data:`UNSURE` for triangles (3, 3) sharing no corner
    (Guigue–Devillers, as :func:`~meshtumble.core.crossings.classify_pairs`)."""
    lone_p, below_p = _lone_corner(plane_q, q[0], p)
    if lone_p < 0:
        return UNSURE if lone_p == -2 else APART
    lone_q, below_q = _lone_corner(plane_p, p[0], q)
    if lone_q < 0:
        return UNSURE if lone_q == -2 else APART
    # each turned so that its lone corner comes first, and the other turned over (corners 1 and 2
    # exchanged) where that corner lies below it, so that it lies above
    p1, p2 = (lone_p + 1) % 3, (lone_p + 2) % 3
    q1, q2 = (lone_q + 1) % 3, (lone_q + 2) % 3
    if below_q:
        p1, p2 = p2, p1
    if below_p:
        q1, q2 = q2, q1
    first = _orient(p[p1], q[lone_q], p[lone_p], q[q1])
    second = _orient(p[lone_p], q[lone_q], p[p2], q[q2])
    if first == _UNSURE_SIGN or second == _UNSURE_SIGN:
        return UNSURE
    # with no zero sign, the segments on the common line meet only by crossing
    return CROSS if first < 0 and second < 0 else APART


@numba.njit(cache=True)
def _neighbour_pair(p, q, at_p, at_q, plane_p, plane_q) -> int:  # pragma: no cover - compiled
    """:data:`APART`, :data:`CROSS` or :data:`UNSURE` for triangles (3, 3) that share corner
    ``at_p`` of ``p``, ``at_q`` of ``q`` (as :func:`~meshtumble.core.crossings.classify_neighbours`)."""
    p0, p1, p2 = p[at_p], p[(at_p + 1) % 3], p[(at_p + 2) % 3]
    q1, q2 = q[(at_q + 1) % 3], q[(at_q + 2) % 3]
    sp0, sp1 = _side(plane_q, q[0], p1), _side(plane_q, q[0], p2)  # the plane turned: the same sign
    if sp0 == _UNSURE_SIGN or sp1 == _UNSURE_SIGN:
        return UNSURE
    if sp0 == sp1:
        return APART
    sq0, sq1 = _side(plane_p, p[0], q1), _side(plane_p, p[0], q2)
    if sq0 == _UNSURE_SIGN or sq1 == _UNSURE_SIGN:
        return UNSURE
    if sq0 == sq1:
        return APART
    below = -sq0
    left, right = _orient(q1, q2, p0, p1), _orient(q1, q2, p2, p0)
    if left == _UNSURE_SIGN or right == _UNSURE_SIGN:
        return UNSURE
    return CROSS if left == below and right == below else APART


@numba.njit(cache=True, inline="always")
def _side(plane, a, d) -> int:  # pragma: no cover - compiled
    """:func:`_orient` (a, b, c, d) from the face's ``plane`` (:func:`_plane`) and corner ``a``:
    det[b − a, c − a, d − a] = (d − a) · ((b − a) × (c − a)), evaluated as Shewchuk's is (a
    difference times a 2 × 2 minor of differences, summed), so under the same bound."""
    wx, wy, wz = d[0] - a[0], d[1] - a[1], d[2] - a[2]
    det = wx * plane[0] + wy * plane[1] + wz * plane[2]
    permanent = abs(wx) * plane[3] + abs(wy) * plane[4] + abs(wz) * plane[5]
    if not (abs(det) > ORIENT3D_BOUND * permanent) or permanent < TINY:
        return _UNSURE_SIGN
    return 1 if det > 0 else -1


@numba.njit(cache=True, inline="always")
def _orient2(a, b, c) -> int:  # pragma: no cover - compiled
    """The sign of det[b − a, c − a] for 2-tuples, certified (Shewchuk's ccwerrboundA), or 2."""
    left, right = (b[0] - a[0]) * (c[1] - a[1]), (b[1] - a[1]) * (c[0] - a[0])
    det, permanent = left - right, abs(left) + abs(right)
    if not (abs(det) > ORIENT2D_BOUND * permanent) or permanent < TINY:
        return _UNSURE_SIGN
    return 1 if det > 0 else -1


@numba.njit(cache=True, inline="always")
def _triangle(vertices, faces, f):  # pragma: no cover - compiled
    """The corners of face ``f`` as a tuple of 3-tuples (values: no array view to count)."""
    a, b, c = faces[f, 0], faces[f, 1], faces[f, 2]
    return (
        (vertices[a, 0], vertices[a, 1], vertices[a, 2]),
        (vertices[b, 0], vertices[b, 1], vertices[b, 2]),
        (vertices[c, 0], vertices[c, 1], vertices[c, 2]),
    )


@numba.njit(cache=True, inline="always")
def _plane(vertices, faces, f):  # pragma: no cover - compiled
    """Face ``f``'s (b − a) × (c − a) and the cross terms of the absolute values (a 6-tuple): the
    parts of :func:`_orient`'s determinant and permanent that do not depend on the fourth point
    (computed when needed, not stored: a face's plane is rarely needed)."""
    a, b, c = _triangle(vertices, faces, f)
    ux, uy, uz = b[0] - a[0], b[1] - a[1], b[2] - a[2]
    vx, vy, vz = c[0] - a[0], c[1] - a[1], c[2] - a[2]
    return (
        uy * vz - uz * vy,
        uz * vx - ux * vz,
        ux * vy - uy * vx,
        abs(uy) * abs(vz) + abs(uz) * abs(vy),
        abs(uz) * abs(vx) + abs(ux) * abs(vz),
        abs(ux) * abs(vy) + abs(uy) * abs(vx),
    )


@numba.njit(cache=True)
def _fans(vertices, faces):  # pragma: no cover - compiled
    """(V,) bool: whether the faces around each vertex are proved to meet only at it and along
    their shared edges (:func:`_fan_certified`); faces as a CSR list per vertex."""
    count = np.zeros(len(vertices) + 1, dtype=np.int64)
    for f in range(len(faces)):
        for k in range(3):
            count[faces[f, k] + 1] += 1
    start = np.cumsum(count)
    fill, around = start[:-1].copy(), np.empty(3 * len(faces), dtype=np.int64)
    for f in range(len(faces)):
        for k in range(3):
            around[fill[faces[f, k]]] = 3 * f + k  # the face and which of its corners
            fill[faces[f, k]] += 1
    certified, balance = np.zeros(len(vertices), dtype=np.bool_), np.zeros(len(vertices), dtype=np.int64)
    for v in range(len(vertices)):
        if start[v + 1] > start[v]:
            certified[v] = _fan_certified(vertices, faces, around[start[v] : start[v + 1]], balance)
    return certified


@numba.njit(cache=True)
def _fan_certified(vertices, faces, fan, balance) -> bool:  # pragma: no cover - compiled
    """Whether the faces ``fan`` (3 × face + corner of the shared vertex) around one vertex meet
    only at it and along shared edges: seen along the coordinate axis closest to their mean
    normal (dropping that coordinate: exact), every face turns the same way about the vertex, the
    far edges close up (every far corner starts one as often as it ends one: ``balance`` (V,),
    zero, counts that and is left zero) and wind once round it (:func:`_winds_once`). Then the
    faces project onto sectors that tile the plane once, so two faces that share only the vertex
    meet only there. Every sign is certified; an unsure one is a refusal."""
    nx = ny = nz = 0.0
    for entry in fan:
        plane = _plane(vertices, faces, entry // 3)
        nx, ny, nz = nx + plane[0], ny + plane[1], nz + plane[2]
    axis = 0 if abs(nx) >= max(abs(ny), abs(nz)) else 1 if abs(ny) >= abs(nz) else 2
    x, y = (axis + 1) % 3, (axis + 2) % 3  # cyclic: the 2D turn has the sign of that normal component
    turn = 1 if (nx, ny, nz)[axis] > 0 else -1
    centre = faces[fan[0] // 3, fan[0] % 3]
    o = (vertices[centre, x], vertices[centre, y])
    good = True
    for entry in fan:
        f, k = entry // 3, entry % 3
        start, end = faces[f, (k + 1) % 3], faces[f, (k + 2) % 3]
        balance[start] += 1
        balance[end] -= 1
        good &= _orient2(o, (vertices[start, x], vertices[start, y]), (vertices[end, x], vertices[end, y])) == turn
    for entry in fan:  # closed: every far corner as often a start as an end
        f, k = entry // 3, entry % 3
        good &= balance[faces[f, (k + 1) % 3]] == 0 and balance[faces[f, (k + 2) % 3]] == 0
    for entry in fan:  # balance left zero, once every count is read
        f, k = entry // 3, entry % 3
        balance[faces[f, (k + 1) % 3]] = balance[faces[f, (k + 2) % 3]] = 0
    return good and _winds_once(vertices, faces, fan, o, x, y, turn)


@numba.njit(cache=True)
def _winds_once(vertices, faces, fan, o, x, y, turn) -> bool:  # pragma: no cover - compiled
    """Whether exactly one of the sectors (far edges of ``fan`` seen from ``o`` in coordinates
    ``x``, ``y``, all turning ``turn``) holds the direction to a point: the midpoint of a sector's
    far edge, tried for up to three sectors until every sign about it is certified."""
    for attempt in range(min(3, len(fan))):
        f, k = fan[attempt] // 3, fan[attempt] % 3
        start, end = faces[f, (k + 1) % 3], faces[f, (k + 2) % 3]
        d = (
            0.5 * (vertices[start, x] + vertices[end, x]),
            0.5 * (vertices[start, y] + vertices[end, y]),
        )
        winds, sure = 0, True
        for entry in fan:
            f, k = entry // 3, entry % 3
            start, end = faces[f, (k + 1) % 3], faces[f, (k + 2) % 3]
            before = _orient2(o, (vertices[start, x], vertices[start, y]), d)
            after = _orient2(o, d, (vertices[end, x], vertices[end, y]))
            if before == _UNSURE_SIGN or after == _UNSURE_SIGN:
                sure = False
                break
            winds += before == turn and after == turn  # the direction to d lies inside (a, b)
        if sure:
            return winds == 1
    return False


@numba.njit(cache=True, inline="always")
def _proved_apart(faces, fans, i, j) -> bool:  # pragma: no cover - compiled
    """Whether faces ``i`` and ``j`` share an edge (not tested) or one corner whose fan is proved
    apart (:func:`_fans`): the common case, decided from the indices alone."""
    a, b, c = faces[i, 0], faces[i, 1], faces[i, 2]
    d, e, f = faces[j, 0], faces[j, 1], faces[j, 2]
    in_a, in_b, in_c = (a == d) | (a == e) | (a == f), (b == d) | (b == e) | (b == f), (c == d) | (c == e) | (c == f)
    shared = np.int64(in_a) + np.int64(in_b) + np.int64(in_c)
    if shared == 1:
        return bool(fans[a if in_a else b if in_b else c])
    return bool(shared >= 2)


@numba.njit(cache=True)
def _decide(vertices, faces, fans, i, j) -> int:  # pragma: no cover - compiled
    """The outcome of faces ``i`` and ``j``, by the corners they share."""
    shared, at_i, at_j = 0, -1, -1
    for a in range(3):
        for b in range(3):
            if faces[i, a] == faces[j, b]:
                shared += 1  # corners of i found in j
                if at_i < 0:
                    at_i, at_j = a, b
                break
    if shared == 0:
        return _apart_pair(
            _triangle(vertices, faces, i),
            _triangle(vertices, faces, j),
            _plane(vertices, faces, i),
            _plane(vertices, faces, j),
        )
    if shared == 1 and not fans[faces[i, at_i]]:
        return _neighbour_pair(
            _triangle(vertices, faces, i),
            _triangle(vertices, faces, j),
            at_i,
            at_j,
            _plane(vertices, faces, i),
            _plane(vertices, faces, j),
        )
    return APART  # an edge shared (not tested), or a corner whose fan is proved apart


@numba.njit(cache=True)
def _boxes(vertices, faces):  # pragma: no cover - compiled
    """(F, 3) lows and highs of the faces' bounding boxes, and (F,) uint64 Morton codes of their
    centres in the bounding box of all (as :func:`meshtumble.core.boxpairs.morton_order`)."""
    low, high = np.empty((len(faces), 3)), np.empty((len(faces), 3))
    for f in range(len(faces)):
        for axis in range(3):
            a, b, c = vertices[faces[f, 0], axis], vertices[faces[f, 1], axis], vertices[faces[f, 2], axis]
            low[f, axis], high[f, axis] = min(a, b, c), max(a, b, c)
    centre = 0.5 * (low + high)
    lowest, highest = np.full(3, np.inf), np.full(3, -np.inf)
    for f in range(len(faces)):
        for axis in range(3):
            lowest[axis], highest[axis] = min(lowest[axis], centre[f, axis]), max(highest[axis], centre[f, axis])
    codes = np.zeros(len(faces), dtype=np.uint64)
    for axis in range(3):
        span = highest[axis] - lowest[axis] if highest[axis] > lowest[axis] else 1.0
        for f in range(len(faces)):
            cell = np.uint64((centre[f, axis] - lowest[axis]) / span * ((1 << MORTON_BITS) - 1))
            codes[f] |= _spread(cell) << np.uint64(axis)
    return low, high, codes


@numba.njit(cache=True, inline="always")
def _spread(x):  # pragma: no cover - compiled
    """The 21 low bits of ``x`` (uint64) moved to every third bit."""
    x &= np.uint64(0x1FFFFF)
    x = (x | (x << np.uint64(32))) & np.uint64(0x1F00000000FFFF)
    x = (x | (x << np.uint64(16))) & np.uint64(0x1F0000FF0000FF)
    x = (x | (x << np.uint64(8))) & np.uint64(0x100F00F00F00F00F)
    x = (x | (x << np.uint64(4))) & np.uint64(0x10C30C30C30C30C3)
    return (x | (x << np.uint64(2))) & np.uint64(0x1249249249249249)


@numba.njit(cache=True)
def _tree(low, high):  # pragma: no cover - compiled
    """The hierarchy over buckets of :data:`BUCKET` consecutive boxes (already in Morton order),
    as a heap: node 1 the root, node k's children 2k and 2k + 1, bucket b at node size + b
    (padded with empty boxes); (2 size, 3) lows, highs, and size."""
    buckets = (len(low) + BUCKET - 1) // BUCKET
    size = 1
    while size < buckets:
        size *= 2
    lo, hi = np.full((2 * size, 3), np.inf), np.full((2 * size, 3), -np.inf)
    for f in range(len(low)):
        node = size + f // BUCKET
        for axis in range(3):
            lo[node, axis], hi[node, axis] = min(lo[node, axis], low[f, axis]), max(hi[node, axis], high[f, axis])
    for node in range(size - 1, 0, -1):
        for axis in range(3):
            lo[node, axis] = min(lo[2 * node, axis], lo[2 * node + 1, axis])
            hi[node, axis] = max(hi[2 * node, axis], hi[2 * node + 1, axis])
    return lo, hi, size


@numba.njit(cache=True, inline="always")
def _meet(lo, hi, a, other_lo, other_hi, b) -> bool:  # pragma: no cover - compiled
    """Whether the closed boxes ``a`` of (lo, hi) and ``b`` of (other_lo, other_hi) overlap (an
    empty box meets nothing)."""
    for axis in range(3):
        if not (lo[a, axis] <= other_hi[b, axis] and other_lo[b, axis] <= hi[a, axis]):
            return False
    return True


@numba.njit(cache=True)
def _bucket_pairs(lo, hi, size):  # pragma: no cover - compiled
    """(P, 2) pairs of buckets (a ≤ b) whose boxes overlap: the hierarchy against itself."""
    pairs, used = np.empty((1024, 2), dtype=np.int64), 0
    stack = np.empty((64 * 64, 2), dtype=np.int64)
    stack[0, 0], stack[0, 1], top = 1, 1, 1
    while top:
        top -= 1
        a, b = stack[top, 0], stack[top, 1]
        if a >= size:
            pairs = _grown(pairs, used)
            pairs[used, 0], pairs[used, 1], used = a - size, b - size, used + 1
            continue
        for c, d in ((2 * a, 2 * b), (2 * a, 2 * b + 1), (2 * a + 1, 2 * b), (2 * a + 1, 2 * b + 1)):
            if (a != b or c <= d) and _meet(lo, hi, c, lo, hi, d):  # a node with itself: each pair once
                stack[top, 0], stack[top, 1], top = c, d, top + 1
    return pairs[:used]


@numba.njit(cache=True)
def _grown(buffer, used):  # pragma: no cover - compiled
    """``buffer`` (n, 2) with room for more rows when ``used`` fills it."""
    if used < len(buffer):
        return buffer
    bigger = np.empty((2 * len(buffer), 2), dtype=np.int64)
    bigger[:used] = buffer[:used]
    return bigger


@numba.njit(cache=True, nogil=True)
def _scan(vertices, faces, boxes, tree, pairs, fans, found, kinds):  # pragma: no cover - compiled
    """Decide every pair of faces whose boxes overlap within the bucket ``pairs`` (P, 2); the
    pairs not :data:`APART` go to ``found`` (n, 2) and their kind to ``kinds`` (n,) as long as there
    is room. Returns how many there are, and the number of candidate pairs."""
    (low, high), (lo, hi, size) = boxes, tree
    used = candidates = 0
    near = np.empty(BUCKET, dtype=np.int64)
    for n in range(len(pairs)):
        first, second = pairs[n, 0], pairs[n, 1]
        count = 0  # the faces of the second bucket that meet the first one's box
        for y in range(second * BUCKET, min((second + 1) * BUCKET, len(faces))):
            if first == second or _meet(low, high, y, lo, hi, size + first):
                near[count], count = y, count + 1
        for x in range(first * BUCKET, min((first + 1) * BUCKET, len(faces))):
            if first != second and not _meet(low, high, x, lo, hi, size + second):
                continue
            for m in range(count):
                y = near[m]
                if y <= x or not _meet(low, high, x, low, high, y):
                    continue
                candidates += 1
                if _proved_apart(faces, fans, x, y):
                    continue
                kind = _decide(vertices, faces, fans, x, y)
                if kind != APART:
                    if used < len(kinds):
                        found[used, 0], found[used, 1], kinds[used] = x, y, kind
                    used += 1
    return used, candidates


@numba.njit(cache=True)
def _prepare(vertices, faces):  # pragma: no cover - compiled
    """The boxes of ``faces`` (F, 3) in Morton order, their tree, the pairs of buckets whose boxes
    overlap, and the vertices whose fans are proved apart."""
    low, high, _ = _boxes(vertices, faces)
    tree = _tree(low, high)
    return (low, high), tree, _bucket_pairs(*tree), _fans(vertices, faces)


@numba.njit(cache=True, nogil=True)
def _scan_all(vertices, faces, boxes, tree, pairs, fans):  # pragma: no cover - compiled
    """:func:`_scan` of the bucket ``pairs`` with room for all it finds: (N, 2) pairs that are
    not :data:`APART`, (N,) their kinds, and the number of candidate pairs."""
    room = 1024
    while True:
        found, kinds = np.empty((room, 2), dtype=np.int64), np.empty(room, dtype=np.int64)
        used, candidates = _scan(vertices, faces, boxes, tree, pairs, fans, found, kinds)
        if used <= room:
            return found[:used], kinds[:used], candidates
        room = used


def fans_apart(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(V,) bool: the vertices whose faces are proved to meet only at them and along shared edges
    (so no pair of them that shares only that vertex needs a test); see :func:`_fan_certified`.

    Parameters
    ----------
    vertices : (V, 3) float64 array
    faces : (F, 3) int array
    """
    vertices = np.ascontiguousarray(vertices, dtype=np.float64)
    faces = np.ascontiguousarray(faces, dtype=np.int64)
    return _fans(vertices, faces)
