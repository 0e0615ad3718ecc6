"""Plots of a run's time series (matplotlib Agg, imported when a plot is drawn)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .publish import writing

#: one color per axis wherever a vector is drawn: x red, y green, z blue (Rerun's convention);
#: a quaternion's scalar part grey
AXIS_COLORS = {"x": "#d62728", "y": "#2ca02c", "z": "#1f77b4", "w": "#555555"}
#: colors of series that are not components of a vector (energy, work, dissipation)
OTHER_COLORS = ("#9467bd", "#ff7f0e", "#8c564b", "#17becf")


def series_color(label: str, index: int) -> str:
    """The color of the series ``label``: its axis's (a label ending in x, y, z or w: ``ωx``,
    ``σy``, ``qw``), else the ``index``-th of :data:`OTHER_COLORS`."""
    if len(label) <= 3 and label[-1:] in AXIS_COLORS:
        return AXIS_COLORS[label[-1]]
    return OTHER_COLORS[index % len(OTHER_COLORS)]


#: a vector series whose last |value| is below this fraction of its largest gets a second panel
#: on a symmetric log scale (a damped run's final flat spin, a hundredth of its start, is a flat
#: line at 0 on the linear scale)
FALLEN = 0.1


def fallen(series: np.ndarray) -> bool:
    """Whether the rows of ``series`` (N, k) end at a norm below :data:`FALLEN` × their largest."""
    norms = np.linalg.norm(np.asarray(series, dtype=float).reshape(len(series), -1), axis=1)
    return bool(norms.max() > 0 and norms[-1] < FALLEN * norms.max())


def plot_series(
    path: Path, t: np.ndarray, series: np.ndarray, labels: list[str], title: str, ylabel: str, *, log_panel=False
) -> Path:
    """A titled line plot of ``series`` (N, k) against time (:func:`series_figure`), saved to ``path``."""
    fig = series_figure(t, series, labels, title, ylabel, log_panel=log_panel)
    with writing(path):
        fig.savefig(path)
    return path


def series_figure(t: np.ndarray, series: np.ndarray, labels: list[str], title: str, ylabel: str, *, log_panel=False):
    """The figure of :func:`plot_series`: ``series`` (N, k) against time, with units and a legend
    beside the axes (never over a curve), each vector component in its axis's color
    (:func:`series_color`).

    With ``log_panel`` a second panel below shows the same curves on a symmetric log scale, linear
    only near 0, below a tenth of the last row's norm: what the series ends at is read off it (see
    :func:`fallen`).
    """
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9, 7.0 if log_panel else 4.5), dpi=120, layout="constrained")
    axes = fig.subplots(2, 1, sharex=True, height_ratios=(3, 2)) if log_panel else [fig.add_subplot()]
    values = np.asarray(series)
    for ax in axes:
        for index, (column, label) in enumerate(zip(values.T, labels)):
            ax.plot(t, column, label=label, linewidth=1.0, color=series_color(label, index))
        ax.set(ylabel=ylabel, xlim=(t[0], t[-1]))
        ax.grid(True, alpha=0.3)
    axes[0].set_title(title)
    axes[-1].set_xlabel("time t (s)")
    axes[0].legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    if log_panel:
        _symlog(axes[1], float(np.linalg.norm(values[-1])))
    return fig


def _symlog(ax, last: float) -> None:
    """A symmetric log y scale, linear within the power of ten below a tenth of ``last`` (so the
    series' end is on the log part), ticks at ±10ⁿ labelled as plain numbers."""
    from matplotlib.ticker import FuncFormatter, NullLocator, SymmetricalLogLocator

    threshold = 10.0 ** np.floor(np.log10(0.1 * last)) if last > 0 else 1e-300
    ax.set_yscale("symlog", linthresh=threshold, linscale=0.5)
    ax.yaxis.set_major_locator(SymmetricalLogLocator(base=10.0, linthresh=threshold))
    ax.yaxis.set_major_formatter(FuncFormatter(lambda value, _: f"{value:g}"))
    ax.yaxis.set_minor_locator(NullLocator())
    ax.set_title(f"the same, symmetric log scale (linear within ±{threshold:g})", fontsize=9)


#: a torqued run's plots, completed with the run's plot format
ENERGY_PLOT = "energy.{plot_format}"
DAMPER_PLOT = "damper.{plot_format}"


def plot_energy(folder: Path, record, plot_format: str = "png") -> Path:
    """A torqued run's ``energy`` plot in ``folder``: kinetic energy, the torques' work and, with a
    damper, the damper's dissipation (J).

    Parameters
    ----------
    folder : Path
    record : meshtumble.record.MotionRecord
        A torqued record: its ``t`` (N,), ``energy`` (N,), ``work`` (N,) and, with a damper,
        ``dissipated`` (N,).
    plot_format : {"png", "jpg"}
    """
    columns, labels = [record.energy, record.work], ["kinetic energy (part + damper)", "work of the torques ∫ω·τ dt"]
    if record.damper_rate_part is not None:
        columns.append(record.dissipated)
        labels.append("dissipated by the damper ∫C|σ|² dt")
    return plot_series(
        folder / ENERGY_PLOT.format(plot_format=plot_format),
        record.t,
        np.column_stack(columns),
        labels,
        "energy: E(t) = E(0) + work − dissipated",
        "energy (J)",
    )


def plot_damper(folder: Path, record, plot_format: str = "png") -> Path:
    """A damped run's ``damper`` plot in ``folder``: the damper's rate σ relative to the part, in
    part axes (rad/s), from ``record.t`` (N,) and ``record.damper_rate_part`` (N, 3)."""
    return plot_series(
        folder / DAMPER_PLOT.format(plot_format=plot_format),
        record.t,
        record.damper_rate_part,
        ["σx", "σy", "σz"],
        "damper rate relative to the part (part axes)",
        "σ (rad/s)",
        log_panel=fallen(record.damper_rate_part),
    )
