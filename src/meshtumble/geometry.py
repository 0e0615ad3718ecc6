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

import dataclasses
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np
from scipy import sparse
from scipy.sparse import csgraph

from .core import mesh, topology
from .core import nesting as nest
from .core.triangles import SurfaceIntegrals, face_integrals
from .errors import MeshtumbleError
from .options import WELD_TOLERANCE, check_memory
from .outputs import atomic_output
from .readers import STL_RECORD, read_mesh
from .units import LENGTH_M, length_scale, length_unit

#: segments around each cylinder of the built-in T-handle: every central moment of inertia is
#: within 1e-4 (relative) of the exact solid's (measured: 2.6e-5; 256 segments give 1.05e-4); the
#: inscribed polygon loses ~(2π/N)²/6 of the area
DEFAULT_SEGMENTS = 512

#: welded corners that moved by less than this fraction of the part's size leave the integrals of
#: the soup standing (they change by less than that, relatively)
SOUP_INTEGRALS_STAND = 1e-12

#: largest |coordinate| (m) of a part: the second moments grow as length⁵, and 1e60⁵ stays far
#: inside float64's range (1e308), whatever the density
MAX_COORDINATE = 1e60

#: peak memory of loading a mesh file and checking it, per byte of the file, with a margin
#: (measured: a 100 MB binary STL of 2M triangles peaks at 4.1× its size, a 64 MB ASCII STL at
#: 2.6×); a file that would need more than the memory available is refused before it is read
LOAD_BYTES_PER_FILE_BYTE = 6

#: length unit of a mesh file that declares none, when none is given
DEFAULT_UNITS = "mm"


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
# the built-in shapes live in meshtumble.shapes (the registry SHAPES); imported lazily, since
# their builders make their parts with _checked_part


def __getattr__(name: str):
    """``build_t_handle``, re-exported lazily from :mod:`meshtumble.shapes` (no import cycle)."""
    if name == "build_t_handle":
        from .shapes import build_t_handle

        return build_t_handle
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


# ------------------------------------------------------------------------------------------
# loading


def load_part(
    spec: str | os.PathLike,
    units: str | None = None,
    segments: int | None = None,
    *,
    allow_open: bool = False,
    weld_tol: float | None = None,
    union: bool = False,
) -> Part:
    """A built-in shape (name, case-insensitive) or a mesh file, checked and in metres.

    Parameters
    ----------
    spec : str or path
        ``"t-handle"`` or a path to ``.stl`` (binary or ASCII), ``.obj``, ``.ply``, ``.off``,
        ``.glb``/``.gltf`` or ``.3mf``.
    units : str, optional
        Length unit of the file's coordinates. A unit the file declares (3MF ``unit``, glTF's
        metres) is used when this is ``None``; an explicit unit that contradicts the file wins,
        with a warning. Neither: :data:`DEFAULT_UNITS` (mm, what CAD usually writes to STL),
        with a warning if the part's size is implausible in it. ``Part.units_source`` says which.
        For a built-in shape only the reporting unit.
    segments : int, optional
        Tessellation of a built-in shape (default :data:`DEFAULT_SEGMENTS`); ignored for files.
    allow_open : bool
        Keep an open surface (with a warning, ``closed=False``) instead of refusing it. Its mass
        properties are then meaningless; for inspection only.
    weld_tol : float, optional
        Ends of unpaired edges closer than this fraction of the bounding-box diagonal are merged
        (default :data:`~meshtumble.options.WELD_TOLERANCE`, 1e-10).
    union : bool
        Merge overlapping solids with a boolean union (manifold3d) instead of counting their
        common volume twice.

    Raises
    ------
    MeshtumbleError
        ``<path>: <problem>`` for anything that cannot give a solid.
    """
    if units is not None:
        length_unit(units)
    text = os.fspath(spec)
    from .shapes import SHAPES  # lazily: the shapes package builds its parts with _checked_part

    shape = SHAPES.get(text.strip().lower())
    if shape is not None:
        return shape.builder(
            segments=DEFAULT_SEGMENTS if segments is None else segments, units=DEFAULT_UNITS if units is None else units
        )

    path = Path(text)
    if not os.path.lexists(path):
        raise MeshtumbleError(f"{text}: no such file (and not a built-in shape: {', '.join(SHAPES)})")
    try:
        size = os.stat(path).st_size
    except OSError:
        size = 0  # read_mesh says what is wrong with it
    check_memory(text, LOAD_BYTES_PER_FILE_BYTE * size)  # before anything is read
    data = read_mesh(path)  # refuses what is not a regular file (a loop of links, a FIFO...) first
    soup = data.triangles
    if len(soup) == 0:
        raise MeshtumbleError(f"{text}: contains no triangles")
    notes = list(data.warnings)
    if units is None:
        units, units_source = (data.unit, "file") if data.unit else (DEFAULT_UNITS, "default")
    else:
        units_source = "option"
        if data.unit and data.unit != units:
            notes.append(f"the file declares its lengths in {data.unit}; read in {units} as --units asks")
    scale = length_scale(units)

    welded = mesh.weld(soup, overwrite_input=True, signed_zeros=False)
    if not np.isfinite(welded.vertices).all():
        raise MeshtumbleError(f"{text}: coordinates contain NaN or infinity")
    vertices = welded.vertices.astype(np.float64)  # the one float32 -> float64 conversion
    vertices *= scale
    bounds = mesh.bounding_box(vertices)
    largest = float(np.max(np.abs(bounds)))
    if not largest <= MAX_COORDINATE:
        raise MeshtumbleError(
            f"{text}: coordinates up to {largest:.4g} m in {units}: too large for a "
            f"part (its mass-property integrals would overflow); check --units"
        )
    reference = 0.5 * (bounds[0] + bounds[1])
    # the surface integrals straight from the soup (sequential reads, no gather: its corners,
    # scaled, are bitwise those of vertices[faces]), on a second thread while this one finds
    # the bodies and balances the edges; numpy releases the GIL in its loops
    with ThreadPoolExecutor(max_workers=1) as pool:
        face_pass = pool.submit(face_integrals, soup, reference, scale=scale, tetra_volumes=True, zero_area=True)
        return _checked_part(
            vertices,
            welded.faces,
            name=path.stem,
            source=text,
            units=units,
            units_source=units_source,
            notes=tuple(notes),
            allow_open=allow_open,
            face_pass=face_pass.result,
            weld=welded,
            bounds=bounds,
            weld_tol=weld_tol,
            union=union,
        )


# ------------------------------------------------------------------------------------------
# checks


def _checked_part(
    vertices: np.ndarray,
    faces: np.ndarray,
    *,
    name: str,
    source: str,
    units: str,
    units_source: str = "default",
    notes: tuple[str, ...] = (),
    allow_open: bool = False,
    face_pass=None,
    weld: mesh.Weld | None = None,
    bounds: tuple[np.ndarray, np.ndarray] | None = None,
    segments: int | None = None,
    weld_tol: float | None = None,
    union: bool = False,
) -> Part:
    """Check an indexed surface in metres and fix what can be fixed; see the module docstring.

    ``face_pass``, if given, returns the :class:`~meshtumble.core.triangles.FacePass` of these
    faces about the bounding-box centre, with ``tetra_volumes`` and ``zero_area`` (e.g. the
    ``result`` of a future computing it from the soup); ``weld`` lends its corners grouped by
    vertex to the body search; ``bounds`` is the bounding box of ``vertices``. ``weld_tol``
    (relative to the bounding-box diagonal, default :data:`WELD_TOLERANCE`) merges the ends of
    unpaired edges lying that close; ``union`` merges overlapping solids (manifold3d).
    """
    where = source if source != "built-in" else name
    if len(faces) == 0:
        raise MeshtumbleError(f"{where}: contains no triangles")
    weld_tol = WELD_TOLERANCE if weld_tol is None else float(weld_tol)
    if not (0 <= weld_tol < 1):
        raise MeshtumbleError(f"--weld-tol {weld_tol!r}: must be a fraction of the part's size in [0, 1)")
    warnings: list[str] = list(notes)
    low, high = mesh.bounding_box(vertices) if bounds is None else bounds
    reference = 0.5 * (low + high)
    diagonal = float(np.linalg.norm(high - low))
    unit_length = LENGTH_M[units]
    n_vertices = len(vertices)
    corners, starts = (weld.corners, weld.starts) if weld is not None else (None, None)
    bodies, labels = mesh.face_components(faces, n_vertices, corners, starts)
    flagged = topology.unbalanced_vertices(faces, n_vertices)
    balanced = not flagged.any()
    loose = None
    reintegrate = False  # once true, face_pass no longer describes ``faces``
    n_repeated = 0  # repeated faces, turned into zero-area ones below
    if not balanced:
        loose = topology.unbalanced_edges(faces, n_vertices, flagged)
        tolerance = weld_tol * diagonal
        mapping = topology.merge_within(vertices, loose.ravel(), tolerance)
        if mapping is not None:
            moved = np.flatnonzero(mapping != np.arange(n_vertices))
            bodies, labels = _join_bodies(faces, labels, bodies, moved, mapping[moved], n_vertices)
            # faces collapsed to an edge now name a vertex twice: dropped below as zero-area. The
            # integrals of the soup stand if no corner moved by more than 1e-12 of the part's
            # size (they change by less than that, relatively); else they are summed again
            shift = float(np.abs(vertices[moved] - vertices[mapping[moved]]).max())
            reintegrate = shift > SOUP_INTEGRALS_STAND * diagonal
            faces = mapping[faces]
            warnings.append(
                f"welded {len(moved)} vert{'ex' if len(moved) == 1 else 'ices'} lying within "
                f"{tolerance / unit_length:.1e} {units} "
                f"of another ({weld_tol:g} of the part's size; --weld-tol)"
            )
            # only edges at flagged vertices can be unbalanced, before or after merging them
            loose = topology.unbalanced_edges(faces, n_vertices, flagged)
        if len(loose):
            repeated = _repeated_faces(faces, flagged)
            if len(repeated):
                n_repeated = len(repeated)
                faces = faces.copy()
                faces[repeated] = faces[repeated][:, :1]  # a vertex thrice: dropped as zero-area
                reintegrate = True  # the soup counted them twice
                warnings.append(
                    f"ignored {len(repeated)} repeated triangle{'s' * (len(repeated) != 1)} "
                    f"(the same corners, the same way round, as another)"
                )
                loose = topology.unbalanced_edges(faces, n_vertices, flagged)
        if len(loose) and _has_misoriented_edges(loose, n_vertices):
            oriented = topology.orient_consistently(faces, n_vertices)
            if oriented.flipped:
                faces, reintegrate = oriented.faces, True
                warnings.append(
                    f"made the winding consistent: flipped {oriented.flipped} of {len(faces)} faces "
                    f"in {oriented.surfaces} surface{'s' * (oriented.surfaces != 1)}"
                )
                loose = topology.unbalanced_edges(faces, n_vertices)
        balanced = len(loose) == 0
    if reintegrate or face_pass is None:
        sums = face_integrals(vertices, reference, faces=faces, tetra_volumes=True, zero_area=True)
    else:
        sums = face_pass()
    integrals = sums.integrals
    volume = integrals.volume

    closure = topology.closure_from_sums(
        vertices,
        faces,
        integrals.area,
        sums.vector_area,
        volume,
        reference,
        balanced=balanced,
        bounds=(low, high),
        loose=loose,
    )
    extent = float((high - low).max())
    if bodies > 1:
        body_volumes = mesh.body_sums(labels, bodies, sums.tetra_volumes) / 6.0
    else:
        body_volumes = np.array([volume])
    # flat when the bodies together enclose nothing (an inside-out copy of a body does not)
    flat = float(np.abs(body_volumes).sum()) <= 1e-9 * integrals.area * extent
    if closure.unpaired_edges == 0 and flat:
        raise MeshtumbleError(
            f"{where}: encloses no volume ({volume / unit_length**3:.3g} {units}³ for "
            f"{integrals.area / unit_length**2:.3g} {units}² of surface: a two-sided surface, or sheets)"
        )
    if not closure.closed:
        if closure.unpaired_edges:
            gaps = topology.openings(vertices, _left_open(vertices, faces, loose, low, high))
            rims = f", the nearest rims {gaps.nearest_rims / unit_length:.3g} {units} apart" if gaps.loops > 1 else ""
            how_open = (
                f"{gaps.edges} boundary edges in {gaps.loops} hole{'s' * (gaps.loops != 1)} or "
                f"crack{'s' * (gaps.loops != 1)}, the widest spanning {gaps.widest / unit_length:.3g} {units}"
                f"{rims} (welded within {weld_tol * diagonal / unit_length:.1e} {units}; --weld-tol)"
            )
        else:
            how_open = (
                f"its edges pair up but its vector area does not vanish (residual "
                f"{closure.vector_area_residual:.1e} of the total area)"
            )
        if not allow_open:
            raise MeshtumbleError(f"{where}: surface is not closed: {how_open}")
        warnings.append(f"the surface is not closed ({how_open}); its mass properties are wrong")
    if closure.t_junction_edges:
        warnings.append(f"closed across T-junctions ({closure.t_junction_edges} edges split)")

    nesting = nest.body_nesting(vertices, faces, labels, bodies, body_volumes)
    windings = nest.interpret_windings(body_volumes, nesting.parent)
    if union and (windings.overlapping.any() or len(nesting.intersecting)):
        return _united(
            vertices,
            faces,
            labels,
            body_volumes,
            nesting,
            windings,
            where=where,
            warnings=warnings,
            name=name,
            source=source,
            units=units,
            units_source=units_source,
            segments=segments,
            weld_tol=weld_tol,
        )
    flip = windings.flip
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
        warnings.append(f"reversed the winding of {inverted} of {bodies} bod{'y' if bodies == 1 else 'ies'}")
    cavities = int(np.count_nonzero(windings.cavity))
    if cavities:
        warnings.append(
            f"{cavities} of {bodies} bodies are wound against the body enclosing them: cavities (kept as voids)"
        )
    overlapping = int(np.count_nonzero(windings.overlapping))
    if overlapping:
        warnings.append(
            f"{overlapping} of {bodies} bodies lie inside a body wound the same way: "
            f"overlapping solids, their common volume counted twice (--union merges them)"
        )
    if len(nesting.intersecting):
        pairs = len(nesting.intersecting)
        warnings.append(
            f"{pairs} pair{'s' * (pairs != 1)} of bodies intersect{'s' * (pairs == 1)}: "
            f"their common volume is counted twice (--union merges them)"
        )
    if bodies > 1:
        warnings.append(f"{bodies} separate bodies; their mass properties are summed")
    crowded = topology.non_manifold_edges(faces, n_vertices)
    if crowded and closure.closed:
        warnings.append(
            f"{crowded} non-manifold edge{'s' * (crowded != 1)} (shared by more than two faces); accepted, "
            f"as every edge is matched by one running the other way"
        )
    touching = crowded + (
        topology.pinched_bodies(faces, labels, bodies, n_vertices)
        if closure.closed and not closure.t_junction_edges
        else 0
    )
    if touching:
        warnings.append(
            "solids touch at an edge or a vertex, so they are taken as one body: whether they "
            "overlap and which way each is wound is not checked; the mass properties are right "
            "only if they do not overlap and all face outwards"
        )

    volume = float(body_volumes.sum())
    if not volume > 1e-12 * diagonal**3:
        raise MeshtumbleError(f"{where}: encloses no volume ({volume / unit_length**3:.3g} {units}³)")

    # zero-area faces add exactly nothing to the integrals, which therefore stand without them
    degenerate = mesh.repeated_vertex_faces(faces) | sums.zero_area
    n_degenerate = int(np.count_nonzero(degenerate))
    if n_degenerate:
        faces = faces[~degenerate]
        zero_area = n_degenerate - n_repeated  # the repeated ones are already told
        if zero_area:
            warnings.append(f"ignored {zero_area} zero-area triangle{'s' * (zero_area != 1)}")
    if units_source == "default":
        warnings.extend(_implausible_size(extent, units))

    part = Part(
        name=name,
        source=source,
        units=units,
        vertices=vertices,
        faces=faces,
        units_source=units_source,
        bodies=bodies,
        inverted_fixed=inverted,
        degenerate=n_degenerate,
        closed=bool(closure.closed),
        warnings=tuple(warnings),
        segments=segments,
    )
    part.__dict__["integrals"] = integrals  # the cached_property, already known
    return part


def _united(vertices, faces, labels, body_volumes, nesting, windings, *, where, warnings, **part):
    """The part with its overlapping solids merged by manifold3d's boolean union (``--union``).

    Each body becomes the region it bounds, wound outwards; a body's region is united with the
    regions of the bodies inside it wound the same way and loses those wound against it
    (recursively, so a solid inside a cavity stays solid); the outermost regions are united.
    The result is checked again from scratch.
    """
    import manifold3d

    count = len(body_volumes)
    children: list[list[int]] = [[] for _ in range(count)]
    for body, parent in enumerate(nesting.parent):
        if parent >= 0:
            children[parent].append(body)
    order = np.argsort(labels, kind="stable")
    starts = np.searchsorted(labels[order], np.arange(count + 1))
    regions = []
    for body in range(count):
        body_faces = faces[order[starts[body] : starts[body + 1]]]
        if body_volumes[body] < 0:
            body_faces = body_faces[:, [0, 2, 1]]
        used, local = np.unique(body_faces, return_inverse=True)
        solid = manifold3d.Manifold(
            manifold3d.Mesh64(
                vert_properties=np.ascontiguousarray(vertices[used], dtype=np.float64),
                tri_verts=np.ascontiguousarray(local.reshape(-1, 3), dtype=np.uint64),
            )
        )
        status = solid.status()
        if status != manifold3d.Error.NoError:
            raise MeshtumbleError(
                f"{where}: cannot --union: body {body + 1} of {count} is not a "
                f"valid solid for manifold3d ({status.name})"
            )
        regions.append(solid)

    def region(body: int):
        result = regions[body]
        for child in children[body]:
            if windings.overlapping[child]:
                result = result + region(child)
        for child in children[body]:
            if windings.cavity[child]:
                result = result - region(child)
        return result

    united = None
    for body in np.flatnonzero(nesting.parent < 0):
        united = region(int(body)) if united is None else united + region(int(body))
    merged = united.to_mesh64()
    new_vertices = np.asarray(merged.vert_properties, dtype=np.float64)[:, :3]
    new_faces = np.asarray(merged.tri_verts, dtype=np.int64)
    before = float(np.sum(np.abs(body_volumes)))
    result = _checked_part(np.ascontiguousarray(new_vertices), new_faces, **part)
    unit_length = LENGTH_M[result.units]
    note = (
        f"united {count} bodies with manifold3d's boolean union (--union): volume "
        f"{before / unit_length**3:.6g} {result.units}³ counted body by body, "
        f"{result.integrals.volume / unit_length**3:.6g} {result.units}³ united"
    )
    united_part = dataclasses.replace(result, warnings=(*warnings, note, *result.warnings))
    united_part.__dict__["integrals"] = result.integrals
    return united_part


#: with the default unit, a largest extent outside this range (m) is probably another unit
PLAUSIBLE_EXTENT = (0.5e-3, 20.0)


def _implausible_size(extent: float, units: str) -> list[str]:
    """A warning when a part read in the default unit is implausibly small or large."""
    shown = f"{extent / LENGTH_M[units]:.3g} {units}"
    if extent < PLAUSIBLE_EXTENT[0]:
        return [f"the part is only {shown} across: is it in metres? pass --units m"]
    if extent > PLAUSIBLE_EXTENT[1]:
        return [f"the part is {shown} across: is it in micrometres? pass --units um"]
    return []


def _join_bodies(faces, labels, bodies, moved, targets, n_vertices):
    """Bodies once the vertices ``moved`` (K,) merge into ``targets`` (K,): merging can only join
    bodies, so their labels are the components of a graph with one node per old body."""
    if bodies == 1:
        return bodies, labels
    body_of_vertex = np.zeros(n_vertices, dtype=np.int64)
    body_of_vertex[faces.ravel()] = np.repeat(labels, 3)
    links = sparse.coo_matrix(
        (np.ones(len(moved)), (body_of_vertex[moved], body_of_vertex[targets])), shape=(bodies, bodies)
    )
    count, joined = csgraph.connected_components(links, directed=False)
    return int(count), joined[labels].astype(labels.dtype)


def _repeated_faces(faces: np.ndarray, flagged: np.ndarray) -> np.ndarray:
    """Indices of faces that repeat an earlier face (same corners, same cyclic order), among the
    faces with two corners at vertices of unbalanced edges (a repeated face unbalances its edges)."""
    candidates = topology.faces_at(faces, flagged)
    if len(candidates) < 2:
        return np.empty(0, dtype=np.int64)
    f = faces[candidates]
    first = np.argmin(f, axis=1)  # rotate each so that its smallest vertex comes first
    rotated = f[np.arange(len(f))[:, None], (first[:, None] + np.arange(3)) % 3]
    _, keep = np.unique(rotated, axis=0, return_index=True)
    repeated = np.ones(len(f), dtype=bool)
    repeated[keep] = False
    return candidates[repeated]


def _has_misoriented_edges(loose: np.ndarray, n_vertices: int) -> bool:
    """Whether some unpaired edge u→v appears twice (two faces running it the same way)."""
    keys = np.minimum(loose[:, 0], loose[:, 1]) * np.int64(n_vertices) + np.maximum(loose[:, 0], loose[:, 1])
    keys.sort()
    return bool(np.any(keys[1:] == keys[:-1]))


def _left_open(vertices, faces, loose, low, high) -> np.ndarray:
    """The unpaired edges that stay unpaired across T-junctions."""
    if loose is None:
        loose = topology.unbalanced_edges(faces, len(vertices))
    tolerance = topology.T_JUNCTION_TOLERANCE * float(np.linalg.norm(high - low))
    return topology.cancel_directed_edges(topology.split_t_junctions(vertices, loose, tolerance), len(vertices))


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
