"""The exact torque-free solution against an independent integration, and its special cases."""

import numpy as np
import pytest
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st
from torquefree import (
    ARTICLE_RUNS,
    KG_CM2,
    SEPARATRIX,
    T_HANDLE,
    T_HANDLE_PRINTED,
    assert_matches_reference,
    bodies,
    reference,
)

from meshtumble.core import quaternion as quat
from meshtumble.core import rigidbody as rb


@pytest.mark.parametrize("moments", [T_HANDLE, T_HANDLE_PRINTED], ids=["converged", "printed"])
@pytest.mark.parametrize("axis", sorted(ARTICLE_RUNS))
def test_article_experiments_match_dop853(moments, axis):
    t = np.linspace(0.0, 20.0, 2001)
    # The intermediate-axis run passes within k' ≈ 0.027 of the unstable axis: the reference's
    # own error is amplified there, hence the looser ω bound.
    omega_tol = 1e-10 if axis == "x" else 1e-12
    assert_matches_reference(moments, ARTICLE_RUNS[axis], t, omega_tol, 1e-9)


def test_article_table_values():
    """docs/stability.md §3: k² and L²/2E for the printed moments."""
    for axis, (ratio, k2) in {"x": (0.299049, 0.99929), "y": (0.407898, 5.9e-4), "z": (0.116933, 1.9e-3)}.items():
        sol = rb.TorqueFreeSolution(T_HANDLE_PRINTED, ARTICLE_RUNS[axis])
        assert sol.angular_momentum_norm[0] ** 2 / (2 * sol.energy[0]) / KG_CM2 == pytest.approx(ratio, abs=1e-6)
        assert sol.modulus_squared[0] == pytest.approx(k2, rel=2e-2)


def flip_times(moments, omega0, horizon):
    """The solution and its intermediate-axis zeros in [0, horizon] (``intermediate_axis_zeros``)."""
    sol = rb.TorqueFreeSolution(moments, omega0)
    return sol, sol.intermediate_axis_zeros(horizon)[0]


def test_intermediate_axis_flip_interval_printed_moments():
    """(0.299, 0.408, 0.116) kg·cm² give docs/stability.md §3's 3.857445 s, the first flip near 2.256 s."""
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


@settings(max_examples=40)
@given(bodies())
@example((np.array([0.1, 1.0, 0.10000000000000002]), np.array([1.0, 0.0, 1.0])))  # issue 19 (4.7e-8 before)
def test_random_bodies_match_dop853(body):
    moments, omega0 = body
    assume(np.linalg.norm(omega0) > 1e-3)
    sol = rb.TorqueFreeSolution(moments, omega0)
    # Stay away from the separatrix, where any solution is ill-conditioned (tested separately).
    assume(not (sol.complementary_modulus_squared[0] < 1e-4))
    rate = sol.rate[0] if np.isfinite(sol.rate[0]) else np.linalg.norm(omega0)
    t = np.linspace(0, min(40.0, 20.0 / max(rate, 1e-3)), 400)
    assert_matches_reference(moments, omega0, t, 1e-9, 1e-8)


@st.composite
def near_symmetric_bodies(draw):
    """Two moments nearly equal ON PURPOSE (relative gap 10**U(−16, −6), either pair, or exactly
    equal, or a sphere), in any order, and ω0 generic, on an axis, in the (nearly) degenerate
    plane, next to the separatrix, or zero; |ω0| ≤ 3 rad/s."""
    moments = np.sort([draw(st.floats(0.1, 3.0)) for _ in range(3)])
    gap = 10.0 ** draw(st.floats(-16.0, -6.0))
    pair = draw(st.sampled_from(["low", "high", "equal low", "equal high", "sphere"]))
    if pair == "low":
        moments[1] = moments[0] * (1 + gap)
    elif pair == "high":
        moments[1] = moments[2] * (1 - gap)
    elif pair == "equal low":
        moments[1] = moments[0]
    elif pair == "equal high":
        moments[1] = moments[2]
    else:
        moments[:] = moments[0]
    omega0 = np.array([draw(st.floats(-3.0, 3.0)) for _ in range(3)])
    kind = draw(st.sampled_from(["generic", "axis", "plane", "separatrix", "zero"]))
    if kind == "axis":
        omega0 = np.eye(3)[draw(st.integers(0, 2))] * omega0[0]
    elif kind == "plane":  # no component along the moment that differs most
        omega0[0 if moments[1] - moments[0] > moments[2] - moments[1] else 2] = 0.0
    elif kind == "separatrix" and moments[2] > moments[1]:
        side = draw(st.sampled_from([-1.0, 1.0])) * 10.0 ** draw(st.floats(-12.0, -3.0))
        ratio = moments[0] * (moments[1] - moments[0]) / (moments[2] * (moments[2] - moments[1]))
        omega0[2] = np.sqrt(ratio) * abs(omega0[0]) * (1 + side)
        omega0 *= 3.0 / max(float(np.linalg.norm(omega0)), 1e-300)
    elif kind == "zero":
        omega0[:] = 0.0
    order = draw(st.permutations([0, 1, 2]))
    return moments[order], omega0[order]


@settings(max_examples=settings().max_examples // 3)  # a third of the profile's (ci: 33, dev: 333)
@given(near_symmetric_bodies())
@example(((0.1, 1.0, 0.10000000000000002), (1.0, 0.0, 1.0)))  # issue 19: attitude was 4.7e-8 off
@example(((2.031239450960827, 0.18066612797208087, 2.0312394509607947), (-1.0091164880489776, 0.0, 1.3524515228434488)))
@example(((2.941097244609272, 2.9410972546780036, 1.560663239681679), (2.18271744658251, 1.2094113963712365, 0.0)))
@example(((0.5180630356966082, 0.5180628768869379, 2.8563447193452123), (3.0, 0.0, 0.0)))  # |q| at 1e6 s
def test_nearly_and_exactly_symmetric_bodies_match_dop853(body):
    """Item 2 of issue 19: ω to 1e-11 of |ω0| and q to 1e-10 over 40 s against DOP853 at rtol 1e-13
    (the reference's own error is ~1e-12 here), unit and finite at 1e6 s, whatever the gap."""
    moments, omega0 = np.asarray(body[0], dtype=float), np.asarray(body[1], dtype=float)
    t = np.linspace(0.0, 40.0, 400)
    assert_matches_reference(moments, omega0, t, 1e-11, 1e-10)
    # the uniform-grid path (Gauss's sum filled in by its addition theorem for the bodies spun
    # near the plane of the nearly equal moments) equals the direct one to 1e-13
    omega_direct, q_direct = rb.TorqueFreeSolution(moments, omega0).evaluate(t, method="direct")
    omega_auto, q_auto = rb.exact_solution(moments, omega0, t)
    np.testing.assert_allclose(q_auto, q_direct, rtol=0, atol=1e-13)
    np.testing.assert_allclose(omega_auto, omega_direct, rtol=0, atol=1e-13 * max(np.linalg.norm(omega0), 1e-300))
    omega, q = rb.exact_solution(moments, omega0, [3.3e5, 1e6])
    assert np.all(np.isfinite(omega)) and np.all(np.isfinite(q))
    np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1.0, atol=1e-14)
    np.testing.assert_allclose(rb.energy(moments, omega), rb.energy(moments, omega0), rtol=1e-13, atol=1e-300)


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


def test_elliptic_k_is_the_dimensionless_k_and_half_period_the_time():
    sol = rb.TorqueFreeSolution(T_HANDLE_PRINTED, ARTICLE_RUNS["x"])
    assert sol.half_period[0] == pytest.approx(2 * sol.elliptic_k[0] / sol.rate[0], rel=1e-15)


@pytest.mark.parametrize("tiny", [1e-162, 1e-161, 3e-163])
def test_an_amplitude_that_squares_below_the_floats_is_a_steady_spin(tiny):
    """ω = (0, 1, ε) on moments (1, 1, 3) with ε² below the smallest float (found by hypothesis):
    the gap L² − 2E·I_mid is a subnormal > 0 but the amplitude about axis 3 rounds to 0, so the
    elliptic form divided by it (NaN attitude). The motion is the steady spin about (0, 1, ε) to
    far below round-off: ω constant, the part turned by |ω| t about it."""
    t = np.linspace(0.0, 40.0, 401)
    omega, q = rb.exact_solution(np.array([1.0, 1.0, 3.0]), np.array([0.0, 1.0, tiny]), t)
    assert np.all(np.isfinite(omega)) and np.all(np.isfinite(q))
    np.testing.assert_allclose(omega, np.tile([0.0, 1.0, 0.0], (len(t), 1)), atol=1e-15)
    steady = np.column_stack([np.cos(t / 2), 0 * t, np.sin(t / 2), 0 * t])  # about y at 1 rad/s
    np.testing.assert_allclose(q * np.sign(q[:, :1] * steady[:, :1] + q[:, 2:3] * steady[:, 2:3]), steady, atol=1e-12)
