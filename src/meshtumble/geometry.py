"""The geometry stage: a part (built-in or a mesh file) to a checked, closed triangle mesh in metres.

:func:`load_part` reads a built-in name or a file, converts to metres once, welds the corners,
and checks the surface before anything is integrated:

* closed surface (T-junctions accepted) — else refused, saying how open;
* inverted winding — fixed per body, with a warning; cavities of hollow parts are kept as voids;
* several bodies — all kept (their mass properties add), counted;
* zero-area triangles — dropped and counted;
* NaN/Inf coordinates, no triangles, zero volume, truncated or unreadable files — refused.

Every refusal is a :class:`~meshtumble.errors.MeshtumbleError` with one line ``<path>: <problem>``.
"""

from __future__ import annotations

import mmap
import os
import re
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np

from .core import mesh
from .core.solids import T_HANDLE_BAR_LENGTH, T_HANDLE_DIAMETER, T_HANDLE_STEM_LENGTH
from .core.triangles import SurfaceIntegrals, face_integrals
from .errors import MeshtumbleError
from .outputs import atomic_output
from .units import LENGTH_M, length_scale, length_unit

#: segments around each cylinder of the built-in T-handle: every central moment of inertia is
#: within 1e-4 (relative) of the exact solid's (measured: 2.6e-5; 256 segments give 1.05e-4); the
#: inscribed polygon loses ~(2π/N)²/6 of the area
DEFAULT_SEGMENTS = 512

#: file extensions read through trimesh (STL is read here directly)
TRIMESH_FORMATS = (".obj", ".ply", ".off", ".glb", ".gltf", ".3mf")

#: the 50-byte record of a binary STL triangle
STL_RECORD = np.dtype(
    [("normal", "<f4", (3,)), ("corners", "<f4", (3, 3)), ("attribute", "<u2")]
)
_STL_HEADER_BYTES = 84


@dataclass(frozen=True, eq=False)
class Part:
    """A closed triangle surface in metres, ready to integrate.

    Attributes
    ----------
    name : str
        ``"t-handle"`` for the built-in, else the file stem.
    source : str
        The path as given, or ``"built-in"``.
    units : str
        Length unit of the source (a key of :data:`meshtumble.units.LENGTH_M`); reports print it.
    units_source : str
        Where ``units`` came from: ``"file"`` (declared by the file: 3MF ``unit``, glTF metres),
        ``"option"`` (given by the caller) or ``"default"`` (neither: mm).
    vertices : (V, 3) float64 array, m
    faces : (F, 3) int64 array
        Counter-clockwise seen from outside (winding fixed per body); degenerate faces removed.
    bodies : int
        Connected pieces (faces sharing vertices); their mass properties add.
    inverted_fixed : int
        Bodies whose winding was reversed.
    degenerate : int
        Zero-area triangles dropped.
    closed : bool
        Whether the surface passed the closed-surface test (always true unless loaded with
        ``allow_open=True``).
    warnings : tuple of str
        Sentences for the user, e.g. ``"reversed the winding of 1 of 2 bodies"``.
    segments : int or None
        Tessellation of a built-in shape (``None`` for a mesh file), so a run can be repeated.
    """

    name: str
    source: str
    units: str
    vertices: np.ndarray = field(repr=False)
    faces: np.ndarray = field(repr=False)
    units_source: str = "default"
    bodies: int = 1
    inverted_fixed: int = 0
    degenerate: int = 0
    closed: bool = True
    warnings: tuple[str, ...] = ()
    segments: int | None = None

    @cached_property
    def triangles(self) -> np.ndarray:
        """(F, 3, 3) float64 corners in metres, read-only; computed once, then kept."""
        triangles = self.vertices[self.faces]
        triangles.setflags(write=False)
        return triangles

    @cached_property
    def integrals(self) -> SurfaceIntegrals:
        """Area, volume, first and second moments (m), about the bounding-box centre.

        Computed once; :func:`load_part` hands over the ones its checks already summed (so
        ``massprops.analyze`` makes no second pass over the faces). A copy made with
        ``dataclasses.replace`` computes its own.
        """
        low, high = mesh.bounding_box(self.vertices)
        return face_integrals(self.vertices, 0.5 * (low + high), faces=self.faces).integrals


# ------------------------------------------------------------------------------------------
# the built-in T-handle


def build_t_handle(
    diameter: float = T_HANDLE_DIAMETER,
    stem_length: float = T_HANDLE_STEM_LENGTH,
    bar_length: float = T_HANDLE_BAR_LENGTH,
    segments: int = DEFAULT_SEGMENTS,
    units: str = "mm",
) -> Part:
    """The T-handle of the article (physics.md §1): the union of two solid cylinders.

    Parameters
    ----------
    diameter : float, m
        Of both cylinders.
    stem_length : float, m
        The stem runs along +x from the origin, x ∈ [0, stem_length].
    bar_length : float, m
        The crossbar runs along z, symmetric about the origin.
    segments : int
        Sides of each cylinder's polygon (inscribed in the circle).
    units : str
        The unit reports and :func:`write_stl` use (default mm, the article's); the geometry
        itself is in metres whatever it is.
    """
    import manifold3d

    if not (diameter > 0 and stem_length > 0 and bar_length > 0):
        raise MeshtumbleError("t-handle: diameter and lengths must be positive")
    if segments < 3:
        raise MeshtumbleError(f"t-handle: needs at least 3 segments, got {segments}")
    radius = diameter / 2
    stem = manifold3d.Manifold.cylinder(stem_length, radius, radius, segments).rotate([0, 90, 0])
    bar = manifold3d.Manifold.cylinder(bar_length, radius, radius, segments, center=True)
    solid = stem + bar
    result = solid.to_mesh64()
    vertices = np.asarray(result.vert_properties, dtype=np.float64)[:, :3]
    faces = np.asarray(result.tri_verts, dtype=np.int64)
    return _checked_part(vertices, faces, name="t-handle", source="built-in", units=length_unit(units),
                         segments=int(segments))


#: built-in shape name -> builder taking ``segments=`` and ``units=``
BUILTIN_SHAPES = {"t-handle": build_t_handle}


# ------------------------------------------------------------------------------------------
# loading


def load_part(
    spec: str | os.PathLike,
    units: str = "mm",
    segments: int | None = None,
    *,
    allow_open: bool = False,
) -> Part:
    """A built-in shape (name, case-insensitive) or a mesh file, checked and in metres.

    Parameters
    ----------
    spec : str or path
        ``"t-handle"`` or a path to ``.stl`` (binary or ASCII), ``.obj``, ``.ply``, ``.off``,
        ``.glb``/``.gltf`` or ``.3mf``.
    units : str
        Length unit of the file's coordinates (mesh files carry none; CAD usually writes mm).
        For a built-in shape only the reporting unit (``Part.units``).
    segments : int, optional
        Tessellation of a built-in shape (default :data:`DEFAULT_SEGMENTS`); ignored for files.
    allow_open : bool
        Keep an open surface (with a warning, ``closed=False``) instead of refusing it. Its mass
        properties are then meaningless; for inspection only.

    Raises
    ------
    MeshtumbleError
        ``<path>: <problem>`` for anything that cannot give a solid.
    """
    scale = length_scale(units)
    text = os.fspath(spec)
    builder = BUILTIN_SHAPES.get(text.strip().lower())
    if builder is not None:
        return builder(segments=DEFAULT_SEGMENTS if segments is None else segments, units=units)

    path = Path(text)
    if not path.exists():
        known = ", ".join(BUILTIN_SHAPES)
        raise MeshtumbleError(f"{text}: no such file (and not a built-in shape: {known})")
    if path.is_dir():
        raise MeshtumbleError(f"{text}: is a directory, not a mesh file")
    suffix = path.suffix.lower()
    if suffix == ".stl":
        soup = read_stl(path)
    elif suffix in TRIMESH_FORMATS:
        soup = _read_with_trimesh(path)
        soup += 0.0  # -0.0 -> +0.0, as read_stl: equal points get equal bits
    else:
        known = ", ".join([".stl", *TRIMESH_FORMATS])
        raise MeshtumbleError(f"{text}: unknown mesh format {suffix or '(no extension)'!r} "
                              f"(known: {known})")
    if len(soup) == 0:
        raise MeshtumbleError(f"{text}: contains no triangles")

    welded = mesh.weld(soup, overwrite_input=True, signed_zeros=False)
    if not np.isfinite(welded.vertices).all():
        raise MeshtumbleError(f"{text}: coordinates contain NaN or infinity")
    vertices = welded.vertices.astype(np.float64)  # the one float32 -> float64 conversion
    vertices *= scale
    bounds = mesh.bounding_box(vertices)
    reference = 0.5 * (bounds[0] + bounds[1])
    # the surface integrals straight from the soup (sequential reads, no gather: its corners,
    # scaled, are bitwise those of vertices[faces]), on a second thread while this one finds
    # the bodies and balances the edges; numpy releases the GIL in its loops
    with ThreadPoolExecutor(max_workers=1) as pool:
        face_pass = pool.submit(
            face_integrals, soup, reference, scale=scale, tetra_volumes=True, zero_area=True
        )
        return _checked_part(
            vertices, welded.faces, name=path.stem, source=text, units=units,
            allow_open=allow_open, face_pass=face_pass.result, weld=welded, bounds=bounds,
        )


def read_stl(path: str | os.PathLike) -> np.ndarray:
    """Triangle corners (n, 3, 3) of a binary or ASCII STL, float32, in the file's unit.

    C-contiguous, with ``-0.0`` turned into ``0.0`` (so equal points have equal bits: the weld
    needs no pass of its own). Binary is recognised by its size: 84 + 50·n bytes for the n in its header (a binary file may
    well begin with ``solid``). Anything else beginning with ``solid`` is read as ASCII.
    """
    path = Path(path)
    size = _file_size(path)
    try:
        with open(path, "rb") as stream:
            head = stream.read(_STL_HEADER_BYTES)
            if size >= _STL_HEADER_BYTES:
                count = int(np.frombuffer(head, dtype="<u4", count=1, offset=80)[0])
                if _STL_HEADER_BYTES + STL_RECORD.itemsize * count == size:
                    return _binary_stl_corners(path, stream, count)
            if head.lstrip()[:5].lower() == b"solid":
                stream.seek(0)
                return _parse_ascii_stl(path, stream.read())
    except OSError as exc:
        raise MeshtumbleError(f"{path}: cannot read: {exc.strerror or exc}") from None
    if size < _STL_HEADER_BYTES:
        raise MeshtumbleError(f"{path}: too short for an STL ({size} bytes)")
    expected = _STL_HEADER_BYTES + STL_RECORD.itemsize * count
    raise MeshtumbleError(
        f"{path}: not a valid STL: binary header announces {count} triangles "
        f"({expected} bytes) but the file has {size} bytes (truncated or garbage)"
    )


def _binary_stl_corners(path: Path, stream, count: int) -> np.ndarray:
    """The corners of ``count`` binary records, copied straight out of a read-only mapping.

    Mapping the file instead of reading it into a 50-byte-record buffer saves that buffer (and
    the page faults of filling it: in a fresh process the copy out of the page cache costs less
    than a third of ``np.fromfile``).
    """
    mapping = mmap.mmap(stream.fileno(), 0, access=mmap.ACCESS_READ)
    try:
        try:
            records = np.frombuffer(mapping, dtype=STL_RECORD, count=count, offset=_STL_HEADER_BYTES)
        except ValueError:  # the file shrank since its size was taken
            raise MeshtumbleError(f"{path}: truncated while reading") from None
        corners = np.add(records["corners"], np.float32(0.0))  # a copy; -0.0 -> 0.0
        del records
    finally:
        mapping.close()
    return corners


def _file_size(path: Path) -> int:
    try:
        return path.stat().st_size
    except OSError as exc:
        raise MeshtumbleError(f"{path}: cannot read: {exc.strerror or exc}") from None


_ASCII_VERTEX = re.compile(rb"vertex\s+(\S+)\s+(\S+)\s+(\S+)")


def _parse_ascii_stl(path: Path, data: bytes) -> np.ndarray:
    """Corners (n, 3, 3) float32 of ASCII STL text (``vertex x y z`` lines, 3 per facet)."""
    if b"\0" in data:
        raise MeshtumbleError(f"{path}: not a valid STL: begins with 'solid' but is not text")
    numbers = _ASCII_VERTEX.findall(data)
    facets = len(re.findall(rb"\bendloop\b", data))
    if len(numbers) != 3 * facets:
        raise MeshtumbleError(
            f"{path}: malformed ASCII STL: {len(numbers)} vertices in {facets} facets"
        )
    try:
        corners = np.array(numbers, dtype=np.bytes_).astype(np.float64)
    except ValueError:
        raise MeshtumbleError(f"{path}: malformed ASCII STL: a vertex coordinate is not a number") from None
    if corners.size and np.abs(corners).max(initial=0.0) > np.finfo(np.float32).max:
        raise MeshtumbleError(f"{path}: coordinates contain NaN or infinity")
    corners = corners.astype(np.float32).reshape(-1, 3, 3)
    corners += np.float32(0.0)  # -0.0 -> 0.0
    return corners


def _read_with_trimesh(path: Path) -> np.ndarray:
    """Triangle corners (n, 3, 3) float64 of any format trimesh reads; scenes are flattened."""
    import trimesh

    try:
        loaded = trimesh.load(str(path), process=False)
    except Exception as exc:  # a third-party parser: any failure means "cannot read this file"
        reason = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise MeshtumbleError(f"{path}: cannot read as {path.suffix.lower()}: {reason}") from None
    if isinstance(loaded, trimesh.Scene):
        meshes = [g for g in loaded.dump() if isinstance(g, trimesh.Trimesh)]
    else:
        meshes = [loaded] if isinstance(loaded, trimesh.Trimesh) else []
    if not meshes:
        raise MeshtumbleError(f"{path}: contains no triangle mesh")
    return np.concatenate([np.asarray(m.triangles, dtype=np.float64) for m in meshes])


# ------------------------------------------------------------------------------------------
# checks


def _checked_part(
    vertices: np.ndarray,
    faces: np.ndarray,
    *,
    name: str,
    source: str,
    units: str,
    allow_open: bool = False,
    face_pass=None,
    weld: mesh.Weld | None = None,
    bounds: tuple[np.ndarray, np.ndarray] | None = None,
    segments: int | None = None,
) -> Part:
    """Check an indexed surface in metres and fix what can be fixed; see the module docstring.

    ``face_pass``, if given, returns the :class:`~meshtumble.core.triangles.FacePass` of these
    faces about the bounding-box centre, with ``tetra_volumes`` and ``zero_area`` (e.g. the
    ``result`` of a future computing it from the soup); ``weld`` lends its corners grouped by
    vertex to the body search; ``bounds`` is the bounding box of ``vertices``.
    """
    where = source if source != "built-in" else name
    if len(faces) == 0:
        raise MeshtumbleError(f"{where}: contains no triangles")
    warnings: list[str] = []
    low, high = mesh.bounding_box(vertices) if bounds is None else bounds
    reference = 0.5 * (low + high)
    n_vertices = len(vertices)
    # combinatorics first (while face_pass may still be running on another thread)
    corners, starts = (weld.corners, weld.starts) if weld is not None else (None, None)
    bodies, labels = mesh.face_components(faces, n_vertices, corners, starts)
    balanced = mesh.edges_balanced(faces, n_vertices)
    repeated = mesh.repeated_vertex_faces(faces)
    if face_pass is None:
        sums = face_integrals(vertices, reference, faces=faces, tetra_volumes=True, zero_area=True)
    else:
        sums = face_pass()
    integrals = sums.integrals
    volume = integrals.volume

    closure = mesh.closure_from_sums(
        vertices, faces, integrals.area, sums.vector_area, volume, reference,
        balanced=balanced, bounds=(low, high),
    )
    if not closure.closed:
        how_open = (
            f"{closure.unpaired_edges} unpaired edges, vector-area residual "
            f"{closure.vector_area_residual:.1e} of the total area"
        )
        if not allow_open:
            raise MeshtumbleError(f"{where}: surface is not closed ({how_open})")
        warnings.append(f"the surface is not closed ({how_open}); its mass properties are wrong")
    if closure.t_junction_edges:
        warnings.append(f"closed across T-junctions ({closure.t_junction_edges} edges split)")

    if bodies > 1:
        body_volumes = mesh.body_sums(labels, bodies, sums.tetra_volumes) / 6.0
    else:
        body_volumes = np.array([volume])
    depths = mesh.nesting_depths(vertices, faces, labels, bodies)
    wanted_sign = np.where(depths % 2 == 0, 1.0, -1.0)  # a cavity of a hollow part is negative
    flip = np.sign(body_volumes) == -wanted_sign
    inverted = int(np.count_nonzero(flip))
    if inverted:
        faces = faces.copy()
        if inverted == bodies:
            faces[:, [1, 2]] = faces[:, [2, 1]]
            integrals = integrals.reversed()  # exact: (c − a) × (b − a) = −(b − a) × (c − a)
        else:
            flip_faces = flip[labels]
            faces[flip_faces] = faces[flip_faces][:, [0, 2, 1]]
            integrals = face_integrals(vertices, reference, faces=faces).integrals
        body_volumes = np.where(flip, -body_volumes, body_volumes)
        warnings.append(f"reversed the winding of {inverted} of {bodies} "
                        f"bod{'y' if bodies == 1 else 'ies'}")
    cavities = int(np.count_nonzero(depths % 2))
    if cavities:
        warnings.append(f"{cavities} of {bodies} bodies are cavities inside others (kept as voids)")
    if bodies > 1:
        warnings.append(f"{bodies} separate bodies; their mass properties are summed")

    volume = float(body_volumes.sum())
    extent = float(np.linalg.norm(high - low))
    if not volume > 1e-12 * extent**3:
        raise MeshtumbleError(f"{where}: encloses no volume ({volume:.3g} m³)")

    # zero-area faces add exactly nothing to the integrals, which therefore stand without them
    degenerate = repeated | sums.zero_area
    n_degenerate = int(np.count_nonzero(degenerate))
    if n_degenerate:
        faces = faces[~degenerate]
        warnings.append(f"ignored {n_degenerate} zero-area triangle{'s' * (n_degenerate != 1)}")

    part = Part(
        name=name,
        source=source,
        units=units,
        vertices=vertices,
        faces=faces,
        bodies=bodies,
        inverted_fixed=inverted,
        degenerate=n_degenerate,
        closed=bool(closure.closed),
        warnings=tuple(warnings),
        segments=segments,
    )
    part.__dict__["integrals"] = integrals  # the cached_property, already known
    return part


# ------------------------------------------------------------------------------------------
# writing


def write_stl(path: str | os.PathLike, part: Part, *, overwrite: bool = False) -> Path:
    """Write ``part`` as a binary STL with coordinates in ``part.units``; return the path.

    STL carries no unit, so coordinates are written in the part's own unit (mm for the
    built-in T-handle), which is what CAD tools assume and what ``load_part(path,
    units=part.units)`` reads back. The header names the unit. Written to a temporary file in
    the same directory, then moved into place (:func:`meshtumble.outputs.atomic_output`); an
    existing file is refused unless ``overwrite``.
    """
    path = Path(path)
    with atomic_output(path, overwrite=overwrite) as temporary:  # refuses an existing file first
        triangles = part.triangles / LENGTH_M[part.units]
        records = np.zeros(len(triangles), dtype=STL_RECORD)
        records["corners"] = triangles
        normals = mesh.doubled_area_vectors(part.vertices, part.faces)
        lengths = np.linalg.norm(normals, axis=1, keepdims=True)
        records["normal"] = np.divide(normals, lengths, out=np.zeros_like(normals), where=lengths > 0)
        header = f"meshtumble {part.name} units={part.units}".encode("ascii", "replace")[:80]
        header = header.ljust(80, b" ") + np.uint32(len(records)).astype("<u4").tobytes()
        with open(temporary, "wb") as stream:
            stream.write(header)
            records.tofile(stream)
    return path
