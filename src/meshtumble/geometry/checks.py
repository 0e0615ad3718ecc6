"""The checks of a surface in metres, and the repairs that can be made: :func:`checked_part`.

* closed surface (T-junctions accepted) — else refused, saying how open;
* inverted winding — fixed per body, with a warning; cavities of hollow parts are kept as voids;
* several bodies — all kept (their mass properties add), counted; overlapping or intersecting
  ones warned (or merged: ``union``, :mod:`meshtumble.geometry.union`);
* zero-area triangles — dropped and counted;
* no triangles, zero volume — refused.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np

from ..core import mesh, topology, weld
from ..core import nesting as nest
from ..core.crossings import find_crossings
from ..core.triangles import FacePass, face_integrals
from ..core.weld import coincident
from ..errors import MeshtumbleError
from ..plausibility import size_warnings
from ..units import LENGTH_M
from .part import Part
from .repairs import balance_edges, weld_fraction
from .surfaces import OPEN_SURFACE_HINT

#: the bodies enclose nothing (a two-sided surface, sheets) when the sum of their volumes' sizes
#: is at most this fraction of area × largest extent
FLAT_FRACTION = 1e-9

#: a solid whose volume differs from the counted one by less than this fraction is the same
#: (bodies that only touch: the boolean union's rounding)
SAME_VOLUME = 1e-12

#: a part encloses no volume when its volume is at most this fraction of its diagonal cubed
EMPTY_FRACTION = 1e-12


def checked_part(  # noqa: C901, PLR0912, PLR0915
    vertices: np.ndarray,
    faces: np.ndarray,
    *,
    name: str,
    source: str,
    units: str,
    units_source: str = "default",
    notes: tuple[str, ...] = (),
    allow_open: bool = False,
    face_pass: Callable[[], FacePass] | None = None,
    weld: mesh.Weld | None = None,
    bounds: tuple[np.ndarray, np.ndarray] | None = None,
    segments: int | None = None,
    weld_tol: float | None = None,
    union: bool = False,
    strict: bool = False,
    measure: bool = True,
    crossings: bool = True,
) -> Part:
    """Check an indexed surface in metres and fix what can be fixed; see the module docstring.

    Parameters
    ----------
    vertices : (V, 3) float64 array, m
    faces : (F, 3) int64 array
    name, source, units, units_source, segments
        The :class:`Part`'s fields; ``notes`` start its warnings.
    allow_open : bool
        Keep an open surface, with a warning, instead of refusing it.
    face_pass : callable, optional
        Returns the :class:`~meshtumble.core.triangles.FacePass` of these faces about the
        bounding-box centre, with ``tetra_volumes`` and ``zero_area`` (e.g. the ``result`` of a
        future computing it from the soup).
    weld : Weld, optional
        Lends its corners grouped by vertex to the body search.
    bounds : ((3,), (3,)) float64 arrays, m, optional
        The bounding box of ``vertices``.
    weld_tol : float, optional
        Relative to the bounding-box diagonal (default :data:`~meshtumble.core.tolerances.WELD_TOLERANCE`): the ends of
        unpaired edges lying that close are merged.
    union : bool
        Take the solid by the winding rules where surfaces cross or bodies overlap (manifold3d;
        :mod:`meshtumble.geometry.union`); else such a part is measured and warned.
    strict : bool
        Refuse a part whose surfaces cross or whose bodies overlap (``--strict``).
    measure : bool
        Measure the volume counted wrongly against the solid (False: a crossing is refused, touching
        accepted; for the check of a union's own result).
    crossings : bool
        Look for surfaces that cross and bodies that overlap (False: a B-rep's tessellation, whose
        solids' overlaps its reader judges exactly, and whose mass properties are the B-rep's).

    Raises
    ------
    MeshtumbleError
        ``<where>: <problem>`` for a surface that gives no solid.
    """
    where = source if source != "built-in" else name
    if len(faces) == 0:
        raise MeshtumbleError(f"{where}: contains no triangles")
    weld_tol = weld_fraction(weld_tol)
    low, high = mesh.bounding_box(vertices) if bounds is None else bounds
    reference = 0.5 * (low + high)
    diagonal = float(np.linalg.norm(high - low))
    unit_length = LENGTH_M[units]
    n_vertices = len(vertices)
    corners, starts = (weld.corners, weld.starts) if weld is not None else (None, None)
    bodies, labels = mesh.face_components(faces, n_vertices, corners, starts)
    repaired = balance_edges(vertices, faces, bodies, labels, weld_tol=weld_tol, diagonal=diagonal, units=units)
    faces, bodies, labels, loose = repaired.faces, repaired.bodies, repaired.labels, repaired.loose
    warnings = [*notes, *repaired.warnings]
    routine = list(repaired.notes)  # repairs that change no number: notes, not warnings
    if repaired.reintegrate or face_pass is None:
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
        balanced=repaired.balanced,
        bounds=(low, high),
        loose=loose,
    )
    extent = float((high - low).max())
    if bodies > 1:
        assert sums.tetra_volumes is not None  # asked for (tetra_volumes=True)
        body_volumes = mesh.body_sums(labels, bodies, sums.tetra_volumes) / 6.0
    else:
        body_volumes = np.array([volume])
    # flat when the bodies together enclose nothing (an inside-out copy of a body does not)
    flat = float(np.abs(body_volumes).sum()) <= FLAT_FRACTION * integrals.area * extent
    if closure.unpaired_edges == 0 and flat and not _crosses(vertices, faces, labels, sums.zero_area):
        raise MeshtumbleError(
            f"{where}: encloses no volume ({volume / unit_length**3:.3g} {units}³ for "
            f"{integrals.area / unit_length**2:.3g} {units}² of surface: a two-sided surface, or sheets)"
        )
    if not closure.closed:
        how_open = _how_open(vertices, faces, loose, closure, (low, high), weld_tol, units)
        if not allow_open:
            raise MeshtumbleError(f"{where}: surface is not closed: {how_open}; {OPEN_SURFACE_HINT}")
        warnings.append(f"the surface is not closed ({how_open}); its mass properties are wrong")
    if closure.t_junction_edges:
        warnings.append(f"closed across T-junctions ({closure.t_junction_edges} edges split)")

    nesting = nest.body_nesting(vertices, faces, labels, bodies, body_volumes)
    windings = nest.interpret_windings(body_volumes, nesting.parent)
    # zero-area faces (a vertex named twice, or collinear corners) add exactly nothing to the
    # integrals, which therefore stand without them; dropped below, they crowd no edge and pinch nothing
    degenerate = mesh.repeated_vertex_faces(faces) | sums.zero_area
    proper = faces[~degenerate]
    found, touching_bodies = _crossings(vertices, faces, labels, degenerate, look=crossings)
    crowded = topology.non_manifold_edges(proper, n_vertices)
    repeats = bool(crowded) and closure.closed and _has_repeats(proper)
    overlap = 0.0
    if not measure and (len(found) or windings.overlapping.any() or repeats):
        raise MeshtumbleError(f"{where}: its surfaces still cross or its bodies overlap")
    if measure and crossings and (len(found) or len(touching_bodies) or windings.overlapping.any() or repeats):
        solid = None
        if union or closure.closed:
            from .union import united  # manifold3d, only where surfaces cross or bodies overlap

            solid = _measured(united, strict or union, warnings, crossing=bool(len(found)))(
                *(vertices, faces, labels, body_volumes, nesting, windings),
                check=checked_part,
                where=where,
                warnings=warnings,
                self_crossing=np.isin(np.arange(bodies), _selves(found, touching_bodies)),
                crossing_pairs=found,
                **dict(name=name, source=source, units=units, units_source=units_source),
                **dict(segments=segments, weld_tol=weld_tol),
            )
        if union:
            assert solid is not None  # refused otherwise
            return dataclasses.replace(solid, notes=(*routine, *solid.notes))
        counted = float(np.where(windings.flip, -body_volumes, body_volumes).sum())
        overlap = _overlap(counted, solid)
        warnings.extend(_overlap_warnings(found, touching_bodies, solid, counted, units, where, strict))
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
    warnings += _body_notes(windings, nesting, bodies)
    if crowded and closure.closed:
        warnings.append(
            f"{crowded} non-manifold edge{'s' * (crowded != 1)} (shared by more than two faces); accepted, "
            f"as every edge is matched by one running the other way"
        )
    touching = crowded + (
        topology.pinched_bodies(faces, labels, bodies, n_vertices)
        + coincident(vertices[_used(proper, n_vertices)], weld_tol * diagonal)  # distinct vertices that meet
        if closure.closed and not closure.t_junction_edges
        else 0
    )
    if touching and crossings:  # a B-rep's solids are judged by its reader
        overlap = overlap if overlap != 0.0 else float("nan")  # not judged: unknown, not zero
        warnings.append(
            "solids touch at an edge or a vertex, so they are taken as one body: whether they "
            "overlap and which way each is wound is not checked; the mass properties are right "
            "only if they do not overlap and all face outwards"
        )

    volume = float(body_volumes.sum())
    if not volume > EMPTY_FRACTION * diagonal**3:
        crossing = "; its surfaces cross: --union takes the solid they bound" if len(found) else ""
        raise MeshtumbleError(f"{where}: encloses no volume ({volume / unit_length**3:.3g} {units}³){crossing}")

    n_degenerate = int(np.count_nonzero(degenerate))
    if n_degenerate:
        faces = faces[~degenerate]
        zero_area = n_degenerate - repaired.repeated  # the repeated ones are already told
        if zero_area:
            routine.append(f"ignored {zero_area} zero-area triangle{'s' * (zero_area != 1)}")
    warnings.extend(size_warnings(extent, units, units_source))

    return Part(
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
        integrals=integrals,
        notes=tuple(routine),
        overlap=overlap,
    )


def _used(faces: np.ndarray, n_vertices: int) -> np.ndarray:
    """Mask (V,) of the vertices ``faces`` (F, 3) name."""
    used = np.zeros(n_vertices, dtype=bool)
    used[faces.ravel()] = True
    return used


def _how_open(vertices, faces, loose, closure, bounds, weld_tol: float, units: str) -> str:
    """What the user is told of a surface that is not closed: its holes and cracks, or the
    vector area that does not vanish."""
    if not closure.unpaired_edges:
        return (
            f"its edges pair up but its vector area does not vanish (residual "
            f"{closure.vector_area_residual:.1e} of the total area)"
        )
    low, high = bounds
    unit_length = LENGTH_M[units]
    diagonal = float(np.linalg.norm(high - low))
    gaps = topology.openings(vertices, _left_open(vertices, faces, loose, low, high))
    rims = f", the nearest rims {gaps.nearest_rims / unit_length:.3g} {units} apart" if gaps.loops > 1 else ""
    if gaps.loops == 1 and np.isfinite(gaps.rim_gap[1]):
        near, far = (g / unit_length for g in gaps.rim_gap)
        apart = f"{near:.3g} {units}" if f"{near:.3g}" == f"{far:.3g}" else f"{near:.3g} to {far:.3g} {units}"
        rims = f", its rims {apart} apart ({gaps.rim_gap[1] / diagonal:.2g} of the part's size)"
    return (
        f"{gaps.edges} boundary edges in {gaps.loops} hole{'s' * (gaps.loops != 1)} or "
        f"crack{'s' * (gaps.loops != 1)}, the widest spanning {gaps.widest / unit_length:.3g} {units}"
        f"{rims} (welded within {weld_tol * diagonal / unit_length:.1e} {units}; --weld-tol)"
    )


def _body_notes(windings, nesting, bodies: int) -> list[str]:
    """Warnings about how the bodies lie in one another: cavities, overlaps, intersections."""
    notes = []
    cavities = int(np.count_nonzero(windings.cavity))
    if cavities:
        notes.append(
            f"{cavities} of {bodies} bodies are wound against the body enclosing them: cavities (kept as voids)"
        )
    if bodies > 1:
        notes.append(f"{bodies} separate bodies; their mass properties are summed")
    return notes


def _overlap(counted: float, solid: Part | None) -> float:
    """The volume (m³) counted wrongly: ``counted`` less the ``solid``'s; NaN if not measured, 0.0
    within the union's rounding."""
    if solid is None:
        return float("nan")
    error = counted - solid.integrals.volume
    return 0.0 if abs(error) <= SAME_VOLUME * abs(counted) else error


def _selves(*pairs: np.ndarray) -> np.ndarray:
    """The bodies paired with themselves in any of ``pairs`` ((K, 2) arrays)."""
    both = np.concatenate(pairs)
    return both[both[:, 0] == both[:, 1], 0]


def _has_repeats(faces: np.ndarray) -> bool:
    """Whether some face repeats another, the same way round or reversed."""
    from .union import repeated_faces

    _, repeats, cancelled = repeated_faces(faces)
    return bool(repeats or cancelled)


def _measured(united, refuse: bool, warnings: list[str], crossing: bool):
    """``united`` that, unless ``refuse``, returns None (with a warning saying why) where the
    solid cannot be made, rather than refusing the part; ``crossing``: surfaces were found to cross
    (else they only touch, and may or may not overlap)."""

    def attempt(*args, **kwargs):
        try:
            return united(*args, **kwargs)
        except MeshtumbleError as exc:
            if refuse:
                raise
            what = "the volume counted wrongly" if crossing else "whether the bodies that touch overlap"
            warnings.append(f"{what} could not be measured: {str(exc).split(': ', 1)[-1]}")
            return None

    return attempt


def _crosses(vertices, faces, labels, zero_area) -> bool:
    """Whether some surfaces cross (so that a zero volume may still bound a solid)."""
    return bool(len(_crossings(vertices, faces, labels, mesh.repeated_vertex_faces(faces) | zero_area)[0]))


def _crossings(vertices, faces, labels, degenerate, look: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """(K, 2) pairs of bodies (0-based, lower first; equal for a body crossing itself) whose
    surfaces cross, and (M, 2) pairs of distinct bodies whose surfaces touch (where they may
    still cross, along an edge or over a shared plane), found exactly
    (:func:`meshtumble.core.crossings.find_crossings`) among the faces not ``degenerate`` (F,) bool;
    none of either unless ``look``."""
    if not look:
        return np.zeros((0, 2), dtype=np.int64), np.zeros((0, 2), dtype=np.int64)
    keep = np.flatnonzero(~degenerate)
    found = find_crossings(vertices, faces[keep])
    # a body touching itself (solids welded at a corner or an edge) is not measured: manifold3d can
    # hang on such a union; the "solids touch" warning says that its overlap is not judged
    touching = found.body_pairs(labels[keep], "touching")
    return found.body_pairs(labels[keep]), touching[touching[:, 0] != touching[:, 1]]


def _overlap_warnings(found, touching, solid: Part | None, counted: float, units: str, where: str, strict: bool):
    """The warnings of a part whose surfaces cross or whose bodies overlap, given its ``solid``
    (:func:`~meshtumble.geometry.union.united`; None: not measured) and the volume ``counted``
    (m³) body by body; a refusal with ``strict``."""
    from .union import body_names, crossing_note, overlap_only_note

    unit_length = LENGTH_M[units]
    if solid is None:
        return []
    error = counted - solid.integrals.volume
    if abs(error) <= SAME_VOLUME * abs(counted):
        error = 0.0  # touching only: the union's rounding
    if abs(error) > 0 and not len(found) and len(touching):
        found = touching  # they cross or overlap where they touch: along edges, over shared planes
    if strict and (len(found) or abs(error) > 0):
        what = f"surfaces cross ({body_names(found[0])})" if len(found) else "bodies overlap"
        raise MeshtumbleError(
            f"{where}: {what}: {abs(error) / unit_length**3:.6g} {units}³ counted wrongly; refused (--strict)"
        )
    if len(found):
        return [crossing_note(found, counted, solid.integrals.volume, units)]
    if error > 0:
        return [overlap_only_note(counted, solid.integrals.volume, units)]
    return []


def _left_open(vertices, faces, loose, low, high) -> np.ndarray:
    """The unpaired edges that stay unpaired across T-junctions."""
    if loose is None:
        loose = topology.unbalanced_edges(faces, len(vertices))
    tolerance = weld.T_JUNCTION_TOLERANCE * float(np.linalg.norm(high - low))
    return topology.cancel_directed_edges(weld.split_t_junctions(vertices, loose, tolerance), len(vertices))
