"""What one run logs to Rerun: the part, its principal axes, polhode, attitude, ω, L and the plots."""

from __future__ import annotations

import numpy as np

from ..core.mesh import doubled_area_vectors, unit_rows
from ..names import PRINCIPAL_NAMES
from ..outputs.drawing import PART_COLOR, part_radius
from ..outputs.plots import AXIS_COLORS
from ..record import MotionRecord
from . import thin
from .layout import RunViews, error_log10, part_paths
from .stream import time_column

#: x red, y green, z blue: the PNG plots' and the video's colors (outputs.plots.AXIS_COLORS)
_AXIS_COLORS = np.array([[int(AXIS_COLORS[a][i : i + 2], 16) for i in (1, 3, 5)] for a in "xyz"], dtype=np.uint8)
_L_COLOR = (250, 200, 40)
_E_COLOR = (240, 150, 40)
_POLHODE_COLOR = (200, 90, 220)
_TORQUE_COLOR = (230, 50, 140)
_DISSIPATED_COLOR = (120, 120, 120)
_WORK_COLOR = (40, 160, 160)
_POINT_MASS_COLOR = (20, 20, 20)
#: the radius of a point mass's dot, a fraction of the part's radius
POINT_MASS_RADIUS = 0.04
#: where a principal axis's label is, part radii from the centroid along it: its arrow ends at 1.25, and the
#: label, centred there, clears the arrowhead (at 1.3 the head covered the max axis's numbers)
AXIS_LABEL_AT = 1.45


def log_world(rec, *, axis_length: float) -> None:
    import rerun as rr

    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    rec.log("world", rr.TransformAxes3D(axis_length), static=True)


def log_run(rec, run: MotionRecord, views: RunViews, *, offset) -> None:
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
    log_shape(rec, run, body, radius)
    ranks = np.argsort(np.argsort(run.principal_moments))  # 0 = min, 1 = intermediate, 2 = max
    rec.log(
        f"{body}/principal_axes",
        rr.Arrows3D(
            vectors=(1.25 * radius * run.principal_axes).astype(np.float32),
            colors=_AXIS_COLORS[ranks],
            radii=0.015 * radius,
        ),
        static=True,
    )
    if offset is None:  # the moments beyond the arrows' tips: an arrow's label sits at its middle, on the part
        rec.log(
            f"{body}/principal_axes/labels",
            rr.Points3D(
                (AXIS_LABEL_AT * radius * run.principal_axes).astype(np.float32),
                colors=_AXIS_COLORS[ranks],
                labels=[f"{PRINCIPAL_NAMES[r]}: {m:.4g} kg·m²" for r, m in zip(ranks, run.principal_moments)],
                radii=0.0,
                show_labels=True,
            ),
            static=True,
        )
    rec.log(
        f"{body}/polhode",
        rr.LineStrips3D(
            [thin.polhode(run.omega_part, 1.3 * radius, directions=run.torqued)],
            colors=[_POLHODE_COLOR],
            radii=0.006 * radius,
        ),
        static=True,
    )

    # Every sample.
    q_xyzw = np.ascontiguousarray(run.q_part[:, [1, 2, 3, 0]], dtype=np.float32)
    send_series(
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
    rows = thin.change_rows(arrow)
    rec.log(
        f"{world}/angular_momentum",
        rr.Arrows3D.from_fields(colors=[_L_COLOR], labels=["L"], radii=0.02 * radius),
        static=True,
    )
    rec.send_columns(
        f"{world}/angular_momentum",
        [time_column(run.t[rows])],
        rr.Arrows3D.columns(vectors=arrow[rows]),
    )

    if run.torqued:
        log_torqued(rec, run, views, radius)
    else:
        send_series(rec, run.t, views.energy, run.energy, ["kinetic energy (J)"], [_E_COLOR], steps=True)
    send_series(
        rec, run.t, views.angular_momentum_norm, run.angular_momentum_norm, ["|L| (kg·m²/s)"], [_L_COLOR], steps=True
    )
    errors = np.column_stack([run.rel_energy_error, run.rel_momentum_error])
    names = ["energy balance", "L balance"] if run.torqued else ["relative energy error", "relative |L| error"]
    kept = thin.envelope_rows(errors, thin.MAX_ERROR_ROWS)
    send_series(rec, run.t, views.errors, errors, names, [_E_COLOR, _L_COLOR], rows=kept)
    send_series(  # what the errors' plot shows: Rerun has no log axis
        rec, run.t, views.errors_log10, error_log10(errors), [f"log₁₀ |{name}|" for name in names],
        [_E_COLOR, _L_COLOR], rows=kept,
    )  # fmt: skip


def log_torqued(rec, run: MotionRecord, views: RunViews, radius: float) -> None:
    """A torqued run's torque arrow (inertial, at ``<world>/torque``, every sample where it
    changes), its energies (kinetic, the torques' work, the damper's dissipation) and the damper's
    relative rate σ (part axes), each as one ``send_columns``."""
    import rerun as rr

    names, colors, energies = ["kinetic energy (J)"], [_E_COLOR], [run.energy]
    if run.work is not None and np.any(run.work):
        names, colors = [*names, "work of the torques (J)"], [*colors, _WORK_COLOR]
        energies.append(run.work)
    if run.damper_rate_part is not None:
        names, colors = [*names, "dissipated by the damper (J)"], [*colors, _DISSIPATED_COLOR]
        energies.append(run.dissipated)
    send_series(rec, run.t, views.energy, np.column_stack(energies), names, colors, steps=True)
    if views.damper is not None:
        send_series(rec, run.t, views.damper, run.damper_rate_part, ["σ_x", "σ_y", "σ_z"], _AXIS_COLORS, steps=True)
    if views.torque is None or run.torque_inertial is None:
        return
    peak = float(np.linalg.norm(run.torque_inertial, axis=1).max())
    if peak == 0:
        return
    arrow = (run.torque_inertial * (1.2 * radius / peak)).astype(np.float32)
    rows = thin.change_rows(arrow)
    rec.log(
        views.torque,
        rr.Arrows3D.from_fields(colors=[_TORQUE_COLOR], labels=[f"τ (max {peak:.3g} N·m)"], radii=0.015 * radius),
        static=True,
    )
    rec.send_columns(views.torque, [time_column(run.t[rows])], rr.Arrows3D.columns(vectors=arrow[rows]))


def log_shape(rec, run: MotionRecord, body: str, radius: float) -> None:
    """The part at ``<body>/mesh``; an assembly's parts at ``<body>/parts/<name>`` in their own
    colors and its point masses at ``<body>/point_masses`` (points, labelled, in the part frame)."""
    import rerun as rr

    if not run.is_assembly:
        rec.log(f"{body}/mesh", _mesh(rr, run.vertices, run.faces, run.color), static=True)
        return
    for part, path in zip(run.parts, part_paths(body, run)):
        vertices, faces = run.part_faces(part)
        rec.log(path, _mesh(rr, vertices, faces, part.color), static=True)
    if run.point_masses:
        rec.log(
            f"{body}/point_masses",
            rr.Points3D(
                np.array([point.at for point in run.point_masses], dtype=np.float32),
                labels=[f"{point.name}: {point.mass:.4g} kg" for point in run.point_masses],
                colors=[_POINT_MASS_COLOR],
                radii=POINT_MASS_RADIUS * radius,
                show_labels=False,
            ),
            static=True,
        )


def send_series(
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
    """One named plot (static names and colors), all samples in one call, at float32 precision.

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
        rows = thin.change_rows(values32) if steps else slice(None)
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
        [time_column(t[rows])],
        [*rr.Scalars.columns(scalars=values32[rows]), *with_columns],
    )


def vertex_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Unit vertex normals (V, 3) float32: the sum of the adjacent faces' area vectors, normalised.

    ``vertices`` (V, 3) float, ``faces`` (F, 3) int; a vertex of no face gets a zero normal.
    """
    f = np.asarray(faces, dtype=np.int64)
    face_normals = doubled_area_vectors(vertices, f)  # length = 2 area
    normals = np.zeros((len(vertices), 3))
    for corner in range(3):
        np.add.at(normals, f[:, corner], face_normals)
    return unit_rows(normals).astype(np.float32)


def _mesh(rr, vertices: np.ndarray, faces: np.ndarray, color):
    color = np.asarray(PART_COLOR if color is None else color)
    per_vertex = color.ndim == 2
    if per_vertex and len(color) != len(vertices):
        raise ValueError(f"color: {len(color)} vertex colors for {len(vertices)} vertices")
    return rr.Mesh3D(
        vertex_positions=vertices.astype(np.float32),
        triangle_indices=faces.astype(np.uint32),
        vertex_normals=vertex_normals(vertices, faces),
        vertex_colors=color if per_vertex else None,
        albedo_factor=None if per_vertex else color,
    )
