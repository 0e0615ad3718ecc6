"""Plots of a run's time series (matplotlib Agg, imported when a plot is drawn)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .publish import writing


def plot_series(path: Path, t: np.ndarray, series: np.ndarray, labels: list[str], title: str, ylabel: str) -> Path:
    """A titled line plot of ``series`` (N, k) against time, with units and a legend."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9, 4.5), dpi=120, layout="constrained")
    ax = fig.add_subplot()
    for column, label in zip(np.asarray(series).T, labels):
        ax.plot(t, column, label=label, linewidth=1.0)
    ax.set(title=title, xlabel="time t (s)", ylabel=ylabel, xlim=(t[0], t[-1]))
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right")
    with writing(path):
        fig.savefig(path)
    return path
