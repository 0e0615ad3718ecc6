"""Tests of meshtumble.readers._common: the regular-file check every reader is behind, and the
invariants finish gives a result."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from meshtumble.errors import MeshtumbleError
from meshtumble.readers import check_regular_file, read_mesh
from meshtumble.readers._common import finish


def test_read_mesh_refuses_character_devices():
    with pytest.raises(MeshtumbleError, match="is a character device, not a regular mesh file"):
        read_mesh("/dev/null")


def test_check_regular_file_gives_the_size_of_a_regular_file(tmp_path):
    path = tmp_path / "a.toml"
    path.write_bytes(b"x = 1\n")
    assert check_regular_file(path, "TOML file", 100) == 6
    with pytest.raises(MeshtumbleError, match="larger than"):
        check_regular_file(path, "TOML file", 5)


def test_finish_keeps_the_transforms_of_the_bodies_it_keeps():
    """Names and transforms of bodies without a triangle are dropped together; fewer than two
    bodies: none (and no transforms)."""
    triangles = np.zeros((3, 3, 3))
    moves = [np.eye(4) * k for k in (1.0, 2.0, 3.0)]
    data = finish(Path("x"), triangles, None, ["a", "b", "c"], np.array([0, 2, 2]), transforms=moves)
    assert data.body_names == ("a", "c")
    assert [t[0, 0] for t in data.body_transforms] == [1.0, 3.0]
    one = finish(Path("x"), triangles, None, ["a", "b"], np.array([1, 1, 1]), transforms=moves[:2])
    assert one.body_names == () and one.body_transforms == () and one.body_of_triangle is None
