"""Where the surfaces of a mesh cross each other or themselves, found exactly (:func:`find_crossings`).

Candidate pairs of triangles are those whose bounding boxes overlap
(:func:`meshtumble.core.boxpairs.overlapping_pairs`, output-sensitive); each pair is then decided
by the exact signs of orientation determinants (:mod:`meshtumble.core.predicates`), following
Guigue and Devillers (*Fast and robust triangle-triangle overlap test using orientation
predicates*, 2003), so no rounding can hide a crossing or invent one.

A pair **crosses** when the triangles pass through each other: each has corners strictly on both
sides of the other's plane and their segments on the common line overlap over a positive length
(the surfaces cross transversally there). A pair **touches** when the closed triangles meet
without crossing: a corner or an edge on the other's face, or coplanar faces overlapping. Two
triangles of one body that share a corner are neighbours: they cross only when one passes
through the other beyond the shared corner; triangles sharing an edge are not tested (they can
meet beyond their edge only if folded flat onto each other).

No I/O, no printing.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .boxpairs import overlapping_pairs
from .predicates import orient2d, orient3d, orient3d_filter, resolve_orient3d

#: outcome of a pair
APART, TOUCH, CROSS = 0, 1, 2
#: pairs classified per step (bounds the memory of the vectorised tests)
CHUNK = 1 << 20
#: faces from which the compiled search (numba) is used: below, importing numba costs more than it saves
COMPILED_FROM = 50_000
#: pairs of faces sharing a vertex (Σ over vertices of valence·(valence − 1)/2) from which it is used
#: for fewer faces too: a fine fan (a cylinder's cap of thousands of sides) makes every pair of its
#: faces a candidate, which the numpy path decides at about 2 µs a pair
COMPILED_FAN_PAIRS = 2_000_000


def _alone_table() -> tuple[np.ndarray, np.ndarray]:
    """For each pattern of three signs (index 9(s₀+1) + 3(s₁+1) + (s₂+1)): the corner alone on
    its side of the other plane (−1: all on one side, or all on it) and whether that side is the
    negative one (then the other triangle is turned over so that it is positive)."""
    corner = np.full(27, -1, dtype=np.int64)
    negative = np.zeros(27, dtype=bool)
    for index in range(27):
        signs = (index // 9 - 1, index // 3 % 3 - 1, index % 3 - 1)
        above = [i for i in range(3) if signs[i] > 0]
        below = [i for i in range(3) if signs[i] < 0]
        zero = [i for i in range(3) if signs[i] == 0]
        if len(above) == 1:
            corner[index] = above[0]
        elif len(below) == 1:
            corner[index], negative[index] = below[0], True
        elif len(above) == 2 and zero:
            corner[index], negative[index] = zero[0], True
        elif len(below) == 2 and zero:
            corner[index] = zero[0]
    return corner, negative


_ALONE, _NEGATIVE = _alone_table()


def _pattern(signs: np.ndarray) -> np.ndarray:
    """Index (N,) into the tables of :func:`_alone_table` of (N, 3) signs."""
    s = signs.astype(np.int64) + 1
    return 9 * s[:, 0] + 3 * s[:, 1] + s[:, 2]


def _rotated(tri: np.ndarray, first: np.ndarray) -> np.ndarray:
    """(N, 3, 3) triangles with their corners turned so that corner ``first`` (N,) comes first."""
    order = (first[:, None] + np.arange(3)) % 3
    return np.take_along_axis(tri, order[:, :, None], axis=1)


def _swap_last(tri: np.ndarray, swap: np.ndarray) -> np.ndarray:
    """(N, 3, 3) triangles with corners 1 and 2 exchanged where ``swap`` (N,) holds."""
    out = tri.copy()
    out[swap, 1], out[swap, 2] = tri[swap, 2], tri[swap, 1]
    return out


def _plane_signs(tri: np.ndarray, points: np.ndarray) -> np.ndarray:
    """(N, k) signs of the points ``points`` (N, k, 3) about the planes of ``tri`` (N, 3, 3)."""
    return np.stack([orient3d(tri[:, 0], tri[:, 1], tri[:, 2], points[:, k]) for k in range(points.shape[1])], axis=1)


def _screened_plane_signs(tri: np.ndarray, points: np.ndarray, parted) -> tuple[np.ndarray, np.ndarray]:
    """:func:`_plane_signs`, and the (N,) mask of the pairs found apart instead.

    Nearly coplanar pairs leave the float filter unsure; those whose projections ``parted(rows)``
    proves apart (exact and in floats, see :func:`_projections_meet`) need no exact signs (theirs
    are left unresolved); the others are resolved exactly.
    """
    columns = [orient3d_filter(tri[:, 0], tri[:, 1], tri[:, 2], points[:, k]) for k in range(points.shape[1])]
    signs = np.stack([sign for sign, _ in columns], axis=1)
    unsure = np.stack([doubt for _, doubt in columns], axis=1)
    apart = np.zeros(len(tri), dtype=bool)
    doubtful = np.flatnonzero(unsure.any(axis=1))
    if len(doubtful):
        apart[doubtful] = parted(doubtful)
        unsure[apart] = False
        for k, (sign, _) in enumerate(columns):
            resolve_orient3d(sign, unsure[:, k], tri[:, 0], tri[:, 1], tri[:, 2], points[:, k])
            signs[:, k] = sign
    return signs, apart


def _straddles(signs: np.ndarray) -> np.ndarray:
    """Whether each row of signs holds both a positive and a negative one."""
    return np.asarray((signs > 0).any(axis=1) & (signs < 0).any(axis=1))


def classify_pairs(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """:data:`APART`, :data:`TOUCH` or :data:`CROSS` (N,) int8 for triangles ``p`` and ``q``
    (N, 3, 3) that share no corner."""
    result = np.full(len(p), APART, dtype=np.int8)
    sp, parted = _screened_plane_signs(q, p, lambda rows: ~_projections_meet(p[rows], q[rows]))
    near = np.flatnonzero(~((sp > 0).all(axis=1) | (sp < 0).all(axis=1) | parted))  # p not wholly on one side
    if len(near) < len(p):
        result[near] = classify_pairs(p[near], q[near]) if len(near) else result[near]
        return result
    sq = _plane_signs(p, q)
    coplanar = (sp == 0).all(axis=1)
    if coplanar.any():
        result[coplanar] = np.where(_projections_meet(p[coplanar], q[coplanar]), TOUCH, APART)
    first_p, first_q = _ALONE[_pattern(sp)], _ALONE[_pattern(sq)]
    live = (first_p >= 0) & (first_q >= 0) & ~coplanar
    if not live.any():
        return result
    p, q, sp, sq = p[live], q[live], sp[live], sq[live]
    p, q = _rotated(p, first_p[live]), _rotated(q, first_q[live])
    q = _swap_last(q, _NEGATIVE[_pattern(sp)])  # p's lone corner now above q
    p = _swap_last(p, _NEGATIVE[_pattern(sq)])  # and q's above p
    # the segments of the common line inside each triangle overlap iff neither test is positive
    first = orient3d(p[:, 1], q[:, 0], p[:, 0], q[:, 1])
    second = orient3d(p[:, 0], q[:, 0], p[:, 2], q[:, 2])
    meet = (first <= 0) & (second <= 0)
    cross = meet & (first < 0) & (second < 0) & _straddles(sp) & _straddles(sq)
    result[live] = np.where(cross, CROSS, np.where(meet, TOUCH, APART))
    return result


def _projected(p: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Triangles ``p`` and ``q`` (N, 3, 3) projected (N, 3, 2) onto the coordinate plane that the
    plane of ``p`` projects onto best (a projection drops a coordinate: exact)."""
    normal = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    drop = np.argmax(np.abs(normal), axis=1)
    keep = np.array([[1, 2], [0, 2], [0, 1]])[drop]
    rows = np.arange(len(p))[:, None, None]
    return (
        p[rows, np.arange(3)[None, :, None], keep[:, None, :]],
        q[rows, np.arange(3)[None, :, None], keep[:, None, :]],
    )


def _projections_meet(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Whether the projections (:func:`_projected`) of closed triangles (N, 3, 3) meet: no edge of
    either separates them. For coplanar triangles, whether they meet; for any pair, False proves
    them apart (a point they shared would project into both)."""
    p2, q2 = _projected(p, q)
    separated = np.zeros(len(p), dtype=bool)
    for a, b in ((p2, q2), (q2, p2)):
        turn = orient2d(a[:, 0], a[:, 1], a[:, 2])
        for i in range(3):
            u, v = a[:, i], a[:, (i + 1) % 3]
            outside = np.ones(len(p), dtype=bool)
            for k in range(3):
                outside &= orient2d(u, v, b[:, k]) * turn < 0
            separated |= outside
    return ~separated


def classify_neighbours(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """:data:`CROSS` or :data:`APART` (N,) int8 for triangles (N, 3, 3) whose corner 0 is shared:
    whether one passes through the other beyond that corner."""
    result = np.full(len(p), APART, dtype=np.int8)
    sp, parted = _screened_plane_signs(q, p[:, 1:], lambda rows: _fan_apart(p[rows], q[rows]))  # 2 corners matter
    live = np.flatnonzero((sp[:, 0] * sp[:, 1] < 0) & ~parted)
    sq = _plane_signs(p[live], q[live][:, 1:])
    straddle = live[sq[:, 0] * sq[:, 1] < 0]
    if len(straddle):
        below = -sq[sq[:, 0] * sq[:, 1] < 0, 0]
        p, q = p[straddle], q[straddle]
        # q's far edge q₁q₂ meets p's plane inside p's angle at the shared corner: on the inner
        # side of both of its edges there (the side that says "inner" turns with the way q₁q₂ runs)
        left = orient3d(q[:, 1], q[:, 2], p[:, 0], p[:, 1])
        right = orient3d(q[:, 1], q[:, 2], p[:, 2], p[:, 0])
        result[straddle] = np.where((left == below) & (right == below), CROSS, APART)
    return result


def _fan_apart(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Whether triangles (N, 3, 3) sharing corner 0 meet only there, proved in projection
    (:func:`_projected`): the line of an edge at the shared corner has the triangle's third corner
    strictly on one side and the other triangle's two far corners strictly on the other."""
    p2, q2 = _projected(p, q)
    apart = np.zeros(len(p), dtype=bool)
    for a, b in ((p2, q2), (q2, p2)):
        for near, far in ((1, 2), (2, 1)):
            side = orient2d(a[:, 0], a[:, near], a[:, far])
            apart |= (side * orient2d(a[:, 0], a[:, near], b[:, 1]) < 0) & (
                side * orient2d(a[:, 0], a[:, near], b[:, 2]) < 0
            )
    return apart


@dataclass(frozen=True)
class Crossings:
    """Outcome of :func:`find_crossings`.

    Attributes
    ----------
    crossing : (K, 2) int64 array
        Pairs of faces that cross (lower index first).
    touching : (M, 2) int64 array
        Pairs of faces that touch without crossing, not neighbours in one body.
    candidates : int
        Pairs of faces whose boxes overlap (the work done).
    """

    crossing: np.ndarray
    touching: np.ndarray
    candidates: int

    def body_pairs(self, labels: np.ndarray, kind: str = "crossing") -> np.ndarray:
        """(P, 2) distinct pairs of bodies (lower first; equal for a body crossing itself) whose
        faces cross (``kind="crossing"``) or touch (``"touching"``); ``labels`` (F,) the body of
        each face."""
        pairs = getattr(self, kind)
        if not len(pairs):
            return np.empty((0, 2), dtype=np.int64)
        bodies = np.sort(np.asarray(labels, dtype=np.int64)[pairs], axis=1)
        return np.unique(bodies, axis=0)


def find_crossings(vertices: np.ndarray, faces: np.ndarray) -> Crossings:
    """Every pair of faces of an indexed mesh that cross or touch, exactly; see the module docstring.

    Parameters
    ----------
    vertices : (V, 3) float64 array
        Any length unit.
    faces : (F, 3) int array
        Non-degenerate faces (a face naming a vertex twice is skipped).

    Returns
    -------
    Crossings
    """
    faces = np.asarray(faces, dtype=np.int64)
    if _worth_compiling(faces) and np.isfinite(vertices).all() and _kernels() is not None:
        return _compiled_crossings(vertices, faces)
    corners = vertices[faces]
    first, second = overlapping_pairs(corners.min(axis=1), corners.max(axis=1))
    crossing, touching = _decided(faces, corners, first, second)
    return Crossings(crossing=crossing, touching=touching, candidates=len(first))


def _worth_compiling(faces: np.ndarray) -> bool:
    """Whether the compiled search pays for importing numba: :data:`COMPILED_FROM` faces or more,
    or :data:`COMPILED_FAN_PAIRS` pairs of faces around shared vertices."""
    if len(faces) >= COMPILED_FROM:
        return True
    valence = np.bincount(faces.ravel()).astype(np.int64) if faces.size else np.zeros(0, dtype=np.int64)
    return int((valence * (valence - 1) // 2).sum()) >= COMPILED_FAN_PAIRS


def _decided(faces, corners, first: np.ndarray, second: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The (K, 2) crossing and (M, 2) touching pairs among the face pairs ``first``, ``second``
    (N,), decided exactly in numpy, a chunk at a time."""
    crossing, touching = [np.empty((0, 2), dtype=np.int64)], [np.empty((0, 2), dtype=np.int64)]
    for start in range(0, len(first), CHUNK):
        i, j = first[start : start + CHUNK], second[start : start + CHUNK]
        kind = _classify_chunk(faces, corners, i, j)
        crossing.append(np.stack([i[kind == CROSS], j[kind == CROSS]], axis=1))
        touching.append(np.stack([i[kind == TOUCH], j[kind == TOUCH]], axis=1))
    return np.concatenate(crossing), np.concatenate(touching)


def _kernels():
    """The compiled search (:mod:`meshtumble.core.crossing_search` over
    :mod:`meshtumble.core.crossing_kernels`), or None without numba."""
    try:
        from . import crossing_search
    except ImportError:
        return None
    return crossing_search


def _compiled_crossings(vertices: np.ndarray, faces: np.ndarray) -> Crossings:
    """:func:`find_crossings` by the compiled search; the pairs its float filter leaves unsure
    decided exactly here. The pairs are in lexicographic order."""
    kernels = _kernels()
    assert kernels is not None
    crossing, unsure, candidates = kernels.search(vertices, faces)
    more_crossing, touching = _decided(faces, vertices[faces] if len(unsure) else None, unsure[:, 0], unsure[:, 1])
    return Crossings(
        crossing=_sorted_pairs(np.concatenate([crossing, more_crossing])),
        touching=_sorted_pairs(touching),
        candidates=candidates,
    )


def _sorted_pairs(pairs: np.ndarray) -> np.ndarray:
    """(K, 2) pairs in lexicographic order."""
    return pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]


def _classify_chunk(faces: np.ndarray, corners: np.ndarray, i: np.ndarray, j: np.ndarray) -> np.ndarray:
    """The kind (N,) of the face pairs ``i``, ``j`` (N,), by the corners they share."""
    fi, fj = np.take(faces, i, axis=0), np.take(faces, j, axis=0)
    equal = fi[:, :, None] == fj[:, None, :]  # (N, 3 of i, 3 of j)
    shared = equal.any(axis=2).sum(axis=1)
    kind = np.full(len(i), APART, dtype=np.int8)
    apart = shared == 0
    if apart.any():
        kind[apart] = classify_pairs(np.take(corners, i[apart], axis=0), np.take(corners, j[apart], axis=0))
    one = shared == 1
    if one.any():
        at_i = np.argmax(equal[one].any(axis=2), axis=1)  # the shared corner in each face
        at_j = np.argmax(equal[one].any(axis=1), axis=1)
        kind[one] = classify_neighbours(
            _rotated(np.take(corners, i[one], axis=0), at_i), _rotated(np.take(corners, j[one], axis=0), at_j)
        )
    return kind
