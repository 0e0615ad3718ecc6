"""``meshtumble tumble`` with no arguments: the article's study, and ``--video`` on simulate."""

import json

import imageio.v3 as iio
import pytest

from meshtumble.cli import main


def test_tumble_with_no_arguments_runs_the_article_study(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # default --out is outputs/ under the working folder
    code = main(["tumble"])
    out, err = capsys.readouterr()
    assert code == 0, err
    outputs = tmp_path / "outputs"
    folders = sorted(p.name for p in outputs.iterdir())
    runs = {axis: next(outputs.glob(f"t-handle_{axis}_*")) for axis in ("min", "max", "intermediate")}
    assert len(folders) == 4 and any(name.startswith("t-handle_study_") for name in folders)
    for axis, folder in runs.items():
        assert (folder / "tumble.rrd").stat().st_size > 0
        summary = json.loads((folder / "summary.json").read_text())
        assert summary["samples"] == 20001 and summary["duration_s"] == 20.0
        if axis == "intermediate":
            assert not summary["stable"] and summary["flips"] >= 5
            assert summary["flip_interval_s"] == pytest.approx(3.8424, abs=1e-3)
        else:
            assert summary["stable"] and summary["flips"] == 0 and summary["flip_interval_s"] is None
        assert f"meshtumble replay {folder.relative_to(tmp_path)}" in out
    assert "6 of 6 agree" in out  # the article's Inventor values


def test_simulate_video_has_the_expected_frames_and_size(capsys, tmp_path):
    code = main(
        [
            "simulate",
            "t-handle",
            "--material",
            "titanium",
            "--duration",
            "1",
            "--out",
            str(tmp_path),
            "--no-record",
            "--video",
        ]
    )
    assert code == 0, capsys.readouterr().err
    (folder,) = tmp_path.iterdir()
    frames = list(iio.imiter(folder / "tumble.mp4"))
    assert len(frames) == 25  # floor(1 s · 24 fps) + 1 frames at exact frame times
    assert frames[0].shape[:2] == (480, 640)


def test_tumble_of_a_cube_calls_no_axis_unstable(capsys, tmp_path):
    """A cube turned off the part axes: float32 corners leave its moments unequal by ~3e-8."""
    import numpy as np
    import trimesh
    from scipy.spatial.transform import Rotation

    cube = trimesh.creation.box(extents=(10, 10, 10))
    turn = np.eye(4)
    turn[:3, :3] = Rotation.from_euler("xyz", [17, 29, 41], degrees=True).as_matrix()
    cube.apply_transform(turn)
    cube.export(tmp_path / "cube.stl")
    code = main(
        [
            "tumble",
            str(tmp_path / "cube.stl"),
            "--material",
            "steel",
            "--duration",
            "2",
            "--no-record",
            "--out",
            str(tmp_path / "out"),
            "--json",
        ]
    )
    out, err = capsys.readouterr()
    assert code == 0, err
    data = json.loads(out)
    assert data["analysis"]["symmetry"] == "spherical"
    for summary in data["runs"].values():
        assert summary["symmetry"] == "spherical" and summary["stable"] and summary["flips"] == 0
        assert summary["flip_interval_s"] is None and summary["precession_rate_rad_s"] == 0.0
    code = main(
        [
            "tumble",
            str(tmp_path / "cube.stl"),
            "--material",
            "steel",
            "--duration",
            "2",
            "--no-record",
            "--out",
            str(tmp_path / "out2"),
        ]
    )
    out = capsys.readouterr().out
    assert code == 0 and "Symmetry         spherical" in out and "spherical part: every axis is principal" in out
    rows = [line.split() for line in out.splitlines() if line.split()[:1] in (["min"], ["max"], ["intermediate"])]
    # stable, no axis circled (a sphere), margin 0, 0 flips
    assert len(rows) == 3 and all(row[1:5] == ["yes", "—", "+0", "0"] for row in rows)


def test_tumble_of_the_t_handle_in_another_material_is_not_compared_with_titanium(capsys, tmp_path):
    """The shipped Inventor values are the titanium T-handle's: steel would 'disagree' (exit 1)."""
    code = main(["tumble", "--material", "steel", "--duration", "0.05", "--no-record", "--out", str(tmp_path)])
    out, err = capsys.readouterr()
    assert code == 0 and "Comparison with Inventor" not in out
    assert err.strip() == (
        "meshtumble: note: no comparison with Inventor (its values are for titanium, "
        "not Steel); --compare FILE gives yours"
    )
