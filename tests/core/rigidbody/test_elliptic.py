"""The elliptic numerics against quadrature and scipy: sn/cn/dn near K, the third-kind integral P
where R_J alone loses digits (close to the separatrix)."""

import numpy as np
import pytest
from scipy import integrate, special

from meshtumble.core.rigidbody import elliptic


def quadrature_p(r, m, rho):
    """P(r) = ∫₀^r ρ sn²/(1 + ρ sn²) du by adaptive quadrature."""

    def f(u):
        sn = special.ellipj(u, m)[0]
        return rho * sn * sn / (1 + rho * sn * sn)

    return integrate.quad(f, 0.0, r, epsabs=1e-15, epsrel=1e-13, limit=400)[0]


@pytest.mark.parametrize("mc", [0.3, 1e-4, 1e-8])
def test_jacobi_agrees_with_scipy_and_the_identities_towards_k(mc):
    m = 1.0 - mc
    big_k = special.ellipk(m)
    r = np.array([0.1, 0.4, 0.7, 0.95]) * big_k
    sn, cn, dn = elliptic.jacobi(r, m, mc, big_k)
    np.testing.assert_allclose(sn * sn + cn * cn, 1.0, rtol=1e-14)
    np.testing.assert_allclose(dn * dn, 1.0 - m * sn * sn, rtol=1e-12, atol=1e-15)
    s_ref, _, d_ref, _ = special.ellipj(r, m)
    np.testing.assert_allclose(sn, s_ref, rtol=1e-12)
    np.testing.assert_allclose(dn, d_ref, rtol=1e-8)  # scipy's own dn loses digits near K as k' → 0
    # the reflection dn(r) dn(K − r) = k' holds to round-off
    _, _, dn_far = elliptic.jacobi(big_k - r, m, mc, big_k)
    np.testing.assert_allclose(dn * dn_far, np.sqrt(mc), rtol=1e-14)


@pytest.mark.parametrize("mc", [1e-3, 1e-6])
@pytest.mark.parametrize("rho", [0.5, 3.0])
def test_third_kind_by_doubling_and_reflection_match_quadrature(mc, rho):
    m = 1.0 - mc
    big_k = special.elliprf(0.0, mc, 1.0)
    r = np.array([0.3, 0.6, 0.9, 0.999]) * big_k
    ones = np.ones_like(r)
    expected = np.array([quadrature_p(x, m, rho) for x in r])
    doubled = elliptic.third_kind_by_doubling(r, m * ones, mc * ones, rho * ones, big_k * ones)
    np.testing.assert_allclose(doubled, expected, rtol=1e-10)
    p_k = elliptic.third_kind_by_doubling(
        np.array([big_k]), np.array([m]), np.array([mc]), np.array([rho]), np.array([big_k])
    )
    accurate = elliptic.third_kind_accurate(-r, m * ones, mc * ones, rho * ones, big_k * ones, p_k * ones)
    np.testing.assert_allclose(accurate, -expected, rtol=1e-10)  # odd in r
