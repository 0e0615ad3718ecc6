"""meshtumble.recording.thin: long runs keep every extreme of what the viewer shows."""

from __future__ import annotations

import numpy as np
from rrdfiles import read_column, uniform_spin

from meshtumble.recording import durations_ns, thin, write_recording


def test_long_runs_keep_the_error_envelope_exactly(tmp_path, monkeypatch):
    """Above MAX_ERROR_ROWS samples the error plot keeps each bucket's extremes (not every sample):
    the global extremes and the attitude rows must all survive."""
    monkeypatch.setattr(thin, "MAX_ERROR_ROWS", 100)
    spin = uniform_spin(n=2000, seed=3)
    rng = np.random.default_rng(4)
    spin["rel_energy_error"] = rng.normal(scale=1e-15, size=2000)
    spin["rel_momentum_error"] = rng.normal(scale=1e-15, size=2000)
    path = write_recording(tmp_path / "long.rrd", recording_id="long", **spin)
    times, errors = read_column(path, "/plots/errors", "Scalars:scalars")
    assert len(times) <= 2 * 100 + 2 < 2000
    for column, key in enumerate(("rel_energy_error", "rel_momentum_error")):
        expected = spin[key].astype(np.float32)
        assert errors[:, column].max() == expected.max() and errors[:, column].min() == expected.min()
    at = durations_ns(spin["t"]).astype(np.int64)
    index = np.searchsorted(at, times)
    np.testing.assert_array_equal(
        errors, np.column_stack([spin["rel_energy_error"], spin["rel_momentum_error"]])[index].astype(np.float32)
    )
    quaternion_times, _ = read_column(path, "/world/body", "Transform3D:quaternion")
    assert len(quaternion_times) == 2000


def test_change_rows_keep_the_first_and_last_rows_and_every_change():
    values = np.array([[1.0], [1.0], [2.0], [2.0], [2.0], [1.0], [1.0]])
    np.testing.assert_array_equal(thin.change_rows(values), [0, 2, 5, 6])


def test_the_polhode_is_thinned_by_a_stride_keeping_its_last_point(monkeypatch):
    monkeypatch.setattr(thin, "MAX_POLHODE_POINTS", 10)
    omega = np.column_stack([np.cos(np.arange(101)), np.sin(np.arange(101)), np.zeros(101)])
    points = thin.polhode(omega, 2.0)
    assert len(points) <= 11 and points.dtype == np.float32
    np.testing.assert_allclose(points[-1], 2.0 * omega[-1], rtol=1e-6)
    np.testing.assert_allclose(np.linalg.norm(points, axis=1), 2.0, rtol=1e-6)
