"""A simulation run of a part: the run computed from checked options, its folder written."""

from __future__ import annotations

import functools
import hashlib
import json
import os
import time
from dataclasses import asdict
from pathlib import Path

import numpy as np

from . import __version__
from .errors import MeshtumbleError
from .massprops import Analysis
from .options import RunOptions
from .outputs import RunFolder, plot_series, run_folder_name, write_csv, write_text
from .tomlfile import to_toml


def simulate_part(analysis: Analysis, options: RunOptions, progress=None):
    """Simulate the part's torque-free motion; returns the dynamics stage's ``Simulation``.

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


def file_sha256(path: str | os.PathLike) -> str:
    """The sha256 hex digest of a file's content (read in 1 MiB pieces)."""
    path = os.path.abspath(path)
    info = os.stat(path)
    return _sha256(path, info.st_size, info.st_mtime_ns)


@functools.lru_cache(maxsize=8)
def _sha256(path: str, size: int, mtime_ns: int) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for piece in iter(lambda: f.read(1 << 20), b""):
            digest.update(piece)
    return digest.hexdigest()


def part_record(part) -> dict:
    """The ``[part]`` table of a config: a file as its resolved absolute path and content hash
    (so that a re-run from any folder reads the same file, and knows if it changed)."""
    record = {"name": part.name, "units": part.units, "segments": part.segments}
    if part.source == "built-in":
        return {"source": part.name, **record}
    return {"source": str(Path(part.source).resolve()), "sha256": file_sha256(part.source), **record}


def run_config(analysis: Analysis, options: RunOptions, omega0: np.ndarray) -> dict:
    """Everything needed to re-run (``meshtumble simulate --config config.toml``)."""
    part, p = analysis.part, analysis.properties
    return {
        "meshtumble_version": __version__,
        "part": part_record(part),
        "material": {"name": analysis.material.name, "density_kg_m3": analysis.material.density},
        "mass_properties": {
            "mass_kg": p.mass,
            "centroid_m": p.centroid,
            "principal_moments_kg_m2": p.principal_moments,
            "principal_axes": p.principal_axes,
            "symmetry": analysis.symmetry,
            "symmetry_tolerance": analysis.symmetry_tolerance,
        },
        "simulation": {
            **{k: v for k, v in asdict(options).items() if v is not None},
            "omega0_part_rad_s": omega0,
            "samples": options.samples,
        },
    }


def write_run(
    out: str | os.PathLike,
    analysis: Analysis,
    options: RunOptions,
    sim,
    *,
    wall: float,
    record: bool = True,
    video: bool = False,
    plot_format: str = "png",
) -> tuple[Path, dict]:
    """Write the run folder; returns its final path and the summary written in it.

    Nothing is left behind on failure."""
    summary = {**sim.summary(), "wall_s": wall}
    t = sim.t
    with RunFolder(out, run_folder_name(analysis.part.name, options.label)) as run:
        d = run.tmp
        write_text(
            d / "config.toml",
            to_toml(
                run_config(analysis, options, sim.omega_part[0]),
                header="meshtumble simulate --config config.toml re-runs this",
            ),
        )
        write_csv(d / "omega.csv", ["t_s", "wx_rad_s", "wy_rad_s", "wz_rad_s"], np.column_stack([t, sim.omega_part]))
        write_csv(d / "quaternion.csv", ["t_s", "qw", "qx", "qy", "qz"], np.column_stack([t, sim.q_part]))
        title = f"{analysis.part.name} ({analysis.material.name}), {options.label} axis, {options.method}"
        plot_series(
            d / f"omega.{plot_format}",
            t,
            sim.omega_part,
            ["ωx", "ωy", "ωz"],
            f"Body angular velocity, part axes — {title}",
            "ω (rad/s)",
        )
        plot_series(
            d / f"quaternion.{plot_format}",
            t,
            sim.q_part,
            ["qw", "qx", "qy", "qz"],
            f"Attitude quaternion, part to inertial — {title}",
            "quaternion component (1)",
        )
        if record:
            from .recording import write_recording

            write_recording(d / "tumble.rrd", **recording_arrays(analysis, sim), recording_id=run.name)
        if video:
            from .video import render_video

            render_video(d / "tumble.mp4", **video_arrays(analysis, sim))
        write_text(d / "summary.json", json.dumps(summary, indent=2, allow_nan=False) + "\n")
    return run.path, summary


def body_mesh(analysis: Analysis) -> tuple[np.ndarray, np.ndarray]:
    """The part's vertices in the body frame (part axes, centroid at the origin) and faces."""
    return analysis.part.vertices - analysis.properties.centroid, analysis.part.faces


def recording_arrays(analysis: Analysis, sim) -> dict:
    vertices, faces = body_mesh(analysis)
    p = analysis.properties
    return dict(
        vertices=vertices,
        faces=faces,
        t=sim.t,
        q_part=sim.q_part,
        omega_part=sim.omega_part,
        energy=sim.energy,
        angular_momentum_norm=sim.angular_momentum_norm,
        rel_energy_error=sim.rel_energy_error,
        rel_momentum_error=sim.rel_momentum_error,
        angular_momentum_inertial=sim.angular_momentum_inertial,
        principal_axes=p.principal_axes,
        principal_moments=p.principal_moments,
        name=analysis.part.name,
    )


def video_arrays(analysis: Analysis, sim) -> dict:
    vertices, faces = body_mesh(analysis)
    return dict(
        vertices=vertices,
        faces=faces,
        t=sim.t,
        q_part=sim.q_part,
        angular_momentum_inertial=sim.angular_momentum_inertial,
    )


def timed(fn, *args, **kwargs):
    """``(fn(*args, **kwargs), wall seconds)``."""
    start = time.perf_counter()
    result = fn(*args, **kwargs)
    return result, time.perf_counter() - start
