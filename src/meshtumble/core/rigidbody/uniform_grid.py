"""The uniform-grid fast path of the exact solution: on ``t[i] = t[0] + i·dt`` the elliptic
functions are evaluated exactly only at anchors and offsets, the samples between follow from the
addition theorems (:func:`evaluate_uniform`); it agrees with direct evaluation to round-off.
"""

from __future__ import annotations

import numpy as np
from scipy import special

from .. import quaternion as quat
from .elliptic import circulating_state, gauss_functions, gauss_sum, reduced_argument

__all__ = ["UNIFORM_CHUNK_ELEMENTS", "block_half_length", "evaluate_uniform", "uniform_constants", "uniform_step"]

#: grids shorter than this are evaluated directly
UNIFORM_MIN_SAMPLES = 64
#: bounds on the offsets each side of an anchor (block 2H + 1 samples) on a uniform grid
BLOCK_MIN, BLOCK_MAX = 4, 128
#: elements per fast-path chunk (its temporaries stay in cache)
UNIFORM_CHUNK_ELEMENTS = 1 << 14


def uniform_step(t: np.ndarray) -> float | None:
    """``dt`` if ``t[i] = t[0] + i·dt`` to within 4 ulps of ``max |t|``, else None."""
    n = t.size
    if n < UNIFORM_MIN_SAMPLES:
        return None
    t0, t1 = float(t[0]), float(t[-1])
    dt = (t1 - t0) / (n - 1)
    if not (np.isfinite(t0) and np.isfinite(t1) and np.isfinite(dt)):
        return None
    grid = np.arange(n, dtype=float)
    grid *= dt
    grid += t0
    grid -= t
    tolerance = 4 * np.spacing(max(abs(t0), abs(t1)))
    return dt if np.abs(grid).max() <= tolerance else None


def uniform_constants(c: dict) -> dict:
    """Per-body constants of the uniform-grid evaluation (:func:`evaluate_uniform`)."""
    rho = c["beta_over_alpha"]  # β/α = J3 (J2 − J1) / (J1 (J3 − J2)): moments only
    root_rho = np.sqrt(rho)
    big_r = np.sqrt((c["m"] + rho) * (1 + rho))
    corr_scale = np.where(big_r > 0, root_rho / np.where(big_r > 0, big_r, 1.0), 0.0)
    scale = np.concatenate((c["a1"], c["sigma"] * c["a2"], c["a3"]), axis=1)  # ω = scale·(cn, sn, dn)
    jn = np.concatenate((c["j1"], c["j2"], c["j3"]), axis=1) * scale / c["ell"]  # n = jn·(cn, sn, dn)
    # q = c0 ⊗ x ⊗ p is linear in x; row j of this matrix is c0 ⊗ e_j ⊗ p. With
    # x = (cz b0, cz n2 + sz n1, sz n2 − cz n1, sz b0) and n1 = jn1 cn, n2 = jn2 sn, q is the
    # product of (cz b0, sz b0, cz sn, sz cn, sz sn, cz cn) with the rows below.
    basis = np.eye(4)[None, :, :]
    rows = quat.multiply(c["c0"][:, None, :], quat.multiply(basis, c["p"][:, None, :]))
    jn1, jn2 = jn[:, 0, None], jn[:, 1, None]
    q_matrix = np.stack(
        (rows[:, 0], rows[:, 3], jn2 * rows[:, 1], jn1 * rows[:, 1], jn2 * rows[:, 2], -jn1 * rows[:, 2]), axis=1
    )
    # Largest |λ·v| the addition formulas take (split_phase, gauss_phase).
    with np.errstate(divide="ignore"):
        reach = np.minimum(
            1.2, np.minimum(3.0 / np.sqrt(1 + rho), 3.0 / (root_rho * np.sqrt((c["m"] + rho) / (1 + rho))))
        )
    reach = np.where(c["gauss"], 1.2, reach)
    # gauss_phase: q = √ν' R₁ (below 1e-150, atan2(q x, y)/q is x/y to all digits: kept off
    # subnormals) and the correction's factor τ A κ / (2q)
    nu1 = c["nu1"]
    gauss_q = np.maximum(np.sqrt(nu1) * np.sqrt((c["m1"] + nu1) * (1 + nu1)), 1e-150)
    gauss_a = c["alpha"] * (1 + c["k1"]) / (c["ell"] + c["c"])
    return dict(
        rho=rho,
        one_p_rho=1 + rho,
        root_1p_rho=np.sqrt(1 + rho),
        corr_q=root_rho * big_r,
        half_psi=-0.5 * c["tau"] * c["ell"] / np.sqrt(1 + rho),
        half_corr=-0.5 * c["tau"] * c["ell"] ** 2 / c["c"] * corr_scale,
        pi_coeff=c["tau"] * c["ell"] ** 2 / c["c"],
        reach=reach,
        omega_matrix=scale[:, :, None] * c["perm"],
        jn=jn,
        q_matrix=q_matrix,
        gauss_q=gauss_q,
        gauss_corr=0.5 * c["tau"] * gauss_a * (c["k1"] + nu1) / gauss_q,
    )


def block_half_length(c: dict, dt: float, n: int) -> np.ndarray:
    """Offsets each side of an anchor, per body (block 2H + 1); 0: evaluate directly."""
    target = int(np.clip(np.sqrt(n / 2), BLOCK_MIN, BLOCK_MAX))
    step = c["lam"][:, 0] * abs(dt)
    with np.errstate(divide="ignore", invalid="ignore"):
        fit = np.floor(c["reach"][:, 0] / step)
    fit = np.where(step > 0, fit, target)
    return np.where(fit >= BLOCK_MIN, np.minimum(fit, target), 0).astype(int)


def evaluate_uniform(c: dict, t: np.ndarray, dt: float, half: int, omega_out, q_out) -> None:
    """ω and q of circulating bodies on the grid ``t[i] = t[0] + i·dt``, written to ``omega_out``
    (b, n, 3) rad/s and ``q_out`` (b, n, 4); ``c`` holds (b, 1) columns of bodies of one kind
    (all or none taking :func:`~meshtumble.core.rigidbody.elliptic.gauss_twist`).

    Blocks of ``2H + 1`` samples around anchors ``t_a = t[0] + (a(2H+1) + H)·dt``: sn, cn, dn
    and the twist integral are evaluated exactly (as in the direct path) at the anchors and at
    the offsets ``v_j = λ·j·dt``, ``0 ≤ j ≤ H`` (sn and the twist are odd, cn and dn even); every
    sample follows from the addition theorems (:func:`add_jacobi`, :func:`split_phase`,
    :func:`gauss_phase`). Nothing is carried from block to block, so the error does not grow
    with the number of samples. The grid matches ``t`` to 4 ulps of ``max |t|``, no more than
    the rounding of the times themselves.
    """
    n = t.size
    block = 2 * half + 1
    n_anchor = -(-n // block)
    ta = t[0] + (np.arange(n_anchor) * block + half) * dt
    s1, c1, d1, g1 = circulating_state(c, ta[None, :])
    phase_a = 0.5 * (c["nu"] * ta - c["tau"] * (g1 - c["G0"]))
    steps = np.arange(half + 1) * dt
    v = c["lam"] * steps
    s2, c2, d2, _ = special.ellipj(v, c["m"])
    d2 = np.sqrt(c2 * c2 + c["mc"] * s2 * s2)
    gauss = bool(np.all(c["gauss"]))
    if gauss:
        offsets, h = _gauss_offsets(c, v, steps)
    else:
        rho = c["rho"]
        p2 = rho / 3 * s2**3 * special.elliprj(c2 * c2, d2 * d2, 1.0, 1.0 + rho * s2 * s2)
        h = c["nu"] * steps + (c["tau"] * c["c"]) * v - c["pi_coeff"] * p2
    s2, c2, d2, phase_v = _odd(s2), _even(c2), _even(d2), _odd(0.5 * h)
    tmp = np.empty((s1.shape[0], n_anchor, block))
    sn, cn, dn, s_sq = add_jacobi((s1, c1, d1), (s2, c2, d2), c["m"], c["mc"], tmp)
    if gauss:
        phase = gauss_phase(c, reduced_argument(c, ta[None, :])[1], offsets, tmp)
    else:
        phase = split_phase(c, (s1, c1), s2, (sn, cn, dn, s_sq), tmp)
    phase += _anchor(phase_a)
    phase += phase_v
    _write_omega(c["omega_matrix"], [x.reshape(x.shape[0], -1)[:, :n] for x in (cn, sn, dn)], omega_out)
    _write_attitude(c, (sn, cn, dn), phase, n, q_out)


def _odd(x):
    """Values at offsets 0..H of an odd function, as (b, 1, 2H + 1) at offsets −H..H."""
    return np.concatenate((-x[:, :0:-1], x), axis=1)[:, None, :]


def _even(x):
    """Values at offsets 0..H of an even function, as (b, 1, 2H + 1) at offsets −H..H."""
    return np.concatenate((x[:, :0:-1], x), axis=1)[:, None, :]


def _anchor(x):
    return x[:, :, None]


def add_jacobi(anchor_state, offset_state, m, mc, tmp):
    """sn, cn, dn (and sn²) at anchor + offset from their values at each (DLMF 22.8.1–2)::

        s = (s1 c2 d2 + s2 c1 d1)/D,   c = (c1 c2 − s1 s2 d1 d2)/D,   D = 1 − k² s1² s2²,

    ``d = √(c² + k'² s²)`` as in the direct path. ``s1, c1, d1`` (b, A) at the anchors,
    ``s2, c2, d2`` (b, 1, M) at the offsets, ``m = k²``, ``mc = k'²`` (b, 1); ``tmp`` a (b, A, M)
    scratch array. For ``|v| ≤ 1.2``, ``D ≥ 1 − k² sn²v = dn²v ≥ sech²v ≥ 0.33`` whatever k, and
    each numerator is a sum of two terms bounded by 1: a few ulps of absolute error, like ellipj's.
    """
    s1, c1, d1 = anchor_state
    s2, c2, d2 = offset_state
    den = np.multiply(_anchor(m * s1 * s1), s2 * s2)
    np.subtract(1.0, den, out=den)
    sn = np.multiply(_anchor(s1), c2 * d2)
    sn += np.multiply(_anchor(c1 * d1), s2, out=tmp)
    sn /= den
    cn = np.multiply(_anchor(c1), c2)
    cn -= np.multiply(_anchor(s1 * d1), s2 * d2, out=tmp)
    cn /= den
    s_sq = np.multiply(sn, sn)
    dn = np.multiply(cn, cn, out=den)
    dn += np.multiply(mc[:, :, None], s_sq, out=tmp)
    np.sqrt(dn, out=dn)
    return sn, cn, dn, s_sq


def split_phase(c: dict, anchor_state, s2, state, tmp):
    """Half the twist's change from the anchor, ``−τ/2 (αG(u) − αG(u_a))`` less the offset's own
    terms, for bodies whose twist is split (:func:`~meshtumble.core.rigidbody.elliptic.twist_integral`).

    ``α·G = L·ψ/√(1+ρ) − c·u + (L²/c)·P(u)``, ``ψ = atan2(√(1+ρ) sn, cn)``, ``ρ = β/α``,
    ``P(u) = ∫₀^u ρ sn²/(1 + ρ sn²)`` (the ``R_J`` term). ψ advances by the angle between the
    vectors ``(c1, √(1+ρ) s1)`` and ``(c, √(1+ρ) s)``, and P obeys the addition theorem of the
    integral of the third kind (Whittaker & Watson §22.741 with ``k² sn²a = −ρ``, a imaginary)::

        P(u+v) = P(u) + P(v) + (√ρ/R) atan2(√ρ R s1 s2 s, 1 + ρ s² − ρ s1 s2 c d),
        R = √((k² + ρ)(1 + ρ)).

    ``ψ' = √(1+ρ) dn/(1 + ρ sn²)`` moves ψ by at most ``√(1+ρ)|v|``; since
    ``0 ≤ P' ≤ ρ/(1+ρ)`` the P-term's angle is at most ``|v|√ρ √((k²+ρ)/(1+ρ))``. ``reach``
    keeps both below 3 < π, so each atan2 is on its principal branch. ``state`` is
    :func:`add_jacobi`'s (its sn² is overwritten).
    """
    s1, c1 = anchor_state
    sn, cn, dn, s_sq = state
    r = c["root_1p_rho"]
    cross = np.multiply(_anchor(r * c1), sn)
    cross -= np.multiply(_anchor(r * s1), cn, out=tmp)
    dot = np.multiply(_anchor(c["one_p_rho"] * s1), sn)
    dot += np.multiply(_anchor(c1), cn, out=tmp)
    phase = np.arctan2(cross, dot)
    phase *= c["half_psi"][:, :, None]
    num = np.multiply(_anchor(c["corr_q"] * s1), s2, out=cross)
    num *= sn
    prod = np.multiply(_anchor(s1), s2, out=dot)
    phase += _third_kind_addition(num, prod, (cn, dn, s_sq), c["rho"], c["half_corr"], tmp)
    return phase


def _third_kind_addition(num, prod, state, rho, factor, out):
    """``factor · atan2(num, 1 + ρ (s² − s1 s2 c d))``, the addition term of the third-kind integral
    (:func:`split_phase`, :func:`gauss_phase`), into ``out``; ``prod = s1 s2`` and ``state``
    ``= (c, d, s²)`` at the sum (b, A, M) are overwritten, ``rho`` and ``factor`` are (b, 1)."""
    cn, dn, s_sq = state
    prod *= cn
    prod *= dn
    s_sq -= prod
    s_sq *= rho[:, :, None]
    s_sq += 1.0
    corr = np.arctan2(num, s_sq, out=out)
    corr *= factor[:, :, None]
    return corr


def _gauss_offsets(c: dict, v, steps):
    """The offsets' functions to modulus k₁ (expanded to −H..H) and twice their own phase,
    ``ν·j·dt − τ·α G(v_j)``, for :func:`gauss_phase`; ``v`` (b, H + 1), ``steps`` (H + 1,) s."""
    w, s2, c2, d2 = gauss_functions(c, v)
    h = c["nu"] * steps - c["tau"] * gauss_sum(c, w, s2, c2, d2)
    return (_odd(s2), _even(c2), _even(d2)), h


def gauss_phase(c: dict, r_anchor, offsets, tmp):
    """Half the twist's change from the anchor, less the offset's own terms, for bodies whose
    twist is Gauss's sum (:func:`~meshtumble.core.rigidbody.elliptic.gauss_twist`).

    With ``V = u/(1 + k₁)`` and the functions of V to modulus k₁, that sum is
    ``α·G = A (V − κ Q(V))``, ``A = α(1 + k₁)/(L + c)``, ``κ = k₁ + ν'``,
    ``Q(V) = ∫₀^V s²/(1 + ν' s²)``, and ``ν'Q`` obeys the third-kind addition theorem of
    :func:`split_phase` with ρ → ν', k → k₁::

        Q(V+W) = Q(V) + Q(W) + atan2(q s1 s2 s, 1 + ν' s² − ν' s1 s2 c d)/q,
        q = √ν' R₁,   R₁ = √((k₁² + ν')(1 + ν')).

    Its second argument is ≥ 1 − ν' > 0 (``ν' = (L − c)k₁/(L + c) < 1``): the atan2 is on its
    principal branch at any offset, and :func:`add_jacobi` to k₁ keeps ``D ≥ sech² W ≥ 0.33`` for
    ``|W| ≤ |v| ≤ 1.2``. ``r_anchor`` (b, A) is the anchors' reduced argument (the correction is
    unchanged by ``V → V + 2K₁``, so the reduced V serves); ``offsets`` from :func:`_gauss_offsets`.
    """
    _, s1, c1, d1 = gauss_functions(c, r_anchor)
    s2 = offsets[0]
    s, cn, dn, s_sq = add_jacobi((s1, c1, d1), offsets, c["m1"], c["mc1"], tmp)
    prod = np.multiply(_anchor(s1), s2)
    num = np.multiply(prod, s, out=s)
    num *= c["gauss_q"][:, :, None]
    return _third_kind_addition(num, prod, (cn, dn, s_sq), c["nu1"], c["gauss_corr"], tmp)


def _write_omega(matrix, ys, omega_out) -> None:
    """``ω_out[i] = Σ_j matrix[j, i] y_j`` with ``y = (cn, sn, dn)`` (b, n): a signed, scaled
    permutation per body, so usually one term per output axis (two where the chunk mixes bodies
    about the min and max axes)."""
    used = np.any(matrix != 0, axis=0)
    for i in range(3):
        terms = np.flatnonzero(used[:, i])
        out = omega_out[..., i]
        if not terms.size:
            out[...] = 0.0
            continue
        np.multiply(matrix[:, terms[0], i, None], ys[terms[0]], out=out)
        for j in terms[1:]:
            out += matrix[:, j, i, None] * ys[j]


def _write_attitude(c: dict, state, phase, n: int, q_out) -> None:
    """q from ``B(t) = (1 + n3, n2, −n1, 0)/|·|`` and ``(cos, sin)(φ/2)`` (``phase``, overwritten),
    then the fixed rotations (the rows of ``q_matrix``); ``state`` is sn, cn, dn (b, A, M), dn
    overwritten."""
    sn, cn, dn = state
    jn = c["jn"][:, :, None, None]
    b0 = np.multiply(dn, jn[:, 2], out=dn)
    b0 += 1.0
    norm = np.multiply(b0, b0)
    tmp = np.multiply(cn, cn * jn[:, 0] ** 2)
    norm += tmp
    norm += np.multiply(sn, sn * jn[:, 1] ** 2, out=tmp)
    np.sqrt(norm, out=norm)
    cz = np.cos(phase)
    sz = np.sin(phase, out=phase)
    cz /= norm
    sz /= norm
    x = np.empty(phase.shape + (6,))
    for k, (f, g) in enumerate(((cz, b0), (sz, b0), (cz, sn), (sz, cn), (sz, sn), (cz, cn))):
        np.multiply(f, g, out=x[..., k])
    x = x.reshape(x.shape[0], -1, 6)[:, :n]
    np.matmul(x, c["q_matrix"], out=q_out)
