"""Solids of one B-rep file that overlap, found exactly: ``BRepAlgoAPI_Common`` of each pair
whose bounding boxes overlap (instances of a product placed by the file included), and the
volume they share.

Summed as they are, overlapping solids count their common volume twice (a pin through a plate
as two solids: 8.7699e-5 m³ for the true 8.1416e-5, with no warning). The volume found is
warned of, given to ``--json`` (``overlap_m3``), refused by ``--strict``; ``--union`` fuses.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: a common volume smaller than this fraction of the smaller solid's is taken as touching (the
#: boolean operation leaves slivers of rounding where two solids share a face)
TOUCHING = 1e-9

#: most pairs of solids whose boxes overlap that are intersected exactly (each a boolean
#: operation); more are refused rather than left unchecked
MAX_PAIRS = 20_000


@dataclass(frozen=True)
class Overlap:
    """Two solids that share volume.

    Attributes
    ----------
    first, second : int
        Indices into the solids checked (first < second).
    volume : float
        Their common volume, mm³.
    """

    first: int
    second: int
    volume: float


def _boxes(solids: list) -> np.ndarray:
    """(n, 2, 3) corners of each solid's bounding box, mm."""
    from .tessellate import bounds

    return np.array([np.stack(bounds([solid])) for solid in solids])


def candidate_pairs(boxes: np.ndarray) -> list[tuple[int, int]]:
    """Pairs (i < j) of boxes (n, 2, 3) whose interiors overlap: a sweep along x (boxes sorted by
    their low x; each compared, at once, with those that start before it ends)."""
    order = np.argsort(boxes[:, 0, 0], kind="stable")
    low, high = boxes[order, 0], boxes[order, 1]
    ends = np.searchsorted(low[:, 0], high[:, 0], side="left")
    pairs = []
    for k in range(len(order)):
        others = slice(k + 1, max(int(ends[k]), k + 1))
        crossing = np.all(low[others] < high[k], axis=1) & np.all(low[k] < high[others], axis=1)
        for m in np.flatnonzero(crossing) + k + 1:
            i, j = int(order[k]), int(order[m])
            pairs.append((min(i, j), max(i, j)))
    return pairs


def _common_volume(a, b, tolerance: float) -> float | None:
    """The volume ``a`` and ``b`` share (mm³), None when OpenCASCADE's boolean operation fails."""
    from OCP.BRepAlgoAPI import BRepAlgoAPI_Common
    from OCP.BRepGProp import BRepGProp
    from OCP.GProp import GProp_GProps

    common = BRepAlgoAPI_Common(a, b)  # the constructor performs the operation (a Build() again redid it)
    if not common.IsDone():
        return None
    props = GProp_GProps()
    BRepGProp.VolumeProperties_s(common.Shape(), props, tolerance)
    return abs(props.Mass())


def overlaps(
    solids: list, volumes: list[float], where: str, tolerance: float = 1e-9, boxes: np.ndarray | None = None
) -> list[Overlap]:
    """The pairs of ``solids`` (placed, mm) that share volume, exactly.

    Parameters
    ----------
    solids : list of TopoDS_Solid
    volumes : list of float
        Each solid's volume, mm³ (what "touching" is measured against).
    where : str
        What a refusal names.
    tolerance : float
        Relative tolerance of the common volume's integration.
    boxes : (n, 2, 3) array, optional
        A bounding box of each solid, mm (measured when not given).

    Raises
    ------
    MeshtumbleError
        More than :data:`MAX_PAIRS` pairs to intersect, or a boolean operation that fails.
    """
    from ..errors import MeshtumbleError

    if len(solids) < 2:
        return []
    pairs = candidate_pairs(_boxes(solids) if boxes is None else boxes)
    if len(pairs) > MAX_PAIRS:
        raise MeshtumbleError(
            f"{where}: {len(pairs)} pairs of solids lie in each other's bounding boxes, more than the "
            f"{MAX_PAIRS} checked for overlap (--union fuses them instead)"
        )
    from OCP.BOPAlgo import BOPAlgo_Options

    parallel = BOPAlgo_Options.GetParallelMode_s()
    BOPAlgo_Options.SetParallelMode_s(True)  # each boolean on both cores (as1-oc-214's 17 pairs: 2.3 s -> 1.5 s)
    try:
        volumes_found = [(i, j, _common_volume(solids[i], solids[j], tolerance)) for i, j in pairs]
    finally:
        BOPAlgo_Options.SetParallelMode_s(parallel)
    found = []
    for i, j, volume in volumes_found:
        if volume is None:
            raise MeshtumbleError(
                f"{where}: OpenCASCADE could not intersect solids {i + 1} and {j + 1} to find whether they overlap"
            )
        if volume > TOUCHING * min(abs(volumes[i]), abs(volumes[j])):
            found.append(Overlap(i, j, volume))
    return found
