"""Tests of meshtumble.geometry.union: --union merges overlapping and crossing solids."""

import numpy as np
import pytest
from cubes import cube_soup
from partfiles import write

from meshtumble.geometry import load_part


def test_a_solid_inside_a_solid_wound_alike_overlaps_and_union_merges_it(tmp_path):
    outer, inner = cube_soup(size=10.0), cube_soup(offset=(2, 2, 2), size=6.0)
    path = write(tmp_path / "overlap.stl", np.concatenate([outer, inner]))
    part = load_part(path, units="mm")
    assert "bodies overlap: 216 mm³" in " ".join(part.warnings) and "--union" in " ".join(part.warnings)
    assert part.overlap == pytest.approx(216e-9, rel=1e-12)
    assert part.integrals.volume == pytest.approx((1000 + 216) * 1e-9, rel=1e-12)  # counted twice
    united = load_part(path, units="mm", union=True)
    assert united.integrals.volume == pytest.approx(1000e-9, rel=1e-9)
    assert united.bodies == 1 and "united 2 bodies" in " ".join(united.warnings)
    # the same file with the inner cube wound inwards: a cavity, and --union keeps it
    cavity = write(tmp_path / "hollow.stl", np.concatenate([outer, inner[:, ::-1]]))
    assert load_part(cavity, units="mm", union=True).integrals.volume == pytest.approx(784e-9, rel=1e-12)


def test_union_of_crossing_solids_counts_their_common_volume_once(tmp_path):
    a, b = cube_soup(size=10.0), cube_soup(offset=(5, 0, 0), size=10.0)
    path = write(tmp_path / "crossing.stl", np.concatenate([a, b]))
    assert load_part(path, units="mm").integrals.volume == pytest.approx(2000e-9, rel=1e-12)
    assert load_part(path, units="mm", union=True).integrals.volume == pytest.approx(1500e-9, rel=1e-9)
