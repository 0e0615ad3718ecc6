"""meshtumble.runs and meshtumble.study: the stage entry points, their summaries, all or nothing."""

from __future__ import annotations

import json

import numpy as np
import pytest

from meshtumble import runs, study
from meshtumble.errors import MeshtumbleError
from meshtumble.options import RunOptions
from meshtumble.record import RunRecord
from meshtumble.requests import OutputSpec
from meshtumble.writers import WRITERS, register_writer

#: what summary.json holds (the keys the CLI's --json, the study table and users' scripts read)
SUMMARY_KEYS = [
    "method", "principal_moments_kg_m2", "omega0_rad_s", "energy_J", "angular_momentum_kg_m2_s", "symmetry",
    "nearest_axis", "stable", "flip_interval_s", "flips", "precession_rate_rad_s", "max_rel_energy_error",
    "max_rel_momentum_error", "max_momentum_angle_rad", "samples", "duration_s", "dt_s", "wall_s",
]  # fmt: skip


@pytest.fixture(scope="module")
def analysis():
    from meshtumble.geometry import load_part
    from meshtumble.massprops import analyze
    from meshtumble.materials import find_material

    return analyze(load_part("t-handle"), find_material("titanium"))


def short(axis="intermediate", **kwargs):
    return RunOptions(axis=axis, duration=0.05, **kwargs).check()


@pytest.fixture
def failing_writer():
    """A writer registered for one test that fails on its ``fail_on``-th call (1-based)."""
    calls = []

    def register(fail_on=1):
        def write(record, output):
            calls.append(output.name)
            if len(calls) == fail_on:
                raise MeshtumbleError(f"{output.name}/broken.bin: No space left on device; nothing was kept")
            (output.folder / "broken.bin").write_bytes(b"ok")

        register_writer("broken", write, ["broken.bin"])
        return calls

    yield register
    WRITERS.pop("broken", None)


def everything_under(folder):
    return sorted(p.relative_to(folder).as_posix() for p in folder.rglob("*")) if folder.exists() else []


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


def test_run_study_publishes_each_run_and_the_combined_recording(tmp_path, analysis):
    options = {axis: short(axis) for axis in ("min", "max", "intermediate")}
    result = study.run_study(analysis, options, OutputSpec(folder=str(tmp_path)))
    assert list(result.runs) == ["min", "max", "intermediate"]
    for axis, run in result.runs.items():
        assert run.record.options is options[axis] and list(run.summary) == SUMMARY_KEYS
        assert (run.path / "tumble.rrd").stat().st_size > 0
    assert result.combined.name == "tumble.rrd" and result.combined.parent.name.startswith("t-handle_study_")
    assert len(list(tmp_path.iterdir())) == 4


def test_run_study_without_recordings_has_no_combined_one(tmp_path, analysis):
    result = study.run_study(analysis, {"max": short("max")}, OutputSpec(folder=str(tmp_path), record=False))
    assert result.combined is None and [p.name for p in tmp_path.iterdir()] == [result.runs["max"].path.name]


def test_run_study_is_all_or_nothing_when_its_second_run_fails(tmp_path, analysis, failing_writer):
    calls = failing_writer(fail_on=2)
    options = {axis: short(axis) for axis in ("min", "max", "intermediate")}
    with pytest.raises(MeshtumbleError, match=r"broken\.bin"):
        study.run_study(analysis, options, OutputSpec(folder=str(tmp_path / "out"), record=False))
    assert len(calls) == 2
    assert everything_under(tmp_path / "out") == []  # the first, complete run is removed too


def test_run_study_is_all_or_nothing_when_the_combined_recording_fails(tmp_path, analysis, monkeypatch):
    def combined_fails(path, runs, recording_id):
        assert [r.name for r in runs] == ["min axis", "max axis"]
        raise MeshtumbleError(f"{path}: No space left on device; nothing was kept")

    monkeypatch.setattr("meshtumble.recording.write_combined_recording", combined_fails)
    options = {axis: short(axis) for axis in ("min", "max")}
    with pytest.raises(MeshtumbleError, match="No space left on device"):
        study.run_study(analysis, options, OutputSpec(folder=str(tmp_path / "out")))
    assert everything_under(tmp_path / "out") == []
