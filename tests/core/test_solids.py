"""The exact T-handle in closed form against two independent references:
the converged values in docs/mass-properties.md §5 (a mesh refined to 8192 segments and
Richardson-extrapolated), and direct numerical quadrature of the overlap (scipy)."""

import numpy as np
import pytest
from scipy import integrate

from meshtumble.core.solids import t_handle_exact

TITANIUM = 4510.0


def test_matches_the_published_converged_values():
    e = t_handle_exact()
    assert e.volume * 1e9 == pytest.approx(11447.6391, abs=1e-4)  # mm³
    assert e.volume * TITANIUM == pytest.approx(0.05162885, abs=1e-8)  # kg
    assert e.centroid[0] * 1e3 == pytest.approx(8.511664, abs=1e-6)  # mm
    np.testing.assert_allclose(
        e.inertia_centroid(TITANIUM).diagonal() * 1e4,  # kg·cm²
        [0.2994311, 0.4084842, 0.1155443],
        atol=1e-7,
    )
    np.testing.assert_allclose(e.inertia_centroid(TITANIUM) - np.diag(e.inertia_centroid(TITANIUM).diagonal()), 0.0)


def test_overlap_integrals_by_quadrature():
    """The half Steinmetz solid's integrals, by scipy's tplquad instead of the closed form."""
    r = 0.005

    # region: -r<y<r, 0<x<s, -s<z<s with s = sqrt(r²-y²)
    def quad(f):
        return integrate.tplquad(
            lambda z, x, y: f(x, y, z),
            -r,
            r,
            0,
            lambda y: np.sqrt(r * r - y * y),
            lambda y, x: -np.sqrt(r * r - y * y),
            lambda y, x: np.sqrt(r * r - y * y),
            epsabs=0,
            epsrel=1e-11,
        )[0]

    big = t_handle_exact(diameter=2 * r, stem_length=0.050, bar_length=0.100)
    disk = np.pi * r * r
    # union = bar + stem − overlap: recover the overlap from the closed form and compare
    overlap_volume = disk * 0.100 + disk * 0.050 - big.volume
    overlap_xx = np.pi * r**4 / 4 * 0.100 + disk * 0.050**3 / 3 - big.second_moments_origin[0, 0]
    assert overlap_volume == pytest.approx(quad(lambda x, y, z: 1.0), rel=1e-9)
    assert overlap_xx == pytest.approx(quad(lambda x, y, z: x * x), rel=1e-9)
    overlap_yy = np.pi * r**4 / 4 * (0.100 + 0.050) - big.second_moments_origin[1, 1]
    assert overlap_yy == pytest.approx(quad(lambda x, y, z: y * y), rel=1e-9)
    overlap_zz = disk * 0.100**3 / 12 + np.pi * r**4 / 4 * 0.050 - big.second_moments_origin[2, 2]
    assert overlap_zz == pytest.approx(quad(lambda x, y, z: z * z), rel=1e-9)


def test_refuses_shapes_outside_the_formula():
    with pytest.raises(ValueError):
        t_handle_exact(diameter=0.2)
