"""meshtumble.runs: run_part publishes the folder its result names, its summary, all or nothing."""

from __future__ import annotations

import json

import numpy as np
import pytest
import runcases
from faults import everything_under
from runcases import SUMMARY_KEYS, short, titanium_t_handle

from meshtumble import runs
from meshtumble.errors import MeshtumbleError
from meshtumble.options import RunOptions
from meshtumble.record import RunRecord
from meshtumble.requests import OutputSpec


@pytest.fixture(scope="module")
def analysis():
    return titanium_t_handle()


@pytest.fixture
def failing_writer():
    """A writer registered for one test that fails on its ``fail_on``-th call (1-based)."""
    with runcases.failing_writer() as register:
        yield register


def test_run_part_publishes_the_folder_its_result_names(tmp_path, analysis):
    result = runs.run_part(analysis, short(), OutputSpec(folder=str(tmp_path), record=False))
    assert result.path.parent == tmp_path and result.path.name.startswith("t-handle_intermediate_")
    assert list(result.summary) == SUMMARY_KEYS
    assert json.loads((result.path / "summary.json").read_text()) == result.summary
    assert result.summary["wall_s"] > 0 and result.summary["samples"] == len(result.record.t) == 51
    assert result.record.options.axis == "intermediate" and result.record.analysis is analysis


def test_omega_csv_is_the_records_omega_to_the_last_bit(tmp_path, analysis):
    result = runs.run_part(analysis, short(), OutputSpec(folder=str(tmp_path), record=False))
    table = np.loadtxt(result.path / "omega.csv", delimiter=",", skiprows=1)
    header = (result.path / "omega.csv").read_text().splitlines()[0]
    assert header == "t_s,wx_rad_s,wy_rad_s,wz_rad_s"
    np.testing.assert_array_equal(table[:, 0], result.record.t)
    np.testing.assert_array_equal(table[:, 1:], result.record.omega_part)
    np.testing.assert_array_equal(result.record.omega_part, result.record.simulation.omega_part)


def test_the_record_carries_the_simulation_unchanged(analysis):
    """One record per run, built from the simulation: the recording's keyword arrays are its fields."""
    options = short()
    sim = runs.simulate_part(analysis, options)
    record = RunRecord.from_run(analysis, options, sim)
    arrays = record.motion()
    for name in ("t", "q_part", "omega_part", "angular_momentum_inertial", "energy"):
        np.testing.assert_array_equal(arrays[name], getattr(sim, name))
    np.testing.assert_array_equal(arrays["vertices"], analysis.part.vertices - analysis.properties.centroid)
    assert arrays["name"] == analysis.part.name


def test_a_diverging_run_is_refused_before_anything_is_written(tmp_path, analysis):
    options = RunOptions(axis="intermediate", method="euler", spin=1e4, duration=2.0).check()
    with pytest.raises(MeshtumbleError, match=r"--method euler diverged \(the state overflowed\) at t = "):
        runs.run_part(analysis, options, OutputSpec(folder=str(tmp_path / "out"), record=False))
    assert not (tmp_path / "out").exists()


def test_run_part_is_all_or_nothing_when_a_writer_fails(tmp_path, analysis, failing_writer):
    failing_writer()
    with pytest.raises(MeshtumbleError, match=r"broken\.bin: No space left"):
        runs.run_part(analysis, short(), OutputSpec(folder=str(tmp_path / "out"), record=False))
    assert everything_under(tmp_path / "out") == []
