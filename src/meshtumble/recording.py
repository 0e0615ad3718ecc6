"""Write a tumbling run to a Rerun ``.rrd`` file (mesh, attitude, plots and layout in one file).

Everything is sent column-wise: one ``send_columns`` call per quantity, one row per sample,
no decimation of the attitude or of the plotted series. Rerun encodes the recording (footer
included) into memory; the bytes are written by Python to a temporary name in the target folder
and then published under its final name, so a full disk is one error naming the file, never a
hang in Rerun's file sink; an existing file is never overwritten.

Entity layout of :func:`write_recording`::

    /world                        view coordinates (right-handed, Z up) and the world axes
    /world/body                   attitude (Transform3D quaternion) and omega in body axes
                                  (Scalars, 3 series, rad/s), every sample on ``sim_time``
    /world/body/mesh              the part, static, in the body frame
    /world/body/principal_axes    the three principal axes (arrows, labelled with the moments)
    /world/body/polhode           the tip of omega in the body frame (line strip, static)
    /world/angular_momentum       L in the world frame, every sample (fixed for a free body)
    /plots/energy                 kinetic energy (J)
    /plots/momentum               |L| (kg m^2/s)
    /plots/errors                 relative energy and momentum errors (1)

Why omega lives on ``/world/body``: every time-varying entity carries its own 16-byte row id
and 8-byte time per sample (about 2.8 MB per 200k samples after compression), so the angular
velocity shares the attitude's rows. Conserved quantities (energy, |L|, the L arrow) are sent
only where their float32 value changes (see :func:`_send_series`): lossless, a few rows.

Rerun is imported inside the functions so that importing this module stays cheap.
"""

from __future__ import annotations

import os
import re
import threading
from collections.abc import Iterable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .core.mesh import doubled_area_vectors, part_radius
from .errors import MeshtumbleError
from .names import PRINCIPAL_NAMES
from .outputs import atomic_output

APPLICATION_ID = "meshtumble"
TIMELINE = "sim_time"

#: the polhode is drawn as a static strip; beyond this many points it is thinned by a stride
#: (it is a closed curve traced over and over, so the shape is kept)
MAX_POLHODE_POINTS = 20_000
#: above this many samples the error plots keep each bucket's extremes instead of every sample
MAX_ERROR_ROWS = 50_000

_DEFAULT_COLOR = (0.62, 0.66, 0.72)  # brushed steel
_AXIS_COLORS = np.array([[230, 60, 60], [60, 190, 60], [60, 110, 230]], dtype=np.uint8)
_L_COLOR = (250, 200, 40)
_E_COLOR = (240, 150, 40)
_POLHODE_COLOR = (200, 90, 220)

_env_lock = threading.Lock()


# --------------------------------------------------------------------------------------------
# Input
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class TumbleRun:
    """One run to record: the part and its sampled motion.

    Parameters
    ----------
    vertices : (V, 3) float, m
        Mesh vertices in the body frame (part axes, centroid at the origin).
    faces : (F, 3) int
        Triangles, indices into ``vertices``.
    t_s : (N,) float, s
        Sample times, increasing (uniform spacing not required).
    q_wxyz : (N, 4) float
        Attitude, body to world, scalar first.
    omega_body : (N, 3) float, rad/s
        Angular velocity in body axes.
    energy : (N,) float, J
        Kinetic energy.
    momentum : (N,) float, kg m^2/s
        Magnitude of the angular momentum.
    rel_energy_error, rel_momentum_error : (N,) float
        Relative drift of the energy and of |L| from their initial values.
    angular_momentum_world : (N, 3) float, kg m^2/s
        Angular momentum in the world frame.
    principal_axes : (3, 3) float
        Rows are the unit principal axes in body coordinates, in the order of
        ``principal_moments``.
    principal_moments : (3,) float, kg m^2
        Principal moments of inertia.
    name : str
        Label of the run (also used, sanitised, in entity paths of combined recordings).
    color : None, (3,) or (4,) or (V, 3|4)
        Flat colour (floats in [0, 1] or uint8) or one colour per vertex (e.g. by material).
    """

    vertices: Any
    faces: Any
    t: Any
    q_part: Any
    omega_part: Any
    energy: Any
    angular_momentum_norm: Any
    rel_energy_error: Any
    rel_momentum_error: Any
    angular_momentum_inertial: Any
    principal_axes: Any
    principal_moments: Any
    name: str = "part"
    color: Any = None

    def checked(self) -> TumbleRun:
        """A copy with arrays of the documented shapes and dtypes; ``ValueError`` otherwise."""
        vertices = _array(self.vertices, "vertices", (None, 3), np.float64)
        faces = _array(self.faces, "faces", (None, 3), np.int64)
        t = _array(self.t, "t_s", (None,), np.float64)
        n = len(t)
        if n == 0:
            raise ValueError("t_s: no samples")
        if np.any(np.diff(t) < 0):
            raise ValueError("t_s: times must be non-decreasing")
        if len(faces) and (faces.min() < 0 or faces.max() >= len(vertices)):
            raise ValueError("faces: index out of range of vertices")
        return TumbleRun(
            vertices=vertices,
            faces=faces,
            t=t,
            q_part=_array(self.q_part, "q_part", (n, 4), np.float64),
            omega_part=_array(self.omega_part, "omega_part", (n, 3), np.float64),
            energy=_array(self.energy, "energy", (n,), np.float64),
            angular_momentum_norm=_array(self.angular_momentum_norm, "momentum", (n,), np.float64),
            rel_energy_error=_array(self.rel_energy_error, "rel_energy_error", (n,), np.float64),
            rel_momentum_error=_array(self.rel_momentum_error, "rel_momentum_error", (n,), np.float64),
            angular_momentum_inertial=_array(
                self.angular_momentum_inertial, "angular_momentum_inertial", (n, 3), np.float64
            ),
            principal_axes=_array(self.principal_axes, "principal_axes", (3, 3), np.float64),
            principal_moments=_array(self.principal_moments, "principal_moments", (3,), np.float64),
            name=str(self.name),
            color=self.color,
        )


def _array(value: Any, name: str, shape: tuple[int | None, ...], dtype: Any) -> np.ndarray:
    array = np.asarray(value, dtype=dtype)
    if array.ndim != len(shape) or any(want is not None and got != want for got, want in zip(array.shape, shape)):
        wanted = "(" + ", ".join("N" if s is None else str(s) for s in shape) + ")"
        raise ValueError(f"{name}: expected shape {wanted}, got {array.shape}")
    if array.dtype.kind == "f" and not np.all(np.isfinite(array)):
        raise ValueError(f"{name}: contains NaN or infinity")
    return array


# --------------------------------------------------------------------------------------------
# Public API
# --------------------------------------------------------------------------------------------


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
) -> Path:
    """Write one tumbling run, with its viewer layout, to a new ``.rrd`` file.

    The arrays are described in :class:`TumbleRun` (shapes and SI units). The mesh is static in
    the body frame, the attitude is logged at every sample on the duration timeline
    ``sim_time``, and the default blueprint (3D view beside the time series, time panel on
    ``sim_time``) is stored in the same file. ``RERUN=off`` in the environment is overridden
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
    run = TumbleRun(
        vertices=vertices,
        faces=faces,
        t=t,
        q_part=q_part,
        omega_part=omega_part,
        energy=energy,
        angular_momentum_norm=angular_momentum_norm,
        rel_energy_error=rel_energy_error,
        rel_momentum_error=rel_momentum_error,
        angular_momentum_inertial=angular_momentum_inertial,
        principal_axes=principal_axes,
        principal_moments=principal_moments,
        name=name,
        color=color,
    ).checked()

    views = _RunViews.under("world", "plots", run)

    def log(rec) -> None:
        _log_world(rec, axis_length=1.5 * part_radius(run.vertices))
        _log_run(rec, run, views, offset=None)

    return _write(
        path,
        recording_id=recording_id,
        recording_name=run.name,
        blueprint=_blueprint(views.world, [views]),
        log=log,
    )


def write_combined_recording(
    path: str | os.PathLike[str],
    runs: Iterable[TumbleRun | Mapping[str, Any]],
    recording_id: str,
) -> Path:
    """Write several runs side by side in one ``.rrd`` file, with one blueprint.

    Each run is placed under ``/world/<name>``, shifted along world X so that the parts do not
    overlap, with its own plots under ``/plots/<name>/...``. The layout shows the 3D view above
    one column of plots per run. Typical use: the spins about the min, intermediate and max
    axes of one part.

    Parameters
    ----------
    path : path-like
        The ``.rrd`` file to create; it must not exist.
    runs : iterable of TumbleRun or of mappings with the same fields
        The runs, in display order. Their names (sanitised for entity paths) must differ.
    recording_id : str
        Recording id stored in the file.

    Returns
    -------
    pathlib.Path
        ``path``, once complete.
    """
    checked = [(r if isinstance(r, TumbleRun) else TumbleRun(**r)).checked() for r in runs]
    if not checked:
        raise ValueError("runs: no run given")
    keys = [_entity_name(r.name) for r in checked]
    if len(set(keys)) != len(keys):
        raise ValueError(f"runs: names must be distinct once sanitised, got {keys}")

    radii = [part_radius(r.vertices) for r in checked]
    spacing = 3.0 * max(radii)
    offsets = (np.arange(len(checked)) - (len(checked) - 1) / 2) * spacing

    views = [_RunViews.under(f"world/{k}", f"plots/{k}", r) for r, k in zip(checked, keys)]

    def log(rec) -> None:
        _log_world(rec, axis_length=1.5 * max(radii))
        for run, run_views, x in zip(checked, views, offsets):
            _log_run(rec, run, run_views, offset=(x, 0.0, 0.0))

    return _write(
        path,
        recording_id=recording_id,
        recording_name="combined",
        blueprint=_blueprint("world", views),
        log=log,
    )


# --------------------------------------------------------------------------------------------
# Writing
# --------------------------------------------------------------------------------------------


@contextmanager
def _rerun_forced_on() -> Iterator[None]:
    """Set ``RERUN=on`` while our file sink is written.

    Rerun reads ``RERUN`` when a stream is created and again when the blueprint is sent, and
    ``RERUN=off`` silently drops everything: this file is an explicit output, not optional
    telemetry, so the switch must not apply to it. The environment is restored afterwards.
    """
    with _env_lock:
        saved = os.environ.get("RERUN")
        os.environ["RERUN"] = "on"
        try:
            yield
        finally:
            if saved is None:
                os.environ.pop("RERUN", None)
            else:
                os.environ["RERUN"] = saved


def import_rerun():
    """``import rerun``, with Rerun's own log lines (Rust, on stderr) off unless ``RUST_LOG`` asks.

    Rerun reads ``RUST_LOG`` once, when its bindings are first imported; its warnings
    (a stream dropped on Ctrl-C, a sink that could not write) would be a second, unformatted
    line after meshtumble's own message, which says what happened.
    """
    import sys

    if "rerun_bindings" in sys.modules or "RUST_LOG" in os.environ:
        import rerun

        return rerun
    with _env_lock:
        os.environ["RUST_LOG"] = "off"
        try:
            import rerun
        finally:
            os.environ.pop("RUST_LOG", None)
    return rerun


#: longest wait for Rerun to finish encoding a recording in memory before it is written, s
FLUSH_TIMEOUT = 120.0


def _write(path, *, recording_id: str, recording_name: str, blueprint, log) -> Path:
    """Encode the recording (with ``blueprint``) in memory, then write it to a temporary file and publish.

    Rerun's own file sink writes from a thread of its own: on a full disk it logs, and its
    disconnect can wait forever. Here Rerun only encodes, into a binary stream in memory
    (its flush bounded by :data:`FLUSH_TIMEOUT_S`); the bytes, footer included, are written by
    Python, so a failed write is an ``OSError`` naming the file (see
    :func:`meshtumble.outputs.atomic_output`) and nothing is left.
    """
    rr = import_rerun()

    from .outputs import uninterrupted

    final = Path(path)
    with atomic_output(final) as tmp:
        with _rerun_forced_on(), uninterrupted():  # a signal inside the constructor breaks its __del__
            rec = rr.RecordingStream(APPLICATION_ID, recording_id=str(recording_id))
        stream = data = None
        try:
            if not rec.is_enabled():
                raise MeshtumbleError(f"{final}: Rerun logging is disabled and could not be enabled")
            rec.set_log_time_enabled(False)  # wall-clock column: ~16 % of the file, unused
            rec.set_log_tick_enabled(False)
            with _rerun_forced_on():
                stream = rec.binary_stream()
                rec.send_blueprint(blueprint, make_active=False, make_default=True)
            rec.send_recording_name(recording_name)
            log(rec)
            try:
                data = stream.read(flush=True, flush_timeout_sec=FLUSH_TIMEOUT)
            except Exception as exc:  # Rerun raises its own error types on a timeout
                raise MeshtumbleError(
                    f"{final}: Rerun did not finish encoding the recording "
                    f"({str(exc).splitlines()[0] if str(exc) else type(exc).__name__})"
                ) from None
        finally:
            with uninterrupted():
                if stream is not None and data is None:  # failed or interrupted: drain what Rerun holds,
                    try:  # or it warns on stderr that it drops it
                        stream.read(flush=True, flush_timeout_sec=5.0)
                    except Exception:
                        pass
                rec.disconnect()
        if not data:
            raise MeshtumbleError(f"{final}: Rerun encoded nothing")
        with open(tmp, "wb") as stream_file:
            stream_file.write(data)
            stream_file.flush()
            os.fsync(stream_file.fileno())  # a full disk or quota shows here, not after publishing
    return final


@dataclass(frozen=True)
class _RunViews:
    """Entity paths of one logged run, and the plot ranges of its conserved quantities."""

    label: str
    world: str
    omega: str
    energy: str
    angular_momentum_norm: str
    errors: str
    energy_top: float
    momentum_top: float

    @classmethod
    def under(cls, world: str, plots: str, run: TumbleRun) -> _RunViews:
        # A conserved quantity plotted on an automatic axis collapses onto a meaningless band
        # (Rerun shows ±1 around a constant); from 0 to 1.5× its peak it is a visibly flat line.
        return cls(
            label=run.name,
            world=world,
            omega=f"{world}/body",
            energy=f"{plots}/energy",
            angular_momentum_norm=f"{plots}/momentum",
            errors=f"{plots}/errors",
            energy_top=1.5 * float(np.max(np.abs(run.energy))) or 1.0,
            momentum_top=1.5 * float(np.max(np.abs(run.angular_momentum_norm))) or 1.0,
        )


def _log_world(rec, *, axis_length: float) -> None:
    import rerun as rr

    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    rec.log("world", rr.TransformAxes3D(axis_length), static=True)


def _log_run(rec, run: TumbleRun, views: _RunViews, *, offset) -> None:
    """Log one checked run at the paths of ``views``; ``offset`` (m) shifts it in space.

    A shifted run (one of several side by side) is named by a label above it, and its
    principal axes are unlabelled to keep the view legible.
    """
    import rerun as rr

    radius = part_radius(run.vertices)
    world = views.world
    body = f"{world}/body"

    if offset is not None:
        rec.log(world, rr.Transform3D(translation=offset), static=True)
        rec.log(
            f"{world}/label",
            rr.Points3D([[0.0, 0.0, 1.8 * radius]], labels=[run.name], radii=0.0, show_labels=True),
            static=True,
        )

    # Static, in the body frame.
    rec.log(f"{body}/mesh", _mesh(rr, run.vertices, run.faces, run.color), static=True)
    ranks = np.argsort(np.argsort(run.principal_moments))  # 0 = min, 1 = intermediate, 2 = max
    rec.log(
        f"{body}/principal_axes",
        rr.Arrows3D(
            vectors=(1.25 * radius * run.principal_axes).astype(np.float32),
            colors=_AXIS_COLORS[ranks],
            labels=None
            if offset is not None
            else [f"{PRINCIPAL_NAMES[rank]}: {moment:.4g} kg·m²" for rank, moment in zip(ranks, run.principal_moments)],
            radii=0.015 * radius,
        ),
        static=True,
    )
    rec.log(
        f"{body}/polhode",
        rr.LineStrips3D([_polhode(run.omega_part, 1.3 * radius)], colors=[_POLHODE_COLOR], radii=0.006 * radius),
        static=True,
    )

    # Every sample.
    q_xyzw = np.ascontiguousarray(run.q_part[:, [1, 2, 3, 0]], dtype=np.float32)
    _send_series(
        rec,
        run.t,
        views.omega,
        run.omega_part,
        ["ω_x", "ω_y", "ω_z"],
        _AXIS_COLORS,
        with_columns=rr.Transform3D.columns(quaternion=q_xyzw),
    )

    # L is constant for a free body, so at float32 it rarely changes: log it where it does
    # (the viewer shows the latest value, so this is exact), not 200k identical rows.
    momentum_scale = 1.6 * radius / max(float(np.linalg.norm(run.angular_momentum_inertial[0])), 1e-300)
    arrow = (run.angular_momentum_inertial * momentum_scale).astype(np.float32)
    rows = _change_rows(arrow)
    rec.log(
        f"{world}/angular_momentum",
        rr.Arrows3D.from_fields(colors=[_L_COLOR], labels=["L"], radii=0.02 * radius),
        static=True,
    )
    rec.send_columns(
        f"{world}/angular_momentum",
        [_time_column(run.t[rows])],
        rr.Arrows3D.columns(vectors=arrow[rows]),
    )

    _send_series(rec, run.t, views.energy, run.energy, ["kinetic energy (J)"], [_E_COLOR], steps=True)
    _send_series(
        rec, run.t, views.angular_momentum_norm, run.angular_momentum_norm, ["|L| (kg·m²/s)"], [_L_COLOR], steps=True
    )
    errors = np.column_stack([run.rel_energy_error, run.rel_momentum_error])
    _send_series(
        rec,
        run.t,
        views.errors,
        errors,
        ["relative energy error", "relative |L| error"],
        [_E_COLOR, _L_COLOR],
        rows=_envelope_rows(errors, MAX_ERROR_ROWS),
    )


def _send_series(
    rec,
    t: np.ndarray,
    entity: str,
    values: np.ndarray,
    names,
    colors,
    *,
    steps: bool = False,
    with_columns=(),
    rows=None,
) -> None:
    """One named plot (static names and colours), all samples in one call, at float32 precision.

    float32 (relative 6e-8) is far finer than a plot can show and compresses much better
    than float64. With ``steps=True`` (for quantities that should stay constant), only the
    samples where the float32 value changes are sent, drawn as a step-after line: the
    plotted curve is the same as with every sample, and a conserved quantity costs a few rows.
    ``with_columns`` (one row per sample, not with ``steps``) are sent in the same rows.
    ``rows`` (indices) sends only those samples.
    """
    import rerun as rr

    values32 = np.asarray(values, dtype=np.float32)
    if rows is None:
        rows = _change_rows(values32) if steps else slice(None)
    rec.log(
        entity,
        rr.SeriesLines(
            names=names,
            colors=colors,
            interpolation_mode="StepAfter" if steps else None,
        ),
        static=True,
    )
    rec.send_columns(
        entity,
        [_time_column(t[rows])],
        [*rr.Scalars.columns(scalars=values32[rows]), *with_columns],
    )


def _blueprint(spatial_origin: str, runs: list[_RunViews]):
    """3D view beside (one run) or above (several runs) the time series; time panel on sim_time."""
    import_rerun()
    import rerun.blueprint as rrb

    def plot_column(views: _RunViews):
        suffix = f" — {views.label}" if len(runs) > 1 else ""
        omega = rrb.TimeSeriesView(origin=views.omega, contents="$origin", name=f"ω body (rad/s){suffix}")
        errors = rrb.TimeSeriesView(origin=views.errors, name=f"relative errors{suffix}")
        if len(runs) > 1:  # side by side, the conserved quantities are read off their errors
            return rrb.Vertical(omega, errors, name=views.label)
        return rrb.Vertical(
            omega,
            rrb.TimeSeriesView(
                origin=views.energy,
                name=f"kinetic energy (J){suffix}",
                axis_y=rrb.ScalarAxis(range=(0.0, views.energy_top)),
            ),
            rrb.TimeSeriesView(
                origin=views.angular_momentum_norm,
                name=f"|L| (kg·m²/s){suffix}",
                axis_y=rrb.ScalarAxis(range=(0.0, views.momentum_top)),
            ),
            errors,
            name=views.label,
        )

    spatial = rrb.Spatial3DView(origin=f"/{spatial_origin}", name="tumbling")
    if len(runs) == 1:
        layout = rrb.Horizontal(spatial, plot_column(runs[0]), column_shares=[3, 2])
    else:
        layout = rrb.Vertical(spatial, rrb.Horizontal(*[plot_column(v) for v in runs]), row_shares=[3, 2])
    return rrb.Blueprint(
        layout,
        rrb.TimePanel(timeline=TIMELINE, state="expanded"),
        rrb.SelectionPanel(state="collapsed"),
    )


# --------------------------------------------------------------------------------------------
# Geometry helpers
# --------------------------------------------------------------------------------------------


def _time_column(t: np.ndarray):
    """``sim_time`` column from seconds, via integer nanoseconds (Rerun truncates float input)."""
    import rerun as rr

    return rr.TimeColumn(TIMELINE, duration=durations_ns(t))


def durations_ns(t: np.ndarray) -> np.ndarray:
    """Seconds (float) to ``timedelta64[ns]``, rounded to the nearest nanosecond."""
    return np.rint(np.asarray(t, dtype=np.float64) * 1e9).astype(np.int64).astype("timedelta64[ns]")


def _change_rows(values: np.ndarray) -> np.ndarray:
    """Indices of the rows that differ from the previous row, plus the first and last rows."""
    flat = values.reshape(len(values), -1)
    changed = np.empty(len(values), dtype=bool)
    changed[0] = changed[-1] = True
    changed[1:-1] = np.any(flat[1:-1] != flat[:-2], axis=1)
    return np.flatnonzero(changed)


def _envelope_rows(values: np.ndarray, max_rows: int) -> slice | np.ndarray:
    """All rows of ``values`` (N, k) if N <= max_rows, else each bucket's argmin and argmax per column.

    The plotted envelope, and so every extreme a reader looks for in an error plot, is kept
    exactly, with about ``max_rows`` rows whatever the run's length.
    """
    n = len(values)
    if n <= max_rows:
        return slice(None)
    buckets = max(1, max_rows // (2 * values.shape[1]))
    edges = np.linspace(0, n, buckets + 1).astype(np.int64)
    picks = [np.array([0, n - 1])]
    for start, stop in zip(edges[:-1], edges[1:]):
        block = values[start:stop]
        picks += [start + block.argmin(axis=0), start + block.argmax(axis=0)]
    return np.unique(np.concatenate(picks))


def vertex_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Area-weighted unit vertex normals.

    Parameters
    ----------
    vertices : (V, 3) float
    faces : (F, 3) int

    Returns
    -------
    (V, 3) float32
        Unit normals (zero for vertices used by no face).
    """
    f = np.asarray(faces, dtype=np.int64)
    face_normals = doubled_area_vectors(vertices, f)  # length = 2 area
    normals = np.zeros((len(vertices), 3))
    for corner in range(3):
        np.add.at(normals, f[:, corner], face_normals)
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    return np.divide(normals, length, out=np.zeros_like(normals), where=length > 0).astype(np.float32)


def _mesh(rr, vertices: np.ndarray, faces: np.ndarray, color):
    colour = np.asarray(_DEFAULT_COLOR if color is None else color)
    per_vertex = colour.ndim == 2
    if per_vertex and len(colour) != len(vertices):
        raise ValueError(f"color: {len(colour)} vertex colours for {len(vertices)} vertices")
    return rr.Mesh3D(
        vertex_positions=vertices.astype(np.float32),
        triangle_indices=faces.astype(np.uint32),
        vertex_normals=vertex_normals(vertices, faces),
        vertex_colors=colour if per_vertex else None,
        albedo_factor=None if per_vertex else colour,
    )


def _polhode(omega_part: np.ndarray, length: float) -> np.ndarray:
    """Tip of omega in the body frame, scaled so its largest magnitude is ``length`` (m).

    Thinned by a stride to at most :data:`MAX_POLHODE_POINTS` points (last point kept).
    """
    stride = max(1, -(-len(omega_part) // MAX_POLHODE_POINTS))
    points = omega_part[::stride]
    if (len(omega_part) - 1) % stride:
        points = np.vstack([points, omega_part[-1:]])
    peak = float(np.linalg.norm(omega_part, axis=1).max())
    return (points * (length / peak if peak > 0 else 1.0)).astype(np.float32)


def _entity_name(name: str) -> str:
    """A run name made safe for an entity path segment."""
    return re.sub(r"[^A-Za-z0-9_\-]+", "_", name).strip("_") or "run"
