"""The quaternion convention the video's frames rely on (moved from tests/test_video.py)."""

from __future__ import annotations

import numpy as np

from meshtumble.core.quaternion import to_rotation_matrix


def test_rotation_matrix_of_a_quarter_turn_about_z():
    """The frames rotate the mesh by ``core.quaternion.to_rotation_matrix``: part to inertial."""
    angle = np.pi / 2
    q = np.array([[np.cos(angle / 2), 0.0, 0.0, np.sin(angle / 2)]])
    R = to_rotation_matrix(q)[0]
    np.testing.assert_allclose(R @ [1, 0, 0], [0, 1, 0], atol=1e-12)
