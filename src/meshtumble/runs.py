"""A simulation run of a part: simulated from checked options, recorded once, its folder published.

:func:`run_part` is the stage's entry point (simulate, time, build the
:class:`meshtumble.record.RunRecord`, publish through :data:`meshtumble.writers.WRITERS`);
what ``config.toml`` holds is :mod:`meshtumble.runconfig`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from . import writers
from .errors import MeshtumbleError
from .massprops import Analysis
from .record import RunRecord
from .requests import OutputSpec

if TYPE_CHECKING:  # the request's type, named in annotations only: stages do not import options
    from .options import RunOptions


def simulate_part(analysis: Analysis, options: RunOptions, progress=None):
    """Simulate the part's motion (with the options' torques and damper, if any); returns the
    dynamics stage's ``Simulation``.

    A run whose state overflows (forward Euler at too large a step or rate) is refused here,
    before anything is written.
    """
    from .dynamics import initial_omega, simulate

    p = analysis.properties
    if options.omega is not None:
        omega0 = np.asarray(options.omega, dtype=float)
    else:
        omega0 = initial_omega(p.principal_moments, p.principal_axes, options.axis, options.spin, options.perturb)
    t = np.arange(options.samples) * options.dt
    with np.errstate(over="ignore", invalid="ignore"):  # divergence is reported below, once
        sim = simulate(
            p.principal_moments,
            p.principal_axes,
            omega0,
            t,
            method=options.method,
            rtol=options.rtol,
            dt=options.dt,
            progress=progress,
            symmetry_tol=analysis.symmetry_tolerance,
            torque_body=options.torque_body,
            torque_inertial=options.torque_inertial,
            orbit_altitude=options.orbit_altitude,
            damper=options.damper,
        )
    finite = np.isfinite(sim.omega_part).all(axis=1) & np.isfinite(sim.q_part).all(axis=1)
    if not finite.all():
        at = float(t[np.argmin(finite)])
        raise MeshtumbleError(
            f"--method {options.method} diverged (the state overflowed) at t = {at:g} s; "
            f"use a smaller --dt or another --method"
        )
    check_finite_summary(sim.summary(), f"--method {options.method}")
    return sim


def check_finite_summary(summary: dict, what: str) -> None:
    """Refuse a run any of whose diagnostics left the finite range (no inf or NaN is ever written)."""

    def bad(value):
        if isinstance(value, float):
            return not np.isfinite(value)
        if isinstance(value, (list, tuple)):
            return any(bad(v) for v in value)
        return False

    for key, value in summary.items():
        if bad(value):
            raise MeshtumbleError(
                f"{what}: {key} is not finite ({value}); the run left the range of floating point (lower --spin)"
            )


@dataclass(frozen=True)
class RunResult:
    """One published run.

    Attributes
    ----------
    path : pathlib.Path
        The published run folder.
    summary : dict
        What ``summary.json`` holds (the simulation's digest and ``wall_s``).
    record : RunRecord
        The run record every writer consumed.
    """

    path: Path
    summary: dict
    record: RunRecord


def run_part(
    analysis: Analysis,
    options: RunOptions,
    output: OutputSpec,
    progress=None,
    *,
    default_material=None,
    material_map: str | None = None,
) -> RunResult:
    """Simulate one run of the part and publish its folder through the selected writers.

    Parameters
    ----------
    analysis : meshtumble.massprops.Analysis
        The part and its mass properties.
    options : meshtumble.options.RunOptions
        Checked run options (axis or ω0, method, duration, dt...).
    output : meshtumble.requests.OutputSpec
        The folder the run folder is made in, and what is written
        (:func:`meshtumble.writers.selected_writers`).
    progress : callable, optional
        Progress callback of :func:`meshtumble.dynamics.simulate`.
    default_material : meshtumble.materials.Material, optional
        For an assembly: the material its parts that name none were given (``config.toml`` records
        it to re-run them so); ignored for a single part.
    material_map : str, optional
        For a scene file read as an assembly: the ``--material-map`` text (recorded likewise).

    Returns
    -------
    RunResult

    Raises
    ------
    MeshtumbleError
        If the run diverges or leaves the finite range (nothing is written), or a writer fails
        (nothing is kept).
    """
    sim, wall = timed(simulate_part, analysis, options, progress=progress)
    record = RunRecord.from_run(analysis, options, sim, default_material=default_material, material_map=material_map)
    path, summary = writers.publish_run(record, output, wall=wall)
    return RunResult(path=path, summary=summary, record=record)


def timed(fn, *args, **kwargs):
    """``(fn(*args, **kwargs), wall seconds)``."""
    start = time.perf_counter()
    result = fn(*args, **kwargs)
    return result, time.perf_counter() - start
