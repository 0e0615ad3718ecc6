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
``recording``   ``tumble.rrd``                         unless ``OutputSpec.record`` is false
``video``       ``tumble.mp4``                         if ``OutputSpec.video``
``gltf``        ``tumble.glb``                         unless ``OutputSpec.gltf`` is false
``summary``     ``summary.json``                       always
==============  =====================================  ==========================================

:func:`register_writer` adds an entry (a file of every run folder): on by default, or switched by an
:class:`meshtumble.requests.OutputSpec` field. Each file name is one constant here. Model files for
other tools (MJCF, URDF, SDF) are not run files: :mod:`meshtumble.exports` writes them (``export``).
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .outputs import RunFolder, plot_series, run_folder_name, write_csv, write_text
from .outputs.plots import fallen
from .record import RunRecord, run_name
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
    description : str
        One line for listings.
    """

    name: str
    files: tuple[str, ...]
    write: Callable[[RunRecord, RunOutput], None]
    default: bool = True
    option: str | None = None
    description: str = ""

    def file_names(self, plot_format: str = "png") -> list[str]:
        """The files this writer makes in a run folder."""
        return [name.format(plot_format=plot_format) for name in self.files]

    def selected(self, output) -> bool:
        """Whether this writer runs for ``output`` (an :class:`meshtumble.requests.OutputSpec`)."""
        return bool(getattr(output, self.option, self.default)) if self.option is not None else self.default


#: run output name -> writer, in the order they run
WRITERS: dict[str, Writer] = {}


def register_writer(
    name: str,
    write: Callable[[RunRecord, RunOutput], None],
    files: tuple[str, ...] | list[str],
    *,
    default: bool = True,
    option: str | None = None,
    description: str = "",
    replace: bool = False,
) -> Writer:
    """Add a writer to :data:`WRITERS` (after the ones there); returns its entry.

    Raises
    ------
    ValueError
        If ``name`` is taken (unless ``replace``) or ``files`` is empty.
    """
    if name in WRITERS and not replace:
        raise ValueError(f"writer {name!r} exists already (replace=True replaces it)")
    if not files:
        raise ValueError(f"writer {name!r}: no file names")
    entry = Writer(name, tuple(files), write, default, option, description)
    WRITERS[name] = entry
    return entry


def selected_writers(output) -> list[Writer]:
    """The writers that run for ``output`` (an :class:`meshtumble.requests.OutputSpec`), in order."""
    return [writer for writer in WRITERS.values() if writer.selected(output)]


def publish_run(record: RunRecord, output, *, wall: float) -> tuple[Path, dict]:
    """Write the run folder of ``record`` through the selected writers; its final path and summary.

    Nothing is left behind on failure (:class:`meshtumble.outputs.RunFolder`).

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
    writers = selected_writers(output)
    with RunFolder(output.folder, run_folder_name(run_name(record.analysis), record.options.label)) as run:
        done = RunOutput(
            folder=run.tmp,
            name=run.name,
            summary=summary,
            plot_format=output.plot_format,
            renderer=getattr(output, "renderer", "matplotlib"),
        )
        for writer in writers:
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


def run_title(record: RunRecord) -> str:
    """``<part> (<material>)``; for an assembly ``<assembly> (<n> parts: <materials>[, <k> point masses])``."""
    analysis = record.analysis
    if not record.is_assembly:
        return f"{analysis.part.name} ({analysis.material.name})"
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


register_writer("config", write_config, [CONFIG_FILE], description="what re-runs this run")
register_writer("omega", write_omega, [OMEGA_FILE], description="ω in part axes (CSV)")
register_writer("quaternion", write_quaternion, [QUATERNION_FILE], description="attitude, part to inertial (CSV)")
register_writer("plots", write_plots, [OMEGA_PLOT, QUATERNION_PLOT], description="ω and attitude plots")
register_writer("part", write_part_picture, [PART_IMAGE], description="picture of the part and its principal axes")
register_writer("recording", write_run_recording, [RECORDING_FILE], option="record", description="Rerun recording")
register_writer("video", write_video, [VIDEO_FILE], default=False, option="video", description="MP4 video")
register_writer("gltf", write_gltf, [GLTF_FILE], option="gltf", description="animated glTF (Blender, three.js)")
register_writer("summary", write_summary, [SUMMARY_FILE], description="the run's digest (JSON)")
