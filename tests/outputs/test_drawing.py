"""meshtumble.outputs.drawing: the drawing scale of a part (moved out of the core)."""

from __future__ import annotations

import numpy as np
import pytest
from cubes import CUBE_VERTICES

from meshtumble.outputs.drawing import part_radius


def test_part_radius_is_the_farthest_vertex_or_one():
    assert part_radius(CUBE_VERTICES - 0.5) == pytest.approx(np.sqrt(0.75), rel=1e-15)
    assert part_radius(np.empty((0, 3))) == 1.0
    assert part_radius(np.zeros((4, 3))) == 1.0
