"""The products of a CAD file worked on once each, whatever the number of their placements.

A product placed a thousand times by a STEP assembly is one shape at a thousand locations: its
solids are checked, integrated (``BRepGProp``) and tessellated (``BRepMesh``) once, and each
placement gets the exact integrals moved (:meth:`BrepSummary.moved`, ``R S Rᵀ``) and the triangles
moved. Only what depends on where a placement is (its distance from the origin, the overlap of
its solids with others) is computed per placement, from the product's bounding box and located
copies of its solids (which share the product's geometry).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..core.brep import BrepSummary
from ..core.mesh import placed_corners as placed_triangles  # noqa: F401 - the one copy, kept by its name here
from ..errors import MeshtumbleError
from .solids import RESOLUTION, CheckedSolids


@dataclass(frozen=True, eq=False)
class Product:
    """One distinct shape of a file, checked, integrated and tessellated (mm, unplaced).

    Attributes
    ----------
    checked : CheckedSolids
    summary : BrepSummary
        Its exact integrals, mm (no deflection set yet).
    low, high : (3,) float64 arrays
        Its bounding box, mm.
    boxes : (k, 2, 3) float64 array
        The bounding box of each of its k solids, mm.
    """

    checked: CheckedSolids
    summary: BrepSummary
    low: np.ndarray
    high: np.ndarray
    boxes: np.ndarray


def corners(low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """The 8 corners (8, 3) of the box [low, high]."""
    pick = np.array([[i, j, k] for i in (0, 1) for j in (0, 1) for k in (0, 1)], dtype=bool)
    return np.where(pick, high, low)


def placed_box(low: np.ndarray, high: np.ndarray, placement: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A box (low, high) holding the box [low, high] at ``placement`` (4, 4), mm: its corners moved."""
    moved = corners(low, high) @ placement[:3, :3].T + placement[:3, 3]
    return moved.min(axis=0), moved.max(axis=0)


def check_placed_resolution(low: np.ndarray, high: np.ndarray, placement: np.ndarray, where: str) -> None:
    """Refuse a shape of bounding box [low, high] (mm) at ``placement`` so far from the origin
    that float64 cannot place its surfaces (coordinates there more than
    :data:`~meshtumble.cad.solids.RESOLUTION` of its size apart; a 10 mm box 1e15 mm away, where
    they are 0.125 mm apart, "enclosed no volume")."""
    size = float(np.linalg.norm(high - low))
    low, high = placed_box(low, high, placement)
    far = float(np.max(np.abs(np.concatenate([low, high]))))
    spacing = float(np.spacing(far))
    if size > 0 and spacing > RESOLUTION * size:
        raise MeshtumbleError(
            f"{where}: a solid of {size:.4g} mm lies {far:.4g} mm from the origin, where float64 coordinates are "
            f"{spacing:.3g} mm apart (more than {RESOLUTION:g} of its size): its shape cannot be measured there"
        )


def placed_summary(summary: BrepSummary, placement: np.ndarray) -> BrepSummary:
    """``summary`` of a product at ``placement`` (exact: the integrals moved, not recomputed)."""
    if np.array_equal(placement, np.eye(4)):
        return summary
    return summary.moved(placement[:3, :3], placement[:3, 3])


def instance_boxes(product: Product, placement: np.ndarray) -> list[np.ndarray]:
    """The (2, 3) boxes of each of ``product``'s solids at ``placement``, mm."""
    return [np.stack(placed_box(box[0], box[1], placement)) for box in product.boxes]


def make_product(checked: CheckedSolids, summary: BrepSummary) -> Product:
    """A :class:`Product` of integrated solids: their boxes measured once."""
    from .tessellate import bounds

    boxes = np.array([np.stack(bounds([solid])) for solid in checked.solids])
    return Product(checked, summary, boxes[:, 0].min(axis=0), boxes[:, 1].max(axis=0), boxes)
