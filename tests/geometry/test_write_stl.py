"""Tests of meshtumble.geometry.write_stl: a part written as binary STL and read back."""

import numpy as np
import pytest

from meshtumble.errors import MeshtumbleError
from meshtumble.geometry import load_part, write_stl
from meshtumble.shapes import build_t_handle


def test_write_stl_round_trip_refuses_to_overwrite(tmp_path):
    part = build_t_handle(segments=32)
    path = write_stl(tmp_path / "t.stl", part)
    again = load_part(path, units=part.units)
    np.testing.assert_allclose(again.triangles, part.triangles, atol=1e-9)
    with pytest.raises(MeshtumbleError, match="exists"):
        write_stl(path, part)
    write_stl(path, build_t_handle(segments=16), overwrite=True)
    assert len(load_part(path).faces) < len(part.faces)
    assert [p.name for p in tmp_path.iterdir()] == ["t.stl"]  # no temporary left behind
