"""Tests of meshtumble.readers.ply: PLY and OFF through trimesh."""

from __future__ import annotations

import numpy as np
from meshfiles import CUBE, CUBE_FACES, CUBE_VERTICES, write

from meshtumble.readers import read_mesh


def test_ply_and_off(tmp_path):
    ply = (
        "ply\nformat ascii 1.0\nelement vertex 8\nproperty double x\nproperty double y\n"
        "property double z\nelement face 12\nproperty list uchar int vertex_indices\nend_header\n"
        + "".join(f"{x:g} {y:g} {z:g}\n" for x, y, z in CUBE_VERTICES)
        + "".join(f"3 {a} {b} {c}\n" for a, b, c in CUBE_FACES)
    )
    off = (
        "OFF\n8 12 0\n"
        + "".join(f"{x:g} {y:g} {z:g}\n" for x, y, z in CUBE_VERTICES)
        + "".join(f"3 {a} {b} {c}\n" for a, b, c in CUBE_FACES)
    )
    for name, text in (("cube.PLY", ply), ("cube.off", off)):
        mesh = read_mesh(write(tmp_path, name, text.encode()))
        assert mesh.unit is None and mesh.triangles.dtype == np.float64
        np.testing.assert_array_equal(mesh.triangles, CUBE)
