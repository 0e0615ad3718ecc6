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

from ..core import primitives
from ..core.primitives import SolidMoments
from ..errors import MeshtumbleError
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

    def solid(self, path: Path) -> SolidMoments | str:
        """The solid of a mesh file read as metres, or why it cannot be one (the refusal's text)."""
        key = path.resolve()
        if key not in self.solids:
            from ..geometry import load_part

            try:
                part = load_part(path, units="m", **self.options)
            except MeshtumbleError as exc:
                self.solids[key] = str(exc)
            else:
                self.solids[key] = primitives.from_integrals(part.mass_integrals)
                if self.keep_triangles:
                    self.triangles[key] = part.triangles
                self.warnings[key] = part.warnings
        return self.solids[key]


def measured(geometry: Geometry, cache: MeshCache) -> SolidMoments | str:
    """``geometry`` as a unit-density solid in its link's frame, or why it cannot be measured."""
    if geometry.problem is not None:
        return geometry.problem
    if geometry.kind == "mesh":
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


def link_triangles(geometries: tuple[Geometry, ...], cache: MeshCache):
    """(n, 3, 3) corners of a link's meshes in its frame, m (scale and pose applied; a mirroring
    scale reverses the winding back), for the recording of a tumbling link; None without meshes."""
    import numpy as np

    pieces = []
    for geometry in geometries:
        if geometry.kind != "mesh" or geometry.mesh is None:
            continue
        corners = cache.triangles.get(geometry.mesh.resolve())
        if corners is None:
            continue
        moved = np.asarray(corners) * geometry.scale
        if np.prod(geometry.scale) < 0:
            moved = moved[:, ::-1]
        pieces.append(moved @ geometry.pose[:3, :3].T + geometry.pose[:3, 3])
    return np.concatenate(pieces) if pieces else None
