"""meshtumble.study: run_study publishes each run and the combined recording, all or nothing."""

from __future__ import annotations

import pytest
import runcases
from faults import everything_under
from runcases import SUMMARY_KEYS, short, titanium_t_handle

from meshtumble import study
from meshtumble.errors import MeshtumbleError
from meshtumble.requests import OutputSpec


@pytest.fixture(scope="module")
def analysis():
    return titanium_t_handle()


@pytest.fixture
def failing_writer():
    """A writer registered for one test that fails on its ``fail_on``-th call (1-based)."""
    with runcases.failing_writer() as register:
        yield register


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
