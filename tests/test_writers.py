"""meshtumble.writers: the registry of run outputs, each writing its files from the same run record."""

from __future__ import annotations

import numpy as np
import pytest

from meshtumble import writers
from meshtumble.errors import MeshtumbleError
from meshtumble.record import RunRecord
from meshtumble.requests import OutputSpec
from meshtumble.writers import WRITERS, Writer, publish_run, selected_writers

BUILT_IN = ["config", "omega", "quaternion", "plots", "part", "recording", "video", "gltf", "summary"]


@pytest.fixture(scope="module")
def record():
    from meshtumble.geometry import load_part
    from meshtumble.massprops import analyze
    from meshtumble.materials import find_material
    from meshtumble.options import RunOptions
    from meshtumble.runs import simulate_part

    analysis = analyze(load_part("t-handle"), find_material("titanium"))
    options = RunOptions(axis="intermediate", duration=0.05).check()
    return RunRecord.from_run(analysis, options, simulate_part(analysis, options))


@pytest.fixture
def extra_writer():
    """Register a writer for the test and remove it afterwards."""
    names = []

    def register(name, write, files, **kwargs):
        entry = WRITERS.register(name, Writer(name, tuple(files), write, **kwargs))
        names.append(name)
        return entry

    yield register
    for name in names:
        WRITERS.unregister(name)


def run_files(folder):
    return sorted(p.name for p in folder.iterdir())


def test_the_built_in_writers_and_their_files():
    assert list(WRITERS)[: len(BUILT_IN)] == BUILT_IN
    assert WRITERS["recording"].files == (writers.RECORDING_FILE,) == ("tumble.rrd",)
    assert WRITERS["video"].files == (writers.VIDEO_FILE,) == ("tumble.mp4",)
    assert WRITERS["plots"].file_names("jpg") == ["omega.jpg", "quaternion.jpg"]
    assert [w.name for w in WRITERS.values() if not w.default] == ["video"]


@pytest.mark.parametrize(
    "output, names",
    [
        (OutputSpec(), ["config", "omega", "quaternion", "plots", "part", "recording", "gltf", "summary"]),
        (
            OutputSpec(record=False),
            ["config", "omega", "quaternion", "plots", "part", "gltf", "summary"],
        ),  # --no-record
        (
            OutputSpec(video=True),
            ["config", "omega", "quaternion", "plots", "part", "recording", "video", "gltf", "summary"],
        ),
        (
            OutputSpec(record=False, video=True),
            ["config", "omega", "quaternion", "plots", "part", "video", "gltf", "summary"],
        ),
    ],
)
def test_no_record_and_video_select_from_the_registry(output, names):
    assert [w.name for w in selected_writers(output)] == names


def test_every_built_in_writer_writes_its_files(tmp_path, record):
    output = OutputSpec(folder=str(tmp_path), record=True, video=True, plot_format="jpg")
    path, summary = publish_run(record, output, wall=0.5)
    expected = sorted(name for w in selected_writers(output) for name in w.file_names("jpg"))
    assert run_files(path) == expected == sorted(
        ["config.toml", "omega.csv", "quaternion.csv", "omega.jpg", "quaternion.jpg", "part.jpg", "summary.json",
         "tumble.rrd", "tumble.mp4", "tumble.glb"]
    )  # fmt: skip
    assert all((path / name).stat().st_size > 0 for name in expected)
    assert summary["wall_s"] == 0.5 and path.parent == tmp_path
    np.testing.assert_array_equal(np.loadtxt(path / "quaternion.csv", delimiter=",", skiprows=1)[:, 1:], record.q_part)


def test_a_registered_writer_runs_with_the_same_record(tmp_path, record, extra_writer):
    seen = []

    def write_notes(run_record, output):
        seen.append((run_record, output.name, output.summary))
        (output.folder / "notes.txt").write_text(f"{len(run_record.t)} samples\n")

    entry = extra_writer("notes", write_notes, ["notes.txt"], description="a test's notes")
    assert WRITERS["notes"] is entry and list(WRITERS)[-1] == "notes"
    path, summary = publish_run(record, OutputSpec(folder=str(tmp_path), record=False), wall=0.0)
    assert (path / "notes.txt").read_text() == f"{len(record.t)} samples\n"
    (got, name, got_summary), = seen  # fmt: skip
    assert got is record and name == path.name and got_summary == summary


def test_a_writer_off_by_default_runs_only_when_its_option_asks(tmp_path, record, extra_writer):
    extra_writer("mp4-copy", lambda r, o: (o.folder / "copy.txt").write_text("x"), ["copy.txt"], option="video")
    assert "mp4-copy" not in [w.name for w in selected_writers(OutputSpec())]
    assert "mp4-copy" in [w.name for w in selected_writers(OutputSpec(video=True))]


def test_a_name_is_registered_once(extra_writer):
    with pytest.raises(ValueError, match="registered already"):
        WRITERS.register("omega", Writer("omega", ("omega.csv",), lambda r, o: None))
    with pytest.raises(ValueError, match="no file names"):
        extra_writer("nothing", lambda r, o: None, [])


def test_a_failing_writer_leaves_no_run_folder(tmp_path, record, extra_writer):
    def full_disk(run_record, output):
        (output.folder / "half.bin").write_bytes(b"x")
        raise MeshtumbleError("half.bin: No space left on device; nothing was kept")

    extra_writer("half", full_disk, ["half.bin"])
    with pytest.raises(MeshtumbleError, match=r"half\.bin"):
        publish_run(record, OutputSpec(folder=str(tmp_path / "out"), record=False), wall=0.0)
    assert not (tmp_path / "out").exists()


def test_the_gltf_is_on_by_default_and_switched_by_an_output_field():
    """``gltf`` runs unless the output spec has ``gltf`` false (``--no-gltf``); a spec without the
    field (an older caller's) gets the writer's default, on."""
    import dataclasses
    from types import SimpleNamespace

    assert WRITERS["gltf"].files == (writers.GLTF_FILE,) == ("tumble.glb",) and WRITERS["gltf"].option == "gltf"
    assert OutputSpec().gltf and "gltf" in [w.name for w in selected_writers(OutputSpec())]
    assert "gltf" not in [w.name for w in selected_writers(dataclasses.replace(OutputSpec(), gltf=False))]
    older = {k: v for k, v in vars(OutputSpec()).items() if k != "gltf"}
    assert "gltf" in [w.name for w in selected_writers(SimpleNamespace(**older))]
