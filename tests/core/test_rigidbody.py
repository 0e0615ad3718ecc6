"""The exact torque-free solution against an independent integration, and its special cases."""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from meshtumble.core import quaternion as quat
from meshtumble.core import rigidbody as rb

KG_CM2 = 1e-4
#: converged T-handle moments (physics.md §1), kg·m², part axes x, y, z
T_HANDLE = np.array([0.2994311, 0.4084842, 0.1155443]) * KG_CM2
#: the article's printed (rounded) moments; physics.md §5's 3.857445 s is computed from these
T_HANDLE_PRINTED = np.array([0.299, 0.408, 0.116]) * KG_CM2
ARTICLE_RUNS = {"x": [4.0, 0.1, 0.1], "y": [0.1, 4.0, 0.1], "z": [0.1, 0.1, 4.0]}


def reference(moments, omega0, t, q0=(1.0, 0.0, 0.0, 0.0), rtol=1e-13):
    """DOP853 on Euler's equations and q' = ½ Ξ(q) ω, written out here independently."""
    i1, i2, i3 = moments

    def rhs(_, y):
        w1, w2, w3, a, b, c, d = y
        return [
            (i2 - i3) / i1 * w2 * w3,
            (i3 - i1) / i2 * w3 * w1,
            (i1 - i2) / i3 * w1 * w2,
            0.5 * (-b * w1 - c * w2 - d * w3),
            0.5 * (a * w1 - d * w2 + c * w3),
            0.5 * (d * w1 + a * w2 - b * w3),
            0.5 * (-c * w1 + b * w2 + a * w3),
        ]

    sol = solve_ivp(rhs, (0.0, t[-1]), [*omega0, *q0], method="DOP853", t_eval=t, rtol=rtol, atol=1e-15)
    assert sol.success
    return sol.y[:3].T, sol.y[3:].T


def assert_matches_reference(moments, omega0, t, omega_tol, q_tol, q0=None):
    omega, q = rb.exact_solution(moments, omega0, t, q0=q0)
    assert np.all(np.isfinite(omega)) and np.all(np.isfinite(q))
    ref_omega, ref_q = reference(moments, omega0, t, q0=(1, 0, 0, 0) if q0 is None else q0)
    scale = max(np.linalg.norm(omega0), 1e-300)
    assert np.abs(omega - ref_omega).max() <= omega_tol * scale
    assert np.abs(q - ref_q).max() <= q_tol


@pytest.mark.parametrize("moments", [T_HANDLE, T_HANDLE_PRINTED], ids=["converged", "printed"])
@pytest.mark.parametrize("axis", sorted(ARTICLE_RUNS))
def test_article_experiments_match_dop853(moments, axis):
    t = np.linspace(0.0, 20.0, 2001)
    # The intermediate-axis run passes within k' ≈ 0.027 of the unstable axis: the reference's
    # own error is amplified there, hence the looser ω bound.
    omega_tol = 1e-10 if axis == "x" else 1e-12
    assert_matches_reference(moments, ARTICLE_RUNS[axis], t, omega_tol, 1e-9)


def test_article_table_values():
    """physics.md §5: k² and L²/2E for the printed moments."""
    for axis, (ratio, k2) in {"x": (0.299049, 0.99929), "y": (0.407898, 5.9e-4), "z": (0.116933, 1.9e-3)}.items():
        sol = rb.TorqueFreeSolution(T_HANDLE_PRINTED, ARTICLE_RUNS[axis])
        assert sol.angular_momentum_norm[0] ** 2 / (2 * sol.energy[0]) / KG_CM2 == pytest.approx(ratio, abs=1e-6)
        assert sol.modulus_squared[0] == pytest.approx(k2, rel=2e-2)


def flip_times(moments, omega0, horizon):
    """The solution and its intermediate-axis zeros in [0, horizon] (``intermediate_axis_zeros``)."""
    sol = rb.TorqueFreeSolution(moments, omega0)
    return sol, sol.intermediate_axis_zeros(horizon)[0]


def test_intermediate_axis_flip_interval_printed_moments():
    """(0.299, 0.408, 0.116) kg·cm² give physics.md's 3.857445 s, the first flip near 2.256 s."""
    sol, times = flip_times(T_HANDLE_PRINTED, ARTICLE_RUNS["x"], 30.0)
    assert sol.half_period[0] == pytest.approx(3.857445, abs=1e-6)
    assert sol.omega_period[0] == pytest.approx(7.714890, abs=2e-6)
    assert times[0] == pytest.approx(2.256, abs=1e-3)
    np.testing.assert_allclose(np.diff(times), 3.857445, atol=1e-6)


def test_intermediate_axis_flip_interval_converged_moments():
    """The converged moments flip slightly faster; the flips are real sign changes of ω_x."""
    sol, times = flip_times(T_HANDLE, ARTICLE_RUNS["x"], 30.0)
    assert sol.half_period[0] == pytest.approx(3.842360, abs=1e-6)
    ref_omega, _ = reference(T_HANDLE, ARTICLE_RUNS["x"], times)
    rate = (
        4.0 * np.sqrt((0.4084842 - 0.2994311) * (0.2994311 - 0.1155443) / (0.4084842 * 0.1155443)) * 4.0
    )  # ≈ |ω_x'| at a flip (order of)
    assert np.abs(ref_omega[:, 0]).max() / rate < 1e-6  # the flip times are right to < 1 µs
    t = np.linspace(0, 30, 30001)
    omega, _ = rb.exact_solution(T_HANDLE, ARTICLE_RUNS["x"], t)
    assert np.count_nonzero(np.diff(np.sign(omega[:, 0]))) == times.size


@pytest.mark.parametrize("axis,spin_index", [("y", 1), ("z", 2)])
def test_min_and_max_axis_runs_do_not_flip(axis, spin_index):
    t = np.linspace(0, 1000, 20001)
    omega, _ = rb.exact_solution(T_HANDLE, ARTICLE_RUNS[axis], t)
    assert np.all(omega[:, spin_index] > 3.9)


@pytest.mark.parametrize("moments", [T_HANDLE, T_HANDLE_PRINTED[[2, 0, 1]]])
def test_invariants_over_ten_thousand_seconds(moments):
    rng = np.random.default_rng(3)
    t = np.sort(rng.uniform(0, 1e4, 4000))
    omega0 = np.array([4.0, 0.1, -0.1])
    omega, q = rb.exact_solution(moments, omega0, t)
    e0 = rb.energy(moments, omega0)
    l0 = moments * omega0
    assert np.abs(rb.energy(moments, omega) / e0 - 1).max() < 1e-13
    assert np.abs(rb.angular_momentum_norm(moments, omega) / np.linalg.norm(l0) - 1).max() < 1e-13
    drift = rb.inertial_angular_momentum(moments, omega, q) - l0
    assert np.abs(drift).max() / np.linalg.norm(l0) < 1e-13
    assert np.abs(np.linalg.norm(q, axis=-1) - 1).max() < 1e-14


def test_direct_evaluation_at_huge_times_is_periodic():
    sol = rb.TorqueFreeSolution(T_HANDLE, ARTICLE_RUNS["x"])
    period = sol.omega_period[0]
    t = np.array([1.0, 1.0 + period, 1e6, 1e6 + period])
    omega, q = sol.evaluate(t)
    np.testing.assert_allclose(omega[1], omega[0], atol=1e-12)
    # t = 1e6 s carries an ulp of 1.2e-10 s; the period's own rounding is amplified by ~1e6/T.
    np.testing.assert_allclose(omega[3], omega[2], atol=1e-7)
    assert np.all(np.isfinite(q))


def test_batched_equals_single_and_shapes():
    rng = np.random.default_rng(7)
    moments = rng.uniform(0.2, 2.0, (6, 3))
    omega0 = rng.normal(size=(6, 3))
    q0 = quat.normalize(rng.normal(size=(6, 4)))
    t = np.linspace(-3, 5, 17)
    omega, q = rb.exact_solution(moments, omega0, t, q0=q0)
    assert omega.shape == (6, 17, 3) and q.shape == (6, 17, 4)
    for i in range(6):
        w_i, q_i = rb.exact_solution(moments[i], omega0[i], t, q0=q0[i])
        np.testing.assert_allclose(omega[i], w_i, rtol=0, atol=1e-14)
        np.testing.assert_allclose(q[i], q_i, rtol=0, atol=1e-14)
    np.testing.assert_allclose(omega[:, 6], omega0, atol=1e-14)  # t = 0 sample
    np.testing.assert_allclose(q[:, 6], q0, atol=1e-14)


def test_negative_time_runs_backwards():
    t = np.linspace(0, 4, 401)
    omega0 = np.array([0.3, -2.0, 1.0])
    omega_end, _ = rb.exact_solution(T_HANDLE, omega0, [4.0])
    omega_back, _ = rb.exact_solution(T_HANDLE, omega_end[0], -t[::-1] + 0.0)
    np.testing.assert_allclose(omega_back[0], omega0, atol=1e-12)


@st.composite
def bodies(draw):
    moments = np.array([draw(st.floats(0.1, 3.0)) for _ in range(3)])
    omega0 = np.array([draw(st.floats(-3.0, 3.0)) for _ in range(3)])
    return moments, omega0


@settings(max_examples=40, deadline=None)
@given(bodies())
def test_random_bodies_match_dop853(body):
    moments, omega0 = body
    assume(np.linalg.norm(omega0) > 1e-3)
    sol = rb.TorqueFreeSolution(moments, omega0)
    # Stay away from the separatrix, where any solution is ill-conditioned (tested separately).
    assume(not (sol.complementary_modulus_squared[0] < 1e-4))
    rate = sol.rate[0] if np.isfinite(sol.rate[0]) else np.linalg.norm(omega0)
    t = np.linspace(0, min(40.0, 20.0 / max(rate, 1e-3)), 400)
    assert_matches_reference(moments, omega0, t, 1e-9, 1e-8)


SPECIAL_CASES = {
    "symmetric 1=2": ((2.0, 2.0, 3.0), (1.0, 0.5, 0.3)),
    "symmetric 2=3": ((3.0, 2.0, 2.0), (1.0, 0.5, 0.3)),
    "symmetric, spin in degenerate plane": ((2.0, 2.0, 3.0), (1.0, 0.5, 0.0)),
    "sphere": ((2.0, 2.0, 2.0), (1.0, 0.5, 0.3)),
    "zero spin": ((1.0, 2.0, 3.0), (0.0, 0.0, 0.0)),
    "min axis spin": ((1.0, 2.0, 3.0), (2.0, 0.0, 0.0)),
    "max axis spin, negative": ((1.0, 2.0, 3.0), (0.0, 0.0, -2.0)),
    "intermediate axis spin": ((1.0, 2.0, 3.0), (0.0, 1.5, 0.0)),
    "intermediate axis spin, unsorted": ((3.0, 1.0, 2.0), (0.0, 0.0, -1.5)),
    "nearly on max axis": ((1.0, 2.0, 3.0), (1e-9, 0.0, 2.0)),
    "nearly symmetric": ((1.0, 1.0 + 1e-12, 3.0), (1.0, 2.0, 3.0)),
    "unsorted": ((3.0, 1.0, 2.0), (0.2, -0.1, 1.5)),
}


@pytest.mark.parametrize("case", sorted(SPECIAL_CASES))
def test_special_cases_match_dop853(case):
    moments, omega0 = SPECIAL_CASES[case]
    t = np.linspace(0.0, 10.0, 501)
    assert_matches_reference(np.array(moments), omega0, t, 1e-11, 1e-10)
    omega, q = rb.exact_solution(moments, omega0, [1e6])
    assert np.all(np.isfinite(omega)) and np.all(np.isfinite(q))


def test_unstable_equilibrium_is_kept_exactly():
    omega, q = rb.exact_solution(T_HANDLE, [4.0, 0.0, 0.0], [1.0, 1e3, 1e6])
    np.testing.assert_array_equal(omega, np.tile([4.0, 0.0, 0.0], (3, 1)))
    np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1, atol=1e-15)


# I1 (I2 − I1) ω1² = I3 (I3 − I2) ω3² exactly in floating point: 1·4·9 = 9·4·1.
SEPARATRIX = ((1.0, 5.0, 9.0), (3.0, 0.5, 1.0))


@pytest.mark.parametrize("signs", [(1, 1, 1), (-1, 1, 1), (1, -1, -1), (-1, -1, 1)])
@pytest.mark.parametrize("order", [(0, 1, 2), (2, 0, 1), (1, 0, 2)])
def test_separatrix_start(signs, order):
    moments = np.array(SEPARATRIX[0])[list(order)]
    omega0 = (np.array(SEPARATRIX[1]) * signs)[list(order)]
    sol = rb.TorqueFreeSolution(moments, omega0)
    assert sol.regime[0] == "separatrix" and sol.modulus_squared[0] == 1
    # Any integration leaves the saddle connection at the rate λ ≈ 2.6/s: compare early.
    assert_matches_reference(moments, omega0, np.linspace(0, 3, 301), 1e-10, 1e-10)
    omega, q = sol.evaluate([0.0, 1e3, 1e6])
    assert np.all(np.isfinite(omega)) and np.all(np.isfinite(q))
    mid = list(order).index(1)
    # heteroclinic: ω tends to a pure intermediate-axis spin and stays there
    assert np.abs(np.delete(omega[2], mid)).max() == 0.0
    assert rb.energy(moments, omega[2]) == pytest.approx(rb.energy(moments, omega0), rel=1e-14)


def test_near_separatrix_on_both_sides():
    """Just above and just below L² = 2E·I_mid: tiny k', same accuracy as the reference allows."""
    moments, (w1, w2, w3) = SEPARATRIX
    for w3_side in (w3 * (1 + 1e-6), w3 * (1 - 1e-6)):
        sol = rb.TorqueFreeSolution(moments, (w1, w2, w3_side))
        assert 0 < sol.complementary_modulus_squared[0] < 1e-5
        assert_matches_reference(np.array(moments), (w1, w2, w3_side), np.linspace(0, 3, 301), 1e-10, 1e-10)


# ---------------------------------------------------------------- uniform-grid fast path
def uses_uniform_path(sol, t):
    """True when evaluate(t) takes the addition-theorem path for at least one body."""
    dt = rb._uniform_step(np.asarray(t, dtype=float))
    group = sol._groups.get("circulating")
    if dt is None or group is None:
        return False
    return bool(np.any(rb._block_half_length(group.columns, dt, len(t)) > 0))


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
    assert rb._uniform_step(np.linspace(0, 20, 2001)) == pytest.approx(0.01, rel=1e-14)
    assert rb._uniform_step(np.arange(1, 20001) * 1e-3) == pytest.approx(1e-3, rel=1e-12)
    assert rb._uniform_step(1e6 + np.arange(5000) * 1e-3) is not None
    assert rb._uniform_step(np.linspace(5, -5, 1001)) == pytest.approx(-0.01, rel=1e-14)
    assert rb._uniform_step(np.full(100, 3.0)) == 0.0
    t = np.linspace(0, 20, 2001)
    t[1000] += 1e-12  # a few hundred ulps off the grid
    assert rb._uniform_step(t) is None
    assert rb._uniform_step(np.cumsum(np.full(100000, 0.1))) is None  # accumulated rounding
    assert rb._uniform_step(np.sort(np.random.default_rng(1).uniform(0, 1, 500))) is None
    assert rb._uniform_step(np.linspace(0, 1, 10)) is None  # too short to pay
    assert rb._uniform_step(np.array([0.0, np.inf] * 50)) is None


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
    halves = rb._block_half_length(sol._groups["circulating"].columns, 0.01, t.size)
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
    bodies fall back to the direct path."""
    t = np.linspace(0.0, 50.0, 5001)
    assert_fast_matches_direct(moments, omega0, t, require_fast=False)
    assert_fast_matches_direct(moments, omega0, 1e6 + t, require_fast=False)
