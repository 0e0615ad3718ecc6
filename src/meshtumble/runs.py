"""A simulation run of a part: simulated from checked options, recorded once, its folder published.

:func:`run_part` is the stage's entry point (simulate, time, build the
:class:`meshtumble.record.RunRecord`, publish through :data:`meshtumble.writers.WRITERS`);
:func:`run_config` is what ``config.toml`` holds (for an assembly, its file and what it held,
:func:`assembly_record`).
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import os
import time
from collections.abc import Iterator
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from . import __version__, writers
from .config import TORQUE_FIELDS, torque_table
from .errors import MeshtumbleError
from .massprops import Analysis
from .options import RunOptions
from .record import RunRecord
from .requests import OutputSpec, is_assembly_file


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
    record = {"name": part.name, "units": part.units, "segments": part.segments, **deflection_record(part)}
    if part.source == "built-in":
        return {"source": part.name, **record}
    return {"source": str(Path(part.source).resolve()), "sha256": file_sha256(part.source), **record}


def reading_record(spec) -> dict:
    """The ``[part]`` keys of how the part was read that changed its numbers: ``weld_tol`` (the
    fraction used, the default included) and ``union`` (when asked for); nothing without a spec."""
    if spec is None:
        return {}
    from .options import WELD_TOLERANCE

    record: dict = {"weld_tol": WELD_TOLERANCE if spec.weld_tol is None else float(spec.weld_tol)}
    if spec.union:
        record["union"] = True
    return record


def deflection_record(part) -> dict:
    """The tessellation of a part read from a B-rep (``linear_deflection_m``,
    ``angular_deflection_rad``: what ``--deflection`` gave, or the defaults), so that a re-run
    meshes it alike; empty for a mesh."""
    brep = getattr(part, "brep", None)
    if brep is None:
        return {}
    return {"linear_deflection_m": brep.linear_deflection, "angular_deflection_rad": brep.angular_deflection}


def assembly_record(assembly) -> tuple[dict, dict]:
    """The ``[part]`` and ``[assembly]`` tables of an assembly's config.

    ``[part]`` names the assembly file by resolved path and sha256, like a part file; ``[assembly]``
    records what it held when run: each component's name, material, density (kg/m³), file (resolved;
    else its source as named, e.g. "built-in") and that file's sha256 (empty when it is not a file
    of its own), and the point masses' names
    and masses (kg), so that a re-run can tell whether it still is the same assembly.
    """
    part = {
        "source": str(Path(assembly.source).resolve()),
        "sha256": file_sha256(assembly.source),
        "name": assembly.name,
    }
    if not is_assembly_file(assembly.source):  # a scene file's unit; an assembly TOML states its own
        part["units"] = assembly.units
    components = assembly.components
    # a component's source: its file, "built-in" for a shape, or "<scene file> (object 'name')"
    # for an object of a scene file (whose own hash is the [part] table's)
    files = [str(Path(c.part.source).resolve()) if os.path.isfile(c.part.source) else c.part.source for c in components]
    table = {
        "parts": [c.name for c in components],
        "materials": [c.material.name for c in components],
        "densities_kg_m3": [float(c.material.density) for c in components],
        "files": files,
        "files_sha256": [file_sha256(f) if os.path.isfile(f) else "" for f in files],
        "point_masses": [m.name for m in assembly.point_masses],
        "point_masses_kg": [float(m.mass) for m in assembly.point_masses],
    }
    return part, table


def run_config(
    analysis: Analysis, options: RunOptions, omega0: np.ndarray, default_material=None, material_map=None
) -> dict:
    """Everything needed to re-run (``meshtumble simulate --config config.toml``).

    For an assembly, ``[material]`` is ``default_material`` (the material of its parts that name
    none; omitted when None), never the mix: each part's own material comes from the assembly
    file again, and ``[assembly]`` (:func:`assembly_record`) records what they were. A scene
    file's ``material_map`` (the ``--material-map`` text) is recorded in ``[part]``.
    """
    part, p = analysis.part, analysis.properties
    if analysis.assembly is None:
        tables = {"part": part_record(part), "material": _material_table(analysis.material)}
    else:
        part_table, assembly_table = assembly_record(analysis.assembly)
        part_table["material_map"] = material_map
        part_table.update(deflection_record(part))
        tables = {"part": part_table, "material": _material_table(default_material), "assembly": assembly_table}
    tables["part"] = {**(tables["part"] or {}), **reading_record(analysis.spec)}
    return {
        "meshtumble_version": __version__,
        **tables,
        "mass_properties": {
            "mass_kg": p.mass,
            "centroid_m": p.centroid,
            "principal_moments_kg_m2": p.principal_moments,
            "principal_axes": p.principal_axes,
            "symmetry": analysis.symmetry,
            "symmetry_tolerance": analysis.symmetry_tolerance,
        },
        "simulation": {
            **{k: v for k, v in asdict(options).items() if v is not None and k not in TORQUE_FIELDS},
            **torque_table(options),
            "omega0_part_rad_s": omega0,
            "samples": options.samples,
        },
    }


def _material_table(material) -> dict | None:
    return None if material is None else {"name": material.name, "density_kg_m3": material.density}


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
    with torqued_writers(record):
        path, summary = writers.publish_run(record, output, wall=wall)
    return RunResult(path=path, summary=summary, record=record)


def write_torqued_plots(record: RunRecord, output) -> None:
    """The ``torqued_plots`` writer: a torqued run's energy and damper plots."""
    from .outputs.plots import plot_torqued

    plot_torqued(output.folder, record, output.plot_format)


#: the writer of a torqued run's plots, registered for that run's publication only
TORQUED_PLOTS = "torqued_plots"


@contextlib.contextmanager
def torqued_writers(record: RunRecord) -> Iterator[None]:
    """While a torqued run is published, :data:`TORQUED_PLOTS` is registered (``energy`` and, with a
    damper, ``damper`` plots), so that a torque-free run's writers and files stay what they were:
    a writer is selected by the output spec, not by the run."""
    if not record.torqued or TORQUED_PLOTS in writers.WRITERS:
        yield
        return
    files = ["energy.{plot_format}"] + (["damper.{plot_format}"] if record.damper_rate_part is not None else [])
    writers.register_writer(
        TORQUED_PLOTS, write_torqued_plots, files, description="a torqued run's energy and damper plots"
    )
    try:
        yield
    finally:
        writers.WRITERS.pop(TORQUED_PLOTS, None)


def timed(fn, *args, **kwargs):
    """``(fn(*args, **kwargs), wall seconds)``."""
    start = time.perf_counter()
    result = fn(*args, **kwargs)
    return result, time.perf_counter() - start
