"""The dynamics stage's runs: part/principal frames, every method against the exact one, the
diagnostics and summaries, refusals."""

import json

import numpy as np
import pytest
from runcases import SUMMARY_KEYS
from torquefree import PRINCIPAL_AXES as AXES
from torquefree import PRINCIPAL_MOMENTS as MOMENTS
from torquefree import TORUS

from meshtumble import dynamics
from meshtumble.core import quaternion as quat
from meshtumble.core import rigidbody
from meshtumble.errors import MeshtumbleError


def test_initial_omega_part_and_principal_axes():
    np.testing.assert_allclose(dynamics.initial_omega(MOMENTS, AXES, "x"), [4.0, 0.1, 0.1])
    # "intermediate" is the part x axis for the T-handle
    np.testing.assert_allclose(dynamics.initial_omega(MOMENTS, AXES, "intermediate"), [4.0, 0.1, 0.1])
    np.testing.assert_allclose(dynamics.initial_omega(MOMENTS, AXES, "min", spin=2, perturb=0), [0.0, 0.0, 2.0])
    with pytest.raises(MeshtumbleError):
        dynamics.initial_omega(MOMENTS, AXES, "w")
    with pytest.raises(MeshtumbleError):
        dynamics.initial_omega(MOMENTS, AXES[[1, 0, 2]], "x")  # left-handed


def test_part_frame_conventions_with_rotated_axes():
    """ω_part = Aᵀ ω_principal and q_part maps part vectors to inertial, q_part(0) = identity."""
    rng = np.random.default_rng(2)
    axes = quat.to_rotation_matrix(quat.normalize(rng.normal(size=4)))
    moments = np.array([1.0, 2.0, 3.5])
    omega0_part = rng.normal(size=3)
    t = np.linspace(0, 5, 51)
    sim = dynamics.simulate(moments, axes, omega0_part, t)
    np.testing.assert_allclose(sim.q_part[0], [1, 0, 0, 0], atol=1e-14)
    np.testing.assert_allclose(sim.omega_part[0], omega0_part, atol=1e-14)
    # inertial angular momentum from the part-frame inertia tensor and part-frame attitude
    inertia_part = axes.T @ np.diag(moments) @ axes
    inertial = quat.rotate(sim.q_part, sim.omega_part @ inertia_part)
    np.testing.assert_allclose(inertial, np.tile(inertia_part @ omega0_part, (t.size, 1)), atol=1e-13)
    np.testing.assert_allclose(inertial, sim.angular_momentum_inertial, atol=1e-13)
    # the same body described directly in principal axes
    omega_p, _q_p = rigidbody.exact_solution(
        moments, axes @ omega0_part, t, q0=quat.conjugate(quat.from_rotation_matrix(axes))
    )
    np.testing.assert_allclose(sim.omega_principal, omega_p, atol=1e-13)


@pytest.mark.parametrize("method", ["splitting", "rk4", "dop853", "euler"])
def test_methods_agree_with_exact(method):
    t = np.linspace(0, 5, 5001)
    omega0 = dynamics.initial_omega(MOMENTS, AXES, "x")
    exact = dynamics.simulate(MOMENTS, AXES, omega0, t)
    sim = dynamics.simulate(MOMENTS, AXES, omega0, t, method=method)
    tolerance = {"splitting": 1e-3, "rk4": 1e-8, "dop853": 1e-8, "euler": 0.2}[method]
    assert np.abs(sim.omega_part - exact.omega_part).max() < tolerance
    assert np.abs(sim.q_part - exact.q_part).max() < tolerance


def test_summary_is_json_ready_and_diagnostics_are_small_for_exact():
    seen = []
    t = np.linspace(0, 100, 1001)
    sim = dynamics.simulate(MOMENTS, AXES, dynamics.initial_omega(MOMENTS, AXES, "x"), t, progress=seen.append)
    summary = sim.summary()
    assert set(summary) == set(SUMMARY_KEYS) - {"wall_s"}  # the run adds its wall time
    assert summary["symmetry"] == "asymmetric" and summary["precession_rate_rad_s"] is None
    json.dumps(summary)
    assert summary["samples"] == 1001 and summary["dt_s"] == pytest.approx(0.1)
    assert summary["flips"] == 26
    assert summary["max_rel_energy_error"] < 1e-14
    assert summary["max_momentum_angle_rad"] < 1e-14
    assert np.abs(sim.quaternion_norm_error).max() < 1e-14
    assert seen and seen[-1] == 1.0
    stable = dynamics.simulate(MOMENTS, AXES, dynamics.initial_omega(MOMENTS, AXES, "y"), t)
    assert stable.summary()["flip_interval_s"] is None


def test_euler_drift_shows_in_the_diagnostics():
    t = np.arange(1, 20001) * 1e-3
    sim = dynamics.simulate(MOMENTS, AXES, dynamics.initial_omega(MOMENTS, AXES, "x"), t, method="euler")
    summary = sim.summary()
    assert summary["max_rel_energy_error"] > 1e-2
    assert summary["dt_s"] == pytest.approx(1e-3)


def test_special_starts():
    t = np.linspace(0, 10, 101)
    at_rest = dynamics.simulate(MOMENTS, AXES, np.zeros(3), t)
    assert at_rest.stable and np.all(at_rest.q_part == [1, 0, 0, 0])
    on_axis = dynamics.simulate(MOMENTS, AXES, [4.0, 0, 0], t)  # unstable equilibrium
    assert not on_axis.stable and on_axis.flips == 0
    np.testing.assert_array_equal(on_axis.omega_part, np.tile([4.0, 0, 0], (101, 1)))
    with pytest.raises(MeshtumbleError):
        dynamics.simulate(MOMENTS, AXES, [1.0, 0, 0], t, method="leapfrog")
    with pytest.raises(MeshtumbleError):
        dynamics.simulate(MOMENTS[::-1], AXES, [1.0, 0, 0], t)


def test_symmetry_tolerance_is_checked():
    with pytest.raises(MeshtumbleError, match="symmetry tolerance"):
        dynamics.simulate(TORUS, np.eye(3), [1.0, 0, 0], [0.0, 1.0], symmetry_tol=-1e-6)
