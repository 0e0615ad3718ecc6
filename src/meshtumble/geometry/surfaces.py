"""Mass properties of surfaces that are not clean solids (docs/open-meshes.md): the registry
:data:`SURFACE_METHODS` (a :class:`meshtumble.registry.Registry`) of what ``--fill-holes``
(``filled``), ``--shell`` (``shell``), ``--hull`` (``hull``) and ``--solid winding``
(``winding``) make of a welded surface, each a :class:`~meshtumble.geometry.part.Part` with its
``method`` and ``error_bound_rel``.

:func:`meshtumble.geometry.load.part_from_soup` hands a welded surface (metres) to
:func:`surface_part`, which looks the method up here; a method is one entry, not a branch.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..core import mesh, topology
from ..core.holes import find_holes, patch_holes, patch_volumes
from ..core.hull import convex_hull
from ..core.shell import shell_bound, shell_integrals
from ..core.triangles import SurfaceIntegrals, face_integrals, summed_integrals
from ..core.winding import fast_winding, reach_boxes, region_moments
from ..errors import MeshtumbleError
from ..plausibility import size_warnings
from ..registry import Registry
from ..requests import SURFACE_OPTIONS, SurfaceMethod
from ..units import LENGTH_M
from .part import Part

__all__ = ["DEFAULT_HOLE_FRACTION", "OPEN_SURFACE_HINT", "SURFACE_METHODS", "Surface", "SurfaceEntry", "surface_part"]

#: ``--fill-holes`` without a size closes the holes whose rim fits in this fraction of the part's diagonal
DEFAULT_HOLE_FRACTION = 0.01

#: a surface whose holes' patches are at least this fraction of its own area is mostly holes: the
#: volume it bounds with them fanned shut says nothing of it
MOSTLY_HOLES = 0.5

#: a wall is refused as not thin when the bound of :func:`meshtumble.core.shell.shell_bound` reaches this
MAX_SHELL_BOUND = 1.0


@dataclass(frozen=True)
class Surface:
    """A welded surface handed to a method, and how to check a solid made of it.

    Attributes
    ----------
    vertices : (V, 3) float64 array, m
    faces : (F, 3) int64 array
    name, source, units, units_source : str
        The part's, as :class:`Part` has them.
    notes : tuple of str
        The reader's warnings, which start the part's.
    checked : callable
        ``checked(vertices, faces, union=False) -> Part``:
        :func:`meshtumble.geometry.checks.checked_part` with the part's name, source, unit and
        options (a closed solid's checks; ``union``: where surfaces cross, their union).
    strict : bool
        ``--strict``: a crossing is refused, not resolved.
    """

    vertices: np.ndarray
    faces: np.ndarray
    name: str
    source: str
    units: str
    units_source: str
    notes: tuple[str, ...]
    checked: Callable[..., Part]
    strict: bool = False

    @property
    def where(self) -> str:
        """What refusals start with."""
        return self.source if self.source != "built-in" else self.name

    def part(self, vertices: np.ndarray, faces: np.ndarray, integrals: SurfaceIntegrals, **fields) -> Part:
        """A :class:`Part` of this surface's name, source and units on ``vertices``/``faces`` (m)
        with ``integrals``, its bodies counted; ``fields`` its other attributes."""
        bodies, _ = mesh.face_components(faces, len(vertices))
        return Part(
            name=self.name,
            source=self.source,
            units=self.units,
            vertices=vertices,
            faces=faces,
            units_source=self.units_source,
            bodies=bodies,
            integrals=integrals,
            **fields,
        )

    def length(self, metres: float, digits: int = 4) -> str:
        """``metres`` in the part's unit, with it."""
        return f"{metres / LENGTH_M[self.units]:.{digits}g} {self.units}"


@dataclass(frozen=True)
class SurfaceEntry:
    """One method of :data:`SURFACE_METHODS`.

    Attributes
    ----------
    hint : str
        What the refusal of an open surface says of it (:data:`OPEN_SURFACE_HINT`).
    build : callable
        ``build(surface, request) -> Part``.
    """

    hint: str
    build: Callable[[Surface, SurfaceMethod], Part]


def surface_part(surface: Surface, request: SurfaceMethod) -> Part:
    """The part ``request`` makes of ``surface`` (:data:`SURFACE_METHODS`); one-line refusals."""
    entry = SURFACE_METHODS.get(request.method)
    if entry is None:
        raise MeshtumbleError(f"{surface.where}: unknown surface method {request.method!r}")
    return entry.build(surface, request)


def _area(vertices: np.ndarray, faces: np.ndarray) -> float:
    """The area (m²) of the surface ``faces`` on ``vertices``."""
    return float(np.linalg.norm(mesh.doubled_area_vectors(vertices, faces), axis=1).sum()) / 2


def own_volume(vertices: np.ndarray, faces: np.ndarray) -> float | None:
    """|signed volume| (m³) of a surface whose every edge is matched by one running the other
    way (a closed surface); None for an open one, whose signed volume depends on the point it is
    taken about."""
    if len(topology.unbalanced_edges(faces, len(vertices))):
        return None
    low, high = mesh.bounding_box(vertices)
    return abs(face_integrals(vertices, 0.5 * (low + high), faces=faces).integrals.volume)


def filled_volume(vertices: np.ndarray, faces: np.ndarray) -> float | None:
    """|signed volume| (m³) of an open surface with every hole closed by a fan about its rim's
    centre (:func:`meshtumble.core.holes.patch_holes`): a closed surface, whose volume no longer
    depends on the point it is taken about. None where that volume says nothing of the surface:
    two faces run an edge the same way (wound against each other: their unmatched edges are no
    hole's rim), the patches are as large as :data:`MOSTLY_HOLES` of the surface, or it encloses
    next to nothing (a soup of triangles, each fanned shut on itself)."""
    edges = topology.directed_edges(faces)
    keys = edges[:, 0] * np.int64(len(vertices)) + edges[:, 1]
    if len(np.unique(keys)) != len(keys):
        return None
    patched = patch_holes(vertices, faces, find_holes(vertices, faces))
    area = _area(vertices, faces)
    volume = own_volume(patched.vertices, patched.faces)
    low, high = mesh.bounding_box(vertices[np.unique(faces)])
    if volume is None or not patched.area < MOSTLY_HOLES * area or not volume > 1e-9 * area * np.ptp(high - low):
        return None
    return volume


def _hull(surface: Surface, request: SurfaceMethod) -> Part:
    """``--hull``: the convex hull of the vertices the faces use, checked as a solid; its
    ``error_bound_rel`` the volume it adds over the surface's own, relative to that: of the surface
    as it is when it is closed, else with its holes closed by fans (:func:`filled_volume`)."""
    used = surface.vertices[np.unique(surface.faces)]
    hull = convex_hull(used)
    if hull is None:
        raise MeshtumbleError(f"{surface.where}: --hull: its vertices lie in one plane (the hull has no volume)")
    part = surface.checked(hull.vertices, hull.faces)
    own = own_volume(surface.vertices, surface.faces)
    whose = "the surface's own volume"
    if own is None:
        own, whose = (
            filled_volume(surface.vertices, surface.faces),
            "the volume of the surface with its holes fanned shut",
        )
    volume = part.integrals.volume
    if own is not None and own > 0:
        bound: float | None = (volume - own) / own
        said = f"the convex hull of its {len(used)} vertices: {bound:.3g} of {whose} added"
    else:
        bound = None
        said = (
            f"the convex hull of its {len(used)} vertices; the surface is open and its own volume is not known "
            f"(its holes are half its area or more, or fanned shut it encloses nothing), so neither is how much "
            f"the hull adds (no error bound)"
        )
    return dataclasses.replace(part, warnings=(said, *part.warnings), method="hull", error_bound_rel=bound)


def _shell(surface: Surface, request: SurfaceMethod) -> Part:
    """``--shell``: a wall of the request's thickness on the surface, mass ρ·t·A, its second
    moments t ∫ r rᵀ dA (exact per triangle; :mod:`meshtumble.core.shell`); its
    ``error_bound_rel`` the leading-order bound :func:`~meshtumble.core.shell.shell_bound`."""
    t = request.thickness
    if t is None or not (np.isfinite(t) and t > 0):
        raise MeshtumbleError(f"{surface.where}: --shell {t!r}: the wall's thickness must be a positive length")
    vertices, faces = surface.vertices, surface.faces
    faces = faces[~mesh.repeated_vertex_faces(faces)]
    doubled = np.linalg.norm(mesh.doubled_area_vectors(vertices, faces), axis=1)
    dropped = len(surface.faces) - int(np.count_nonzero(doubled > 0))
    faces = faces[doubled > 0]
    if not len(faces):
        raise MeshtumbleError(f"{surface.where}: --shell: the surface has no area")
    low, high = mesh.bounding_box(vertices[np.unique(faces)])
    integrals = shell_integrals(vertices[faces], 0.5 * (low + high), t)
    bound = shell_bound(vertices, faces, t)
    if not bound.reach < 1:
        raise MeshtumbleError(
            f"{surface.where}: --shell {surface.length(t)}: not a thin wall on this surface (at its sharpest bend "
            f"the wall's overlap reaches {bound.reach:.3g} of the faces' width, at least 1); give a thinner wall"
        )
    if not bound.total < MAX_SHELL_BOUND:
        raise MeshtumbleError(
            f"{surface.where}: --shell {surface.length(t)}: not a thin wall on this surface (its bent edges and "
            f"curvature bound the error by {bound.total:.3g}, at least 1); give a thinner wall"
        )
    closed = not len(topology.unbalanced_edges(faces, len(vertices)))
    said = (
        f"a thin wall {surface.length(t)} thick on its {integrals.area / LENGTH_M[surface.units] ** 2:.4g} "
        f"{surface.units}² of surface "
        f"(ρ·t·A; bent edges {bound.edges:.2g}, curvature {bound.vertices:.2g} of its mass)"
    )
    return surface.part(
        vertices,
        faces,
        integrals,
        degenerate=dropped,
        closed=closed,
        warnings=(*surface.notes, said, *size_warnings(float((high - low).max()), surface.units, surface.units_source)),
        method="shell",
        error_bound_rel=bound.total,
    )


def _rounded_up(metres: float, units: str) -> float:
    """``metres`` rounded up to three significant figures in ``units`` (back in metres): a size
    that, printed, still holds it."""
    import math

    unit = LENGTH_M[units]
    value = metres / unit
    step = 10 ** (math.floor(math.log10(value)) - 2)
    return math.ceil(value / step * (1 + 1e-12)) * step * unit


def _filled(surface: Surface, request: SurfaceMethod) -> Part:
    """``--fill-holes``: every hole whose rim fits in the request's size closed by a fan about its
    centre (:mod:`meshtumble.core.holes`), then checked as a solid; its ``error_bound_rel`` the
    volume of the cones from the solid's centre of mass to the patches, relative to its volume
    (docs/open-meshes.md §4). A hole too large is refused, naming the largest rim."""
    vertices, faces = surface.vertices, surface.faces
    holes = find_holes(vertices, faces)
    if not holes.count:
        part = surface.checked(vertices, faces)
        return dataclasses.replace(part, notes=(*part.notes, "--fill-holes: the surface has no holes"))
    low, high = mesh.bounding_box(vertices[np.unique(faces)])
    diagonal = float(np.linalg.norm(high - low))
    limit = DEFAULT_HOLE_FRACTION * diagonal if request.max_hole is None else float(request.max_hole)
    largest = float(holes.sizes.max())
    if not largest <= limit:
        wide = int(np.count_nonzero(holes.sizes > limit))
        given = f"{DEFAULT_HOLE_FRACTION:.0%} of the part's diagonal" if request.max_hole is None else "the size given"
        raise MeshtumbleError(
            f"{surface.where}: --fill-holes {surface.length(limit, 3)} ({given}): {wide} of its {holes.count} "
            f"hole{'s' * (holes.count != 1)} {'are' if wide != 1 else 'is'} wider, the largest rim spanning "
            f"{surface.length(largest, 3)}; --fill-holes '{surface.length(_rounded_up(largest, surface.units))}' "
            f"would close {'them' if wide != 1 else 'it'}, or "
            + ", ".join(entry.hint for name, entry in SURFACE_METHODS.items() if name != "filled")
        )
    patched = patch_holes(vertices, faces, holes)
    part = surface.checked(patched.vertices, patched.faces)
    integrals = part.integrals
    centre = integrals.reference + integrals.first / integrals.volume
    added = float(np.abs(patch_volumes(patched, holes.count, centre)).sum())
    bound = added / abs(integrals.volume)
    unit = LENGTH_M[surface.units]
    said = (
        f"filled {holes.count} hole{'s' * (holes.count != 1)} (rims up to {surface.length(largest, 3)}): "
        f"{patched.area / unit**2:.4g} {surface.units}² of surface and cones of {added / unit**3:.4g} "
        f"{surface.units}³ added ({bound:.2g} of the volume: its error bound)"
    )
    return dataclasses.replace(part, warnings=(said, *part.warnings), method="filled", error_bound_rel=bound)


def _winding(surface: Surface, request: SurfaceMethod) -> Part:
    """``--solid winding``: the solid where the surface's winding number has magnitude ≥ ½
    (:mod:`meshtumble.core.winding`, docs/open-meshes.md §5): its holes fanned shut and the
    closed surface checked (crossings united), then corrected near the fans by an octree of the
    difference; ``error_bound_rel`` the volume of the octree's unresolved cubes, relative."""
    vertices, faces = surface.vertices, surface.faces
    open_winding = fast_winding(vertices, faces)
    used = vertices[np.unique(faces)]
    region = (used.min(axis=0), used.max(axis=0))
    holes = find_holes(vertices, faces)
    if not holes.count:
        try:
            part = surface.checked(vertices, faces, union=not surface.strict)
        except MeshtumbleError as exc:
            if surface.strict:
                raise
            return _octree_part(
                surface, vertices, faces, open_winding, region, np.zeros((0, 2, 3)), "a closed surface", exc
            )
        said = "--solid winding: the surface is closed, so its winding solid is its own (crossings united)"
        return dataclasses.replace(part, notes=(*part.notes, said), method="winding", error_bound_rel=0.0)
    patched = patch_holes(vertices, faces, holes)
    area = _area(vertices, faces)
    if not patched.area < MOSTLY_HOLES * area:
        raise MeshtumbleError(
            f"{surface.where}: --solid winding: its {holes.count} hole{'s' * (holes.count != 1)} fanned shut are "
            f"{patched.area / area:.2g} of its own area (at least {MOSTLY_HOLES:g}): a surface of holes, whose "
            f"winding number bounds no solid to speak of; --shell THICKNESS takes it as a thin wall"
        )
    fans = patched.vertices[patched.faces[len(faces) :]]
    low, high = np.full((holes.count, 3), np.inf), np.full((holes.count, 3), -np.inf)
    np.minimum.at(low, patched.patch_loop, fans.min(axis=1))
    np.maximum.at(high, patched.patch_loop, fans.max(axis=1))
    doubled = np.linalg.norm(np.cross(fans[:, 1] - fans[:, 0], fans[:, 2] - fans[:, 0]), axis=1)
    areas = 0.5 * np.bincount(patched.patch_loop, weights=doubled, minlength=holes.count)
    fan_winding = fast_winding(patched.vertices, patched.faces[len(faces) :])
    box = np.stack([low, high], axis=1)
    unit = LENGTH_M[surface.units]
    shut = f"{holes.count} hole{'s' * (holes.count != 1)} ({patched.area / unit**2:.4g} {surface.units}² fanned shut)"
    try:
        part = surface.checked(patched.vertices, patched.faces, union=not surface.strict)
    except MeshtumbleError as exc:
        if surface.strict:
            raise
        return _octree_part(surface, patched.vertices, patched.faces, open_winding, region, box, shut, exc)

    def difference(points: np.ndarray) -> np.ndarray:
        w = open_winding(points)
        return (np.abs(w) >= 0.5).astype(np.int8) - (np.abs(w + fan_winding(points)) >= 0.5).astype(np.int8)

    reference = part.integrals.reference
    cells = region_moments(difference, region[0], region[1], reach_boxes(low, high, areas), box, reference)
    correction = SurfaceIntegrals(reference, 0.0, cells.volume, cells.first, cells.second)
    integrals = summed_integrals([part.integrals, correction])
    said = f"{shut}, {cells.volume / unit**3:+.4g} {surface.units}³ found beside the fans"
    return _winding_solid(surface, part, integrals, cells, said)


def _winding_solid(surface: Surface, part: Part, integrals: SurfaceIntegrals, cells, said: str) -> Part:
    """``part`` with the winding solid's ``integrals`` (from ``cells``, a
    :class:`~meshtumble.core.winding.CellMoments`), its bound and what it did (``said``)."""
    if not integrals.volume > 0:
        raise MeshtumbleError(f"{surface.where}: --solid winding: its winding number is below ½ everywhere (no solid)")
    bound = cells.mixed_volume / integrals.volume
    if not bound < 1:
        raise MeshtumbleError(
            f"{surface.where}: --solid winding: the octree leaves {bound:.2g} of the volume unresolved (at least "
            f"all of it): no solid it can measure; --shell THICKNESS takes it as a thin wall"
        )
    said = (
        f"the solid where its winding number is at least ½: {said} ({cells.samples} winding numbers, cubes "
        f"down to {surface.length(cells.finest, 3)}); {bound:.2g} of the volume unresolved: its error bound"
    )
    return dataclasses.replace(
        part, integrals=integrals, warnings=(said, *part.warnings), method="winding", error_bound_rel=bound
    )


def _octree_part(surface: Surface, vertices, faces, winding, region, fans, said: str, cause: Exception) -> Part:
    """The winding solid measured by the octree alone, where the surface ``vertices``/``faces`` (m;
    fanned shut, or closed) is no solid manifold3d can unite (``cause``): the indicator
    ``|winding| ≥ ½`` over the box ``region`` (two (3,) corners), refined near ``fans``
    ((K, 2, 3) boxes); a :class:`Part` on that surface, which shows it."""
    cells = region_moments(
        lambda points: (np.abs(winding(points)) >= 0.5).astype(np.int8),
        region[0],
        region[1],
        np.stack(region)[None],
        fans,
        0.5 * (region[0] + region[1]),
    )
    said = f"{said}; the octree measures the whole solid, as {str(cause).split(': ', 1)[-1]}"
    integrals = SurfaceIntegrals(cells.reference, 0.0, cells.volume, cells.first, cells.second)
    area = _area(vertices, faces)
    part = surface.part(vertices, faces, dataclasses.replace(integrals, area=area), warnings=surface.notes)
    return _winding_solid(surface, part, part.integrals, cells, said)


#: what each surface method (a key of :data:`meshtumble.requests.SURFACE_OPTIONS`) makes of a surface
SURFACE_METHODS: Registry[SurfaceEntry] = Registry("surface method", SurfaceEntry)
SURFACE_METHODS.register("filled", SurfaceEntry(f"{SURFACE_OPTIONS['filled']} closes small holes", _filled))
SURFACE_METHODS.register("shell", SurfaceEntry(f"{SURFACE_OPTIONS['shell']} THICKNESS takes it as a thin wall", _shell))
SURFACE_METHODS.register("hull", SurfaceEntry(f"{SURFACE_OPTIONS['hull']} its convex hull", _hull))
SURFACE_METHODS.register(
    "winding", SurfaceEntry(f"{SURFACE_OPTIONS['winding']} the solid its winding number bounds", _winding)
)

#: what the refusal of an open surface adds: the options that give it mass properties
OPEN_SURFACE_HINT = ", ".join(entry.hint for entry in SURFACE_METHODS.values())
