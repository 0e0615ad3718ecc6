"""The run record: one run's part and sampled motion, checked once, which every writer consumes.

:class:`MotionRecord` holds the arrays (mesh in the part frame, times, attitude, ω, L, energy,
errors, principal frame) in the vocabulary of :class:`meshtumble.dynamics.Simulation`: Python
names carry no unit suffix (SI always), frames are ``part`` (the part's own axes, about the
centroid) and ``inertial``. It is what :func:`meshtumble.recording.write_recording` builds from
keyword arrays. :class:`RunRecord` adds where the run came from (analysis, options, simulation),
so that a writer needs nothing else; :meth:`RunRecord.from_run` builds it once per run.

:func:`checked_array` and :func:`checked_times` are the one input check (shapes, dtypes, finite,
non-decreasing times) that the record and the video's keyword arrays share.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

import numpy as np


def checked_array(value: Any, name: str, shape: tuple[int | None, ...], dtype: Any) -> np.ndarray:
    """``value`` as an array of ``shape`` (None: any length) and ``dtype``, finite if floating.

    Raises
    ------
    ValueError
        Naming ``name``, the expected and the given shape, or the non-finite values.
    """
    array = np.asarray(value, dtype=dtype)
    if array.ndim != len(shape) or any(want is not None and got != want for got, want in zip(array.shape, shape)):
        wanted = "(" + ", ".join("N" if s is None else str(s) for s in shape) + ")"
        raise ValueError(f"{name}: expected shape {wanted}, got {array.shape}")
    if array.dtype.kind == "f" and not np.all(np.isfinite(array)):
        raise ValueError(f"{name}: contains NaN or infinity")
    return array


def checked_times(t: Any) -> np.ndarray:
    """Sample times (N,) float, s: at least one, finite, non-decreasing; ``ValueError`` otherwise."""
    t = checked_array(t, "t", (None,), np.float64)
    if len(t) == 0:
        raise ValueError("t: no samples")
    if np.any(np.diff(t) < 0):
        raise ValueError("t: times must be non-decreasing")
    return t


def checked_mesh(vertices: Any, faces: Any) -> tuple[np.ndarray, np.ndarray]:
    """Vertices (V, 3) float64 and faces (F, 3) int64 indexing them; ``ValueError`` otherwise."""
    vertices = checked_array(vertices, "vertices", (None, 3), np.float64)
    faces = checked_array(faces, "faces", (None, 3), np.int64)
    if len(faces) and (faces.min() < 0 or faces.max() >= len(vertices)):
        raise ValueError("faces: index out of range of vertices")
    return vertices, faces


#: the per-sample arrays of a record: name -> shape after the sample axis N
SAMPLED = {
    "q_part": (4,),
    "omega_part": (3,),
    "energy": (),
    "angular_momentum_norm": (),
    "rel_energy_error": (),
    "rel_momentum_error": (),
    "angular_momentum_inertial": (3,),
}


@dataclass(frozen=True)
class MotionRecord:
    """A part and its sampled torque-free motion, checked when made (``ValueError`` otherwise).

    Parameters
    ----------
    vertices : (V, 3) float, m
        Mesh vertices in the part frame (part axes, centroid at the origin).
    faces : (F, 3) int
        Triangles, indices into ``vertices``.
    t : (N,) float, s
        Sample times, non-decreasing (uniform spacing not required).
    q_part : (N, 4) float
        Attitude, part frame to inertial frame, scalar first.
    omega_part : (N, 3) float, rad/s
        Angular velocity in part axes.
    energy : (N,) float, J
        Kinetic energy.
    angular_momentum_norm : (N,) float, kg m^2/s
        Magnitude of the angular momentum.
    rel_energy_error, rel_momentum_error : (N,) float
        Relative drift of the energy and of |L| from their initial values.
    angular_momentum_inertial : (N, 3) float, kg m^2/s
        Angular momentum in the inertial frame.
    principal_axes : (3, 3) float
        Rows are the unit principal axes in part coordinates, in the order of ``principal_moments``.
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

    def __post_init__(self) -> None:
        vertices, faces = checked_mesh(self.vertices, self.faces)
        t = checked_times(self.t)
        checked = {"vertices": vertices, "faces": faces, "t": t, "name": str(self.name)}
        for key, tail in SAMPLED.items():
            checked[key] = checked_array(getattr(self, key), key, (len(t), *tail), np.float64)
        checked["principal_axes"] = checked_array(self.principal_axes, "principal_axes", (3, 3), np.float64)
        checked["principal_moments"] = checked_array(self.principal_moments, "principal_moments", (3,), np.float64)
        for key, value in checked.items():
            object.__setattr__(self, key, value)

    def motion(self) -> dict:
        """The fields of :class:`MotionRecord` (keyword arguments of ``write_recording``)."""
        return {f.name: getattr(self, f.name) for f in fields(MotionRecord)}


@dataclass(frozen=True)
class RunRecord(MotionRecord):
    """One run, built once from the analysis, the options and the simulation: what every writer reads.

    The arrays are those of :class:`MotionRecord` (checked once, here); ``analysis``
    (:class:`meshtumble.massprops.Analysis`), ``options`` (:class:`meshtumble.options.RunOptions`)
    and ``simulation`` (:class:`meshtumble.dynamics.Simulation`) are what it came from.
    """

    analysis: Any = None
    options: Any = None
    simulation: Any = None

    @classmethod
    def from_run(cls, analysis, options, simulation, *, name: str | None = None, color=None) -> RunRecord:
        """The record of ``simulation``, a run of ``analysis``'s part with ``options``.

        Parameters
        ----------
        analysis : meshtumble.massprops.Analysis
            The part (mesh in its file's frame) and its mass properties (centroid, principal frame).
        options : meshtumble.options.RunOptions or None
            The checked run options.
        simulation : meshtumble.dynamics.Simulation
            The sampled motion.
        name : str, optional
            Label of the run; the part's name by default.
        color : optional
            See :class:`MotionRecord`.
        """
        vertices, faces = part_frame_mesh(analysis)
        p = analysis.properties
        return cls(
            vertices=vertices,
            faces=faces,
            **{key: getattr(simulation, key) for key in ("t", *SAMPLED)},
            principal_axes=p.principal_axes,
            principal_moments=p.principal_moments,
            name=analysis.part.name if name is None else name,
            color=color,
            analysis=analysis,
            options=options,
            simulation=simulation,
        )


def part_frame_mesh(analysis) -> tuple[np.ndarray, np.ndarray]:
    """The part's vertices (V, 3) in m about the centroid, in part axes, and its faces (F, 3)."""
    return analysis.part.vertices - analysis.properties.centroid, analysis.part.faces
