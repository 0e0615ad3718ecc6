"""Write one run, or several side by side, to a new ``.rrd`` file with its viewer layout."""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping
from dataclasses import fields
from pathlib import Path
from typing import Any

import numpy as np

from ..outputs.drawing import part_radius
from ..record import MotionRecord
from . import stream
from .layout import RunViews, blueprint, entity_name
from .log import log_run, log_world


def record_run(path: str | os.PathLike[str], record: MotionRecord, *, recording_id: str) -> Path:
    """Write one checked run (a :class:`meshtumble.record.RunRecord` or ``MotionRecord``) to a new ``.rrd``.

    See :func:`write_recording` for what is in the file and what is raised.
    """
    views = RunViews.under("world", "plots", record)

    def log(rec) -> None:
        log_world(rec, axis_length=1.5 * part_radius(record.vertices))
        log_run(rec, record, views, offset=None)

    return stream.write_stream(
        path,
        recording_id=recording_id,
        recording_name=record.name,
        blueprint=blueprint(views.world, [views], radius=part_radius(record.vertices)),
        log=log,
    )


def write_recording(
    path: str | os.PathLike[str],
    *,
    vertices,
    faces,
    t,
    q_part,
    omega_part,
    energy,
    angular_momentum_norm,
    rel_energy_error,
    rel_momentum_error,
    angular_momentum_inertial,
    principal_axes,
    principal_moments,
    recording_id: str,
    name: str = "part",
    color=None,
    parts=(),
    point_masses=(),
    torque_inertial=None,
    damper_rate_part=None,
    work=None,
    dissipated=None,
) -> Path:
    """Write one tumbling run, with its viewer layout, to a new ``.rrd`` file.

    The arrays are described in :class:`meshtumble.record.MotionRecord` (shapes and SI units). The
    mesh is static in the part frame, the attitude is logged at every sample on the duration
    timeline ``sim_time``, and the default blueprint (3D view beside the time series, time panel
    on ``sim_time``) is stored in the same file. ``RERUN=off`` in the environment is overridden
    for this file sink.

    Parameters
    ----------
    path : path-like
        The ``.rrd`` file to create; it must not exist.
    recording_id : str
        Recording id stored in the file (the application id is ``"meshtumble"``).

    Returns
    -------
    pathlib.Path
        ``path``, once complete.

    Raises
    ------
    MeshtumbleError
        If ``path`` exists, its folder is missing or not writable, or Rerun cannot write it.
    ValueError
        If an array has the wrong shape or non-finite values.
    """
    given = locals()
    record = MotionRecord(**{field.name: given[field.name] for field in fields(MotionRecord)})
    return record_run(path, record, recording_id=recording_id)


def write_combined_recording(
    path: str | os.PathLike[str],
    runs: Iterable[MotionRecord | Mapping[str, Any]],
    recording_id: str,
) -> Path:
    """Write several runs side by side in one ``.rrd`` file, with one blueprint.

    Each run is placed under ``/world/<name>``, shifted along inertial X so that the parts do not
    overlap, with its own plots under ``/plots/<name>/...``. The layout shows the 3D view above
    one column of plots per run. Typical use: the spins about the min, intermediate and max
    axes of one part.

    Parameters
    ----------
    path : path-like
        The ``.rrd`` file to create; it must not exist.
    runs : iterable of MotionRecord (or RunRecord) or of mappings with its fields
        The runs, in display order. Their names (sanitised for entity paths) must differ.
    recording_id : str
        Recording id stored in the file.

    Returns
    -------
    pathlib.Path
        ``path``, once complete.
    """
    checked = [r if isinstance(r, MotionRecord) else MotionRecord(**r) for r in runs]
    if not checked:
        raise ValueError("runs: no run given")
    keys = [entity_name(r.name) for r in checked]
    if len(set(keys)) != len(keys):
        raise ValueError(f"runs: names must be distinct once sanitised, got {keys}")

    radii = [part_radius(r.vertices) for r in checked]
    spacing = 3.0 * max(radii)
    offsets = (np.arange(len(checked)) - (len(checked) - 1) / 2) * spacing

    views = [RunViews.under(f"world/{k}", f"plots/{k}", r) for r, k in zip(checked, keys)]

    def log(rec) -> None:
        log_world(rec, axis_length=1.5 * max(radii))
        for run, run_views, x in zip(checked, views, offsets):
            log_run(rec, run, run_views, offset=(x, 0.0, 0.0))

    return stream.write_stream(
        path,
        recording_id=recording_id,
        recording_name="combined",
        blueprint=blueprint("world", views),
        log=log,
    )
