"""Tests of meshtumble.geometry.part: the integrals a Part carries are those of its surface."""

import numpy as np
import pytest
from cubes import cube_soup
from partfiles import write

from meshtumble.core import triangles
from meshtumble.geometry import load_part, surface_integrals


@pytest.mark.parametrize(
    "soup, expected_volume",
    [
        (cube_soup(size=2.0), 8.0),
        (cube_soup()[:, ::-1], 1.0),  # all bodies reversed: the integrals are negated
        (np.concatenate([cube_soup(), cube_soup(offset=(3, 0, 0), size=2)[:, ::-1]]), 9.0),  # mixed
        (np.concatenate([cube_soup(size=3), cube_soup(offset=(1, 1, 1))[:, ::-1]]), 26.0),  # cavity
    ],
)
def test_handed_over_integrals_match_a_fresh_computation(tmp_path, soup, expected_volume):

    part = load_part(write(tmp_path / "p.stl", soup), units="m")
    fresh = surface_integrals(part.vertices, part.faces)  # computed afresh from vertices and faces
    assert fresh is not part.integrals
    assert part.integrals.volume == pytest.approx(expected_volume, rel=1e-12)
    for key in ("reference", "first", "second"):
        np.testing.assert_allclose(getattr(part.integrals, key), getattr(fresh, key), rtol=1e-12, atol=1e-12)
    assert part.integrals.area == pytest.approx(fresh.area, rel=1e-13)
    soup_props = triangles.mass_properties(part.triangles, 2700.0)
    from meshtumble.massprops import analyze
    from meshtumble.materials import Material

    props = analyze(part, Material("x", 2700.0, "test")).properties
    np.testing.assert_allclose(
        props.inertia_centroid,
        soup_props.inertia_centroid,
        rtol=0,
        atol=1e-11 * np.abs(soup_props.inertia_centroid).max(),
    )
    np.testing.assert_allclose(props.centroid, soup_props.centroid, rtol=0, atol=1e-12)
