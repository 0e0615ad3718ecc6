"""The torque-free analysis: nearest axis, stability, flips (the article's three runs), and the
symmetric verdicts (docs/stability.md §4), through simulate and directly."""

import numpy as np
import pytest
from torquefree import PRINCIPAL_AXES as AXES
from torquefree import PRINCIPAL_MOMENTS as MOMENTS
from torquefree import ROD, TORUS

from meshtumble import dynamics
from meshtumble.core import rigidbody
from meshtumble.dynamics import analysis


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
    # Ω = (I3 − I1)/I1 · ω3 (docs/stability.md §4), with I1 the mean of the equal pair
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
    """Prolate: I_s < I_p, so Ω = (I_s − I_p)/I_p · ω_s < 0 for ω_s > 0 (docs/stability.md §4)."""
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


def test_analyze_directly_from_the_solution_and_samples():
    omega0 = np.array([0.1, 4.0, 0.1])  # principal axes: the intermediate (part x) axis
    t = np.linspace(0, 10, 1001)
    solution = rigidbody.TorqueFreeSolution(MOMENTS, omega0)
    omega, _ = solution.evaluate(t)
    exact = analysis.analyze(MOMENTS, omega0, "asymmetric", None, solution, t, omega, exact=True)
    sampled = analysis.analyze(MOMENTS, omega0, "asymmetric", None, solution, t, omega, exact=False)
    assert exact.nearest_axis == "intermediate" and not exact.stable and exact.precession_rate is None
    assert exact.flip_interval == pytest.approx(3.857445, abs=1e-6) == sampled.flip_interval
    np.testing.assert_allclose(sampled.flip_times, exact.flip_times, atol=1e-5)  # interpolated vs exact
    assert analysis.lists_flips(MOMENTS, omega0, "asymmetric")
    assert not analysis.lists_flips(MOMENTS, omega0, "axisymmetric")
    assert not analysis.lists_flips(MOMENTS, np.zeros(3), "asymmetric")
    assert analysis.nearest_axis_index(MOMENTS, np.zeros(3)) == 2  # at rest: called the max axis


def test_sign_changes_are_interpolated_in_time_order():
    t = np.array([0.0, 1.0, 2.0, 3.0])
    np.testing.assert_allclose(analysis.sign_changes(t, np.array([1.0, -1.0, -3.0, 1.0])), [0.5, 2.75])
    np.testing.assert_allclose(analysis.sign_changes(t[::-1], np.array([1.0, -3.0, -1.0, 1.0])), [0.5, 2.75])
    assert analysis.sign_changes(t, np.ones(4)).size == 0


def encircled_by_the_samples(omega_principal):
    """The axis whose ω component never changes sign over the samples (the motion's own answer)."""
    keeps = [k for k in (0, 2) if np.all(omega_principal[:, k] > 0) or np.all(omega_principal[:, k] < 0)]
    return {0: "min", 2: "max"}[keeps[0]] if len(keeps) == 1 else None


@pytest.mark.parametrize(
    "omega_part,encircled,nearest",
    [
        ((2.0, 0.0, 3.464), "min", "intermediate"),  # issue 19: it cones about its min axis
        ((4.0, 0.1, 0.1), "max", "intermediate"),  # the article's x run: flips every 3.857 s
        ((0.1, 4.0, 0.1), "max", "max"),
        ((0.1, 0.1, 4.0), "min", "min"),
        ((3.0, 2.0, 0.5), "max", "intermediate"),
    ],
)
def test_the_verdict_follows_the_motion(omega_part, encircled, nearest):
    """The axis the polhode circles (from D = L²/2E against I_mid) is the one whose ω component
    never changes sign in the samples (DOP853, an independent integration); the cone half-angles
    are those the samples reach between that axis and L; the polhode period is ω's."""
    t = np.linspace(0, 40, 8001)
    omega0 = np.asarray(omega_part)
    sim = dynamics.simulate(MOMENTS, AXES, omega0, t, method="dop853")
    assert sim.encircled_axis == encircled == encircled_by_the_samples(sim.omega_principal)
    assert sim.nearest_axis == nearest and sim.stable == (nearest == encircled)
    body_l = MOMENTS * sim.omega_principal
    k = {"min": 0, "max": 2}[encircled]
    angle = np.arccos(np.abs(body_l[:, k]) / np.linalg.norm(body_l, axis=-1))
    assert angle.max() == pytest.approx(sim.cone_half_angle, abs=1e-4)
    assert angle.min() == pytest.approx(sim.cone_half_angle_min, abs=1e-4)
    later = dynamics.simulate(MOMENTS, AXES, omega0, [0.0, sim.polhode_period], method="dop853")
    np.testing.assert_allclose(later.omega_part[1], omega0, atol=1e-8)
    i2 = MOMENTS[1]
    w = AXES @ omega0
    d = np.sum((MOMENTS * w) ** 2) / np.sum(MOMENTS * w * w)
    assert sim.separatrix_margin == pytest.approx((d - i2) / i2, rel=1e-12)
    if nearest == "intermediate":
        assert sim.flip_interval is not None and sim.flips > 0
    else:
        assert sim.flip_interval is None and sim.flips == 0


def test_the_article_intermediate_run_keeps_its_verdict():
    sim = dynamics.simulate(MOMENTS, AXES, dynamics.initial_omega(MOMENTS, AXES, "x"), np.linspace(0, 20, 2001))
    assert sim.encircled_axis == "max" and 0 < sim.separatrix_margin < 1e-3
    assert sim.flip_interval == pytest.approx(3.857445, abs=1e-6)


@pytest.mark.parametrize("scale", [1e-200, 1e-100, 1.0, 2e8])
def test_the_margin_does_not_depend_on_the_spins_scale(scale):
    omega0 = np.array([0.3, 2.0, 1.0])
    margin = analysis.separatrix_margin(MOMENTS, omega0 * scale)
    assert margin == pytest.approx(analysis.separatrix_margin(MOMENTS, omega0), rel=1e-15)
    assert np.isnan(analysis.separatrix_margin(MOMENTS, np.zeros(3)))


def test_a_tray_whose_perturbation_carries_it_past_the_separatrix_says_so():
    """Min and intermediate moments 0.07 % apart: spun at 4 rad/s about the min axis with 0.1 rad/s
    about the others, L²/2E lands above I_mid and the part cones about its MAX axis."""
    moments = np.array([1.0, 1.0007, 1.9]) * 1e-3
    omega0 = dynamics.initial_omega(moments, np.eye(3), "min")
    sim = dynamics.simulate(moments, np.eye(3), omega0, np.linspace(0, 60, 6001), method="dop853")
    assert sim.nearest_axis == "min" and sim.encircled_axis == "max" and not sim.stable
    assert sim.encircled_axis == encircled_by_the_samples(sim.omega_principal)
    from meshtumble.summaries import spin_verdict

    words = spin_verdict(sim.summary())
    assert words.startswith("started nearest the min axis, but past the separatrix: cones about the max axis")
