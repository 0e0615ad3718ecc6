"""The scheduling of an exact-solution evaluation: the bodies of one regime with their constants
(:class:`Group`), chunks of bodies × samples for the uniform-grid and the direct paths
(:func:`uniform_tasks`, :func:`direct_tasks`), and their running on a thread pool
(:func:`run_tasks`; numpy and scipy release the GIL).

A task is ``(kind, group, columns, half)``: the regime (``"circulating"`` or ``"separatrix"``),
the bodies, a slice of the samples, and the half block of the uniform grid (0: evaluate directly).
"""

from __future__ import annotations

import os
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from .uniform_grid import UNIFORM_CHUNK_ELEMENTS

__all__ = ["CHUNK_ELEMENTS", "THREAD_MIN_ELEMENTS", "Group", "direct_tasks", "run_tasks", "subgroup", "uniform_tasks"]

#: elements per direct evaluation chunk (keeps temporaries small; chunks run on a thread pool)
CHUNK_ELEMENTS = 1 << 16
#: below this many samples in total, evaluate on the calling thread
THREAD_MIN_ELEMENTS = 1 << 16


@dataclass(frozen=True)
class Group:
    """Per-body constants of one regime, as (b, 1) columns ready to broadcast against t."""

    index: np.ndarray
    columns: dict


def subgroup(group: Group, rows) -> Group:
    """The bodies ``rows`` (a slice or an index array into the group) of a group."""
    return Group(group.index[rows], {k: v[rows] for k, v in group.columns.items()})


def uniform_tasks(group: Group, halves: np.ndarray, n_times: int) -> list:
    """Chunks of a uniform-grid evaluation: rows of bodies × whole blocks of samples.

    Rows stay in the caller's order (contiguous rows are written in place); a chunk uses the
    smallest block any of its bodies needs.
    """
    tasks = []
    rows = max(1, UNIFORM_CHUNK_ELEMENTS // n_times)
    for start in range(0, group.index.size, rows):
        half = int(halves[start : start + rows].min())
        block = 2 * half + 1
        n_blocks = -(-n_times // block)
        per_chunk = -(-UNIFORM_CHUNK_ELEMENTS // (rows * block))  # blocks per chunk
        n_chunks = -(-n_blocks // per_chunk)
        cols = -(-n_blocks // n_chunks) * block  # equal chunks, none nearly empty
        sub = subgroup(group, slice(start, start + rows))
        for t0 in range(0, n_times, cols):
            tasks.append(("circulating", sub, slice(t0, t0 + cols), half))
    return tasks


def direct_tasks(kind: str, group: Group, n_times: int) -> list:
    """Chunks of a direct evaluation of the bodies of ``group`` at ``n_times`` samples."""
    tasks = []
    rows = max(1, CHUNK_ELEMENTS // max(n_times, 1))
    cols = min(n_times, max(1, CHUNK_ELEMENTS // rows))
    for start in range(0, group.index.size, rows):
        sub = subgroup(group, slice(start, start + rows))
        for t0 in range(0, n_times, cols):
            tasks.append((kind, sub, slice(t0, t0 + cols), 0))
    return tasks


def run_tasks(
    tasks: list,
    t: np.ndarray,
    evaluate_chunk: Callable,
    out: tuple,
    progress: Callable[[float], None] | None,
    workers: int | None,
) -> None:
    """Run ``tasks`` into ``out = (omega, q)`` (B, N, 3) and (B, N, 4) at the times ``t`` (N,) s.

    ``evaluate_chunk(kind, group, t_chunk, half, omega_chunk, q_chunk)`` fills one chunk (a view
    of ``out`` where the rows are contiguous). Threads (``workers``, default the CPU count) are
    used only when there is enough work to share out; ``progress`` gets the completed fraction
    after each chunk, on the calling thread.
    """
    omega, q = out

    def run(task):
        kind, sub, cols, block = task
        rows = sub.index
        if rows[-1] - rows[0] == rows.size - 1:  # contiguous: a view, not a scatter
            rows = slice(rows[0], rows[-1] + 1)
            w_chunk, q_chunk = omega[rows, cols], q[rows, cols]
        else:
            w_chunk = np.empty((sub.index.size, t[cols].size, 3))
            q_chunk = np.empty((sub.index.size, t[cols].size, 4))
        evaluate_chunk(kind, sub, t[cols], block, w_chunk, q_chunk)
        if not isinstance(rows, slice):
            omega[rows, cols] = w_chunk
            q[rows, cols] = q_chunk

    workers = min(workers or os.cpu_count() or 1, len(tasks))
    if t.size * sum(task[1].index.size for task in tasks) < THREAD_MIN_ELEMENTS:
        workers = 1
    pool = ThreadPoolExecutor(max_workers=workers) if workers > 1 else None
    try:
        results = pool.map(run, tasks) if pool else map(run, tasks)
        for done, _ in enumerate(results, start=1):
            if progress is not None:
                progress(done / len(tasks))
    finally:
        if pool:
            pool.shutdown()
    if not tasks and progress is not None:
        progress(1.0)
