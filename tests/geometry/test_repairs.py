"""Tests of meshtumble.geometry.repairs: welding within --weld-tol, inconsistent winding, repeated triangles."""

import numpy as np
import pytest
from cubes import cube_soup
from partfiles import noisy_cube_soup, refusal, write, write_obj

from meshtumble.core import triangles
from meshtumble.geometry import load_part


def test_noise_at_zero_is_welded_and_the_result_does_not_depend_on_position(tmp_path):
    part = load_part(write_obj(tmp_path / "noisy.obj", noisy_cube_soup()), units="mm")
    assert part.closed and part.bodies == 1
    assert any("welded" in w and "--weld-tol" in w for w in part.notes)  # a routine repair: a note
    assert not any("welded" in w for w in part.warnings)
    assert part.integrals.volume == pytest.approx(1e-6, rel=1e-12)  # 10 mm cube, closed form
    far = load_part(write_obj(tmp_path / "far.obj", noisy_cube_soup((1234.5, -987.25, 3e4))), units="mm")
    a = triangles.properties_from_integrals(part.integrals, 1000.0)
    b = triangles.properties_from_integrals(far.integrals, 1000.0)
    assert b.volume == pytest.approx(a.volume, rel=1e-9)
    np.testing.assert_allclose(b.inertia_centroid, a.inertia_centroid, rtol=0, atol=1e-9 * a.inertia_centroid.max())
    # the exact weld alone would have refused it: a tolerance of 0 leaves the cracks open
    assert "not closed" in refusal(tmp_path / "noisy.obj", units="mm", weld_tol=0.0)


def test_a_crack_wider_than_the_tolerance_is_refused_with_its_width(tmp_path):
    """A 10 mm cube cut at z = 5 mm into two open boxes 1 µm apart: two rims, 1 µm between them."""
    bottom_box = cube_soup(size=10.0) * [1, 1, 0.5]
    top_box = cube_soup(size=10.0) * [1, 1, 0.5] + [0, 0, 5.001]
    keep_bottom = ~np.all(bottom_box[:, :, 2] == 5.0, axis=1)  # the lower box without its top
    keep_top = ~np.all(top_box[:, :, 2] == 5.001, axis=1)  # the upper box without its bottom
    path = write_obj(tmp_path / "cracked.obj", np.concatenate([bottom_box[keep_bottom], top_box[keep_top]]))
    message = refusal(path, units="mm")
    assert "not closed: 8 boundary edges in 2 holes or cracks" in message
    assert "the widest spanning 14.1 mm, the nearest rims 0.001 mm apart" in message
    part = load_part(path, units="mm", weld_tol=1e-3)  # 1e-3 of its 17.3 mm diagonal: 0.017 mm
    # the upper rim welded onto the lower one: one box from z = 0 to 10.001 mm
    assert part.closed and part.integrals.volume == pytest.approx(1000.1e-9, rel=1e-9)


def test_inconsistent_winding_is_fixed_and_counted(tmp_path):
    soup = cube_soup(size=10.0)
    soup[[1, 4, 9]] = soup[[1, 4, 9]][:, ::-1]
    part = load_part(write(tmp_path / "mixed.stl", soup), units="mm")
    assert "flipped 3 of 12 faces in 1 surface" in " ".join(part.warnings)
    assert part.integrals.volume == pytest.approx(1e-6, rel=1e-12)


def test_a_triangle_written_twice_is_ignored_not_called_a_hole(tmp_path):
    """A 10 mm cube with one triangle repeated (same corners, same way round): the copy is
    dropped with a warning and the cube is 1000 mm³; a triangle repeated the other way round
    cancels itself and needs nothing."""
    soup = cube_soup(size=10.0)
    part = load_part(write(tmp_path / "twice.stl", np.concatenate([soup, soup[3:4]])), units="mm")
    assert part.integrals.volume == pytest.approx(1000e-9, rel=1e-12)
    assert "ignored 1 repeated triangle (the same corners, the same way round, as another)" in part.warnings
    assert not any("zero-area" in w for w in part.warnings)
    rolled = np.concatenate([soup, soup[3:4][:, [1, 2, 0]]])  # the same triangle from another corner
    assert load_part(write(tmp_path / "rolled.stl", rolled), units="mm").integrals.volume == pytest.approx(
        1e-6, rel=1e-12
    )
