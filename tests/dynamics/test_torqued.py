"""Torqued runs through meshtumble.dynamics.simulate: the T-handle's minimum-axis spin turned into a
maximum-axis spin by a nutation damper, the balances in the summary, the part-frame torques, the
refusals naming the methods that can."""

from __future__ import annotations

import json

import numpy as np
import pytest
from runcases import titanium_t_handle

from meshtumble.dynamics import initial_omega, simulate
from meshtumble.dynamics.torqued import equations_of, final_axis
from meshtumble.errors import MeshtumbleError

#: a damper of a sixth of the T-handle's smallest moment, damped at about its nutation rate
DAMPER = (2e-6, 2e-6)


@pytest.fixture(scope="module")
def damped_min_spin():
    """600 s of the titanium T-handle spun about its minimum axis (4 rad/s, 0.1 about the others)."""
    p = titanium_t_handle().properties
    omega0 = initial_omega(p.principal_moments, p.principal_axes, "min")
    t = np.arange(60001) * 0.01
    return simulate(p.principal_moments, p.principal_axes, omega0, t, method="dop853", damper=DAMPER)


def test_a_damper_turns_the_t_handles_minimum_axis_spin_into_a_maximum_axis_spin(damped_min_spin):
    sim = damped_min_spin
    omega = sim.omega_principal
    assert sim.nearest_axis == "min" and sim.final_axis == "max"
    assert abs(omega[-1, 2]) > 0.99 * np.linalg.norm(omega[-1])  # the criterion
    assert sim.final_axis_fraction > 0.999999
    # with no external torque the part + damper angular momentum is conserved (inertial vector)
    drift = np.linalg.norm(sim.angular_momentum_inertial - sim.angular_momentum_inertial[0], axis=-1)
    assert drift.max() < 1e-9 * sim.angular_momentum_norm[0]
    # the energy falls monotonically (steps up only at its float resolution, 2 ulp of E(0))
    assert np.all(np.diff(sim.energy) <= 2 * np.spacing(sim.energy[0]))
    assert sim.energy[-1] < 0.5 * sim.energy[0]
    # it ends at the energy of a max-axis spin of the same |h|: h² / (2 (I3 + J))
    i3 = sim.principal_moments[2] + DAMPER[0]
    assert sim.energy[-1] == pytest.approx(sim.angular_momentum_norm[0] ** 2 / (2 * i3), rel=1e-6)
    # what was lost is what the damper dissipated: E(0) − E = ∫ C |σ|² dt
    np.testing.assert_allclose(sim.energy[0] - sim.energy, sim.dissipated, atol=1e-10 * sim.energy[0])
    assert sim.damper_rate_part.shape == (sim.t.size, 3) and np.abs(sim.damper_rate_part[-1]).max() < 1e-6


def test_the_damped_runs_summary_has_the_balances_and_no_flip_verdict(damped_min_spin):
    summary = damped_min_spin.summary()
    json.dumps(summary, allow_nan=False)
    assert summary["max_rel_energy_balance_error"] < 1e-10
    assert summary["max_rel_momentum_balance_error"] < 1e-9
    assert summary["models"] == ["damper"] and summary["final_axis"] == "max"
    assert summary["stable"] is None and summary["flips"] is None and summary["flip_interval_s"] is None
    assert summary["energy_dissipated_J"] == pytest.approx(summary["energy_J"] - summary["final_energy_J"], rel=1e-9)
    assert summary["torques"] == {"models": ["damper"], "damper_inertia_kg_m2": 2e-6, "damper_damping_N_m_s": 2e-6}


def test_without_a_damper_the_minimum_axis_spin_stays_there():
    # the same start with no damper: a stable torque-free spin (the control for the test above)
    p = titanium_t_handle().properties
    omega0 = initial_omega(p.principal_moments, p.principal_axes, "min")
    sim = simulate(p.principal_moments, p.principal_axes, omega0, np.arange(601) * 1.0, method="exact")
    assert sim.stable and np.all(np.abs(sim.omega_principal[:, 0]) > 0.99 * np.linalg.norm(sim.omega_principal, axis=1))


def test_a_body_torque_is_given_in_part_axes_and_an_inertial_one_in_the_inertial_frame():
    # principal axes: min along part z, intermediate along part x, max along part y (rows)
    moments, axes = np.array([1.0, 2.0, 4.0]), np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    t = np.linspace(0.0, 2.0, 201)
    body = simulate(moments, axes, np.zeros(3), t, method="rk4", torque_body=(0.0, 0.0, 0.5))
    np.testing.assert_allclose(body.omega_part[:, 2], 0.5 * t / 1.0, rtol=1e-13)  # part z is the min axis
    assert np.all(body.omega_part[:, :2] == 0.0) and body.final_axis == "min"
    inertial = simulate(moments, axes, np.zeros(3), t, method="dop853", torque_inertial=(0.0, 0.3, 0.0))
    np.testing.assert_allclose(inertial.angular_momentum_inertial[-1], [0.0, 0.6, 0.0], atol=1e-12)  # L = τ t
    np.testing.assert_allclose(inertial.torque_inertial, np.tile([0.0, 0.3, 0.0], (t.size, 1)), atol=1e-15)
    assert inertial.summary()["work_J"] == pytest.approx(inertial.energy[-1], rel=1e-10)


@pytest.mark.parametrize(
    ("method", "options", "message"),
    [
        (
            "exact",
            {"damper": DAMPER},
            "--method exact: integrates torque-free equations only, not damper; use --method rk4 or dop853 or euler",
        ),
        ("exact", {"torque_body": (1.0, 0, 0)}, "not body-torque; use --method splitting or rk4 or dop853 or euler"),
        ("splitting", {"damper": DAMPER, "orbit_altitude": 5e5}, "not damper; use --method rk4 or dop853 or euler"),
    ],
)
def test_a_method_is_refused_the_models_it_cannot_integrate_naming_those_that_can(method, options, message):
    with pytest.raises(MeshtumbleError, match=message.replace("(", r"\(")):
        simulate([1.0, 2.0, 3.0], np.eye(3), [1.0, 0.0, 0.0], [0.0, 1.0], method=method, **options)


def test_zero_torques_are_torque_free_and_bad_settings_are_refused():
    assert equations_of(np.eye(3), (0.0, 0.0, 0.0), None, None, None) == (None, {})
    with pytest.raises(MeshtumbleError, match="--damper"):
        equations_of(np.eye(3), damper=(1.0, -1.0))
    with pytest.raises(MeshtumbleError, match="--orbit-altitude"):
        equations_of(np.eye(3), orbit_altitude=-5.0)


def test_the_final_axis_counts_equal_moments_as_one_plane():
    omega = np.array([[0.0, 0.6, 0.8]])
    assert final_axis(np.array([1.0, 2.0, 2.0]), omega * [1, 2, 2], omega) == ("max", 1.0)  # a flat spin
    assert final_axis(np.array([1.0, 1.0, 2.0]), np.array([[0.0, 2.0, 0.1]]), np.array([[0.0, 2.0, 0.05]]))[0] == "min"
    assert final_axis(np.array([1.0, 1.0, 1.0]), omega, omega) == ("any", 1.0)
    assert final_axis(np.array([1.0, 2.0, 3.0]), np.zeros((1, 3)), np.zeros((1, 3))) == ("max", 0.0)


def test_dop853_is_refused_a_run_its_torques_would_spin_beyond_its_angle_limit():
    # |L| grows by at most τ t, so |ω| ≤ (|L0| + τ t) / I_min: 1 rad/s + 1e3 N·m × 300 s / 1 kg·m²
    with pytest.raises(MeshtumbleError, match="the torques may spin it up so far\\); use --method rk4"):
        simulate(
            [1.0, 2.0, 3.0], np.eye(3), [1.0, 0, 0], np.linspace(0, 300, 3), method="dop853", torque_body=(1e3, 0, 0)
        )
    sim = simulate(
        [1.0, 2.0, 3.0], np.eye(3), [1.0, 0, 0], np.linspace(0, 3, 3), method="dop853", torque_body=(1e3, 0, 0)
    )
    assert sim.omega_part[-1, 0] == pytest.approx(3001.0, rel=1e-12)


def test_gravity_gradient_through_simulate_uses_the_part_frames_attitude():
    # principal axes (rows) along part z, x, y: a part attitude that puts them along the orbit
    # frame's radial, along-track and normal axes, tilted by θ0 in pitch, librates at
    # n √(3 (I1 − I0) / I2) (closed form, tests/core/test_torques); the principal frame is handled
    from meshtumble.core import quaternion as quat
    from meshtumble.core.torques import orbit_rate

    moments, axes = np.array([1.0, 2.0, 2.5]), np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    n, theta0 = orbit_rate(700e3), 1e-3
    libration = n * np.sqrt(3 * (2.0 - 1.0) / 2.5)
    tilt = np.array([np.cos(theta0 / 2), 0.0, 0.0, np.sin(theta0 / 2)])
    q0 = quat.multiply(tilt, quat.from_rotation_matrix(axes))  # part -> inertial
    t = np.linspace(0.0, 2 * np.pi / libration, 2001)
    sim = simulate(moments, axes, axes.T @ [0.0, 0.0, n], t, method="dop853", q0=q0, orbit_altitude=700e3)
    radial = quat.rotate(sim.q_part, axes[0])  # the min axis in the inertial frame
    theta = np.unwrap(np.arctan2(radial[:, 1], radial[:, 0])) - n * t
    np.testing.assert_allclose(theta, theta0 * np.cos(libration / (1 + theta0**2 / 4) * t), atol=1e-6 * theta0)
    assert sim.summary()["torques"]["orbit_altitude_m"] == 700e3


def test_a_stiff_damper_is_refused_before_work_at_the_methods_bound():
    """Issue 19: --damper 1e-12,1e12 ran DOP853 past 60 s for 1 s of motion. The relative motion
    decays at C(1/J + 1/I_min) (here 2C): RK4 at h = 0.01 s is stable to h·rate = 2.785, so C = 130
    runs (finite, the energy only dissipated) and C = 140 is refused; DOP853 may take rate × duration
    up to its 2e5 budget."""
    moments, t = np.array([1.0, 2.0, 3.0]), np.linspace(0.0, 2.0, 201)
    sim = simulate(moments, np.eye(3), [0.1, 2.0, 0.1], t, method="rk4", damper=(1.0, 130.0))
    assert np.all(np.isfinite(sim.omega_part)) and np.all(np.diff(sim.energy) <= 1e-12 * sim.energy[0])
    with pytest.raises(MeshtumbleError, match=r"--method rk4 is unstable above a step of 2.785/rate = 0.009946 s"):
        simulate(moments, np.eye(3), [0.1, 2.0, 0.1], t, method="rk4", damper=(1.0, 140.0))
    with pytest.raises(MeshtumbleError, match=r"rate × duration = 2\.8e\+05, more than the 2e\+05"):
        simulate(moments, np.eye(3), [0.1, 2.0, 0.1], t, method="dop853", damper=(1.0, 7e4))
