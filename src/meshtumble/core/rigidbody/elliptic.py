"""Elliptic-function numerics of the exact solution: the constants of one orbit, sn/cn/dn to full
relative accuracy, and the twist integral of the third kind (Carlson's R_J, made accurate near the
separatrix by reflection and doubling).

The formulas are derived in :mod:`meshtumble.core.rigidbody.solution`; arrays of per-body
constants are (b, 1) columns broadcasting against times. Everything is dimensionless except where
a docstring says otherwise.
"""

from __future__ import annotations

import numpy as np
from scipy import special

__all__ = [
    "GAUSS_AMPLIFICATION",
    "RJ_SAFE_DN2",
    "circulating_state",
    "elliptic_constants",
    "gauss_functions",
    "gauss_sum",
    "gauss_twist",
    "jacobi",
    "reduced_argument",
    "third_kind_accurate",
    "third_kind_by_doubling",
    "twist_integral",
]


def elliptic_constants(j: np.ndarray, w: np.ndarray) -> dict:
    """Constants of the elliptic solution in the working frame (see module docstring)."""
    j1, j2, j3 = j.T
    w1, w2, w3 = w.T
    sigma = np.sign(j3 - j1)
    two_e = j1 * w1 * w1 + j2 * w2 * w2 + j3 * w3 * w3
    l2 = (j1 * w1) ** 2 + (j2 * w2) ** 2 + (j3 * w3) ** 2
    ell = np.sqrt(l2)
    p3 = j1 * w1 * w1 * (j3 - j1) + j2 * w2 * w2 * (j3 - j2)  # 2E·J3 − L², sign σ
    p1 = j2 * w2 * w2 * (j2 - j1) + j3 * w3 * w3 * (j3 - j1)  # L² − 2E·J1, sign σ
    gap = j3 * w3 * w3 * (j3 - j2) - j1 * w1 * w1 * (j2 - j1)  # L² − 2E·J2, sign σ
    a1 = np.sqrt(p3 / (j1 * (j3 - j1)))
    a2 = np.sqrt(p3 / (j2 * (j3 - j2)))
    a3 = np.sqrt(p1 / (j3 * (j3 - j1)))
    lam = np.sqrt((j3 - j2) * p1 / (j1 * j2 * j3))
    m = (j2 - j1) * p3 / ((j3 - j2) * p1)
    mc = (j3 - j1) * gap / ((j3 - j2) * p1)
    # Near the separatrix take m = 1 − k'² (to half an ulp) so that ellipj's quarter period
    # is the K computed from k'²: the quotient above can land an ulp or two off, even above
    # 1 (ellipj: NaN), which shifts sn's period when k'² is below ~1e-16.
    m = np.minimum(np.where(mc < 0.5, 1.0 - mc, m), 1.0)
    # Initial amplitude φ0: cos φ0 = ω1/a1, sin φ0 = σ ω2/a2 (scaled to avoid 0/0).
    phi0 = np.arctan2(sigma * w2 * np.sqrt(j2 * (j3 - j2) * sigma), w1 * np.sqrt(j1 * (j3 - j1) * sigma))
    s0, c0 = np.sin(phi0), np.cos(phi0)
    big_k = special.elliprf(0.0, mc, 1.0)
    # elliprf overflows for subnormal k'²; there K = ln(4/k') to all digits
    big_k = np.where(np.isinf(big_k) & (mc > 0), np.log(4.0) - 0.5 * np.log(mc), big_k)
    f_reduced = s0 * special.elliprf(c0 * c0, c0 * c0 + mc * s0 * s0, 1.0)
    u0 = np.where(c0 >= 0, f_reduced, np.copysign(2.0, s0) * big_k - f_reduced)
    cc = j3 * a3
    alpha = (j1 * a1) ** 2
    beta = cc * cc * m
    # Below this, B(t) is constant to round-off (the twist is O(α/L²)); α = 0 is spin
    # exactly about axis 3.
    has_twist = alpha > 1e-200 * l2
    # τ = twist/α = σ J2 a2 / (J1 a1 L), finite as a1 → 0
    tau = sigma * j2 / (j1 * ell) * np.sqrt(j1 * (j3 - j1) / (j2 * (j3 - j2)))
    constants = dict(
        sigma=sigma,
        a1=a1,
        a2=a2,
        a3=a3,
        lam=lam,
        m=m,
        mc=mc,
        K=big_k,
        u0=u0,
        ell=ell,
        nu=two_e / ell,
        c=cc,
        alpha=np.where(has_twist, alpha, 1.0),
        beta=beta,
        beta_over_alpha=np.where(has_twist, beta / alpha, 0.0),
        tau=np.where(has_twist, tau, 0.0),
        j1=j1,
        j2=j2,
        j3=j3,
    )
    constants["half_period"] = 2 * big_k / lam
    # P(K) (see twist_integral), by doubling where R_J would lose digits
    ratio = constants["beta_over_alpha"]
    p_k = ratio / 3 * special.elliprj(0.0, mc, 1.0, 1.0 + ratio)
    fix = (mc < RJ_SAFE_DN2) & (ratio > 0) & np.isfinite(big_k)
    if np.any(fix):
        p_k[fix] = third_kind_by_doubling(big_k[fix], m[fix], mc[fix], ratio[fix], big_k[fix])
    constants["P_K"] = p_k
    # G over one period of dn, 2·G(K): sn = 1, cn = 0, dn = k'.
    constants["G_period"] = 2 * twist_integral(constants, big_k, np.ones_like(big_k), np.zeros_like(big_k), np.sqrt(mc))
    # J3 close to J2 (spin near the plane of two nearly equal moments): the split form of α·G
    # cancels to ~ulp·√((J3 − J1)/(J3 − J2)) of the twist; evaluate those bodies by gauss_twist
    constants["gauss"] = (j3 - j1) / (j3 - j2) > GAUSS_AMPLIFICATION
    _gauss_constants(constants)
    return constants


def jacobi(r, m, mc, big_k):
    """sn, cn, dn for ``|r| ≤ K``, with ellipj called at ``|argument| ≤ K/2`` only."""
    far = np.abs(r) > 0.5 * big_k
    w = np.where(far, big_k - np.abs(r), r)
    s_w, c_w, _, _ = special.ellipj(w, m)
    d_w = np.sqrt(c_w * c_w + mc * s_w * s_w)  # accurate where dn is small
    k_c = np.sqrt(mc)
    sn = np.where(far, np.copysign(c_w / d_w, r), s_w)
    cn = np.where(far, k_c * s_w / d_w, c_w)
    dn = np.where(far, k_c / d_w, d_w)
    return sn, cn, dn


def reduced_argument(c: dict, t):
    """Half-periods ``n`` and ``r = u − 2nK`` (``|r| ≤ K``) of ``u = λt + u0``, exactly in t."""
    turns = np.rint((c["lam"] * t + c["u0"]) / (2 * c["K"]))
    return turns, c["lam"] * (t - turns * c["half_period"]) + c["u0"]


def circulating_state(c: dict, t):
    """sn, cn, dn of ``u = λt + u0`` and the twist integral ``α·G(u)``, directly (any t)."""
    turns, r = reduced_argument(c, t)
    # ellipj loses digits towards u = K as k → 1 (~3e-13 at k'² = 1e-8, 1e-11 at 1e-12), but
    # not below K/2: beyond it use w = K − |r| (exact) and sn = cd w, cn = k' sd w, dn = k' nd w,
    # which also gives cn and dn to full relative accuracy where they are small.
    sn, cn, dn = jacobi(r, c["m"], c["mc"], c["K"])
    gauss = c["gauss"][:, 0]
    if np.all(gauss):
        twist = gauss_twist(c, r)
    elif np.any(gauss):
        twist = np.array(twist_integral(c, r, sn, cn, dn), dtype=float)
        twist = np.array(np.broadcast_to(twist, np.broadcast_shapes(np.shape(r), gauss[:, None].shape)))
        rows = np.flatnonzero(gauss)
        sub = {key: value[rows] for key, value in c.items()}
        twist[rows] = gauss_twist(sub, np.broadcast_to(r, twist.shape)[rows])
    else:
        twist = twist_integral(c, r, sn, cn, dn)
    g = turns * c["G_period"] + twist
    parity = 1.0 - 2.0 * np.mod(turns, 2.0)  # sn, cn change sign every 2K
    return parity * sn, parity * cn, dn, g


def twist_integral(c: dict, r, sn, cn, dn):
    """``α·G(r)``, ``G(r) = ∫₀^r dn/(L + c dn) du``, for ``|r| ≤ K`` (module docstring).

    Scaled by α so that every term stays finite as α → 0 (spin close to axis 3).
    """
    alpha, beta, ell, cc = c["alpha"], c["beta"], c["ell"], c["c"]
    ratio = c["beta_over_alpha"]
    amplitude_part = np.sqrt(alpha / (alpha + beta)) * np.arctan2(np.sqrt(alpha + beta) * sn, np.sqrt(alpha) * cn)
    third_kind = ratio * special.elliprj(cn * cn, dn * dn, 1.0, 1.0 + ratio * sn * sn)
    third_kind = sn**3 * third_kind  # 3·P(r)
    # scipy's elliprj loses digits when two arguments are small (cn², dn² → 0 near r = ±K close
    # to the separatrix: P off by ~1e-12 at k'² = 1e-5, 1e-9 at 1e-8); redo those by doubling.
    fix = (dn * dn < RJ_SAFE_DN2) & (ratio > 0) & np.isfinite(r)
    if np.any(fix):
        shape = np.broadcast_shapes(np.shape(r), np.shape(ratio))
        pick = np.broadcast_to(fix, shape)

        def take(x):
            return np.broadcast_to(x, shape)[pick]

        third_kind = np.array(np.broadcast_to(third_kind, shape))
        third_kind[pick] = 3 * third_kind_accurate(
            take(r), take(c["m"]), take(c["mc"]), take(ratio), take(c["K"]), take(c["P_K"])
        )
    return ell * amplitude_part - cc * r + (ell * ell / (3 * cc)) * third_kind


#: bodies whose split twist integral would lose more than this factor on round-off
#: (√((J3 − J1)/(J3 − J2)) squared) take :func:`gauss_twist`
GAUSS_AMPLIFICATION = 1e2


def _gauss_constants(c: dict) -> None:
    """Constants of :func:`gauss_twist` (k₁, k₁², k₁'², K₁, ν'), and G over a period for its bodies."""
    root_mc = np.sqrt(c["mc"])
    k1 = c["m"] / (1 + root_mc) ** 2  # (1 − k')/(1 + k'), without the cancellation
    c["k1"] = k1
    c["m1"] = k1 * k1
    c["mc1"] = 4 * root_mc / (1 + root_mc) ** 2  # 1 − k₁²
    c["K1"] = c["K"] / (1 + k1)
    c["nu1"] = c["alpha"] * k1 / (c["ell"] + c["c"]) ** 2  # (L − c) k₁ / (L + c)
    if np.any(c["gauss"]):
        rows = np.flatnonzero(c["gauss"])
        sub = {key: value[rows, None] for key, value in c.items()}
        c["G_period"] = np.array(c["G_period"], dtype=float)
        c["G_period"][rows] = 2 * gauss_twist(sub, c["K"][rows, None])[:, 0]


def gauss_twist(c: dict, r):
    """``α·G(r)``, ``G(r) = ∫₀^r dn/(L + c dn) du`` (``|r| ≤ K``), without the split of
    :func:`twist_integral`, for bodies with J3 close to J2 (its terms then cancel).

    Gauss's transformation (DLMF 22.7.3) ``dn(u, k) = (1 − k₁ s²)/(1 + k₁ s²)``, ``s = sn(v, k₁)``,
    ``v = u/(1 + k₁)``, ``k₁ = (1 − k')/(1 + k')``, makes the integrand
    ``(1 − k₁ s²)/((L + c)(1 + ν' s²))``, ``ν' = (L − c) k₁/(L + c) ≥ 0``, so that::

        G(r) = (1 + k₁)/(L + c) · (v − (k₁ + ν')/3 · s³ R_J(cn², dn², 1, 1 + ν' s²))

    (the functions of ``v`` to modulus k₁), a sum with no large coefficient: its error is
    round-off of G itself. Arrays of constants are (b, 1) columns, ``r`` (b, n).
    """
    return gauss_sum(c, *gauss_functions(c, r))


def gauss_functions(c: dict, r):
    """``v = r/(1 + k₁)`` and sn, cn, dn of v to modulus k₁ (``|r| ≤ K``; :func:`gauss_twist`)."""
    v = r / (1 + c["k1"])
    s, cn, dn = jacobi(v, c["m1"], c["mc1"], c["K1"])
    return v, s, cn, dn


def gauss_sum(c: dict, v, s, cn, dn):
    """:func:`gauss_twist`'s sum from ``v`` and its functions to modulus k₁ (:func:`gauss_functions`)."""
    k1, nu1 = c["k1"], c["nu1"]
    third = s**3 * special.elliprj(cn * cn, dn * dn, 1.0, 1.0 + nu1 * s * s)
    return c["alpha"] * (1 + k1) / (c["ell"] + c["c"]) * (v - (k1 + nu1) / 3 * third)


#: R_J(cn², dn², 1, p) is used directly where dn² ≥ this (P then good to ~2e-14 for any k';
#: dn ≥ k', so only orbits with k'² below it ever take the doubling route)
RJ_SAFE_DN2 = 5e-3


def third_kind_accurate(r, m, mc, rho, big_k, p_k):
    """``P(r)`` (1-D arrays, ``|r| ≤ K``) where ``R_J`` at ``r`` itself would lose digits.

    Beyond K/2, reflect: the addition theorem at ``u = K`` (sn = 1, cn = 0, dn = k') gives
    ``P(K − w) = P(K) − P(w) − (√ρ/R) atan(√ρ R sn w cd w / (1 + ρ))`` (its second argument is
    1 + ρ > 0), with ``w = K − |r| ≤ K/2`` where dn² ≥ k'; below that, or where dn²(w) is still
    small, double (:func:`third_kind_by_doubling`).
    """
    far = np.abs(r) > 0.5 * big_k
    w = np.where(far, big_k - np.abs(r), np.abs(r))
    s_w, c_w, d_w = jacobi(w, m, mc, big_k)
    # P(w): from R_J where dn²(w) is safe (only beyond K/2), by doubling elsewhere
    easy = far & (d_w * d_w >= RJ_SAFE_DN2)
    hard = ~easy
    p = np.empty_like(r)
    rho_e = rho[easy]
    s_e, c_e, d_e = s_w[easy], c_w[easy], d_w[easy]
    p[easy] = rho_e / 3 * s_e**3 * special.elliprj(c_e * c_e, d_e * d_e, 1.0, 1.0 + rho_e * s_e * s_e)
    if np.any(hard):
        p[hard] = third_kind_by_doubling(w[hard], m[hard], mc[hard], rho[hard], big_k[hard])
    # beyond K/2, reflect: P(r) = P(K) − P(w) − (√ρ/R) atan(√ρ R sn w cd w / (1 + ρ))
    rho_f = rho[far]
    big_r = np.sqrt((m[far] + rho_f) * (1 + rho_f))
    p[far] = (
        p_k[far]
        - p[far]
        - np.sqrt(rho_f) / big_r * np.arctan(np.sqrt(rho_f) * big_r * s_w[far] * c_w[far] / (d_w[far] * (1 + rho_f)))
    )
    return np.copysign(p, r)


def third_kind_by_doubling(r, m, mc, rho, big_k):
    """``P(r) = ∫₀^r ρ sn²/(1 + ρ sn²) du`` (1-D arrays), halving r until ``|r|/2^j ≤ 2``.

    ``P`` there comes from ``R_J`` at arguments ≥ sech² 2 = 0.07, then the
    duplication case of the third-kind addition theorem (:func:`evaluate_uniform`)::

        P(2u) = 2 P(u) + (√ρ/R) atan2(√ρ R sn²u sn 2u, 1 + ρ sn²2u − ρ sn²u cn 2u dn 2u),

    whose second argument is ≥ 1 for |u| ≤ K (principal branch). The error doubles per level
    (≤ 8 levels even for k'² ~ 1e-300).
    """
    with np.errstate(divide="ignore"):  # r = 0: one level, harmlessly
        level = np.clip(np.ceil(np.log2(np.abs(r) / 2.0)), 1.0, 1100.0)  # finite r only
    big_r = np.sqrt((m + rho) * (1 + rho))
    kappa, q_scale = np.sqrt(rho) / big_r, np.sqrt(rho) * big_r
    s, c, d, _ = special.ellipj(np.ldexp(r, -level.astype(int)), m)
    d = np.sqrt(c * c + mc * s * s)
    p = rho / 3 * s**3 * special.elliprj(c * c, d * d, 1.0, 1.0 + rho * s * s)
    while np.any(level > 0):
        act = level > 0
        level[act] -= 1
        s_half = s[act]
        s2, c2, d2 = jacobi(np.ldexp(r[act], -level[act].astype(int)), m[act], mc[act], big_k[act])
        rho_a = rho[act]
        p[act] = 2 * p[act] + kappa[act] * np.arctan2(
            q_scale[act] * s_half * s_half * s2, 1 + rho_a * s2 * s2 - rho_a * s_half * s_half * c2 * d2
        )
        s[act] = s2
    return p
