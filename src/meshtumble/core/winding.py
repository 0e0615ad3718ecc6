"""The solid where a surface's generalized winding number has magnitude ≥ ½ (``--solid winding``;
docs/open-meshes.md §5), integrated as the solid of the surface with its holes fanned shut plus a
correction near the fans.

The winding number of a surface at a point is the solid angle it subtends there over 4π,
signed by which side it is seen from. A closed surface's is an integer: 1 inside, 0 outside, −1
in a region wound inside out. An open one's is smooth away from the surface and jumps by 1
across it. With every hole closed by a fan F (:mod:`meshtumble.core.holes`), the closed surface
M' has an integer winding number w', and the open one's is ``w = w' − w_F``. The two solids
``{|w| ≥ ½}`` and ``{|w'| ≥ ½}`` differ only where ``|w_F| ≥ ½``: near the fans. A fan of area
``A`` whose bounding box is at distance ``d`` subtends at most ``A / d²`` (its projected area),
so with K fans nothing farther than ``sqrt(K A_i / 2π)`` from every fan's box can differ
(:func:`reach_boxes`). A fan on a plane (a planar rim) is the level set ``w = ½`` itself, and
the difference is empty.

:func:`region_moments` integrates the difference over an octree of cubes in those boxes: a cube
whose centre and corners agree is taken whole (its moments exactly); cubes within a cube's edge
of a fan are refined to the finest level; what is still mixed there is taken at its samples'
mean, and its volume is the error bound. Pure numpy, SI in and out; no I/O.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

__all__ = ["CellMoments", "cube_moments", "fast_winding", "reach_boxes", "region_moments", "solid_angle_winding"]

#: the samples of a cube, in units of its edge from its low corner: its centre, then its corners
CUBE_SAMPLES = np.array([[0.5, 0.5, 0.5]] + [[i, j, k] for i in (0, 1) for j in (0, 1) for k in (0, 1)], dtype=float)

#: cubes along the longest side of the region at the octree's first level
ROOT_CUBES = 8

#: the octree stops refining where its next level would take more winding-number samples than this
MAX_SAMPLES = 1_500_000

#: points of the first call of libigl's fast winding number; the next are sized to take this long (s)
FAST_WINDING_FIRST = 20_000
FAST_WINDING_SECONDS = 0.5

#: how far the octree's lattice starts outside its box, as a fraction of its longest side
GRID_OFFSET = float(np.pi) * 1e-4

#: the finest cube's edge, as a fraction of the region's longest side (2⁻¹² of it)
FINEST_FRACTION = 2.0**-12


@dataclass(frozen=True, eq=False)
class CellMoments:
    """Volume integrals of an indicator over a region, from an octree of cubes.

    Attributes
    ----------
    reference : (3,) float64 array, L
        The point the moments are taken about.
    volume : float
        ``∫ d dV``, L³ (d the indicator, −1, 0 or 1).
    first : (3,) float64 array
        ``∫ d r dV``, L⁴, r from ``reference``.
    second : (3, 3) float64 array
        ``∫ d r rᵀ dV``, L⁵.
    mixed_volume : float
        L³: the cubes of the finest level whose samples disagree; the indicator there is known
        only to lie between −1 and 1, so the volume is uncertain by at most this.
    samples : int
        Points at which the indicator was evaluated.
    finest : float
        The finest cube's edge, L.
    """

    reference: np.ndarray
    volume: float
    first: np.ndarray
    second: np.ndarray
    mixed_volume: float
    samples: int
    finest: float


def solid_angle_winding(corners: np.ndarray, points: np.ndarray, chunk: int = 2_000_000) -> np.ndarray:
    """The exact winding number of the triangles ``corners`` (n, 3, 3) at ``points`` (q, 3): the
    sum of their signed solid angles over 4π (Van Oosterom and Strackee's formula). O(n q): a
    reference for small surfaces.

    Returns
    -------
    (q,) float64 array
        1 inside a closed surface wound counter-clockwise seen from outside, 0 outside.
    """
    corners = np.asarray(corners, dtype=np.float64)
    points = np.asarray(points, dtype=np.float64)
    out = np.empty(len(points))
    step = max(1, chunk // max(1, len(corners)))
    for start in range(0, len(points), step):
        p = points[start : start + step, None, None, :]
        a, b, c = (corners[None, :, k, :] - p[:, :, 0, :] for k in range(3))
        la, lb, lc = (np.linalg.norm(v, axis=2) for v in (a, b, c))
        det = np.einsum("qnk,qnk->qn", a, np.cross(b, c))
        den = (
            la * lb * lc
            + np.einsum("qnk,qnk->qn", a, b) * lc
            + np.einsum("qnk,qnk->qn", b, c) * la
            + np.einsum("qnk,qnk->qn", c, a) * lb
        )
        out[start : start + step] = np.arctan2(det, den).sum(axis=1) / (2.0 * np.pi)
    return out


def fast_winding(vertices: np.ndarray, faces: np.ndarray) -> Callable[[np.ndarray], np.ndarray]:
    """``points (q, 3) -> (q,)``: the winding number of the surface ``faces`` on ``vertices`` by
    libigl's fast winding number (a tree of dipole expansions, exact in the near field; Barill et
    al. 2018). Its sign is that of :func:`solid_angle_winding`."""
    import igl

    v = np.ascontiguousarray(vertices, dtype=np.float64)
    f = np.ascontiguousarray(faces, dtype=np.int64)

    chunk = [FAST_WINDING_FIRST]

    def winding(points: np.ndarray) -> np.ndarray:
        points = np.ascontiguousarray(points, dtype=np.float64)
        out = np.empty(len(points))
        # libigl holds the interpreter while it works: calls sized to take about
        # FAST_WINDING_SECONDS each let a signal (Ctrl-C, SIGTERM) take effect between them
        start = 0
        while start < len(points):
            size = chunk[0]
            began = time.perf_counter()
            out[start : start + size] = igl.fast_winding_number(v, f, points[start : start + size])
            took = time.perf_counter() - began
            if size <= len(points) - start:  # a full call: how many points the next may take
                chunk[0] = int(np.clip(size * FAST_WINDING_SECONDS / max(took, 1e-3), 1000, 4 * size))
            start += size
        return out

    return winding


def reach_boxes(low: np.ndarray, high: np.ndarray, areas: np.ndarray) -> np.ndarray:
    """Boxes outside which K fans together subtend less than half the sphere: fan i's box
    (``low[i]``, ``high[i]``, (K, 3)) grown by ``sqrt(K A_i / 2π)`` (``areas`` (K,), L²).

    Returns
    -------
    (K, 2, 3) float64 array
        Low and high corners.
    """
    grow = np.sqrt(len(areas) * np.asarray(areas, dtype=float) / (2.0 * np.pi))[:, None]
    return np.stack([low - grow, high + grow], axis=1)


def cube_moments(lows: np.ndarray, edge: float, weights: np.ndarray, reference: np.ndarray):
    """``(volume, first, second)`` of cubes of ``edge`` at ``lows`` (n, 3), each counted with its
    weight (n,), about ``reference``: exact (a cube's second moment about its centre is
    ``edge⁵ / 12`` times the identity)."""
    centres = lows + 0.5 * edge - reference
    cube = edge**3
    volume = cube * float(weights.sum())
    first = cube * (weights @ centres)
    second = cube * (
        np.einsum("n,ni,nj->ij", weights, centres, centres) + float(weights.sum()) * edge**2 / 12 * np.eye(3)
    )
    return volume, first, second


def _touching(lows: np.ndarray, edge: float, boxes: np.ndarray, grow: float = 0.0) -> np.ndarray:
    """Which cubes of ``edge`` at ``lows`` (n, 3), grown by ``grow``, touch any of ``boxes`` (K, 2, 3)."""
    hit = np.zeros(len(lows), dtype=bool)
    step = max(1, 4_000_000 // max(1, len(boxes)))
    for start in range(0, len(lows), step):
        low = lows[start : start + step, None, :] - grow
        high = low + edge + 2 * grow
        inside = (low <= boxes[None, :, 1, :]) & (high >= boxes[None, :, 0, :])
        hit[start : start + step] = np.any(np.all(inside, axis=2), axis=1)
    return hit


def region_moments(
    indicator: Callable[[np.ndarray], np.ndarray],
    low: np.ndarray,
    high: np.ndarray,
    reach: np.ndarray,
    fans: np.ndarray,
    reference: np.ndarray,
    *,
    max_samples: int = MAX_SAMPLES,
) -> CellMoments:
    """The moments of ``indicator`` (points (q, 3) -> (q,) in −1, 0, 1, zero outside ``reach``)
    over the box ``low``..``high``, by an octree (see the module docstring).

    Parameters
    ----------
    indicator : callable
    low, high : (3,) float arrays, L
        The region holding every point where the indicator is not zero.
    reach : (K, 2, 3) float array, L
        Boxes outside which it is zero (:func:`reach_boxes`).
    fans : (K, 2, 3) float array, L
        Boxes of the surfaces the indicator's jumps start at: cubes within an edge of one are
        refined to the finest level.
    reference : (3,) float array, L
    max_samples : int
        No level is refined that would take the samples past this.

    Returns
    -------
    CellMoments
    """
    low, high, reference = (np.asarray(x, dtype=float) for x in (low, high, reference))
    # the lattice moved off the box by a fraction no dyadic step meets, so that no sample lies on
    # a face in the box's planes (where the winding number jumps, and is neither side's)
    pad = GRID_OFFSET * float((high - low).max())
    low, high = low - pad, high + pad
    side = float((high - low).max())
    edge = side / ROOT_CUBES
    finest = side * FINEST_FRACTION
    counts = np.maximum(1, np.ceil((high - low) / edge).astype(int))
    grid = np.stack(np.meshgrid(*(np.arange(n) for n in counts), indexing="ij"), axis=-1).reshape(-1, 3)
    lows = low + grid * edge
    volume, first, second = 0.0, np.zeros(3), np.zeros((3, 3))
    mixed_volume, samples = 0.0, 0
    while len(lows):
        lows = lows[_touching(lows, edge, reach)]
        if not len(lows):
            break
        points = (lows[:, None, :] + edge * CUBE_SAMPLES[None]).reshape(-1, 3)
        # corners shared by neighbouring cubes are evaluated once: every sample lies on the
        # lattice of half the finest edge, so its lattice coordinates name it exactly
        keys = np.rint((points - low) / (0.5 * finest)).astype(np.int64) @ np.array([1 << 42, 1 << 21, 1])
        unique, first_of, inverse = np.unique(keys, return_index=True, return_inverse=True)
        values = indicator(points[first_of])[inverse].reshape(len(lows), -1)
        samples += len(unique)
        uniform = (values == values[:, :1]).all(axis=1)
        settled = uniform & ~_touching(lows, edge, fans, grow=edge)
        # the next level's eight children of each cube left share their corners: about 4.5 new
        # samples a child
        last = edge / 2 < finest or samples + 36 * int(np.count_nonzero(~settled)) > max_samples
        if last:
            settled[:] = True
        weights = np.where(uniform, values[:, 0], values.mean(axis=1))[settled]
        v, f, s = cube_moments(lows[settled], edge, weights.astype(float), reference)
        volume, first, second = volume + v, first + f, second + s
        if last:
            mixed_volume += edge**3 * int(np.count_nonzero(~uniform))
            break
        edge /= 2
        rest = lows[~settled]
        lows = (rest[:, None, :] + edge * CUBE_SAMPLES[None, 1:]).reshape(-1, 3)
    return CellMoments(reference, volume, first, second, mixed_volume, samples, edge)
