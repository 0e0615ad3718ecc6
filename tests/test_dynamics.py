"""The dynamics stage: part/principal frames, the article's three runs, summaries."""

import json

import numpy as np
import pytest

from meshtumble import dynamics
from meshtumble.core import quaternion as quat
from meshtumble.core import rigidbody
from meshtumble.errors import MeshtumbleError

KG_CM2 = 1e-4
#: the article's printed moments (physics.md §5), part axes x, y, z
PRINTED = np.array([0.299, 0.408, 0.116]) * KG_CM2
#: principal frame of the T-handle: ascending z < x < y; rows e_z, e_x, e_y (right-handed)
MOMENTS = PRINTED[[2, 0, 1]]
AXES = np.eye(3)[[2, 0, 1]]


def test_initial_omega_part_and_principal_axes():
    np.testing.assert_allclose(dynamics.initial_omega(MOMENTS, AXES, "x"), [4.0, 0.1, 0.1])
    # "intermediate" is the part x axis for the T-handle
    np.testing.assert_allclose(dynamics.initial_omega(MOMENTS, AXES, "intermediate"), [4.0, 0.1, 0.1])
    np.testing.assert_allclose(dynamics.initial_omega(MOMENTS, AXES, "min", spin=2, perturb=0), [0.0, 0.0, 2.0])
    with pytest.raises(MeshtumbleError):
        dynamics.initial_omega(MOMENTS, AXES, "w")
    with pytest.raises(MeshtumbleError):
        dynamics.initial_omega(MOMENTS, AXES[[1, 0, 2]], "x")  # left-handed


def test_intermediate_axis_run_flips_every_3_857445_s():
    t = np.linspace(0, 40, 4001)
    omega0 = dynamics.initial_omega(MOMENTS, AXES, "x")
    sim = dynamics.simulate(MOMENTS, AXES, omega0, t)
    assert sim.nearest_axis == "intermediate" and not sim.stable
    assert sim.flip_interval == pytest.approx(3.857445, abs=1e-6)
    assert sim.flip_times[0] == pytest.approx(2.256, abs=1e-3)
    np.testing.assert_allclose(np.diff(sim.flip_times), 3.857445, atol=1e-6)
    # the flips are the sign changes of ω_x seen in the samples
    assert np.count_nonzero(np.diff(np.sign(sim.omega_part[:, 0]))) == sim.flips == 10
    steppers = dynamics.simulate(MOMENTS, AXES, omega0, t, method="rk4", step=1e-3)
    np.testing.assert_allclose(steppers.flip_times, sim.flip_times, atol=2e-4)


@pytest.mark.parametrize("axis,nearest", [("y", "max"), ("z", "min")])
def test_min_and_max_runs_are_stable(axis, nearest):
    t = np.linspace(0, 40, 4001)
    sim = dynamics.simulate(MOMENTS, AXES, dynamics.initial_omega(MOMENTS, AXES, axis), t)
    assert sim.nearest_axis == nearest and sim.stable
    assert sim.flip_interval is None and sim.flips == 0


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
    assert set(summary) == {
        "method",
        "principal_moments_kg_m2",
        "omega0_rad_s",
        "energy_J",
        "angular_momentum_kg_m2_s",
        "nearest_axis",
        "stable",
        "flip_interval_s",
        "flips",
        "max_rel_energy_error",
        "max_rel_momentum_error",
        "max_momentum_angle_rad",
        "samples",
        "duration_s",
        "dt_s",
        "symmetry",
        "precession_rate_rad_s",
    }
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


# ------------------------------------------------------------------------------------------
# symmetric parts (physics.md §10)

#: a torus-like body: I1 = I2 but for 1e-8 of tessellation noise, I3 the symmetry axis, kg·m²
TORUS = np.array([1.0, 1.0 + 1e-8, 1.94]) * 1e-5
#: a rod-like body: I2 = I3 but for the noise, I1 the symmetry axis
ROD = np.array([2e-8, 8.2e-6, 8.2e-6 * (1 + 3e-8)])


def precession_angle(omega_principal, axis):
    """Unwrapped angle of ω's component across ``axis`` (0 or 2), measured about +axis."""
    a, b = (1, 2) if axis == 0 else (0, 1)
    return np.unwrap(np.arctan2(omega_principal[:, b], omega_principal[:, a]))


def test_noise_in_equal_moments_made_the_torus_unstable_and_no_longer_does():
    t = np.linspace(0, 100, 10001)
    omega0 = dynamics.initial_omega(TORUS, np.eye(3), "intermediate")  # 4 rad/s in the plane, 0.1 off it
    strict = dynamics.simulate(TORUS, np.eye(3), omega0, t, symmetry_tol=0)
    assert not strict.stable and strict.flips > 0  # what the strict I1 < I2 < I3 classifier said
    sim = dynamics.simulate(TORUS, np.eye(3), omega0, t)
    assert sim.symmetry == "axisymmetric" and sim.stable
    assert sim.flip_interval is None and sim.flips == 0
    assert sim.nearest_axis == "equal-moment plane"
    # Ω = (I3 − I1)/I1 · ω3 (physics.md §10), with I1 the mean of the equal pair
    i1, i3 = TORUS[:2].mean(), TORUS[2]
    expected = (i3 - i1) / i1 * omega0[2]
    assert sim.precession_rate == pytest.approx(expected, rel=1e-12)
    summary = sim.summary()
    assert summary["symmetry"] == "axisymmetric" and summary["flip_interval_s"] is None
    assert summary["precession_rate_rad_s"] == pytest.approx(expected, rel=1e-12)
    # and the motion is that precession: ω's in-plane part turns about +e3 at Ω, ω3 constant
    angle = precession_angle(sim.omega_principal, 2)
    np.testing.assert_allclose(angle - angle[0], expected * t, atol=1e-9)
    np.testing.assert_allclose(sim.omega_principal[:, 2], omega0[2], rtol=1e-12)


def rod_phase_error(method, step):
    """Largest error (rad) of ω's precession angle about the rod's axis against Ω·t over 20 s."""
    t = np.linspace(0, 20, 2001)
    omega0 = np.array([0.5, 4.0, 0.3])  # principal axes: symmetry axis first
    sim = dynamics.simulate(ROD, np.eye(3), omega0, t, method=method, step=step)
    i_s, i_p = ROD[0], ROD[1:].mean()
    expected = (i_s - i_p) / i_p * 0.5
    assert sim.symmetry == "axisymmetric" and sim.precession_rate == pytest.approx(expected, rel=1e-12)
    assert expected < 0 and sim.stable and sim.flips == 0 and sim.nearest_axis == "equal-moment plane"
    angle = precession_angle(sim.omega_principal, 0)
    return np.abs(angle - angle[0] - expected * t).max()


@pytest.mark.parametrize("method", ["exact", "rk4", "dop853"])
def test_rod_precesses_backwards_about_its_axis(method):
    """Prolate: I_s < I_p, so Ω = (I_s − I_p)/I_p · ω_s < 0 for ω_s > 0 (physics.md §10)."""
    assert rod_phase_error(method, 1e-3) < 1e-9


def test_splitting_precesses_the_rod_to_second_order():
    coarse, fine = rod_phase_error("splitting", 1e-3), rod_phase_error("splitting", 1e-4)
    assert coarse < 0.03 and fine < coarse / 50  # Strang: error ∝ step²


def test_a_cube_is_spherical_and_its_omega_stays_constant():
    cube = np.array([1.0, 1.0 + 3e-8, 1.0 + 7e-8]) * 1.3e-7
    t = np.linspace(0, 50, 501)
    omega0 = np.array([4.0, 0.1, 0.1])
    for method in ("exact", "rk4"):
        sim = dynamics.simulate(cube, np.eye(3), omega0, t, method=method)
        assert sim.symmetry == "spherical" and sim.nearest_axis == "any"
        assert sim.stable and sim.flips == 0 and sim.flip_interval is None
        assert sim.precession_rate == 0.0
        np.testing.assert_allclose(sim.omega_part, np.tile(omega0, (t.size, 1)), atol=1e-12)


@pytest.mark.parametrize("omega0", [[4.0, 0.1, 0.0], [0.0, 0.0, 4.0], [0.0, 0.0, 0.0], [3.0, 0.0, 0.0]])
@pytest.mark.parametrize("method", ["exact", "splitting", "rk4", "dop853", "euler"])
def test_symmetric_special_starts_give_no_nan(omega0, method):
    """In the equal-moment plane (ω3 = 0, ω constant), along the symmetry axis, at rest."""
    t = np.linspace(0, 5, 501)
    sim = dynamics.simulate(TORUS, np.eye(3), omega0, t, method=method, step=1e-3)
    assert np.isfinite(sim.omega_part).all() and np.isfinite(sim.q_part).all()
    summary = sim.summary()
    assert all(v is None or np.isfinite(v) for v in summary.values() if isinstance(v, (float, type(None))))
    assert sim.stable and sim.flips == 0
    assert sim.precession_rate == pytest.approx((1.94 - 1.0) / 1.0 * omega0[2], abs=1e-7)
    if omega0[2] == 0:  # in the plane: no precession, ω constant (the 1e-8 no longer makes it flip)
        # the splitting's sub-rotations about single axes leave it only to O(step²): 1.3e-5 rad/s
        np.testing.assert_allclose(
            sim.omega_part, np.tile(omega0, (t.size, 1)), atol=1e-4 if method == "splitting" else 1e-9
        )


def test_symmetry_tolerance_is_checked():
    with pytest.raises(MeshtumbleError, match="symmetry tolerance"):
        dynamics.simulate(TORUS, np.eye(3), [1.0, 0, 0], [0.0, 1.0], symmetry_tol=-1e-6)
