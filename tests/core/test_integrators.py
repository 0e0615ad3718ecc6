"""Steppers: orders of convergence, long-time behaviour, the article's drift, kinematics."""

import numpy as np
import pytest

from meshtumble.core import integrators as ig
from meshtumble.core import quaternion as quat
from meshtumble.core import rigidbody as rb

#: the article's printed moments, kg·m² (docs/stability.md §3 and docs/integrators.md §6 were measured with these)
ARTICLE = np.array([0.299, 0.408, 0.116]) * 1e-4
INTERMEDIATE_RUN = np.array([4.0, 0.1, 0.1])


def final_error(method, dt, horizon=2.0, moments=ARTICLE, omega0=INTERMEDIATE_RUN):
    t = np.array([horizon])
    omega, q = ig.integrate(method, moments, omega0, t, step=dt)
    omega_exact, q_exact = rb.exact_solution(moments, omega0, t)
    return max(np.abs(omega - omega_exact).max(), np.abs(q - q_exact).max())


@pytest.mark.parametrize(
    "method,order,steps",
    [
        ("euler", 1, (2e-4, 1e-4, 5e-5)),
        ("splitting", 2, (2e-2, 1e-2, 5e-3)),
        ("rk4", 4, (2e-2, 1e-2, 5e-3)),
    ],
)
def test_convergence_order(method, order, steps):
    errors = [final_error(method, dt) for dt in steps]
    observed = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    np.testing.assert_allclose(observed, order, atol=0.15)


def test_splitting_energy_bounded_while_rk4_drifts():
    dt = 0.05
    t = np.arange(1, int(1e4 / dt) + 1) * dt
    tenth = t.size // 10
    errors = {}
    for method in ("splitting", "rk4"):
        omega, _ = ig.integrate(method, ARTICLE, INTERMEDIATE_RUN, t)
        rel = np.abs(rb.energy(ARTICLE, omega) / rb.energy(ARTICLE, INTERMEDIATE_RUN) - 1)
        errors[method] = (rel[:tenth].max(), rel[-tenth:].max())
        if method == "splitting":  # |L| is a Casimir of every sub-flow: round-off only
            norm = rb.angular_momentum_norm(ARTICLE, omega)
            assert np.abs(norm / norm[0] - 1).max() < 1e-12
    first, last = errors["splitting"]
    assert last < 1.05 * first  # bounded, no drift over 1e4 s
    first, last = errors["rk4"]
    assert last > 5 * first  # grows steadily


def test_euler_reproduces_the_article_drift():
    """docs/integrators.md §6: 1.5e-1 in energy, 7.2e-2 in |L|, 0.46 rad/s in ω over 100 s at 1 ms."""
    t = np.arange(1, 100001) * 1e-3
    omega, q = ig.euler(ARTICLE, INTERMEDIATE_RUN, t)
    energy = rb.energy(ARTICLE, omega) / rb.energy(ARTICLE, INTERMEDIATE_RUN) - 1
    norm = rb.angular_momentum_norm(ARTICLE, omega) / np.linalg.norm(ARTICLE * INTERMEDIATE_RUN)
    assert np.abs(energy).max() == pytest.approx(0.150, abs=0.005)
    assert np.all(np.diff(energy) > 0)  # forward Euler pumps energy in at every step
    assert np.abs(norm - 1).max() == pytest.approx(0.072, abs=0.003)
    omega_exact, _ = rb.exact_solution(ARTICLE, INTERMEDIATE_RUN, t)
    assert np.abs(omega - omega_exact).max() == pytest.approx(0.46, abs=0.02)
    assert np.abs(np.linalg.norm(q, axis=-1) - 1).max() > 1e-2  # not renormalised


def article_xi(q, omega):
    """The article's printed kinematics matrix (row 2 wrong): keeps |q| ≈ 1 but is wrong."""
    q1, q2, q3, q4 = q
    xi = 0.5 * np.array([[-q2, -q3, -q4], [q2, -q4, q3], [q4, q1, -q2], [-q3, q2, q1]])
    return xi @ omega


def test_kinematics_keeps_inertial_angular_momentum():
    """The test that catches a wrong quaternion matrix: R(q) I ω must stay constant."""
    t = np.linspace(0.01, 20, 2000)
    l0 = ARTICLE * INTERMEDIATE_RUN
    for method, tolerance in (("rk4", 1e-6), ("splitting", 1e-12), ("dop853", 1e-9)):
        omega, q = ig.integrate(method, ARTICLE, INTERMEDIATE_RUN, t)
        drift = rb.inertial_angular_momentum(ARTICLE, omega, q) - l0
        assert np.abs(drift).max() / np.linalg.norm(l0) < tolerance, method
    # The same RK4 with the article's matrix, renormalising q like ours does, fails the test.
    omega, _ = ig.rk4(ARTICLE, INTERMEDIATE_RUN, t)
    q = np.array([1.0, 0, 0, 0])
    dt = t[1] - t[0]
    worst = 0.0
    for w in omega:
        q = quat.normalize(q + dt * article_xi(q, w))
        worst = max(worst, np.linalg.norm(rb.inertial_angular_momentum(ARTICLE, w, q) - l0))
    assert worst / np.linalg.norm(l0) > 0.1


def test_splitting_angular_momentum_direction_exact_per_step():
    t = np.linspace(0.1, 50, 500)
    omega, q = ig.splitting(ARTICLE, INTERMEDIATE_RUN, t, step=1e-2)
    l0 = ARTICLE * INTERMEDIATE_RUN
    drift = rb.inertial_angular_momentum(ARTICLE, omega, q) - l0
    assert np.abs(drift).max() / np.linalg.norm(l0) < 1e-12


def test_dop853_matches_exact_at_requested_times():
    t = np.sort(np.random.default_rng(0).uniform(0, 20, 50))
    omega, q = ig.dop853(ARTICLE, INTERMEDIATE_RUN, t, rtol=1e-12, atol=1e-14)
    omega_exact, q_exact = rb.exact_solution(ARTICLE, INTERMEDIATE_RUN, t)
    assert np.abs(omega - omega_exact).max() < 1e-8
    assert np.abs(q - q_exact).max() < 1e-8


@pytest.mark.parametrize("method", ["euler", "rk4", "splitting", "dop853"])
def test_batched_bodies_equal_single_runs(method):
    rng = np.random.default_rng(5)
    moments = rng.uniform(0.5, 2.0, (3, 3))
    omega0 = rng.normal(size=(3, 3))
    t = np.linspace(0.0, 1.0, 21)
    omega, q = ig.integrate(method, moments, omega0, t, step=0.01)
    assert omega.shape == (3, 21, 3) and q.shape == (3, 21, 4)
    for i in range(3):
        w_i, q_i = ig.integrate(method, moments[i], omega0[i], t, step=0.01)
        np.testing.assert_allclose(omega[i], w_i, atol=1e-13)
        np.testing.assert_allclose(q[i], q_i, atol=1e-13)
    np.testing.assert_allclose(omega[:, 0], omega0)  # t = 0 is the initial state


def test_step_smaller_than_output_spacing_and_progress():
    seen = []
    t = np.linspace(0, 2, 11)
    coarse = ig.rk4(ARTICLE, INTERMEDIATE_RUN, t, step=1e-3, progress=seen.append)[0]
    exact = rb.exact_solution(ARTICLE, INTERMEDIATE_RUN, t)[0]
    assert np.abs(coarse - exact).max() < 1e-9
    assert seen[-1] == 1.0 and all(0 < f <= 1 for f in seen)


def test_special_states_stay_finite():
    t = np.linspace(0, 5, 51)
    for moments, omega0 in (
        ((2.0, 2.0, 2.0), (1.0, 0.5, 0.3)),
        ((1.0, 2.0, 3.0), (0.0, 0.0, 0.0)),
        ((1.0, 2.0, 3.0), (0.0, 1.5, 0.0)),
    ):
        for method in ig.STEPPERS:
            omega, q = ig.integrate(method, moments, omega0, t, step=0.01)
            assert np.all(np.isfinite(omega)) and np.all(np.isfinite(q))
            # (a sphere under splitting moves by its O(h²) error: the sub-rotations do not commute)
            np.testing.assert_allclose(omega[-1], omega0, atol=1e-12 if method != "splitting" else 1e-4)


def test_rejects_bad_input():
    with pytest.raises(ValueError):
        ig.integrate("leapfrog", ARTICLE, INTERMEDIATE_RUN, [1.0])
    with pytest.raises(ValueError):
        ig.rk4(ARTICLE, INTERMEDIATE_RUN, [2.0, 1.0])


class Damped:
    """Euler's equations plus a linear damper ω' = … − c ω: equations of motion the seam admits."""

    name = "damped"

    def __init__(self, c):
        self.c = c

    def angular_acceleration(self, i1, i2, i3, fns):
        euler = ig.TORQUE_FREE.angular_acceleration(i1, i2, i3, fns)
        c = self.c

        def rates(t, w1, w2, w3, a, b, cq, d):
            d1, d2, d3 = euler(t, w1, w2, w3, a, b, cq, d)
            return d1 - c * w1, d2 - c * w2, d3 - c * w3

        return rates


@pytest.mark.parametrize("method", ["rk4", "dop853", "euler"])
def test_other_equations_of_motion_are_integrated(method):
    """A damped sphere: ω(t) = ω0 e^(−ct) (no gyroscopic term), for one body and for a batch."""
    t = np.linspace(0, 2, 201)
    omega0 = np.array([1.0, -2.0, 0.5])
    expected = omega0 * np.exp(-0.7 * t)[:, None]
    tolerance = {"rk4": 1e-9, "dop853": 1e-9, "euler": 2e-2}[method]
    omega, _ = ig.integrate(method, [2.0, 2.0, 2.0], omega0, t, step=1e-3, equations=Damped(0.7))
    np.testing.assert_allclose(omega, expected, atol=tolerance)
    batch, _ = ig.integrate(method, [[2.0, 2.0, 2.0]] * 2, [omega0, -omega0], t, step=1e-3, equations=Damped(0.7))
    np.testing.assert_allclose(batch[1], -expected, atol=tolerance)


def test_splitting_integrates_the_torque_free_equations_only():
    with pytest.raises(ValueError, match="torque-free equations only, not damped"):
        ig.splitting(ARTICLE, INTERMEDIATE_RUN, [1.0], equations=Damped(0.1))
