"""The viewer layout: entity paths of a run and the blueprint (3D view, time series, time panel)."""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from ..record import MotionRecord
from .stream import TIMELINE, import_rerun

#: the floor of the plotted log₁₀ |relative error| (an error of exactly 0 is drawn there): below
#: double precision's 2.2e-16
ERROR_FLOOR_LOG10 = -17.0


@dataclass(frozen=True)
class RunViews:
    """Entity paths of one logged run, and the plot ranges of its series (so that nothing is cut
    and a constant is a visibly flat line, not Rerun's ±1 band with a single "0" tick)."""

    label: str
    world: str
    omega: str
    energy: str
    angular_momentum_norm: str
    errors: str
    energy_top: float
    momentum_top: float
    torque: str | None = None
    damper: str | None = None
    #: the y ranges of the ω and σ plots, rad/s (:func:`padded_range`)
    omega_range: tuple[float, float] = (-1.0, 1.0)
    damper_range: tuple[float, float] = (-1.0, 1.0)
    #: the log₁₀ |relative errors| (the plotted ones) and the top of their range
    errors_log10: str = ""
    errors_top: float = 0.0
    #: the time axis's range, s: the run with a margin, so that its last label is not cut
    time_range: tuple[float, float] = (0.0, 1.0)

    @classmethod
    def under(cls, world: str, plots: str, run: MotionRecord) -> RunViews:
        # A conserved quantity plotted on an automatic axis collapses onto a meaningless band
        # (Rerun shows ±1 around a constant); from 0 to 1.5× its peak it is a visibly flat line.
        damper = getattr(run, "damper_rate_part", None)
        start, end = float(run.t[0]), float(run.t[-1])
        span = (end - start) or 1.0
        return cls(
            label=run.name,
            world=world,
            omega=f"{world}/body",
            energy=f"{plots}/energy",
            angular_momentum_norm=f"{plots}/momentum",
            errors=f"{plots}/errors",
            energy_top=1.5 * float(np.max(np.abs(run.energy))) or 1.0,
            momentum_top=1.5 * float(np.max(np.abs(run.angular_momentum_norm))) or 1.0,
            torque=f"{world}/torque" if getattr(run, "torque_inertial", None) is not None else None,
            damper=f"{plots}/damper" if damper is not None else None,
            omega_range=padded_range(run.omega_part),
            damper_range=padded_range(damper) if damper is not None else (-1.0, 1.0),
            errors_log10=f"{plots}/errors_log10",
            errors_top=errors_top(run.rel_energy_error, run.rel_momentum_error),
            time_range=(start - 0.02 * span, end + 0.05 * span),
        )


def padded_range(values: np.ndarray) -> tuple[float, float]:
    """From the least to the largest of ``values`` (and 0) with 8 % of the span on each side: every
    curve inside, and no wider than that (Rerun labels the y ticks only when they are at least ~16
    px apart: a needlessly wide range left the ω plot with a single "0")."""
    low, high = min(0.0, float(np.min(values))), max(0.0, float(np.max(values)))
    pad = 0.08 * (high - low) or 1.0
    return low - pad, high + pad


def error_log10(error: np.ndarray) -> np.ndarray:
    """log₁₀ |error|, an error of 0 (or below 10^ERROR_FLOOR_LOG10) at :data:`ERROR_FLOOR_LOG10`."""
    return np.log10(np.maximum(np.abs(np.asarray(error, dtype=np.float64)), 10.0**ERROR_FLOOR_LOG10))


def errors_top(*errors: np.ndarray) -> float:
    """The top of the log₁₀ |error| plot: half a decade above the largest, at least 10⁻¹³."""
    largest = max(float(error_log10(e).max()) for e in errors)
    return max(-13.0, np.ceil(largest + 0.5))


#: the camera of one run's 3D view, part radii from the centroid (its L arrow, 1.6 radii, in view)
EYE_DISTANCE = 3.6


def blueprint(spatial_origin: str, runs: list[RunViews], *, radius: float | None = None):
    """3D view beside (one run) or above (several runs) the time series; time panel on sim_time.

    Every plot has its units in its name and a y range (:class:`RunViews`); the relative errors are
    shown as log₁₀ |error| (Rerun has no log axis), from :data:`ERROR_FLOOR_LOG10`, their legend at
    the top (the errors are low in the plot); the time axis spans the run with a margin. With
    ``radius`` (m, the part's) the 3D view looks at the centroid from the video's direction, from
    :data:`EYE_DISTANCE` radii (Rerun's own framing of the scene's bounds left the part small).
    """
    import_rerun()
    import rerun.blueprint as rrb

    def series(views: RunViews, origin: str, name: str, low: float, high: float, contents: str = "$origin/**", **more):
        time = rrb.TimeRange(
            start=rrb.TimeRangeBoundary.absolute(seconds=views.time_range[0]),
            end=rrb.TimeRangeBoundary.absolute(seconds=views.time_range[1]),
        )
        return rrb.TimeSeriesView(
            origin=origin,
            contents=contents,
            name=name,
            axis_x=rrb.TimeAxis(view_range=time),
            axis_y=rrb.ScalarAxis(range=(low, high)),
            **more,
        )

    def plot_column(views: RunViews):
        suffix = f" — {views.label}" if len(runs) > 1 else ""
        omega = series(views, views.omega, f"ω body (rad/s){suffix}", *views.omega_range, contents="$origin")
        what = "relative balance errors" if views.torque else "relative errors"
        errors = series(
            views, views.errors_log10, f"{what}, log₁₀ |error| (−12 = 10⁻¹²){suffix}",
            ERROR_FLOOR_LOG10 - 0.5, views.errors_top, plot_legend=rrb.PlotLegend(corner="LeftTop"),
        )  # fmt: skip
        if len(runs) > 1:  # side by side, the conserved quantities are read off their errors
            return rrb.Vertical(omega, errors, name=views.label, row_shares=[3, 2])
        energy = "energy (J)" if views.torque else "kinetic energy (J)"
        middle = [
            series(views, views.energy, f"{energy}{suffix}", 0.0, views.energy_top),
            series(views, views.angular_momentum_norm, f"|L| (kg·m²/s){suffix}", 0.0, views.momentum_top),
        ]
        if views.damper:
            name = f"damper rate σ, part axes (rad/s){suffix}"
            middle.append(series(views, views.damper, name, *views.damper_range))
        # ω and the errors taller: their y ticks are labelled only when far enough apart
        return rrb.Vertical(omega, *middle, errors, name=views.label, row_shares=[3, *[2] * len(middle), 3])

    eye = None
    if radius is not None:
        from ..videoframes import view_direction

        position = (EYE_DISTANCE * radius * view_direction()).tolist()
        eye = rrb.EyeControls3D(position=position, look_target=[0.0, 0.0, 0.0], eye_up=[0.0, 0.0, 1.0])
    spatial = rrb.Spatial3DView(origin=f"/{spatial_origin}", name="tumbling", eye_controls=eye)
    layout: rrb.Horizontal | rrb.Vertical
    if len(runs) == 1:
        layout = rrb.Horizontal(spatial, plot_column(runs[0]), column_shares=[3, 2])
    else:
        layout = rrb.Vertical(spatial, rrb.Horizontal(*[plot_column(v) for v in runs]), row_shares=[3, 2])
    return rrb.Blueprint(
        layout,
        rrb.TimePanel(timeline=TIMELINE, state="expanded"),
        rrb.SelectionPanel(state="collapsed"),
    )


def entity_name(name: str) -> str:
    """A run name made safe for an entity path segment."""
    return re.sub(r"[^A-Za-z0-9_\-]+", "_", name).strip("_") or "run"


def part_paths(body: str, run: MotionRecord) -> list[str]:
    """The entity path of each of an assembly's parts: ``<body>/parts/<name>``, names made safe and,
    where two become the same (``ボディ`` and ``ナット`` are both ``run``; ``a/b`` and ``a b``), told
    apart by ``_2``, ``_3`` in part order (the part's own name stays its label)."""
    keys: list[str] = []
    for part in run.parts:
        key, n = entity_name(part.name), 1
        while (key if n == 1 else f"{key}_{n}") in keys:
            n += 1
        keys.append(key if n == 1 else f"{key}_{n}")
    return [f"{body}/parts/{key}" for key in keys]
