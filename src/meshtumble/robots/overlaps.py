"""Geometries of one link that overlap: found, measured and, with ``--union``, united.

A link's geometries are summed solid by solid (closed forms and mesh integrals), which counts
twice the volume where two of them overlap. When their bounding boxes meet, the link's
geometry is put together as one surface in the link's frame (meshes as read, primitives
tessellated inscribed: trimesh's, their corners on the exact surface) and checked by the
geometry stage (:func:`meshtumble.geometry.load.part_from_soup`: the exact crossing search and
manifold3d's union), as ``analyze`` checks a mesh of several bodies. Without ``--union`` the
volume counted twice is measured (on that surface) and said; with it the link's solid is the
union (method ``united``), whose volume error from the tessellated primitives is bounded by
the volume they lose (``error_bound_rel``: an inscribed polytope lies inside its convex
primitive, so the union loses at most the sum of what each loses).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..core import primitives
from ..core.primitives import SolidMoments
from ..errors import MeshtumbleError
from .measure import MeshCache, placed_corners, primitive_triangles
from .model import Geometry

#: most geometries of one link checked for overlaps (the crossing search grows with the pairs
#: of crossing triangles: sixty overlapping spheres take minutes); beyond it the row says so
MAX_CHECKED = 12


@dataclass(frozen=True)
class Overlap:
    """What the overlap check of one link found.

    Attributes
    ----------
    volume_m3 : float or None
        Volume counted more than once (None: it could not be measured, ``note`` says why).
    note : str or None
        The sentence for the row.
    united : SolidMoments or None
        The link's solid with ``--union`` (unit density, link frame).
    error_bound_rel : float or None
        Bound of the relative error of ``united``'s volume (tessellated primitives).
    """

    volume_m3: float | None
    note: str | None = None
    united: SolidMoments | None = None
    error_bound_rel: float | None = None


def boxes_meet(used: tuple[Geometry, ...], solids: list[SolidMoments], cache: MeshCache) -> bool:
    """Whether the axis-aligned boxes (link frame) of two of the geometries intersect."""
    boxes = [_box(g, s, cache) for g, s in zip(used, solids)]
    for i, (low, high) in enumerate(boxes):
        for other_low, other_high in boxes[i + 1 :]:
            if np.all(low < other_high) and np.all(other_low < high):
                return True
    return False


def _box(geometry: Geometry, solid: SolidMoments, cache: MeshCache) -> tuple[np.ndarray, np.ndarray]:
    """(low, high) of a geometry in its link's frame: a primitive's from its bounding sphere
    (cheap and safe), a mesh's from its corners."""
    if geometry.kind == "mesh":
        corners = placed_corners(cache.corners_of(geometry), geometry).reshape(-1, 3)
        return corners.min(axis=0), corners.max(axis=0)
    reach = 0.5 * float(np.linalg.norm(geometry.size)) if geometry.kind == "box" else _round_reach(geometry)
    centre = geometry.pose[:3, 3]
    return centre - reach, centre + reach


def _round_reach(geometry: Geometry) -> float:
    size = geometry.size
    if geometry.kind in ("cylinder", "capsule"):
        return math.hypot(size[0], 0.5 * size[1]) + (size[0] if geometry.kind == "capsule" else 0.0)
    return float(max(size))


def link_overlap(
    name: str, used: tuple[Geometry, ...], solids: list[SolidMoments], cache: MeshCache, union: bool
) -> Overlap | None:
    """The overlap of a link's geometries (None when there is nothing to check: fewer than two,
    or their boxes apart)."""
    if len(used) < 2 or not boxes_meet(used, solids, cache):
        return None
    if len(used) > MAX_CHECKED:
        return Overlap(None, f"whether its {len(used)} geometries overlap is not checked (more than {MAX_CHECKED})")
    pieces, lost, tessellated = [], 0.0, 0.0
    for g, s in zip(used, solids):
        corners = placed_corners(cache.corners_of(g), g) if g.kind == "mesh" else primitive_triangles(g)
        pieces.append(corners)
        volume = s.volume if g.kind == "mesh" else _soup_volume(corners)
        lost += s.volume - volume
        tessellated += volume
    where = f"link {name!r}: its {len(used)} geometries as one surface"
    try:
        part = cache.soup_part(np.concatenate(pieces), name, where, union=union)
    except MeshtumbleError as exc:
        return Overlap(None, f"whether its geometries overlap is not known ({exc})")
    if part.method == "united":
        solid = primitives.from_integrals(part.mass_integrals)
        bound = lost / solid.volume if lost > 0 else None
        twice = max(tessellated - solid.volume, 0.0)  # both measured on the same surfaces
        note = f"its geometries overlap: united (--union), {twice:.4g} m³ no longer counted twice"
        return Overlap(twice, note, solid, bound)
    if not math.isfinite(part.overlap):
        return Overlap(None, "its geometries touch: whether they overlap is not checked")
    if part.overlap <= 0.0:
        return Overlap(0.0)
    share = part.overlap / max(sum(s.volume for s in solids) - part.overlap, 1e-300)
    note = (
        f"its geometries overlap: {part.overlap:.4g} m³ ({100 * share:.3g} % of the solid) counted twice; "
        "--union unites them"
    )
    return Overlap(float(part.overlap), note)


def _soup_volume(corners: np.ndarray) -> float:
    """Volume (m³) enclosed by a closed, outward-wound triangle soup (n, 3, 3)."""
    a, b, c = corners[:, 0], corners[:, 1], corners[:, 2]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)
