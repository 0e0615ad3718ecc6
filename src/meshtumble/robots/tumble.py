"""One link of a description as a part to tumble: its geometry (meshes as read, primitives
tessellated for the picture only) and its computed mass properties (closed forms and mesh
integrals, not the tessellation's)."""

from __future__ import annotations

import numpy as np

from ..core.triangles import properties_from_totals
from ..errors import MeshtumbleError
from .audit import LinkAudit
from .measure import MeshCache, link_triangles, primitive_triangles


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
