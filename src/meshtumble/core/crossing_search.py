"""The compiled crossing search driven from Python (:mod:`meshtumble.core.crossing_kernels`): the
faces put in Morton order, the pairs of buckets whose boxes overlap shared between two threads
(the scan holds no lock, so both cores work), the pairs found put back in the faces' own order.
No I/O, no printing.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import numpy as np

from .crossing_kernels import CROSS, UNSURE, _boxes, _prepare, _scan_all

__all__ = ["THREADED_PAIRS", "search"]

#: bucket pairs below which the search stays on one thread
THREADED_PAIRS = 4096


def _search(vertices, faces):
    """Every pair of faces (``faces`` (F, 3) in Morton order) whose boxes overlap, decided: (N, 2)
    pairs that are not APART, (N,) their kinds, and the number of candidate pairs."""
    boxes, tree, pairs, fans = _prepare(vertices, faces)
    if len(pairs) < THREADED_PAIRS:
        return _scan_all(vertices, faces, boxes, tree, pairs, fans)
    halves = [np.ascontiguousarray(pairs[k::2]) for k in range(2)]  # interleaved: neighbours share the work
    with ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(lambda half: _scan_all(vertices, faces, boxes, tree, half, fans), halves))
    found = np.concatenate([r[0] for r in results])
    kinds = np.concatenate([r[1] for r in results])
    return found, kinds, sum(r[2] for r in results)


def search(vertices: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:
    """Every pair of faces whose boxes overlap, decided where the float filter is sure.

    Parameters
    ----------
    vertices : (V, 3) float64 array
        Any length unit.
    faces : (F, 3) int64 array
        Indices into ``vertices``.

    Returns
    -------
    crossing, unsure : (K, 2), (U, 2) int64 arrays
        Pairs of faces (lower first) that cross, and those the filter left undecided.
    candidates : int
        The pairs of faces whose boxes overlap.
    """
    vertices = np.ascontiguousarray(vertices, dtype=np.float64)
    faces = np.ascontiguousarray(faces, dtype=np.int64)
    order = np.argsort(_boxes(vertices, faces)[2], kind="stable")  # the boxes are made again, sorted
    found, kinds, candidates = _search(vertices, faces[order])
    found = np.sort(order[found], axis=1)
    return found[kinds == CROSS], found[kinds == UNSURE], int(candidates)
