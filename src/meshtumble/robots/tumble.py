"""One link of a description as a part to tumble: its geometry (meshes as read, primitives
tessellated for the picture only) and its computed mass properties (closed forms and mesh
integrals, not the tessellation's)."""

from __future__ import annotations

import numpy as np

from ..core.triangles import properties_from_totals
from ..errors import MeshtumbleError
from .audit import LinkAudit
from .measure import MeshCache, link_triangles

#: segments around a tessellated round primitive (the picture only: its mass properties are exact)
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


def link_analysis(row: LinkAudit, cache: MeshCache, source: str, symmetry_tol: float | None = None):
    """The :class:`~meshtumble.massprops.Analysis` of one audited link, in its own frame.

    Raises
    ------
    MeshtumbleError
        When the link has no computed inertial (its row's reason) or no geometry to show.
    """
    from ..geometry.load import part_from_soup
    from ..massprops import Analysis, with_symmetry
    from ..materials import Material

    name = row.link.name
    if row.computed is None or row.density is None:
        raise MeshtumbleError(f"link {name!r}: cannot be tumbled: {row.reason or 'it has no geometry'}")
    pieces = [primitive_triangles(g) for g in row.used if g.kind != "mesh"]
    meshes = link_triangles(row.used, cache)
    if meshes is not None:
        pieces.append(meshes)
    soup = np.concatenate(pieces)
    part = part_from_soup(soup, name=name, source=source, units="m", units_source="description", union=False)
    c = row.computed
    volume = c.mass / row.density
    properties = properties_from_totals(c.mass, volume, float(part.integrals.area), c.com, c.inertia, row.density)
    properties, symmetry, tolerance = with_symmetry(properties, symmetry_tol)
    material = Material(f"link {name}", row.density, row.mass_source)
    return Analysis(
        part=part, material=material, properties=properties, symmetry=symmetry, symmetry_tolerance=tolerance
    )
