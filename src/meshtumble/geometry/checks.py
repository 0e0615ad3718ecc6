"""The checks of a surface in metres, and the repairs that can be made: :func:`checked_part`.

* closed surface (T-junctions accepted) — else refused, saying how open;
* inverted winding — fixed per body, with a warning; cavities of hollow parts are kept as voids;
* several bodies — all kept (their mass properties add), counted; overlapping or intersecting
  ones warned (or merged: ``union``, :mod:`meshtumble.geometry.union`);
* zero-area triangles — dropped and counted;
* no triangles, zero volume — refused.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..core import mesh, topology, weld
from ..core import nesting as nest
from ..core.tolerances import WELD_TOLERANCE
from ..core.triangles import FacePass, face_integrals
from ..errors import MeshtumbleError
from ..units import LENGTH_M
from .part import Part
from .repairs import balance_edges

#: with the default unit, a largest extent outside this range (m) is probably another unit
PLAUSIBLE_EXTENT = (0.5e-3, 20.0)

#: the bodies enclose nothing (a two-sided surface, sheets) when the sum of their volumes' sizes
#: is at most this fraction of area × largest extent
FLAT_FRACTION = 1e-9

#: a part encloses no volume when its volume is at most this fraction of its diagonal cubed
EMPTY_FRACTION = 1e-12


def checked_part(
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
        Relative to the bounding-box diagonal (default :data:`WELD_TOLERANCE`): the ends of
        unpaired edges lying that close are merged.
    union : bool
        Merge overlapping solids (manifold3d).

    Raises
    ------
    MeshtumbleError
        ``<where>: <problem>`` for a surface that gives no solid.
    """
    where = source if source != "built-in" else name
    if len(faces) == 0:
        raise MeshtumbleError(f"{where}: contains no triangles")
    weld_tol = WELD_TOLERANCE if weld_tol is None else float(weld_tol)
    if not (0 <= weld_tol < 1):
        raise MeshtumbleError(f"--weld-tol {weld_tol!r}: must be a fraction of the part's size in [0, 1)")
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
    if closure.unpaired_edges == 0 and flat:
        raise MeshtumbleError(
            f"{where}: encloses no volume ({volume / unit_length**3:.3g} {units}³ for "
            f"{integrals.area / unit_length**2:.3g} {units}² of surface: a two-sided surface, or sheets)"
        )
    if not closure.closed:
        how_open = _how_open(vertices, faces, loose, closure, (low, high), weld_tol, units)
        if not allow_open:
            raise MeshtumbleError(f"{where}: surface is not closed: {how_open}")
        warnings.append(f"the surface is not closed ({how_open}); its mass properties are wrong")
    if closure.t_junction_edges:
        warnings.append(f"closed across T-junctions ({closure.t_junction_edges} edges split)")

    nesting = nest.body_nesting(vertices, faces, labels, bodies, body_volumes)
    windings = nest.interpret_windings(body_volumes, nesting.parent)
    if union and (windings.overlapping.any() or len(nesting.intersecting)):
        from .union import noted, united  # manifold3d, only for --union

        merged = united(vertices, faces, labels, body_volumes, nesting, windings, where=where)
        again = checked_part(  # the united surface is checked again from scratch
            merged.vertices,
            merged.faces,
            name=name,
            source=source,
            units=units,
            units_source=units_source,
            segments=segments,
            weld_tol=weld_tol,
        )
        return noted(again, merged, warnings)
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
    if not volume > EMPTY_FRACTION * diagonal**3:
        raise MeshtumbleError(f"{where}: encloses no volume ({volume / unit_length**3:.3g} {units}³)")

    # zero-area faces add exactly nothing to the integrals, which therefore stand without them
    degenerate = mesh.repeated_vertex_faces(faces) | sums.zero_area
    n_degenerate = int(np.count_nonzero(degenerate))
    if n_degenerate:
        faces = faces[~degenerate]
        zero_area = n_degenerate - repaired.repeated  # the repeated ones are already told
        if zero_area:
            warnings.append(f"ignored {zero_area} zero-area triangle{'s' * (zero_area != 1)}")
    if units_source == "default":
        warnings.extend(_implausible_size(extent, units))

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
    )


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
    overlapping = int(np.count_nonzero(windings.overlapping))
    if overlapping:
        notes.append(
            f"{overlapping} of {bodies} bodies lie inside a body wound the same way: "
            f"overlapping solids, their common volume counted twice (--union merges them)"
        )
    if len(nesting.intersecting):
        pairs = len(nesting.intersecting)
        notes.append(
            f"{pairs} pair{'s' * (pairs != 1)} of bodies intersect{'s' * (pairs == 1)}: "
            f"their common volume is counted twice (--union merges them)"
        )
    if bodies > 1:
        notes.append(f"{bodies} separate bodies; their mass properties are summed")
    return notes


def _implausible_size(extent: float, units: str) -> list[str]:
    """A warning when a part read in the default unit is implausibly small or large."""
    shown = f"{extent / LENGTH_M[units]:.3g} {units}"
    if extent < PLAUSIBLE_EXTENT[0]:
        return [f"the part is only {shown} across: is it in metres? pass --units m"]
    if extent > PLAUSIBLE_EXTENT[1]:
        return [f"the part is {shown} across: is it in micrometres? pass --units um"]
    return []


def _left_open(vertices, faces, loose, low, high) -> np.ndarray:
    """The unpaired edges that stay unpaired across T-junctions."""
    if loose is None:
        loose = topology.unbalanced_edges(faces, len(vertices))
    tolerance = weld.T_JUNCTION_TOLERANCE * float(np.linalg.norm(high - low))
    return topology.cancel_directed_edges(weld.split_t_junctions(vertices, loose, tolerance), len(vertices))
