"""meshtumble.sweep.cases: the Fibonacci lattice, and the verdicts of many starts at once against a
direct loop over the library call behind ``meshtumble simulate`` (one body at a time, its flips
counted from the exact solution's zeros or from sampled ω), and against DOP853's integration."""

from __future__ import annotations

import numpy as np
import pytest

from meshtumble.dynamics import simulate
from meshtumble.sweep.cases import ENCIRCLED_NAMES, NEAREST_NAMES, fibonacci_directions, verdicts
from meshtumble.sweep.samples import parse_spread, samples_of

#: the T-handle's principal moments (docs/mass-properties.md §5, kg·m²), ascending: z, x, y
T_HANDLE = np.array([0.1155443e-4, 0.2994311e-4, 0.4084842e-4])


def test_fibonacci_lattice_is_unit_and_equal_area():
    n = 20_000
    d = fibonacci_directions(n)
    assert d.shape == (n, 3) and np.allclose(np.linalg.norm(d, axis=1), 1.0, atol=1e-15)
    assert np.linalg.norm(d.mean(axis=0)) < 1e-3
    # a cap about any axis holds its share of the area, 2π(1 − cos θ)/4π (Archimedes)
    for axis in np.eye(3):
        for theta in (0.2, 0.7, 1.3):
            share = np.mean(d @ axis > np.cos(theta))
            assert abs(share - (1 - np.cos(theta)) / 2) < 3e-3
    assert np.array_equal(fibonacci_directions(n, 100, 200), d[100:200])


def _simulated(moments, axes, omega_part, duration, method="exact", **kwargs):
    t = np.linspace(0.0, duration, 20_001)
    return simulate(moments, axes, omega_part, t, method=method, **kwargs)


@pytest.mark.parametrize("moments", [T_HANDLE, np.array([1.0, 1.7, 2.2])], ids=["t-handle", "generic"])
def test_verdicts_equal_a_loop_over_simulate(moments):
    n, spin, duration = 60, 4.0, 20.0
    axes = np.eye(3)
    d = fibonacci_directions(n)
    v = verdicts(moments, spin * d, duration)
    flipping = []
    for i in range(n):
        s = _simulated(moments, axes, spin * d[i], duration)
        flipping.append(not s.stable)
        assert NEAREST_NAMES[v.nearest[i]] == s.nearest_axis
        assert bool(v.stable[i]) == s.stable
        assert int(v.flips[i]) == s.flips, i
        assert ENCIRCLED_NAMES.get(int(v.encircled[i])) == s.encircled_axis
        assert v.margin[i] == pytest.approx(s.separatrix_margin, rel=1e-14, abs=1e-16)
        assert v.period[i] == pytest.approx(s.polhode_period, rel=1e-12)
        if s.flip_interval is None:
            assert np.isnan(v.flip_interval[i])
        else:
            assert v.flip_interval[i] == pytest.approx(s.flip_interval, rel=1e-12)
    assert np.mean(~v.stable) == np.mean(flipping)
    assert v.flips.dtype == np.int64
    assert 0.2 < np.mean(flipping) < 0.8  # both kinds are present


def test_flip_counts_agree_with_dop853():
    """An integration (DOP853, rtol 1e-12) counts the same sign changes along the nearest axis."""
    n, spin, duration = 16, 4.0, 20.0
    d = fibonacci_directions(n)
    v = verdicts(T_HANDLE, spin * d, duration)
    for i in range(n):
        s = _simulated(T_HANDLE, np.eye(3), spin * d[i], duration, method="dop853")
        assert int(v.flips[i]) == s.flips, i


def test_symmetric_bodies_get_the_symmetric_verdict():
    moments = np.array([1.0, 1.0 + 1e-9, 3.0])  # equal within the default 1e-6
    d = fibonacci_directions(40)
    v = verdicts(moments, 2.0 * d, 50.0)
    assert v.stable.all() and (v.flips == 0).all() and np.isnan(v.flip_interval).all()
    for i in range(40):
        s = _simulated(moments, np.eye(3), 2.0 * d[i], 50.0)
        assert NEAREST_NAMES[v.nearest[i]] == s.nearest_axis and s.stable and s.flips == 0


@pytest.mark.parametrize("spin", [1e-200, 1e-100, 1e-3, 2e8, 1e9])
def test_the_verdicts_do_not_depend_on_the_spins_scale(spin):
    """Issue 19: --spin 1e-200 said "100 % flip". Euler's equations are homogeneous in ω: the same
    directions get the same verdicts at any spin, the times scale as 1/spin, and over a duration
    scaled as 1/spin the same flips."""
    d = fibonacci_directions(300)
    unit = verdicts(T_HANDLE, d, 20.0)
    scaled = verdicts(T_HANDLE, spin * d, 20.0 / spin)
    for field in ("nearest", "stable", "encircled", "flips"):
        np.testing.assert_array_equal(getattr(scaled, field), getattr(unit, field))
    np.testing.assert_allclose(scaled.margin, unit.margin, rtol=1e-14, atol=1e-16)
    np.testing.assert_allclose(scaled.flip_interval * spin, unit.flip_interval, rtol=1e-13)
    np.testing.assert_allclose(scaled.period * spin, unit.period, rtol=1e-13)
    assert 0.2 < np.mean(~unit.stable) < 0.8


def test_flip_counts_are_int64_at_the_bounds_the_sweep_accepts():
    """--spin 1e9 for --duration 1e9 s: ~1e18 flips per start, counted (int32 wrapped to −2³¹);
    beyond int64 the count is refused."""
    d = fibonacci_directions(50)
    v = verdicts(T_HANDLE, 1e9 * d, 1e9)
    flipping = np.isfinite(v.flip_interval)
    assert v.flips.dtype == np.int64 and np.all(v.flips[flipping] > 1e16) and np.all(v.flips[~flipping] == 0)
    expected = 1e9 / v.flip_interval[flipping]
    np.testing.assert_allclose(v.flips[flipping], expected, rtol=1e-12)
    with pytest.raises(ValueError, match="too many to count"):
        verdicts(T_HANDLE, 1e9 * d, 1e12)


def test_spreads_parse_and_samples():
    assert parse_spread("2%", "--density-spread") == pytest.approx(0.02)
    assert parse_spread("0.01", "--moments-spread") == 0.01


def test_moment_samples_are_real_bodies_and_a_one_material_density_spread_only_scales(t_handle_analysis):
    a = t_handle_analysis
    m = samples_of(a, 50, 0.0, 0.05, seed=1)
    assert np.array_equal(m.moments[0], a.properties.principal_moments)
    assert np.all(np.diff(m.moments, axis=1) >= 0) and np.all(m.moments[:, 0] + m.moments[:, 1] >= m.moments[:, 2])
    assert np.allclose(np.linalg.det(m.axes), 1.0)
    spread = np.std(m.moments[1:] / m.moments[0], axis=0)
    assert np.all((spread > 0.03) & (spread < 0.07))
    dens = samples_of(a, 10, 0.05, 0.0, seed=1)
    ratios = dens.moments / dens.moments[:, 2:]
    assert np.allclose(ratios, ratios[0], rtol=1e-12)  # Euler's equations are homogeneous in I
    assert not np.allclose(dens.moments, dens.moments[0])


@pytest.fixture(scope="module")
def t_handle_analysis():
    from meshtumble.massprops import analyze_part
    from meshtumble.materials import resolve_material
    from meshtumble.requests import PartSpec

    return analyze_part(PartSpec(source="t-handle"), resolve_material("titanium", None))
