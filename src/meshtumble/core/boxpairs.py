"""Pairs of overlapping axis-aligned boxes, output-sensitive: a bounding-volume hierarchy over the
boxes in Morton order, traversed against itself one level at a time (vectorised).

The work is proportional to the number of node pairs whose boxes overlap (about the number of
overlapping box pairs times the depth), never to all pairs. No I/O, no printing.
"""

from __future__ import annotations

import numpy as np

#: bits of each coordinate in the Morton code (3 × 21 = 63 bits)
MORTON_BITS = 21


def _spread(x: np.ndarray) -> np.ndarray:
    """The 21 low bits of ``x`` (uint64) moved to every third bit."""
    x = x & np.uint64(0x1FFFFF)
    for shift, mask in (
        (32, 0x1F00000000FFFF),
        (16, 0x1F0000FF0000FF),
        (8, 0x100F00F00F00F00F),
        (4, 0x10C30C30C30C30C3),
        (2, 0x1249249249249249),
    ):
        x = (x | (x << np.uint64(shift))) & np.uint64(mask)
    return x


def morton_order(points: np.ndarray) -> np.ndarray:
    """Indices (N,) sorting ``points`` (N, 3) along a Z-order curve of their bounding box."""
    low, high = points.min(axis=0), points.max(axis=0)
    span = np.where(high > low, high - low, 1.0)
    cells = ((points - low) / span * ((1 << MORTON_BITS) - 1)).astype(np.uint64)
    code = _spread(cells[:, 0]) | (_spread(cells[:, 1]) << np.uint64(1)) | (_spread(cells[:, 2]) << np.uint64(2))
    return np.argsort(code, kind="stable")


def _overlap(boxes: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Whether the closed boxes ``a`` and ``b`` (index arrays into ``boxes``, (N, 6): low, high) overlap."""
    box_a, box_b = np.take(boxes, a, axis=0), np.take(boxes, b, axis=0)  # take: ~10x faster than [a]
    meet = (box_a[:, :3] <= box_b[:, 3:]) & (box_b[:, :3] <= box_a[:, 3:])
    return meet[:, 0] & meet[:, 1] & meet[:, 2]


def overlapping_pairs(low: np.ndarray, high: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """All pairs of closed boxes that overlap (share at least a point).

    Parameters
    ----------
    low, high : (N, 3) float64 arrays
        Corners of the boxes (any length unit).

    Returns
    -------
    first, second : (K,) int64 arrays
        ``first[k] < second[k]``: the boxes of each overlapping pair, each pair once.
    """
    count = len(low)
    empty = np.empty(0, dtype=np.int64)
    if count < 2:
        return empty, empty
    order = morton_order(0.5 * (low + high))
    depth = int(np.ceil(np.log2(count)))
    size = 1 << depth
    # the leaves: the boxes (low, high) in Morton order, padded with empty boxes that overlap nothing
    leaves = np.empty((size, 6))
    leaves[:count, :3], leaves[:count, 3:] = low[order], high[order]
    leaves[count:, :3], leaves[count:, 3:] = np.inf, -np.inf
    levels = [leaves]
    while len(levels[-1]) > 1:
        below = levels[-1]
        levels.append(
            np.concatenate(
                [np.minimum(below[0::2, :3], below[1::2, :3]), np.maximum(below[0::2, 3:], below[1::2, 3:])], axis=1
            )
        )
    # from the root down: pairs (a, b), a <= b, of nodes of one level whose boxes overlap
    a = b = np.zeros(1, dtype=np.int64)
    for level in range(depth - 1, -1, -1):
        same = a == b
        sa, oa, ob = a[same], a[~same], b[~same]
        # a node against itself: its two children against themselves and each other
        a = np.concatenate([2 * sa, 2 * sa + 1, 2 * sa, 2 * oa, 2 * oa, 2 * oa + 1, 2 * oa + 1])
        b = np.concatenate([2 * sa, 2 * sa + 1, 2 * sa + 1, 2 * ob, 2 * ob + 1, 2 * ob, 2 * ob + 1])
        keep = _overlap(levels[level], a, b)
        a, b = a[keep], b[keep]
    distinct = a != b
    first, second = order[a[distinct]], order[b[distinct]]
    return np.minimum(first, second), np.maximum(first, second)
