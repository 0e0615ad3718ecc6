"""Drawing helpers shared by the recording and the video: the part's scale and color."""

from __future__ import annotations

import numpy as np

#: the part's color when none is given (brushed steel, RGB in [0, 1])
PART_COLOR = (0.62, 0.66, 0.72)


def part_radius(vertices: np.ndarray) -> float:
    """Largest distance of a vertex from the origin; 1 for an empty or point mesh (a drawing scale).

    Parameters
    ----------
    vertices : (V, 3) float, m
        Vertices about the centroid.

    Returns
    -------
    float
        The radius (m) that axes, arrows and view limits are drawn to.
    """
    if len(vertices) == 0:
        return 1.0
    radius = float(np.sqrt((vertices**2).sum(axis=1).max()))
    return radius if radius > 0 else 1.0
