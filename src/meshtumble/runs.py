"""A simulation run of a part: options checked up front, the run computed, its folder written."""

from __future__ import annotations

import json
import math
import os
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from . import __version__
from .errors import MeshtumbleError
from .massprops import Analysis
from .names import AXES, METHODS
from .outputs import RunFolder, plot_series, run_folder_name, to_toml, write_csv, write_text

#: bytes held per output sample (ω, q, diagnostics, CSV buffers), to refuse runs that cannot fit
BYTES_PER_SAMPLE = 400


@dataclass(frozen=True)
class RunOptions:
    """What to simulate. ``omega`` (rad/s, part axes) overrides ``axis``/``spin``/``perturb``."""

    axis: str = "intermediate"
    spin: float = 4.0
    perturb: float = 0.1
    omega: tuple[float, float, float] | None = None
    duration: float = 20.0
    dt: float = 0.001
    method: str = "exact"
    rtol: float = 1e-12

    @property
    def label(self) -> str:
        """The run's name in folder names: the axis, or ``omega`` for an explicit vector."""
        return "omega" if self.omega is not None else self.axis

    @property
    def samples(self) -> int:
        """Output samples from t = 0 to the last multiple of dt not beyond the duration."""
        return int(math.floor(self.duration / self.dt * (1 + 1e-12))) + 1

    def check(self) -> "RunOptions":
        """Refuse impossible options with one line each, before any work is done."""
        if self.method not in METHODS:
            raise MeshtumbleError(f"--method {self.method!r}: choose from {', '.join(METHODS)}")
        if self.omega is None and self.axis not in AXES:
            raise MeshtumbleError(f"--axis {self.axis!r}: choose from {', '.join(AXES)}")
        for name, value in (("--dt", self.dt), ("--duration", self.duration)):
            if not (math.isfinite(value) and value > 0):
                raise MeshtumbleError(f"{name} {value!r}: must be a positive number of seconds")
        if self.dt > self.duration:
            raise MeshtumbleError(f"--dt {self.dt} s is longer than --duration {self.duration} s")
        for name, value in (("--spin", self.spin), ("--perturb", self.perturb), ("--rtol", self.rtol)):
            if not math.isfinite(value):
                raise MeshtumbleError(f"{name} {value!r}: must be finite")
        if self.omega is not None and not all(math.isfinite(w) for w in self.omega):
            raise MeshtumbleError(f"--omega {','.join(map(str, self.omega))}: components must be finite numbers")
        needed = self.samples * BYTES_PER_SAMPLE
        available = os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
        if needed > available / 2:
            raise MeshtumbleError(
                f"{self.samples} samples (--duration {self.duration} s at --dt {self.dt} s) need about "
                f"{needed / 1e9:.1f} GB, more than half of the {available / 1e9:.1f} GB free"
            )
        return self


def parse_omega(text: str) -> tuple[float, float, float]:
    """``"wx,wy,wz"`` in rad/s; refuses anything but three finite numbers."""
    try:
        values = tuple(float(v) for v in text.split(","))
    except ValueError:
        values = ()
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise MeshtumbleError(f"--omega {text!r}: expected three finite numbers wx,wy,wz in rad/s")
    return values  # type: ignore[return-value]


def simulate_part(analysis: Analysis, options: RunOptions, progress=None):
    """Simulate the part's torque-free motion; returns the dynamics stage's ``Simulation``."""
    from .dynamics import initial_omega, simulate

    p = analysis.properties
    if options.omega is not None:
        omega0 = np.asarray(options.omega, dtype=float)
    else:
        omega0 = initial_omega(p.principal_moments, p.principal_axes, options.axis, options.spin, options.perturb)
    t = np.arange(options.samples) * options.dt
    return simulate(p.principal_moments, p.principal_axes, omega0, t, method=options.method,
                    rtol=options.rtol, progress=progress)


def run_config(analysis: Analysis, options: RunOptions, omega0: np.ndarray) -> dict:
    """Everything needed to re-run (``meshtumble simulate --config config.toml``)."""
    part, p = analysis.part, analysis.properties
    return {
        "meshtumble_version": __version__,
        "part": {"source": part.source if part.source != "built-in" else part.name, "name": part.name,
                 "units": part.units, "segments": getattr(part, "segments", None)},
        "material": {"name": analysis.material.name, "density_kg_m3": analysis.material.density},
        "mass_properties": {
            "mass_kg": p.mass, "centroid_m": p.centroid,
            "principal_moments_kg_m2": p.principal_moments,
            "principal_axes": p.principal_axes,
        },
        "simulation": {**{k: v for k, v in asdict(options).items() if v is not None},
                       "omega0_part_rad_s": omega0, "samples": options.samples},
    }


def write_run(out: str | os.PathLike, analysis: Analysis, options: RunOptions, sim, *,
              wall_s: float, record: bool = True, video: bool = False,
              plot_format: str = "png") -> tuple[Path, dict]:
    """Write the run folder; returns its final path and the summary written in it.

    Nothing is left behind on failure."""
    summary = {**sim.summary(), "dt_s": options.dt, "wall_s": wall_s}
    t = sim.t_s
    with RunFolder(out, run_folder_name(analysis.part.name, options.label)) as run:
        d = run.tmp
        write_text(d / "config.toml", to_toml(run_config(analysis, options, sim.omega_part[0]),
                                              header="meshtumble simulate --config config.toml re-runs this"))
        write_csv(d / "omega.csv", ["t_s", "wx_rad_s", "wy_rad_s", "wz_rad_s"], np.column_stack([t, sim.omega_part]))
        write_csv(d / "quaternion.csv", ["t_s", "qw", "qx", "qy", "qz"], np.column_stack([t, sim.q_part]))
        title = f"{analysis.part.name} ({analysis.material.name}), {options.label} axis, {options.method}"
        plot_series(d / f"omega.{plot_format}", t, sim.omega_part, ["ωx", "ωy", "ωz"],
                    f"Body angular velocity, part axes — {title}", "ω (rad/s)")
        plot_series(d / f"quaternion.{plot_format}", t, sim.q_part, ["qw", "qx", "qy", "qz"],
                    f"Attitude quaternion, part to inertial — {title}", "quaternion component (1)")
        if record:
            from .recording import write_recording

            write_recording(d / "tumble.rrd", **recording_arrays(analysis, sim), recording_id=run.name)
        if video:
            from .video import render_video

            render_video(d / "tumble.mp4", **video_arrays(analysis, sim))
        write_text(d / "summary.json", json.dumps(summary, indent=2) + "\n")
    return run.path, summary


def body_mesh(analysis: Analysis) -> tuple[np.ndarray, np.ndarray]:
    """The part's vertices in the body frame (part axes, centroid at the origin) and faces."""
    return analysis.part.vertices - analysis.properties.centroid, analysis.part.faces


def recording_arrays(analysis: Analysis, sim) -> dict:
    vertices, faces = body_mesh(analysis)
    p = analysis.properties
    return dict(vertices=vertices, faces=faces, t_s=sim.t_s, q_wxyz=sim.q_part, omega_body=sim.omega_part,
                energy=sim.energy_J, momentum=sim.angular_momentum_norm, rel_energy_error=sim.rel_energy_error,
                rel_momentum_error=sim.rel_momentum_error, angular_momentum_world=sim.angular_momentum_inertial,
                principal_axes=p.principal_axes, principal_moments=p.principal_moments,
                name=analysis.part.name)


def video_arrays(analysis: Analysis, sim) -> dict:
    vertices, faces = body_mesh(analysis)
    return dict(vertices=vertices, faces=faces, t_s=sim.t_s, q_wxyz=sim.q_part,
                angular_momentum_world=sim.angular_momentum_inertial)


def timed(fn, *args, **kwargs):
    """``(fn(*args, **kwargs), wall seconds)``."""
    start = time.perf_counter()
    result = fn(*args, **kwargs)
    return result, time.perf_counter() - start
