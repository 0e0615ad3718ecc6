"""Attitude keys for an animation: which samples a viewer needs to show a run within a bound.

A viewer interpolates a rotation between two keys by slerp (glTF ``LINEAR``, three.js) or by
normalised linear interpolation of the components (Blender's f-curves, nlerp). :func:`key_indices`
keeps the samples needed so that, at every sample time of the run, both interpolations are within
``tolerance`` rad of the run's attitude, and consecutive keys lie on the same side in quaternion
space (non-negative dot product: a viewer that takes the short way and one that does not agree).

The keys are found by subdivision, vectorised over all segments of a level: the run is cut into
segments of :data:`FIRST_SEGMENT` samples; a segment that fails (a sample between its ends beyond
the bound, or ends of opposite sign) is cut in two at its middle sample, down to neighbouring
samples, which always pass. Every sample is checked against the segment it ends up in, so the bound
holds for all of them; the largest error is measured again over the final keys and returned.
"""

from __future__ import annotations

import numpy as np

from ..core.quaternion import slerp  # the one slerp; viewers interpolate keys by it


def continuous(q: np.ndarray) -> np.ndarray:
    """``q`` (N, 4) with signs flipped so that each quaternion has a non-negative dot product with
    the one before (the same attitudes, a path without jumps)."""
    q = np.array(q, dtype=float)
    flips = np.concatenate([[False], np.sum(q[1:] * q[:-1], axis=1) < 0])
    sign = np.where(np.cumsum(flips) % 2 == 1, -1.0, 1.0)
    return q * sign[:, None]


def angle_between(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Rotation angle (rad) from attitude ``a`` to ``b`` (..., 4 unit quaternions), whatever their
    signs: ``4 atan2(|a − b|, |a + b|)`` with ``b`` on ``a``'s side (exact down to small angles)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    b = np.where(np.sum(a * b, axis=-1, keepdims=True) < 0, -b, b)
    return 4.0 * np.arctan2(np.sqrt(np.sum((a - b) ** 2, axis=-1)), np.sqrt(np.sum((a + b) ** 2, axis=-1)))


def nlerp(q0: np.ndarray, q1: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Normalised linear interpolation of the components, row by row (as :func:`slerp`)."""
    s = np.asarray(s, dtype=float)[:, None]
    out = (1.0 - s) * np.atleast_2d(q0) + s * np.atleast_2d(q1)
    return out / np.sqrt(np.sum(out * out, axis=1, keepdims=True))


def _interior(starts: np.ndarray, stops: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The samples strictly inside each segment (flat), and the segment each belongs to."""
    counts = np.maximum(stops - starts - 1, 0)
    owner = np.repeat(np.arange(len(starts)), counts)
    first = np.repeat(starts + 1 - np.concatenate([[0], np.cumsum(counts)[:-1]]), counts)
    return first + np.arange(counts.sum()), owner


#: samples whose errors are evaluated at once (bounds the temporaries to some tens of MB)
CHUNK = 1 << 17
#: the longest segment tried first, in samples: keys are never further apart (a 20 s run at 1 ms
#: needs keys every ~20-60 samples; longer first tries would only cost passes over the whole run)
FIRST_SEGMENT = 256


def _errors(t: np.ndarray, q: np.ndarray, starts: np.ndarray, stops: np.ndarray) -> np.ndarray:
    errors = np.zeros(len(starts))
    samples, owner = _interior(starts, stops)
    if len(samples):
        a, b = starts[owner], stops[owner]
        span = t[b] - t[a]
        s = np.clip(np.divide(t[samples] - t[a], span, out=np.zeros_like(span), where=span > 0), 0.0, 1.0)
        worst = np.maximum(
            angle_between(slerp(q[a], q[b], s), q[samples]), angle_between(nlerp(q[a], q[b], s), q[samples])
        )
        np.maximum.at(errors, owner, worst)
    errors[np.sum(q[starts] * q[stops], axis=1) < 0] = np.inf
    return errors


def segment_errors(t: np.ndarray, q: np.ndarray, starts: np.ndarray, stops: np.ndarray) -> np.ndarray:
    """For each segment (keys ``starts[k]``, ``stops[k]``), the largest angle (rad) between a sample
    inside it and the slerp or nlerp of its keys at that sample's time; ``inf`` where the keys' dot
    product is negative; 0 for a segment with nothing inside. Evaluated :data:`CHUNK` samples at a time."""
    if len(starts) == 0:
        return np.zeros(0)
    inside = np.cumsum(np.maximum(stops - starts - 1, 0))
    cuts = np.searchsorted(inside, np.arange(CHUNK, inside[-1] + CHUNK, CHUNK)) + 1
    edges = np.unique(np.concatenate([[0], np.minimum(cuts, len(starts)), [len(starts)]]))
    return np.concatenate([_errors(t, q, starts[i:j], stops[i:j]) for i, j in zip(edges[:-1], edges[1:])])


def key_indices(t: np.ndarray, q: np.ndarray, tolerance: float) -> tuple[np.ndarray, float]:
    """The samples kept as keys (ascending, first and last included) and the largest error (rad)
    of any sample against the keys' slerp or nlerp.

    Parameters
    ----------
    t : (N,) float, s
        Sample times as the viewer reads them (e.g. float32 values), non-decreasing. Keys get
        strictly increasing times: of samples of equal time only the first can be a key.
    q : (N, 4) float
        Sign-continuous unit quaternions (:func:`continuous`).
    tolerance : float, rad
        0 leaves out only samples that both interpolations give exactly.
    """
    n = len(t)
    if n <= 2:
        return np.arange(n), 0.0
    starts = np.arange(0, n - 1, FIRST_SEGMENT)
    stops = np.append(starts[1:], n - 1)
    keys = [starts, stops]
    while len(starts):
        failed = (segment_errors(t, q, starts, stops) > tolerance) & (stops - starts > 1)
        starts, stops = starts[failed], stops[failed]
        middle = (starts + stops) // 2
        keys.append(middle)
        starts, stops = np.concatenate([starts, middle]), np.concatenate([middle, stops])
    kept = np.unique(np.concatenate(keys))
    kept = kept[np.concatenate([[True], t[kept[1:]] > t[kept[:-1]]])]  # strictly increasing times
    if kept[-1] != n - 1 and t[n - 1] > t[kept[-1]]:
        kept = np.append(kept, n - 1)
    errors = segment_errors(t, q, kept[:-1], kept[1:]) if len(kept) > 1 else np.zeros(1)
    return kept, float(errors.max())
