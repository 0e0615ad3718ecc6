"""The uniform-grid fast path of the exact solution against its direct evaluation."""

import numpy as np
import pytest
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st
from torquefree import ARTICLE_RUNS, SEPARATRIX, T_HANDLE, T_HANDLE_PRINTED, assert_matches_reference, bodies

from meshtumble.core import quaternion as quat
from meshtumble.core import rigidbody as rb
from meshtumble.core.rigidbody import uniform_grid


def uses_uniform_path(sol, t):
    """True when evaluate(t) takes the addition-theorem path for at least one body."""
    dt = uniform_grid.uniform_step(np.asarray(t, dtype=float))
    group = sol._groups.get("circulating")
    if dt is None or group is None:
        return False
    return bool(np.any(uniform_grid.block_half_length(group.columns, dt, len(t)) > 0))


def assert_fast_matches_direct(moments, omega0, t, q0=None, rel=1e-12, require_fast=True):
    """method="auto" against method="direct" on the same times.

    Both evaluate the same formulas; they differ by round-off, and at large |t| by the rounding
    of t itself (and of ν·t in the phase) that the direct path carries as well: an ulp of t
    moves ω by |ω'|·ulp and q by |ω|/2·ulp, hence the slack term.
    """
    sol = rb.TorqueFreeSolution(moments, omega0, q0)
    t = np.asarray(t, dtype=float)
    if require_fast:
        assert uses_uniform_path(sol, t)
    omega, q = sol.evaluate(t)
    omega_d, q_d = sol.evaluate(t, method="direct")
    case = f"{np.asarray(moments).tolist()!r}, {np.asarray(omega0).tolist()!r}"
    assert np.all(np.isfinite(omega)) and np.all(np.isfinite(q)), case
    scale = np.linalg.norm(omega_d, axis=-1).max()
    slack = 16 * np.spacing(np.abs(t).max())
    rate = np.linalg.norm(rb.euler_rates(np.asarray(moments, dtype=float), omega_d), axis=-1).max()
    assert np.abs(omega - omega_d).max() <= rel * scale + slack * rate, case
    assert np.abs(q - q_d).max() <= rel + slack * scale, case
    unit = max(1e-14, 2 * np.abs(np.linalg.norm(q_d, axis=-1) - 1).max())
    assert np.abs(np.linalg.norm(q, axis=-1) - 1).max() < unit, case
    return sol, omega, q


def test_uniform_grid_detection():
    assert uniform_grid.uniform_step(np.linspace(0, 20, 2001)) == pytest.approx(0.01, rel=1e-14)
    assert uniform_grid.uniform_step(np.arange(1, 20001) * 1e-3) == pytest.approx(1e-3, rel=1e-12)
    assert uniform_grid.uniform_step(1e6 + np.arange(5000) * 1e-3) is not None
    assert uniform_grid.uniform_step(np.linspace(5, -5, 1001)) == pytest.approx(-0.01, rel=1e-14)
    assert uniform_grid.uniform_step(np.full(100, 3.0)) == 0.0
    t = np.linspace(0, 20, 2001)
    t[1000] += 1e-12  # a few hundred ulps off the grid
    assert uniform_grid.uniform_step(t) is None
    assert uniform_grid.uniform_step(np.cumsum(np.full(100000, 0.1))) is None  # accumulated rounding
    assert uniform_grid.uniform_step(np.sort(np.random.default_rng(1).uniform(0, 1, 500))) is None
    assert uniform_grid.uniform_step(np.linspace(0, 1, 10)) is None  # too short to pay
    assert uniform_grid.uniform_step(np.array([0.0, np.inf] * 50)) is None


@pytest.mark.parametrize("moments", [T_HANDLE, T_HANDLE_PRINTED], ids=["converged", "printed"])
@pytest.mark.parametrize("axis", sorted(ARTICLE_RUNS))
@pytest.mark.parametrize("grid", ["article", "linspace", "offset 1e4", "offset 1e6", "backwards"])
def test_fast_path_matches_direct_article_cases(moments, axis, grid):
    t = {
        "article": np.arange(1, 20001) * 1e-3,
        "linspace": np.linspace(0.0, 20.0, 2001),
        "offset 1e4": 1e4 + np.arange(20000) * 1e-3,
        "offset 1e6": 1e6 + np.arange(20000) * 1e-3,
        "backwards": np.linspace(3.0, -17.0, 4001),
    }[grid]
    assert_fast_matches_direct(moments, ARTICLE_RUNS[axis], t)


def test_fast_path_tight_at_small_times():
    """Where t carries little rounding, the two paths agree to a few 1e-14 in ω and q."""
    for axis in sorted(ARTICLE_RUNS):
        sol = rb.TorqueFreeSolution(T_HANDLE, ARTICLE_RUNS[axis])
        t = np.arange(20001) * 2.0**-10  # exactly representable samples, 0 … 19.5 s
        omega, q = sol.evaluate(t)
        omega_d, q_d = sol.evaluate(t, method="direct")
        assert np.abs(omega - omega_d).max() <= 2e-14 * 4.0
        assert np.abs(q - q_d).max() <= 5e-14


def test_fast_path_does_not_accumulate_over_ten_thousand_seconds():
    """Exact anchors every block: the difference stays at the rounding of t (and ν t), with no
    growth over 1e4 s, and the invariants hold to round-off."""
    sol = rb.TorqueFreeSolution(T_HANDLE, ARTICLE_RUNS["x"], quat.normalize([1.0, 0.2, -0.3, 0.1]))
    t = np.arange(2**20) * (1e4 / 2**20)
    omega, q = sol.evaluate(t)
    _omega_d, q_d = sol.evaluate(t, method="direct")
    diff = np.abs(q - q_d).max(axis=-1)
    ulp_phase = np.spacing(sol.energy[0] * 2 / sol.angular_momentum_norm[0] * t[-1])
    assert diff.max() <= 8 * ulp_phase + 1e-13
    head, tail = diff[: t.size // 100].max(), diff[-t.size // 100 :].max()
    assert tail <= 8 * ulp_phase and head <= 1e-13
    l_inertial = rb.inertial_angular_momentum(T_HANDLE, omega, q)
    l0 = rb.inertial_angular_momentum(T_HANDLE, omega[0], q[0])
    assert np.abs(l_inertial - l0).max() / np.linalg.norm(l0) < 1e-13
    assert np.abs(rb.energy(T_HANDLE, omega) / sol.energy[0] - 1).max() < 1e-13


def test_fast_path_batched_mixed_regimes_and_threads():
    """Bodies on the fast path, on the direct path (step too coarse), stationary and on the
    separatrix, in one batch: each row equals its own direct evaluation."""
    moments = np.array([T_HANDLE, T_HANDLE_PRINTED, (1.0, 2.0, 3.0), SEPARATRIX[0], (2.0, 2.0, 3.0), T_HANDLE])
    omega0 = np.array(
        [ARTICLE_RUNS["x"], ARTICLE_RUNS["y"], (0.0, 1.5, 0.0), SEPARATRIX[1], (1.0, 0.5, 0.3), (400.0, 10.0, 10.0)]
    )  # last: λ·dt ≈ 5, direct
    q0 = quat.normalize(np.random.default_rng(5).normal(size=(6, 4)))
    t = np.linspace(-2.0, 8.0, 1001)
    sol = rb.TorqueFreeSolution(moments, omega0, q0)
    halves = uniform_grid.block_half_length(sol._groups["circulating"].columns, 0.01, t.size)
    assert np.count_nonzero(halves) == 3 and np.count_nonzero(halves == 0) == 1
    omega_d, q_d = sol.evaluate(t, method="direct")
    fractions = []
    omega, q = sol.evaluate(t, progress=fractions.append, workers=2)
    assert fractions[-1] == 1.0
    omega_1, q_1 = sol.evaluate(t, workers=1)
    np.testing.assert_array_equal(omega, omega_1)  # chunking does not depend on the threads
    np.testing.assert_array_equal(q, q_1)
    scale = np.linalg.norm(omega0, axis=-1)[:, None, None]
    assert np.all(np.abs(omega - omega_d) <= 1e-12 * scale)
    assert np.abs(q - q_d).max() <= 1e-12


def test_fast_path_many_bodies_and_long_chunks():
    rng = np.random.default_rng(11)
    moments = np.tile(T_HANDLE, (300, 1))
    omega0 = np.array(ARTICLE_RUNS["x"]) + 0.05 * rng.normal(size=(300, 3))  # both sides
    t = np.linspace(0.0, 20.0, 1000)
    sol = rb.TorqueFreeSolution(moments, omega0)
    assert len(set(sol.circulated_axis)) == 2
    omega, q = sol.evaluate(t)
    omega_d, q_d = sol.evaluate(t, method="direct")
    assert np.abs(omega - omega_d).max() <= 1e-12 * 4.2
    assert np.abs(q - q_d).max() <= 1e-12
    t = np.linspace(0.0, 100.0, 200001)  # one body, several time chunks
    assert_fast_matches_direct(T_HANDLE, ARTICLE_RUNS["z"], t)


@settings(max_examples=60, deadline=None)
@given(bodies(), st.integers(64, 3000), st.floats(1e-4, 0.4), st.floats(-1e3, 1e3), st.booleans())
def test_random_bodies_fast_path_matches_direct(body, n, step, t0, backwards):
    moments, omega0 = body
    assume(np.linalg.norm(omega0) > 1e-3)
    sol = rb.TorqueFreeSolution(moments, omega0)
    rate = sol.rate[0] if np.isfinite(sol.rate[0]) else np.linalg.norm(omega0)
    dt = step / max(rate, 1e-3) * (-1 if backwards else 1)  # λ·|dt| = step
    t = t0 + np.arange(n) * dt
    assert_fast_matches_direct(moments, omega0, t, require_fast=False)


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.floats(0.1, 3.0), min_size=3, max_size=3, unique=True),
    st.integers(2, 14),
    st.booleans(),
    st.floats(0.05, 1.0),
    st.floats(0.1, 3.0),
    st.floats(1e-3, 0.2),
)
def test_near_separatrix_fast_path_matches_direct(moments, digits, above, w1, w2, step):
    """L² − 2E·I_mid = ±10^-digits (relative), on both sides of the separatrix.

    Below k'² ~ 1e-15 scipy's ellipj itself carries ~1e-12 near u = K/2 (both paths call it,
    at different arguments), hence the looser bound there."""
    i1, i2, i3 = sorted(moments)
    gap = 10.0**-digits * (1 if above else -1)
    # I3 (I3 − I2) ω3² = I1 (I2 − I1) ω1² (1 + gap)
    w3 = np.sqrt(i1 * (i2 - i1) * w1 * w1 * (1 + gap) / (i3 * (i3 - i2)))
    sol = rb.TorqueFreeSolution((i1, i2, i3), (w1, w2, w3))
    assume(sol.regime[0] == "circulating")
    t = np.arange(2000) * step / sol.rate[0]
    rel = 1e-12 if sol.complementary_modulus_squared[0] > 1e-15 else 5e-12
    assert_fast_matches_direct((i1, i2, i3), (w1, w2, w3), t, rel=rel, require_fast=False)


@pytest.mark.parametrize(
    "moments",
    [
        (1.0, 1.0 + 1e-6, 3.0),
        (1.0, 1.0 + 1e-12, 3.0),
        (1.0, 3.0 - 1e-6, 3.0),
        (1.0, 3.0 - 1e-12, 3.0),
        (2.0, 2.0, 3.0),
        (3.0, 2.0, 2.0),
    ],
)
@pytest.mark.parametrize("omega0", [(1.0, 2.0, 3.0), (3.0, 0.2, -0.1), (0.1, -0.2, 3.0)])
def test_near_symmetric_fast_path_matches_direct(moments, omega0):
    """k → 0 (I1 ≈ I2 about the max axis) and ρ → ∞ (I2 ≈ I3), where reach shrinks and the
    bodies fall back to the direct path, or, spun near the plane of the equal pair, take Gauss's
    sum (tested on its own below)."""
    t = np.linspace(0.0, 50.0, 5001)
    assert_fast_matches_direct(moments, omega0, t, require_fast=False)
    assert_fast_matches_direct(moments, omega0, 1e6 + t, require_fast=False)


def takes_gauss_sum(sol) -> bool:
    """True when the (single) body's twist is Gauss's sum (elliptic.gauss_twist)."""
    group = sol._groups.get("circulating")
    return group is not None and bool(group.columns["gauss"][0, 0])


@st.composite
def nearly_degenerate_plane_spins(draw):
    """Two moments nearly equal ON PURPOSE (relative gap 10**U(−16, −4), the low or the high
    pair, the third at least 10 % away) and ω0 in their plane, exactly or off it by
    10**U(−12, −3) of its size, in any order: the bodies whose twist is Gauss's sum."""
    moments = np.sort([draw(st.floats(0.1, 3.0)) for _ in range(3)])
    assume(moments[2] - moments[0] > 0.1 * moments[2])
    gap = 10.0 ** draw(st.floats(-16.0, -4.0))
    lone = draw(st.sampled_from([0, 2]))  # the moment that differs
    if lone == 2:
        moments[1] = moments[0] * (1 + gap)
    else:
        moments[1] = moments[2] * (1 - gap)
    omega0 = np.array([draw(st.floats(-3.0, 3.0)) for _ in range(3)])
    omega0[lone] = 0.0
    size = float(np.linalg.norm(omega0))
    assume(size > 1e-2)
    omega0[lone] = draw(st.sampled_from([0.0, 1.0, -1.0])) * 10.0 ** draw(st.floats(-12.0, -3.0)) * size
    order = draw(st.permutations([0, 1, 2]))
    return moments[order], omega0[order]


@settings(max_examples=40, deadline=None)
@given(nearly_degenerate_plane_spins())
@example(((0.1, 0.10000000000000002, 1.0), (1.0, 1.0, 0.0)))  # bench_dynamics "gap 1e-16 low, in plane"
@example(((1.0, 3.0 - 3e-6, 3.0), (0.0, 2.0, 3.0)))  # bench_dynamics "gap 1e-6 high, in plane"
@example(((0.1, 1.0, 0.10000000000000002), (1.0, 0.0, 1.0)))  # issue 19's case
def test_gauss_bodies_take_the_fast_path_and_match_direct_and_dop853(body):
    """Spins near the plane of two nearly equal moments: on a uniform grid their Gauss sum is
    filled in by the addition theorem to modulus k₁ (uniform_grid.gauss_phase). It must equal
    the direct evaluation to 1e-13, match DOP853 at rtol 1e-13 over 40 s as the direct path
    does (ω to 1e-11 of |ω0|, q to 1e-10: the reference's own error is ~1e-12), and stay unit
    with E conserved at 1e6 s."""
    moments, omega0 = np.asarray(body[0], dtype=float), np.asarray(body[1], dtype=float)
    sol = rb.TorqueFreeSolution(moments, omega0)
    assume(sol.regime[0] == "circulating" and takes_gauss_sum(sol))
    t = np.arange(1, 20001) * 2e-3  # 40 s at 2 ms
    assert_fast_matches_direct(moments, omega0, t, rel=1e-13)
    assert_matches_reference(moments, omega0, t, 1e-11, 1e-10)
    t_far = 1e6 + np.arange(5000) * 1e-3
    omega, q = assert_fast_matches_direct(moments, omega0, t_far, rel=1e-13)[1:]
    np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1.0, atol=1e-14)
    np.testing.assert_allclose(rb.energy(moments, omega), rb.energy(moments, omega0), rtol=1e-13)


@pytest.mark.parametrize(
    "moments, omega0",
    [((0.1, 0.10000000000000002, 1.0), (1.0, 1.0, 0.0)), ((1.0, 3.0 - 3e-6, 3.0), (0.0, 2.0, 3.0))],
    ids=["gap 1e-16 low", "gap 1e-6 high"],
)
def test_gauss_fast_path_does_not_accumulate(moments, omega0):
    """2**18 samples over 1e4 s: exact anchors every block, so the difference from the direct
    path stays at the rounding of t (and of ν t), the same at the end as at the start."""
    sol = rb.TorqueFreeSolution(moments, omega0, quat.normalize([1.0, 0.2, -0.3, 0.1]))
    assert takes_gauss_sum(sol)
    t = np.arange(2**18) * (1e4 / 2**18)
    omega, q = sol.evaluate(t)
    omega_d, q_d = sol.evaluate(t, method="direct")
    diff = np.abs(q - q_d).max(axis=-1)
    ulp_phase = np.spacing(sol.energy[0] * 2 / sol.angular_momentum_norm[0] * t[-1])
    head, tail = diff[: t.size // 100].max(), diff[-t.size // 100 :].max()
    assert head <= 1e-13 and tail <= 8 * ulp_phase + 1e-13
    rate = np.linalg.norm(rb.euler_rates(np.asarray(moments), omega_d), axis=-1).max()
    assert np.abs(omega - omega_d).max() <= 1e-13 * np.linalg.norm(omega0) + 16 * np.spacing(t[-1]) * rate
    assert np.abs(rb.energy(moments, omega) / sol.energy[0] - 1).max() < 1e-13
