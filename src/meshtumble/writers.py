"""What a run writes: :data:`WRITERS`, run output name -> writer, each consuming the same run record.

Every writer takes the run's :class:`meshtumble.record.RunRecord` and a :class:`RunOutput` (the
run's temporary folder, its name, its summary, the plot format) and writes its files into that
folder; :func:`publish_run` runs the selected writers and publishes the folder whole or not at
all. The built-in entries, in the order they run:

==============  =====================================  ==========================================
name            files                                  on
==============  =====================================  ==========================================
``config``      ``config.toml``                        always (re-runs with ``--config``)
``omega``       ``omega.csv``                          always
``quaternion``  ``quaternion.csv``                     always
``plots``       ``omega.png``, ``quaternion.png``      always (``.jpg`` with ``plot_format``)
``part``        ``part.png``                           always (the part, its principal axes)
``recording``   ``tumble.rrd``                         unless ``OutputSpec.record`` is false
``video``       ``tumble.mp4``                         if ``OutputSpec.video``
``gltf``        ``tumble.glb``                         unless ``OutputSpec.gltf`` is false
``summary``     ``summary.json``                       always
``energy``      ``energy.png``                         a torqued run (``Writer.applies``)
``damper``      ``damper.png``                         a run with a damper
==============  =====================================  ==========================================

The drawings (``plots``, ``part``, ``energy``, ``damper``: :attr:`Writer.beside`) run in a forked
child process while this one writes the rest (:mod:`meshtumble.outputs.beside`), so both cores
work; the files are the same in one process (:data:`RUN_PROCESSES` = 1).

``WRITERS.register(name, Writer(name, files, write, ...))`` adds an entry (a file of every run
folder; :data:`WRITERS` is a :class:`meshtumble.registry.Registry`): on by default, or switched by
an :class:`meshtumble.requests.OutputSpec` field, and only for the runs its ``applies`` accepts.
Each file name is one constant here. Model files for
other tools (MJCF, URDF, SDF) are not run files: :mod:`meshtumble.exports` writes them (``export``).
"""

from __future__ import annotations

import json
import threading
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .outputs import RunFolder, plot_series, run_folder_name, write_csv, write_text
from .outputs.beside import beside
from .outputs.plots import DAMPER_PLOT, ENERGY_PLOT, fallen
from .record import RunRecord, run_name
from .registry import Registry, named
from .runconfig import run_config
from .tomlfile import to_toml

CONFIG_FILE = "config.toml"
OMEGA_FILE = "omega.csv"
QUATERNION_FILE = "quaternion.csv"
#: the plots' names, completed with the run's plot format ("png" or "jpg")
OMEGA_PLOT = "omega.{plot_format}"
QUATERNION_PLOT = "quaternion.{plot_format}"
SUMMARY_FILE = "summary.json"
#: the Rerun recording of a run folder (and of a study's combined folder)
RECORDING_FILE = "tumble.rrd"
VIDEO_FILE = "tumble.mp4"
#: the animated glTF of a run (:mod:`meshtumble.exports.gltf`)
GLTF_FILE = "tumble.glb"

OMEGA_COLUMNS = ("t_s", "wx_rad_s", "wy_rad_s", "wz_rad_s")
QUATERNION_COLUMNS = ("t_s", "qw", "qx", "qy", "qz")


@dataclass(frozen=True)
class RunOutput:
    """Where and how a writer writes one run.

    Attributes
    ----------
    folder : pathlib.Path
        The run's temporary folder (published under the run folder's name when all writers are done).
    name : str
        The run folder's name (also the recording id).
    summary : dict
        What ``summary.json`` holds.
    plot_format : {"png", "jpg"}
        Format of the plots.
    renderer : {"matplotlib", "blender"}
        Who renders the video (:data:`meshtumble.requests.RENDERERS`).
    """

    folder: Path
    name: str
    summary: dict
    plot_format: str = "png"
    renderer: str = "matplotlib"


@dataclass(frozen=True)
class Writer:
    """One entry of :data:`WRITERS`.

    Attributes
    ----------
    name : str
        The output's name.
    files : tuple of str
        The file names it writes (``{plot_format}`` is completed with the run's plot format).
    write : callable
        ``write(record: RunRecord, output: RunOutput) -> None``.
    default : bool
        Whether it runs when no ``option`` decides.
    option : str or None
        The boolean field of :class:`meshtumble.requests.OutputSpec` that switches it (``record``
        for the recording, ``video`` for the video, ``gltf`` for ``tumble.glb``); None, or an
        output without that field: ``default`` decides.
    applies : callable or None
        ``applies(record) -> bool``: whether it writes anything for that run (the torqued
        plots for a torqued run only); None: every run.
    description : str
        One line for listings.
    beside : bool
        It may run in a second process beside the others (:mod:`meshtumble.outputs.beside`): it
        reads only the record and writes only its own files (the matplotlib drawings).
    """

    name: str
    files: tuple[str, ...]
    write: Callable[[RunRecord, RunOutput], None]
    default: bool = True
    option: str | None = None
    description: str = ""
    applies: Callable[[RunRecord], bool] | None = None
    beside: bool = False

    def file_names(self, plot_format: str = "png") -> list[str]:
        """The files this writer makes in a run folder."""
        return [name.format(plot_format=plot_format) for name in self.files]

    def selected(self, output, record: RunRecord | None = None) -> bool:
        """Whether this writer runs for ``output`` (an :class:`meshtumble.requests.OutputSpec`) and
        ``record``; without a record, a writer with ``applies`` is not selected (it depends on the
        run)."""
        if self.applies is not None and (record is None or not self.applies(record)):
            return False
        return bool(getattr(output, self.option, self.default)) if self.option is not None else self.default


def _files(name: str, writer: Writer) -> None:
    named(name, writer)
    if not writer.files:
        raise ValueError(f"writer {name!r}: no file names")


#: run output name -> :class:`Writer`, in the order they run
WRITERS: Registry[Writer] = Registry("writer", Writer, check=_files)


def selected_writers(output, record: RunRecord | None = None) -> list[Writer]:
    """The writers that run for ``output`` (an :class:`meshtumble.requests.OutputSpec`) and
    ``record``, in order (:meth:`Writer.selected`)."""
    return [writer for writer in WRITERS.values() if writer.selected(output, record)]


#: processes a run folder is written with (:func:`publish_run`): 2, the drawings beside the rest
RUN_PROCESSES = 2


def publish_run(record: RunRecord, output, *, wall: float, processes: int | None = None) -> tuple[Path, dict]:
    """Write the run folder of ``record`` through the selected writers; its final path and summary.

    Nothing is left behind on failure (:class:`meshtumble.outputs.RunFolder`). With two
    ``processes`` (None: :data:`RUN_PROCESSES`), the writers marked :attr:`Writer.beside` run in
    a forked child while this process runs the others (the files are the same either way).

    Parameters
    ----------
    record : RunRecord
        The run (with its analysis, options and simulation).
    output : meshtumble.requests.OutputSpec
        The folder the run folder is made in, and what is written.
    wall : float, s
        The simulation's wall time (``wall_s`` in the summary).
    """
    summary = {**record.simulation.summary(), "wall_s": wall}
    writers = selected_writers(output, record)
    with RunFolder(output.folder, run_folder_name(run_name(record.analysis), record.options.label)) as run:
        done = RunOutput(
            folder=run.tmp,
            name=run.name,
            summary=summary,
            plot_format=output.plot_format,
            renderer=getattr(output, "renderer", "matplotlib"),
        )
        apart = [writer for writer in writers if writer.beside]
        here = [writer for writer in writers if not writer.beside]
        # a fork copies only the calling thread: with other Python threads alive, stay in one process
        two = (
            (RUN_PROCESSES if processes is None else processes) > 1
            and bool(apart)
            and bool(here)
            and threading.active_count() == 1
        )

        def drawings() -> None:
            for writer in apart:
                writer.write(record, done)

        with beside(drawings, enabled=two):
            for writer in here:
                writer.write(record, done)
    return run.path, summary


# --------------------------------------------------------------------------------------------
# The built-in writers
# --------------------------------------------------------------------------------------------


def write_config(record: RunRecord, output: RunOutput) -> None:
    """``config.toml``: everything needed to re-run (:func:`meshtumble.runconfig.run_config`)."""
    config = run_config(
        record.analysis, record.options, record.omega_part[0], record.default_material, record.material_map
    )
    write_text(
        output.folder / CONFIG_FILE, to_toml(config, header="meshtumble simulate --config config.toml re-runs this")
    )


def write_omega(record: RunRecord, output: RunOutput) -> None:
    """``omega.csv``: t and ω in part axes."""
    write_csv(output.folder / OMEGA_FILE, list(OMEGA_COLUMNS), np.column_stack([record.t, record.omega_part]))


def write_quaternion(record: RunRecord, output: RunOutput) -> None:
    """``quaternion.csv``: t and the attitude, part to inertial, scalar first."""
    write_csv(output.folder / QUATERNION_FILE, list(QUATERNION_COLUMNS), np.column_stack([record.t, record.q_part]))


#: the picture of the part in every run folder (its plot format)
PART_IMAGE = "part.{plot_format}"


def write_part_picture(record: RunRecord, output: RunOutput) -> None:
    """``part.<format>``: the part shaded, its centre of mass, its principal axes labelled with
    their moments, a scale bar (:func:`meshtumble.outputs.part_image.write_part_image`)."""
    from .outputs.part_image import write_part_image

    fmt = output.plot_format
    write_part_image(output.folder / PART_IMAGE.format(plot_format=fmt), record.analysis, fmt=fmt)


def write_plots(record: RunRecord, output: RunOutput) -> None:
    """``omega.<format>`` and ``quaternion.<format>``: the two time series, titled."""
    options = record.options
    title = f"{run_title(record)}, {options.label} axis, {options.method}"
    fmt = output.plot_format
    plot_series(
        output.folder / OMEGA_PLOT.format(plot_format=fmt),
        record.t,
        record.omega_part,
        ["ωx", "ωy", "ωz"],
        f"Body angular velocity, part axes — {title}",
        "ω (rad/s)",
        log_panel=fallen(record.omega_part),  # a damped run's final flat spin
    )
    plot_series(
        output.folder / QUATERNION_PLOT.format(plot_format=fmt),
        record.t,
        record.q_part,
        ["qw", "qx", "qy", "qz"],
        f"Attitude quaternion, part to inertial — {title}",
        "quaternion component (1)",
    )


def is_torqued(record: RunRecord) -> bool:
    """Whether ``record`` is a torqued run (the ``energy`` writer applies)."""
    return bool(record.torqued)


def has_damper(record: RunRecord) -> bool:
    """Whether ``record`` ran with a damper (the ``damper`` writer applies)."""
    return record.damper_rate_part is not None


def write_energy_plot(record: RunRecord, output: RunOutput) -> None:
    """The ``energy`` writer: :func:`meshtumble.outputs.plots.plot_energy`."""
    from .outputs.plots import plot_energy

    plot_energy(output.folder, record, output.plot_format)


def write_damper_plot(record: RunRecord, output: RunOutput) -> None:
    """The ``damper`` writer: :func:`meshtumble.outputs.plots.plot_damper`."""
    from .outputs.plots import plot_damper

    plot_damper(output.folder, record, output.plot_format)


def run_title(record: RunRecord) -> str:
    """``<part> (<material>)``; for an assembly ``<assembly> (<n> parts: <materials>[, <k> point masses])``."""
    analysis = record.analysis
    if not record.is_assembly:
        return f"{analysis.part.name} ({analysis.material.label})"
    materials = ", ".join(dict.fromkeys(part.material for part in record.parts))
    count = len(record.parts)
    title = f"{run_name(analysis)} ({count} part{'s' if count != 1 else ''}: {materials}"
    masses = len(record.point_masses)
    return title + (f", {masses} point mass{'es' if masses != 1 else ''})" if masses else ")")


def write_gltf(record: RunRecord, output: RunOutput) -> None:
    """``tumble.glb``: the mesh tumbling as the run's attitude (:func:`meshtumble.exports.gltf.write_glb`)."""
    from .exports.gltf import write_glb

    write_glb(output.folder / GLTF_FILE, record)


def write_summary(record: RunRecord, output: RunOutput) -> None:
    """``summary.json``: the run's digest and its wall time."""
    write_text(output.folder / SUMMARY_FILE, json.dumps(output.summary, indent=2, allow_nan=False) + "\n")


def write_run_recording(record: RunRecord, output: RunOutput) -> None:
    """``tumble.rrd``: the Rerun recording (:func:`meshtumble.recording.record_run`)."""
    from .recording import record_run

    record_run(output.folder / RECORDING_FILE, record, recording_id=output.name)


def write_video(record: RunRecord, output: RunOutput) -> None:
    """``tumble.mp4`` (24 fps, :func:`meshtumble.video.render_run`), captioned with the part, its
    material and the axis (ω and the time on each frame); the frames rendered so far are shown on
    standard error while it renders, when that is a terminal."""
    import sys

    if output.renderer == "blender":  # Blender's Workbench, from the run's glTF (meshtumble.blender)
        from .blender import render_run as render_blender

        render_blender(output.folder / VIDEO_FILE, record, progress=_progress(sys.stderr))
        return
    from .video import render_run

    render_run(output.folder / VIDEO_FILE, record, caption=video_caption(record), progress=_progress(sys.stderr))


def video_caption(record: RunRecord) -> str:
    """``<part> (<material>), <axis> axis`` (``run_title``; ``given ω`` for an explicit ``--omega``)."""
    options = record.options
    if options is None:
        return run_title(record)
    return f"{run_title(record)}, " + ("given ω" if options.omega is not None else f"{options.label} axis")


def _progress(stream):
    """A progress callback writing ``rendering tumble.mp4: k/K frames`` over itself on ``stream``
    if it is a terminal (nothing otherwise: logs and pipes keep one line per message)."""
    try:
        live = stream.isatty()
    except (AttributeError, ValueError):
        live = False
    if not live:
        return None

    def show(done: int, total: int) -> None:
        end = "\n" if done == total else ""
        print(f"\rmeshtumble: rendering {VIDEO_FILE}: {done}/{total} frames", end=end, file=stream, flush=True)

    return show


for _writer in (
    Writer("config", (CONFIG_FILE,), write_config, description="what re-runs this run"),
    Writer("omega", (OMEGA_FILE,), write_omega, description="ω in part axes (CSV)"),
    Writer("quaternion", (QUATERNION_FILE,), write_quaternion, description="attitude, part to inertial (CSV)"),
    Writer("plots", (OMEGA_PLOT, QUATERNION_PLOT), write_plots, description="ω and attitude plots", beside=True),
    Writer(
        "part", (PART_IMAGE,), write_part_picture, description="picture of the part and its principal axes", beside=True
    ),
    Writer("recording", (RECORDING_FILE,), write_run_recording, option="record", description="Rerun recording"),
    Writer("video", (VIDEO_FILE,), write_video, default=False, option="video", description="MP4 video"),
    Writer("gltf", (GLTF_FILE,), write_gltf, option="gltf", description="animated glTF (Blender, three.js)"),
    Writer("summary", (SUMMARY_FILE,), write_summary, description="the run's digest (JSON)"),
    Writer(
        "energy",
        (ENERGY_PLOT,),
        write_energy_plot,
        description="a torqued run's energy plot",
        applies=is_torqued,
        beside=True,
    ),
    Writer(
        "damper", (DAMPER_PLOT,), write_damper_plot, description="the damper's rate", applies=has_damper, beside=True
    ),
):
    WRITERS.register(_writer.name, _writer)
