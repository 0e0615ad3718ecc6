"""Each geometry of a link measured in the link's frame, as a solid of unit density
(:class:`~meshtumble.core.primitives.SolidMoments`): primitives in closed form, meshes through
the geometry stage (:func:`meshtumble.geometry.load_part`, each file read once per run, in metres).

The mesh options (``weld_tol``, ``union``, and whatever else :func:`~meshtumble.geometry.load_part`
takes: the repairs of open meshes as the geometry stage gains them) are passed through unchanged,
so that every link's mesh is made a solid the same way a part file is; a mesh that cannot be
made one gives its reason, which becomes that link's row.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..core import primitives
from ..core.primitives import SolidMoments
from ..errors import MeshtumbleError
from ..geometry import load_part
from .model import Geometry

#: a primitive's solid from its dimensions (m), centred at its origin, round ones along z
CLOSED_FORMS = {
    "box": lambda size: primitives.box(size),
    "cylinder": lambda size: primitives.cylinder(*size),
    "capsule": lambda size: primitives.capsule(*size),
    "sphere": lambda size: primitives.sphere(size[0]),
    "ellipsoid": lambda size: primitives.ellipsoid(size),
}


@dataclass
class MeshCache:
    """The mesh files of one run, each loaded once: {path: (solid in its own coordinates, m) or
    the reason it cannot be one}, and the geometry stage's options they are loaded with."""

    options: dict = field(default_factory=dict)
    keep_triangles: bool = False
    solids: dict[Path, SolidMoments | str] = field(default_factory=dict)
    triangles: dict[Path, object] = field(default_factory=dict)
    warnings: dict[Path, tuple[str, ...]] = field(default_factory=dict)
    methods: dict[Path, tuple[str, float | None]] = field(default_factory=dict)
    joined: dict[str, tuple[str, float | None]] = field(default_factory=dict)
    inline: dict[str, tuple] = field(default_factory=dict)

    def solid(self, path: Path) -> SolidMoments | str:
        """The solid of a mesh file read as metres, or why it cannot be one (the refusal's text)."""
        key = path.resolve()
        if key not in self.solids:
            try:
                part = load_part(path, units="m", **self.options)
            except MeshtumbleError as exc:
                self.solids[key] = str(exc)
            else:
                self.solids[key] = primitives.from_integrals(part.mass_integrals)
                if self.keep_triangles:
                    self.triangles[key] = part.triangles
                self.warnings[key] = part.warnings
                self.methods[key] = (part.method, part.error_bound_rel)
        return self.solids[key]

    def method(self, geometry: Geometry) -> tuple[str, float | None]:
        """How the geometry stage made the mesh a solid (``exact``, ``united``, or an open
        surface's method) and the bound of its volume's relative error (None: exact)."""
        if geometry.inline is not None:
            return self.inline[geometry.written][1] if geometry.written in self.inline else ("exact", None)
        assert geometry.mesh is not None
        return self.methods.get(geometry.mesh.resolve(), ("exact", None))

    def inline_solid(self, geometry: Geometry) -> SolidMoments | str:
        """The solid of an MJCF mesh asset's own vertices (its faces, else their convex hull, as
        MuJoCo takes them), or why it cannot be one; each asset once."""

        name = geometry.written
        if name not in self.inline:
            assert geometry.inline is not None
            where = f"mesh {name!r} (its vertices in the model)"
            corners = np.zeros((0, 3, 3))
            try:
                corners = inline_corners(*geometry.inline)
                part = self.soup_part(corners.copy(), name, where)
            except MeshtumbleError as exc:
                self.inline[name] = (str(exc), ("exact", None), corners)
            else:
                solid = primitives.from_integrals(part.mass_integrals)
                self.inline[name] = (solid, (part.method, part.error_bound_rel), corners)
        return self.inline[name][0]

    def soup_part(self, corners: np.ndarray, name: str, where: str, union: bool | None = None):
        """The checked :class:`~meshtumble.geometry.part.Part` of a triangle soup (n, 3, 3) in a
        link's frame, m, read with this run's options (``union`` overriding ``--union``);
        refusals start with ``where``."""
        from ..geometry.load import part_from_soup

        return part_from_soup(
            corners,
            name=name,
            source=where,
            units="m",
            units_source="description",
            weld_tol=self.options.get("weld_tol"),
            union=bool(self.options.get("union")) if union is None else union,
            surface=self.options.get("surface"),
        )

    def corners_of(self, geometry: Geometry):
        """(n, 3, 3) corners of a mesh geometry in its own coordinates, m."""
        if geometry.inline is not None:
            self.inline_solid(geometry)
            return self.inline[geometry.written][2]
        return self.corners(geometry.mesh)

    def corners(self, path: Path | None):
        """(n, 3, 3) corners of a mesh file's surface in its own coordinates, m (read again if
        the first reading did not keep them)."""
        assert path is not None
        key = path.resolve()
        if key not in self.triangles:
            self.triangles[key] = load_part(path, units="m", **self.options).triangles
        return self.triangles[key]


def measured(geometry: Geometry, cache: MeshCache) -> SolidMoments | str:
    """``geometry`` as a unit-density solid in its link's frame, or why it cannot be measured."""
    if geometry.problem is not None:
        return geometry.problem
    if geometry.kind == "mesh":
        if geometry.inline is not None:
            solid = cache.inline_solid(geometry)
        else:
            assert geometry.mesh is not None
            solid = cache.solid(geometry.mesh)
        if isinstance(solid, str):
            return solid
        solid = primitives.scaled(solid, geometry.scale)
    elif geometry.kind in CLOSED_FORMS:
        solid = CLOSED_FORMS[geometry.kind](geometry.size)
    else:
        return f"{geometry.kind!r} is not a solid meshtumble measures"
    return primitives.placed(solid, geometry.pose[:3, :3], geometry.pose[:3, 3])


def joined_meshes(geometries: list[Geometry], cache: MeshCache, name: str) -> SolidMoments | str | None:
    """The meshes of one link, each open, checked as one surface in the link's frame (a visual
    split into pieces by color closes only as a whole), or why it is not a solid; None when the
    pieces differ in density (MJCF) and so cannot be one solid."""

    if len({g.density for g in geometries}) > 1 or len({g.mass for g in geometries}) > 1:
        return None
    soups = []
    for geometry in geometries:
        assert geometry.mesh is not None
        try:
            part = load_part(geometry.mesh, units="m", **{**cache.options, "allow_open": True})
        except MeshtumbleError as exc:
            return str(exc)
        soups.append(placed_corners(part.triangles, geometry))
    where = f"link {name!r}: its {len(geometries)} meshes joined"
    try:
        part = cache.soup_part(np.concatenate(soups), name, where)
    except MeshtumbleError as exc:
        return str(exc)
    cache.joined[name] = (part.method, part.error_bound_rel)
    return primitives.from_integrals(part.mass_integrals)


def placed_corners(corners, geometry: Geometry):
    """(n, 3, 3) corners of a mesh scaled and placed in its link's frame (a mirroring scale's
    winding turned back)."""
    moved = np.asarray(corners) * geometry.scale
    if np.prod(geometry.scale) < 0:
        moved = moved[:, ::-1]
    return moved @ geometry.pose[:3, :3].T + geometry.pose[:3, 3]


def link_triangles(geometries: tuple[Geometry, ...], cache: MeshCache):
    """(n, 3, 3) corners of a link's meshes in its frame, m (scale and pose applied; a mirroring
    scale reverses the winding back), for the recording of a tumbling link; None without meshes."""
    pieces = []
    for geometry in geometries:
        if geometry.kind != "mesh":
            continue
        if geometry.inline is not None:
            corners = cache.corners_of(geometry)
        elif geometry.mesh is not None:
            corners = cache.triangles.get(geometry.mesh.resolve())
        else:
            continue
        if corners is None:
            continue
        pieces.append(placed_corners(corners, geometry))
    return np.concatenate(pieces) if pieces else None


#: segments around a tessellated round primitive (for the picture and the overlap check of a
#: link's geometries; a primitive's mass properties are its closed form's)
PICTURE_SEGMENTS = 64


def primitive_triangles(geometry) -> np.ndarray:
    """(n, 3, 3) triangles of a primitive in its link's frame, m (trimesh's tessellation)."""
    import trimesh

    size = geometry.size
    makers = {
        "box": lambda: trimesh.creation.box(extents=size),
        "cylinder": lambda: trimesh.creation.cylinder(radius=size[0], height=size[1], sections=PICTURE_SEGMENTS),
        "capsule": lambda: trimesh.creation.capsule(radius=size[0], height=size[1], count=[PICTURE_SEGMENTS, 32]),
        "sphere": lambda: trimesh.creation.icosphere(subdivisions=3, radius=size[0]),
        "ellipsoid": lambda: trimesh.creation.icosphere(subdivisions=3, radius=1.0).apply_scale(size),
    }
    corners = np.asarray(makers[geometry.kind]().triangles, dtype=float)
    return corners @ geometry.pose[:3, :3].T + geometry.pose[:3, 3]


def inline_corners(vertices: np.ndarray, faces: np.ndarray | None) -> np.ndarray:
    """(n, 3, 3) corners of an inline mesh: ``vertices[faces]``, or the convex hull's (wound
    outwards) without faces."""
    if faces is not None:
        return np.asarray(vertices, dtype=float)[faces]
    import trimesh

    points = np.asarray(vertices, dtype=float)
    spread = np.linalg.svd(points - points.mean(axis=0), compute_uv=False)
    if not spread[-1] > 1e-12 * max(float(spread[0]), 1e-300):
        raise MeshtumbleError("its vertices have no convex hull with a volume (they lie on a plane or a line)")

    try:
        hull = trimesh.convex.convex_hull(points)
    except Exception as exc:  # qhull's own errors: flat or repeated points
        raise MeshtumbleError(f"its vertices have no convex hull with a volume ({type(exc).__name__})") from None
    return np.asarray(hull.triangles, dtype=float)
