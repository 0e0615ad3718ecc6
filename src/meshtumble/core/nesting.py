"""Which body of a mesh lies inside which, and what the windings then mean (cavity or overlap).

Bodies are the connected pieces of a mesh (:func:`meshtumble.core.mesh.face_components`), each a
closed surface with a signed volume (positive when wound counter-clockwise seen from outside).
Containment is decided by the winding number of a few points of one body about another (robust:
a point is inside or outside by a whole turn, whatever the noise in the coordinates), after a
bounding-box search that looks only at boxes near each body (output-sensitive, no all-pairs
loop).

No I/O, no printing.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Nesting:
    """Outcome of :func:`body_nesting`.

    Attributes
    ----------
    parent : (B,) int64 array
        The innermost body enclosing each body, ``-1`` for an outermost one.
    depth : (B,) int64 array
        How many bodies enclose each body.
    intersecting : (K, 2) int64 array
        Pairs of bodies (lower number first) whose surfaces cross: their boxes overlap and some
        sample points of one lie inside the other, but not all of them in a box inside its box.
    """

    parent: np.ndarray
    depth: np.ndarray
    intersecting: np.ndarray


def body_boxes(vertices: np.ndarray, faces: np.ndarray, labels: np.ndarray, count: int):
    """Bounding boxes of the bodies, and the faces of each body.

    Returns
    -------
    low, high : (B, 3) float arrays
    order : (F,) int64 array
        Faces sorted by body; body ``b`` has ``order[starts[b]:starts[b + 1]]``.
    starts : (B + 1,) int64 array
    """
    order = np.argsort(labels, kind="stable")
    starts = np.searchsorted(labels[order], np.arange(count + 1))
    # per vertex, not per corner: each vertex with the body of a face that uses it
    body_of_vertex = np.full(len(vertices), -1, dtype=np.int64)
    body_of_vertex[faces.ravel()] = np.repeat(labels, 3)
    used = np.flatnonzero(body_of_vertex >= 0)
    by_body = used[np.argsort(body_of_vertex[used], kind="stable")]
    first = np.searchsorted(body_of_vertex[by_body], np.arange(count))
    points = vertices[by_body]
    low = np.minimum.reduceat(points, first, axis=0)
    high = np.maximum.reduceat(points, first, axis=0)
    return low, high, order, starts


def body_nesting(
    vertices: np.ndarray,
    faces: np.ndarray,
    labels: np.ndarray,
    count: int,
    volumes: np.ndarray,
    samples: int = 5,
) -> Nesting:
    """Containment of the bodies of a mesh.

    Parameters
    ----------
    vertices : (V, 3) float array
    faces : (F, 3) int array
    labels : (F,) int array
        Body of each face, ``0 .. count - 1``.
    count : int
    volumes : (B,) float array
        Signed volume of each body (its magnitude orders the enclosing bodies).
    samples : int
        Faces of each inner body (spread over its faces) whose centroids' winding numbers about
        an outer body are taken: all inside (or on the outer surface) means inside, some inside
        and some outside means the surfaces cross. A centroid on the outer surface itself
        (coplanar faces, winding number near 1/2) decides nothing.
    """
    parent = np.full(count, -1, dtype=np.int64)
    depth = np.zeros(count, dtype=np.int64)
    none = np.empty((0, 2), dtype=np.int64)
    if count < 2:
        return Nesting(parent, depth, none)
    low, high, order, starts = body_boxes(vertices, faces, labels, count)
    outer, inner = overlapping_boxes(low, high)
    inside_box = np.all(low[inner] >= low[outer], axis=1) & np.all(high[inner] <= high[outer], axis=1)
    # a pair whose outer box lies inside the inner one is looked at the other way round only; of two
    # equal boxes (a body written twice), only the lower-numbered one may contain the other, so that
    # no two bodies are each other's container (a cycle of parents)
    around_box = np.all(low[outer] >= low[inner], axis=1) & np.all(high[outer] <= high[inner], axis=1)
    keep = (inside_box & ~(around_box & (outer > inner))) | ~around_box
    outer, inner, inside_box = outer[keep], inner[keep], inside_box[keep]
    if len(outer) == 0:
        return Nesting(parent, depth, none)
    # sample points: centroids of faces spread over each inner body
    sizes = starts[1:] - starts[:-1]
    picks = np.round(np.linspace(0, 1, samples)[None, :] * (sizes[inner][:, None] - 1)).astype(np.int64)
    points = vertices[faces[order[starts[inner][:, None] + picks]]].mean(axis=2)  # (K, samples, 3)
    w = np.abs(_pair_windings(points, outer, vertices, faces, order, starts))
    # a point on the other surface (coplanar faces) has w near 1/2: it decides nothing
    inside, outside = w > 0.75, w < 0.25
    all_in = inside.any(axis=1) & ~outside.any(axis=1) & inside_box
    some_in = inside.any(axis=1) & ~all_in
    containers = [np.stack([inner[all_in], outer[all_in]], axis=1)]
    crossing = [np.stack([inner[some_in], outer[some_in]], axis=1)]
    pairs = np.concatenate(containers)
    intersecting = np.unique(np.sort(np.concatenate(crossing), axis=1), axis=0)
    # a body nested in another is not also "crossing" it (a sample on a shared plane may say so)
    if len(pairs) and len(intersecting):
        nested = set(map(tuple, np.sort(pairs, axis=1).tolist()))
        intersecting = np.array([p for p in intersecting.tolist() if tuple(p) not in nested], dtype=np.int64).reshape(
            -1, 2
        )
    if len(pairs):
        depth = np.bincount(pairs[:, 0], minlength=count).astype(np.int64)
        # the innermost container: the smallest enclosed volume
        rank = np.lexsort((np.abs(volumes[pairs[:, 1]]), pairs[:, 0]))
        pairs = pairs[rank]
        first = np.concatenate([[True], pairs[1:, 0] != pairs[:-1, 0]])
        parent[pairs[first, 0]] = pairs[first, 1]
    return Nesting(parent, depth, intersecting)


#: bodies up to which every pair of boxes is compared (B² booleans) instead of a k-d tree search
ALL_PAIRS_BODIES = 1024


def overlapping_boxes(low: np.ndarray, high: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The ordered pairs (outer, inner) of distinct boxes (B, 3) that overlap (touching counts),
    ``outer`` ascending and ``inner`` ascending within it.

    Up to :data:`ALL_PAIRS_BODIES` boxes every pair is compared; beyond, a k-d tree lists the
    pairs whose centres are closer than the sum of their circumscribed radii (as overlapping boxes
    are), which are then compared.
    """
    count = len(low)
    if count <= ALL_PAIRS_BODIES:
        overlap = np.all(low[None, :] <= high[:, None], axis=2) & np.all(high[None, :] >= low[:, None], axis=2)
        np.fill_diagonal(overlap, False)
        outer, inner = np.nonzero(overlap)
        return outer.astype(np.int64), inner.astype(np.int64)
    from scipy.spatial import cKDTree

    centre = 0.5 * (low + high)
    radius = 0.5 * np.linalg.norm(high - low, axis=1)
    near = cKDTree(centre).query_ball_point(centre, radius + radius.max() + 1e-300)
    outer = np.repeat(np.arange(count), [len(n) for n in near])
    inner = np.concatenate([np.asarray(n, dtype=np.int64) for n in near])
    overlap = (outer != inner) & np.all(low[inner] <= high[outer], axis=1) & np.all(high[inner] >= low[outer], axis=1)
    return outer[overlap], inner[overlap]


def half_solid_angles(r: np.ndarray) -> np.ndarray:
    """Half the signed solid angle of triangles seen from the origin: (..., 3, 3) corners in, (...,) out.

    Van Oosterom & Strackee (1983): tan(Ω/2) = a·(b × c) / (|a||b||c| + (a·b)|c| + (b·c)|a| + (c·a)|b|);
    positive for a triangle counter-clockwise seen from the origin's far side (i.e. the origin
    inside a counter-clockwise closed surface). Summed over a closed surface and divided by 2π:
    the winding number.
    """
    length = np.sqrt(np.einsum("...ci,...ci->...c", r, r))
    a, b, c = r[..., 0, :], r[..., 1, :], r[..., 2, :]
    numerator = np.einsum("...i,...i->...", a, np.cross(b, c))
    denominator = (
        length[..., 0] * length[..., 1] * length[..., 2]
        + np.einsum("...i,...i->...", a, b) * length[..., 2]
        + np.einsum("...i,...i->...", b, c) * length[..., 0]
        + np.einsum("...i,...i->...", c, a) * length[..., 1]
    )
    return np.arctan2(numerator, denominator)


def winding_numbers(points: np.ndarray, triangles: np.ndarray, chunk: int = 1 << 18) -> np.ndarray:
    """Winding number (P,) of each point with respect to a closed surface given as (F, 3, 3).

    Sum of signed solid angles over 4π (:func:`half_solid_angles`): ≈ ±1 inside, ≈ 0 outside.
    """
    points = np.atleast_2d(points)
    total = np.zeros(len(points))
    step = max(1, chunk // max(1, len(points)))
    for first in range(0, len(triangles), step):
        r = triangles[None, first : first + step] - points[:, None, None, :]  # (P, f, 3, 3)
        total += half_solid_angles(r).sum(axis=1)
    return total / (2.0 * np.pi)


def _pair_windings(points, outer, vertices, faces, order, starts, chunk: int = 1 << 20) -> np.ndarray:
    """Winding numbers (K, S) of the sample points (K, S, 3) of pair k about body ``outer[k]``.

    All pairs in one vectorised pass (in chunks of about ``chunk`` point–triangle terms): the
    signed solid angle of every triangle of the outer body seen from every sample point
    (:func:`half_solid_angles`), summed per point with ``bincount``.
    """
    n_pairs, samples = points.shape[:2]
    counts = (starts[outer + 1] - starts[outer]) * samples  # terms of each pair
    total = np.zeros(n_pairs * samples)
    bounds = np.searchsorted(np.cumsum(counts), np.arange(chunk, int(counts.sum()) + chunk, chunk))
    first = 0
    for last in np.unique(np.minimum(bounds + 1, n_pairs)):
        if last <= first:
            continue
        k = np.arange(first, last)
        n_faces = starts[outer[k] + 1] - starts[outer[k]]
        pair_of = np.repeat(k, n_faces * samples)
        rank = np.arange(len(pair_of)) - np.repeat(np.cumsum(n_faces * samples) - n_faces * samples, n_faces * samples)
        sample = rank // np.repeat(n_faces, n_faces * samples)
        face = order[starts[outer[pair_of]] + rank % np.repeat(n_faces, n_faces * samples)]
        r = vertices[faces[face]] - points[pair_of, sample][:, None, :]  # (E, 3, 3)
        total += np.bincount(pair_of * samples + sample, weights=half_solid_angles(r), minlength=n_pairs * samples)
        first = last
    return (total / (2.0 * np.pi)).reshape(n_pairs, samples)


@dataclass(frozen=True)
class Windings:
    """What the windings of nested bodies mean (:func:`interpret_windings`).

    Attributes
    ----------
    flip : (B,) bool array
        Bodies to reverse: an outermost body wound inside out, with every body nested in it.
    cavity : (B,) bool array
        Bodies wound against the body enclosing them: voids (or solids inside a void).
    overlapping : (B,) bool array
        Bodies wound like the body enclosing them: overlapping solids, their common volume
        counted twice.
    """

    flip: np.ndarray
    cavity: np.ndarray
    overlapping: np.ndarray


def interpret_windings(volumes: np.ndarray, parent: np.ndarray) -> Windings:
    """Trust a consistently wound file; flip what is inverted as a whole.

    An outermost body with negative volume is inverted: it is flipped together with the bodies
    nested in it (their relative windings are kept). A body wound against its innermost enclosing
    body is a cavity; one wound like it overlaps it.
    """
    volumes = np.asarray(volumes, dtype=np.float64)
    parent = np.asarray(parent, dtype=np.int64)
    count = len(volumes)
    root = np.where(parent < 0, np.arange(count), parent)
    while True:  # pointer doubling up to the outermost body
        up = np.where(parent[root] < 0, root, parent[root])
        if np.array_equal(up, root):
            break
        root = up
    flip = volumes[root] < 0
    nested = parent >= 0
    safe_parent = np.where(nested, parent, 0)
    same = np.sign(volumes) == np.sign(volumes[safe_parent])
    return Windings(flip=flip, cavity=nested & ~same, overlapping=nested & same)
