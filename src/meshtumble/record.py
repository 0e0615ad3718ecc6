"""The run record: one run's part and sampled motion, checked once, which every writer consumes.

:class:`MotionRecord` holds the arrays (mesh in the part frame, times, attitude, ω, L, energy,
errors, principal frame) in the vocabulary of :class:`meshtumble.dynamics.Simulation`: Python
names carry no unit suffix (SI always), frames are ``part`` (the part's own axes, about the
centroid) and ``inertial``. It is what :func:`meshtumble.recording.write_recording` builds from
keyword arrays. :class:`RunRecord` adds where the run came from (analysis, options, simulation),
so that a writer needs nothing else; :meth:`RunRecord.from_run` builds it once per run.

An assembly's record also holds its pieces: :class:`RecordedPart` (name, the range of its faces
in the merged mesh, its color from :data:`PART_PALETTE` by component order, its material) and
:class:`RecordedPointMass` (name, mass, position in the part frame). A single part has none, and
every writer then draws it as before.

:func:`checked_array` and :func:`checked_times` are the one input check (shapes, dtypes, finite,
non-decreasing times) that the record and the video's keyword arrays share.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from .massprops import Analysis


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


#: the colors of an assembly's parts, by component order (RGB uint8; cycled beyond ten parts):
#: Tableau's ten, distinguishable side by side
PART_PALETTE = np.array(
    [
        [31, 119, 180],
        [255, 127, 14],
        [44, 160, 44],
        [214, 39, 40],
        [148, 103, 189],
        [140, 86, 75],
        [227, 119, 194],
        [127, 127, 127],
        [188, 189, 34],
        [23, 190, 207],
    ],
    dtype=np.uint8,
)


def palette_color(index: int) -> np.ndarray:
    """The color (3,) uint8 of the ``index``-th part of an assembly (:data:`PART_PALETTE`, cycled)."""
    return PART_PALETTE[index % len(PART_PALETTE)]


@dataclass(frozen=True, eq=False)
class RecordedPart:
    """One part of an assembly in a record: faces ``start:stop`` of the record's mesh.

    Attributes
    ----------
    name : str
        The component's name, unique in the record.
    start, stop : int
        Its faces are ``faces[start:stop]`` of the record (the parts tile the faces in order).
    color : (3,) uint8
        Its color: the file's own (a STEP or IGES product's), else :func:`palette_color` of its
        component index.
    material : str
        The name of its material.
    density : float
        kg/m³.
    """

    name: str
    start: int
    stop: int
    color: Any
    material: str = ""
    density: float = float("nan")


@dataclass(frozen=True, eq=False)
class RecordedPointMass:
    """A point mass of an assembly in a record.

    Attributes
    ----------
    name : str
    mass : float
        kg.
    at : (3,) float
        Position in the part frame (part axes, about the centroid), m.
    """

    name: str
    mass: float
    at: Any


def checked_pieces(parts: Any, point_masses: Any, face_count: int) -> tuple[tuple, tuple]:
    """An assembly's parts and point masses, checked: the parts tile ``face_count`` faces in
    order, names are distinct (parts and point masses together), colors RGB, masses positive
    and positions finite (3,); ``ValueError`` naming the piece otherwise."""
    parts = tuple(parts or ())
    point_masses = tuple(point_masses or ())
    checked_parts: list[RecordedPart] = []
    checked_masses: list[RecordedPointMass] = []
    names: set[str] = set()
    end = 0
    for part in parts:
        if not isinstance(part, RecordedPart):
            raise ValueError(f"parts: expected RecordedPart, got {type(part).__name__}")
        if int(part.start) != end or int(part.stop) < int(part.start):
            raise ValueError(f"parts: {part.name!r} faces {part.start}:{part.stop} do not follow on from {end}")
        end = int(part.stop)
        color = checked_array(part.color, f"parts: {part.name!r} color", (3,), np.uint8)
        checked_parts.append(RecordedPart(str(part.name), int(part.start), end, color, part.material, part.density))
    if parts and end != face_count:
        raise ValueError(f"parts: cover {end} faces of {face_count}")
    for point in point_masses:
        if not isinstance(point, RecordedPointMass):
            raise ValueError(f"point_masses: expected RecordedPointMass, got {type(point).__name__}")
        at = checked_array(point.at, f"point_masses: {point.name!r} at", (3,), np.float64)
        if not (np.isfinite(point.mass) and point.mass > 0):
            raise ValueError(f"point_masses: {point.name!r} mass {point.mass!r} must be positive")
        checked_masses.append(RecordedPointMass(str(point.name), float(point.mass), at))
    for name in [p.name for p in checked_parts] + [m.name for m in checked_masses]:
        if name in names:
            raise ValueError(f"parts: the name {name!r} is given twice")
        names.add(name)
    return tuple(checked_parts), tuple(checked_masses)


#: the optional per-sample arrays of a torqued run's record (None otherwise): name -> shape after N
TORQUED = {"torque_inertial": (3,), "damper_rate_part": (3,), "work": (), "dissipated": ()}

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
        Flat color (floats in [0, 1] or uint8) or one color per vertex (e.g. by material).
    parts : tuple of RecordedPart
        An assembly's parts (empty for one part): each drawn as its own mesh in its own color.
    point_masses : tuple of RecordedPointMass
        An assembly's point masses (drawn as points).
    torque_inertial : None or (N, 3) float, N·m
        A torqued run's external torque in the inertial frame (drawn as an arrow).
    damper_rate_part : None or (N, 3) float, rad/s
        A damper's rate relative to the part, in part axes.
    work, dissipated : None or (N,) float, J
        The work of the external torques and the energy the damper dissipated, from t = 0.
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
    parts: Any = ()
    point_masses: Any = ()
    torque_inertial: Any = None
    damper_rate_part: Any = None
    work: Any = None
    dissipated: Any = None

    def __post_init__(self) -> None:
        vertices, faces = checked_mesh(self.vertices, self.faces)
        t = checked_times(self.t)
        checked = {"vertices": vertices, "faces": faces, "t": t, "name": str(self.name)}
        checked["parts"], checked["point_masses"] = checked_pieces(self.parts, self.point_masses, len(faces))
        for key, tail in SAMPLED.items():
            checked[key] = checked_array(getattr(self, key), key, (len(t), *tail), np.float64)
        for key, tail in TORQUED.items():
            if getattr(self, key) is not None:
                checked[key] = checked_array(getattr(self, key), key, (len(t), *tail), np.float64)
        checked["principal_axes"] = checked_array(self.principal_axes, "principal_axes", (3, 3), np.float64)
        checked["principal_moments"] = checked_array(self.principal_moments, "principal_moments", (3,), np.float64)
        for key, value in checked.items():
            object.__setattr__(self, key, value)

    @property
    def torqued(self) -> bool:
        """Whether the record is of a run with external torques or a damper."""
        return self.work is not None

    @property
    def is_assembly(self) -> bool:
        """Whether the record is of an assembly (it has parts or point masses)."""
        return bool(self.parts or self.point_masses)

    def part_faces(self, part: RecordedPart) -> tuple[np.ndarray, np.ndarray]:
        """The mesh of one of :attr:`parts`: its vertices (U, 3) m (part frame) and faces (G, 3)
        indexing them."""
        faces = self.faces[part.start : part.stop]
        used, local = np.unique(faces, return_inverse=True)
        return self.vertices[used], local.reshape(faces.shape)

    def face_colors(self) -> np.ndarray | None:
        """One color per face (F, 3) uint8 from :attr:`parts`; None for a single part."""
        if not self.parts:
            return None
        colors = np.empty((len(self.faces), 3), dtype=np.uint8)
        for part in self.parts:
            colors[part.start : part.stop] = part.color
        return colors

    def motion(self) -> dict:
        """The fields of :class:`MotionRecord` (keyword arguments of ``write_recording``)."""
        return {f.name: getattr(self, f.name) for f in fields(MotionRecord)}


@dataclass(frozen=True)
class RunRecord(MotionRecord):
    """One run, built once from the analysis, the options and the simulation: what every writer reads.

    The arrays are those of :class:`MotionRecord` (checked once, here); ``analysis``
    (:class:`meshtumble.massprops.Analysis`), ``options`` (:class:`meshtumble.options.RunOptions`)
    and ``simulation`` (:class:`meshtumble.dynamics.Simulation`) are what it came from;
    ``default_material`` (a :class:`meshtumble.materials.Material` or None), for an assembly, the
    material of its parts that name none; ``material_map`` the ``--material-map`` text that gave a
    scene file's objects their materials (None: none).
    """

    analysis: Any = None
    options: Any = None
    simulation: Any = None
    default_material: Any = None
    material_map: str | None = None

    @classmethod
    def from_run(
        cls,
        analysis,
        options,
        simulation,
        *,
        name: str | None = None,
        color=None,
        default_material=None,
        material_map: str | None = None,
    ) -> RunRecord:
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
        default_material : meshtumble.materials.Material, optional
        material_map : str, optional
            See above.
        """
        from .geometry.instances import expanded_analysis

        analysis = expanded_analysis(analysis)  # every copy of an instanced part, for every writer
        vertices, faces = part_frame_mesh(analysis)
        p = analysis.properties
        parts, point_masses = assembly_pieces(analysis)
        return cls(
            vertices=vertices,
            faces=faces,
            **{key: getattr(simulation, key) for key in ("t", *SAMPLED)},
            **{key: getattr(simulation, key, None) for key in TORQUED},
            principal_axes=p.principal_axes,
            principal_moments=p.principal_moments,
            name=run_name(analysis) if name is None else name,
            color=color,
            parts=parts,
            point_masses=point_masses,
            analysis=analysis,
            options=options,
            simulation=simulation,
            default_material=default_material,
            material_map=material_map,
        )


def run_name(analysis: Analysis) -> str:
    """What a run of ``analysis`` is called (its folder, its recording): the assembly's name, else the part's."""
    assembly = analysis.assembly
    return analysis.part.name if assembly is None else assembly.name


def part_frame_mesh(analysis: Analysis) -> tuple[np.ndarray, np.ndarray]:
    """The part's vertices (V, 3) in m about the centroid, in part axes, and its faces (F, 3).

    For an assembly, its components' meshes one after the other in component order
    (:meth:`meshtumble.assembly.Assembly.merged_vertices_faces`), so that each part is a range of faces.
    The one place the run folder's triangles are taken: a B-rep face without triangles is warned of
    here (:func:`meshtumble.cad.facets.warn_untessellated`).
    """
    from .cad.facets import warn_untessellated

    warn_untessellated(analysis, "the recording, glTF, video and part picture")
    assembly = analysis.assembly
    if assembly is None:
        return analysis.part.vertices - analysis.properties.centroid, analysis.part.faces
    vertices, faces, _ = assembly.merged_vertices_faces()
    return vertices - analysis.properties.centroid, faces


def assembly_pieces(analysis: Analysis) -> tuple[tuple[RecordedPart, ...], tuple[RecordedPointMass, ...]]:
    """An assembly's parts (face ranges of :func:`part_frame_mesh`, palette colors, materials) and
    point masses (about the centroid); two empty tuples for a single part."""
    assembly = analysis.assembly
    if assembly is None:
        return (), ()
    parts, start = [], 0
    for index, component in enumerate(assembly.components):
        stop = start + len(component.part.faces)
        material = component.material
        color = component.part.color  # the file's own (a STEP product's), else the palette's
        shown = palette_color(index) if color is None else np.round(np.clip(color, 0.0, 1.0) * 255).astype(np.uint8)
        parts.append(RecordedPart(component.name, start, stop, shown, material.name, material.density))
        start = stop
    centroid = analysis.properties.centroid
    masses = tuple(
        RecordedPointMass(point.name, point.mass, np.asarray(point.at, dtype=float) - centroid)
        for point in assembly.point_masses
    )
    return tuple(parts), masses
