"""Loading a part: a built-in shape by its name in :data:`meshtumble.shapes.SHAPES`, or a mesh file
through :data:`meshtumble.readers.READERS`, in metres and checked (:func:`load_part`)."""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

from ..core import mesh
from ..core.brep import BrepSummary, combined, tessellation_gap
from ..core.triangles import face_integrals
from ..errors import MeshtumbleError
from ..limits import check_memory
from ..plausibility import scaling_loss
from ..readers import MeshData, read_mesh, takes_option
from ..requests import SurfaceMethod
from ..units import DEFAULT_UNITS, length_scale, length_unit
from .checks import checked_part
from .part import Part
from .surfaces import OPEN_SURFACE_HINT

#: segments around each cylinder of the built-in T-handle: every central moment of inertia is
#: within 1e-4 (relative) of the exact solid's (measured: 2.6e-5; 256 segments give 1.05e-4); the
#: inscribed polygon loses ~(2π/N)²/6 of the area
DEFAULT_SEGMENTS = 512

#: largest |coordinate| (m) of a part: the second moments grow as length⁵, and 1e60⁵ stays far
#: inside float64's range (1e308), whatever the density
MAX_COORDINATE = 1e60

#: peak memory of loading a mesh file and checking it, per byte of the file, with a margin
#: (measured: a 100 MB binary STL of 2M triangles peaks at 4.1× its size, a 64 MB ASCII STL at
#: 2.6×); a file that would need more than the memory available is refused before it is read
LOAD_BYTES_PER_FILE_BYTE = 6


def load_part(
    spec: str | os.PathLike,
    units: str | None = None,
    segments: int | None = None,
    *,
    allow_open: bool = False,
    weld_tol: float | None = None,
    union: bool = False,
    strict: bool = False,
    deflection=None,
    units_by: str = "--units",
    surface: SurfaceMethod | None = None,
) -> Part:
    """A built-in shape (name, case-insensitive) or a mesh file, checked and in metres.

    Parameters
    ----------
    spec : str or path
        A key of :data:`meshtumble.shapes.SHAPES` (e.g. ``"t-handle"``) or a path to a file of a
        suffix in :data:`meshtumble.readers.READERS` (``.stl`` binary or ASCII, ``.obj``,
        ``.ply``, ``.off``, ``.glb``/``.gltf``, ``.3mf``, and any format registered there).
    units : str, optional
        Length unit of the file's coordinates. A unit the file declares (3MF ``unit``, glTF's
        metres) is used when this is ``None``; an explicit unit that contradicts the file wins,
        with a warning. Neither: :data:`~meshtumble.units.DEFAULT_UNITS` (mm, what CAD usually writes to STL),
        with a warning if the part's size is implausible in it. ``Part.units_source`` says which.
        For a built-in shape only the reporting unit.
    segments : int, optional
        Tessellation of a built-in shape (default :data:`DEFAULT_SEGMENTS`); ignored for files.
    allow_open : bool
        Keep an open surface (with a warning, ``closed=False``) instead of refusing it. Its mass
        properties are then meaningless; for inspection only.
    weld_tol : float, optional
        Ends of unpaired edges closer than this fraction of the bounding-box diagonal are merged
        (default :data:`~meshtumble.core.tolerances.WELD_TOLERANCE`, 1e-10).
    union : bool
        Take the solid by the winding rules where surfaces cross or bodies overlap (manifold3d's
        boolean union) instead of counting their common volume twice.
    strict : bool
        Refuse a part whose surfaces cross or whose bodies overlap (a B-rep's solids, by its
        reader's option ``strict``).
    deflection : meshtumble.requests.Deflection, optional
        Tessellation of a B-rep file (STEP, IGES, BREP); refused for other files.
    units_by : str
        Who gave ``units``, as the warning says it when they contradict the file's own unit
        (an assembly's ``[[part]] units``).
    surface : meshtumble.requests.SurfaceMethod, optional
        How a surface that is not a clean solid gets mass properties (``--hull``, ``--shell``,
        ``--fill-holes``: :data:`meshtumble.geometry.surfaces.SURFACE_METHODS`); mesh files only.

    Returns
    -------
    Part
        Checked, in metres, with its surface integrals (and, read from a B-rep, ``brep``: the
        exact integrals its mass properties come from).

    Raises
    ------
    MeshtumbleError
        ``<path>: <problem>`` for anything that cannot give a solid.
    """
    if units is not None:
        length_unit(units)
    text = os.fspath(spec)
    from ..shapes import SHAPES  # lazily: the shapes package builds its parts with checked_part

    shape = SHAPES.get(text.strip().lower())
    if shape is not None:
        if deflection is not None or surface is not None:
            option = "--deflection" if deflection is not None else surface.option  # type: ignore[union-attr]
            raise MeshtumbleError(f"{text}: {option} applies to files, not to a built-in shape (a solid already)")
        return shape.builder(
            segments=DEFAULT_SEGMENTS if segments is None else segments, units=DEFAULT_UNITS if units is None else units
        )

    data, _, make = _read_file(
        text,
        units,
        deflection,
        strict,
        allow_open=allow_open,
        weld_tol=weld_tol,
        union=union,
        units_by=units_by,
        surface=surface,
        instances=True,
    )
    if data.instances is not None:
        part = _instanced(make, data, text)
    else:
        part = make(data.triangles, Path(text).stem, text, combined(data.brep) if data.brep else None)
    if data.brep and len(data.body_names) > 1:  # a CAD assembly read as one part
        shown = ", ".join(repr(n) for n in data.body_names[:4]) + (", ..." if len(data.body_names) > 4 else "")
        note = (
            f"{len(data.body_names)} parts in the file's product structure ({shown}) taken as one part of one "
            f"material; --material-map gives each its own material and results"
        )
        part = dataclasses.replace(part, warnings=(*part.warnings, note))
    return part


def load_objects(
    spec: str | os.PathLike,
    units: str | None = None,
    *,
    allow_open: bool = False,
    weld_tol: float | None = None,
    union: bool = False,
    strict: bool = False,
    max_objects: int | None = None,
    deflection=None,
    surface: SurfaceMethod | None = None,
) -> list[tuple[str, np.ndarray, Part]]:
    """The named objects of a scene file (3MF, glTF, OBJ, ASCII STL), each checked as a solid of its own.

    The file is read once (:func:`meshtumble.readers.read_mesh`); each body it names
    (:attr:`MeshData.body_names`) is welded and checked on its own, exactly as :func:`load_part`
    checks a whole file, and its refusals name the file and the object. A file of one object gives
    one entry named by the file's stem.

    Parameters
    ----------
    spec : str or path
        A mesh file.
    units, allow_open, weld_tol, union, strict, deflection, surface
        As for :func:`load_part`.
    max_objects : int, optional
        Refuse a file of more named objects than this, before any is checked.

    Returns
    -------
    list of (str, ndarray (4, 4), Part)
        Each object's name (as the file gives it; not necessarily unique), its placement in the
        file (the node or build-item transform, acting on column vectors, translation in metres;
        the identity where the format has none; already applied to the part's vertices) and
        its checked part, in metres.
    """
    if units is not None:
        length_unit(units)
    text = os.fspath(spec)
    data, units, make = _read_file(
        text, units, deflection, allow_open=allow_open, weld_tol=weld_tol, union=union, strict=strict, surface=surface
    )
    if not data.body_names or data.body_of_triangle is None:
        whole = combined(data.brep) if data.brep else None
        return [(Path(text).stem, np.eye(4), make(data.triangles, Path(text).stem, text, whole))]
    if max_objects is not None and len(data.body_names) > max_objects:
        raise MeshtumbleError(f"{text}: {len(data.body_names)} named objects, more than the {max_objects} allowed")
    scale = length_scale(units)
    body_of = data.body_of_triangle
    order = np.argsort(body_of, kind="stable")
    starts = np.searchsorted(body_of[order], np.arange(len(data.body_names) + 1))
    transforms = data.body_transforms or (np.eye(4),) * len(data.body_names)
    objects = []
    for i, name in enumerate(data.body_names):
        placement = np.array(transforms[i], dtype=np.float64)
        placement[:3, 3] *= scale
        soup = np.ascontiguousarray(data.triangles[order[starts[i] : starts[i + 1]]])
        brep = data.brep[i] if data.brep else None
        part = make(soup, name, f"{text} (object {name!r})", brep)
        color = data.body_colors[i] if data.body_colors else None
        objects.append((name, placement, part if color is None else dataclasses.replace(part, color=color)))
    return objects


def _instanced(make: Callable[[np.ndarray, str, str, BrepSummary | None], Part], data: MeshData, text: str) -> Part:
    """The part of a file of copies of one product (:attr:`MeshData.instances`): the product's
    soup checked once (against one copy's B-rep: volume and area are those of every copy), then
    :func:`~meshtumble.geometry.instances.instanced_part` at the placements, with the file's B-rep."""
    from .instances import instanced_part

    one = make(data.triangles, Path(text).stem, text, data.brep[0])
    scale = length_scale(one.units)
    placements = np.array(data.instances, dtype=np.float64)
    placements[:, :3, 3] *= scale
    bodies = one.bodies * len(placements)
    said = [w for w in one.warnings if not w.endswith(" separate bodies; their mass properties are summed")]
    said += [f"its tessellation: {bodies} separate bodies; their mass properties are summed"] if bodies > 1 else []
    whole = dataclasses.replace(one, brep=combined(data.brep).scaled(scale), warnings=tuple(said))
    return instanced_part(whole, placements)


def _read_file(
    text: str,
    units: str | None,
    deflection,
    strict: bool = False,
    *,
    units_by: str = "--units",
    instances: bool = False,
    **checks,
) -> tuple[MeshData, str, Callable[[np.ndarray, str, str, BrepSummary | None], Part]]:
    """A mesh file read (memory checked first): what it holds, its unit, and ``make(soup, name,
    source, brep)``, :func:`part_from_soup` of a soup of it with its unit, where that unit came
    from, its warnings (with a note when ``units`` contradicts the file's) and ``checks``, given
    ``brep`` (the file's unit) scaled to metres. ``instances``: a reader that can give a file of
    copies of one product as the product and its placements (:attr:`MeshData.instances`) does."""
    path = Path(text)
    if not os.path.lexists(path):
        from ..shapes import SHAPES

        raise MeshtumbleError(f"{text}: no such file (and not a built-in shape: {', '.join(SHAPES)})")
    try:
        size = os.stat(path).st_size
    except OSError:
        size = 0  # read_mesh says what is wrong with it
    from ..cad import CAD_BYTES_PER_FILE_BYTE, CAD_FORMATS

    per_byte = CAD_BYTES_PER_FILE_BYTE if path.suffix.lower() in CAD_FORMATS else LOAD_BYTES_PER_FILE_BYTE
    check_memory(text, per_byte * size)  # before anything is read
    # refuses what is not a regular file (a loop of links, a FIFO...) first, and a deflection for a mesh;
    # a reader that fuses solids itself (a B-rep's, exactly) is asked to
    fuses = checks.get("union") and takes_option(path, "union")
    strictly = strict and takes_option(path, "strict")
    copies = True if instances and takes_option(path, "instances") else None
    data = read_mesh(
        path, deflection=deflection, union=True if fuses else None, strict=True if strictly else None, instances=copies
    )
    # a reader that takes ``strict`` judges the overlaps of its exact solids; the checks, those of a mesh
    checks["strict"] = strict and not takes_option(path, "strict")
    if len(data.triangles) == 0:
        raise MeshtumbleError(f"{text}: contains no triangles")
    notes = list(data.warnings)
    if units is None:
        units, units_source = (data.unit, "file") if data.unit else (DEFAULT_UNITS, "default")
    else:
        units_source = "option"
        if data.unit and data.unit != units:
            notes.append(
                f"the file declares its lengths in {data.unit}; read in {units} as {units_by} asks"
                f" ({units_by} wins over the file's unit)"
            )
    found: str = units

    def make(soup: np.ndarray, name: str, source: str, brep: BrepSummary | None = None) -> Part:
        def checked(**more) -> Part:
            given = {**checks, **more}
            return part_from_soup(
                soup, name=name, source=source, units=found, units_source=units_source, notes=tuple(notes), **given
            )

        if brep is None:
            return checked()
        if checks.get("surface") is not None:  # the B-rep is the exact solid; its facets are not the part
            raise MeshtumbleError(f"{source}: {checks['surface'].option} applies to mesh files, not to a B-rep's solid")
        try:  # the reader judged its solids' overlaps exactly: the facets' crossings are not looked for
            part = checked(crossings=False)
        except MeshtumbleError as refusal:  # BRepMesh's facets may not meet (cracks between faces):
            if "surface is not closed" not in str(refusal):  # the B-rep's integrals need none of them
                raise
            part = checked(allow_open=True, crossings=False)
            said = str(refusal).split(": surface is not closed: ", 1)[-1].removesuffix(f"; {OPEN_SURFACE_HINT}")
            opened = (
                f"its tessellation is not closed ({said}): the mass properties are the B-rep's, exact; what "
                f"needs triangles (recording, video, exports) gets these open facets"
            )
            return dataclasses.replace(
                part,
                brep=brep.scaled(length_scale(found)),
                warnings=(*notes, opened, *(w for w in part.warnings if w not in notes and "not closed" not in w)),
            )
        brep = brep.scaled(length_scale(found))
        gap = tessellation_gap(part.integrals.volume, brep)
        if gap is not None:
            to_unit = length_scale(found) ** 3
            raise MeshtumbleError(
                f"{source}: its B-rep encloses {brep.integrals.volume / to_unit:.6g} {found}³ but its own facets "
                f"{part.integrals.volume / to_unit:.6g} {found}³ ({gap:+.2%}, more than the deflection allows): "
                f"the B-rep is not a valid solid (faces missing, repeated or turned the wrong way)"
            )
        return dataclasses.replace(part, brep=brep, warnings=tuple(_of_tessellation(part.warnings, notes)))

    return data, units, make


def _of_tessellation(warnings: tuple[str, ...], notes: list[str]) -> list[str]:
    """A B-rep part's warnings: the reader's as they are, the mesh checks' said of its tessellation
    (its mass properties come from the B-rep, which the facets were just found to agree with)."""
    return [w if w in notes else f"its tessellation: {w}" for w in warnings]


def part_from_soup(
    soup: np.ndarray,
    *,
    name: str,
    source: str,
    units: str,
    units_source: str,
    notes: tuple[str, ...] = (),
    allow_open: bool = False,
    weld_tol: float | None = None,
    union: bool = False,
    strict: bool = False,
    surface: SurfaceMethod | None = None,
    crossings: bool = True,
) -> Part:
    """A triangle soup (n, 3, 3) in ``units`` welded, scaled to metres and checked (:func:`load_part`'s
    work after reading); refusals start with ``source``. With ``surface``, the part its method
    makes of the welded surface (:func:`meshtumble.geometry.surfaces.surface_part`); without
    ``crossings``, surfaces that cross are not looked for (a B-rep's facets)."""
    if len(soup) == 0:
        raise MeshtumbleError(f"{source}: contains no triangles")
    if surface is not None and union:
        raise MeshtumbleError(f"{source}: --union and {surface.option} are two ways to make the solid: choose one")
    scale = length_scale(units)
    welded = mesh.weld(soup, overwrite_input=True, signed_zeros=False)
    if not np.isfinite(welded.vertices).all():
        raise MeshtumbleError(f"{source}: coordinates contain NaN or infinity")
    vertices = welded.vertices.astype(np.float64)  # the one float32 -> float64 conversion
    vertices *= scale
    bounds = mesh.bounding_box(vertices)
    largest = float(np.max(np.abs(bounds)))
    if not largest <= MAX_COORDINATE:
        raise MeshtumbleError(
            f"{source}: coordinates up to {largest:.4g} m in {units}: too large for a "
            f"part (its mass-property integrals would overflow); check --units"
        )
    if surface is not None:
        return _surface_part(
            vertices,
            welded.faces,
            surface,
            dict(name=name, source=source, units=units),
            units_source,
            notes,
            weld_tol,
            strict,
        )
    reference = 0.5 * (bounds[0] + bounds[1])
    # the surface integrals straight from the soup (sequential reads, no gather: its corners,
    # scaled, are bitwise those of vertices[faces]), on a second thread while this one finds
    # the bodies and balances the edges; numpy releases the GIL in its loops
    with ThreadPoolExecutor(max_workers=1) as pool:
        face_pass = pool.submit(face_integrals, soup, reference, scale=scale, tetra_volumes=True, zero_area=True)
        part = checked_part(
            vertices,
            welded.faces,
            name=name,
            source=source,
            units=units,
            units_source=units_source,
            notes=tuple(notes),
            allow_open=allow_open,
            face_pass=face_pass.result,
            weld=welded,
            bounds=bounds,
            weld_tol=weld_tol,
            union=union,
            strict=strict,
            crossings=crossings,
        )
    lost = scaling_loss(soup, scale, part.integrals.area, part.integrals.volume)
    return part if not lost else dataclasses.replace(part, warnings=(*part.warnings, *lost))


def _surface_part(vertices, faces, request, named: dict, units_source: str, notes, weld_tol, strict) -> Part:
    """The part ``request`` (a :class:`~meshtumble.requests.SurfaceMethod`) makes of the welded
    surface (m) once its cracks are welded, repeats dropped and winding made consistent
    (:func:`~meshtumble.geometry.repairs.repaired_surface`); a solid it builds gets
    :func:`checked_part` with the part's own options."""
    from .repairs import repaired_surface
    from .surfaces import Surface, surface_part

    faces, repairs = repaired_surface(vertices, faces, weld_tol=weld_tol, units=named["units"])

    def checked(solid_vertices: np.ndarray, solid_faces: np.ndarray, union: bool = False) -> Part:
        return checked_part(
            solid_vertices,
            solid_faces,
            **named,
            units_source=units_source,
            notes=(*notes, *repairs),
            weld_tol=weld_tol,
            union=union,
            strict=strict,
        )

    surface = Surface(
        vertices, faces, **named, units_source=units_source, notes=(*notes, *repairs), checked=checked, strict=strict
    )
    return surface_part(surface, request)
