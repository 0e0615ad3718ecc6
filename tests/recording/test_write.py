"""meshtumble.recording (write): what is in the .rrd, read back with rerun.chunk.RrdReader."""

from __future__ import annotations

import os
import subprocess

import numpy as np
import pytest
from rerun.chunk import RrdReader
from rrdfiles import blueprint_view_classes, expand_steps, read_column, read_static, uniform_spin

from meshtumble.errors import MeshtumbleError
from meshtumble.recording import durations_ns, write_combined_recording, write_recording
from meshtumble.replay import rerun_env, rerun_executable, validate_recording


@pytest.fixture
def spin():
    return uniform_spin()


@pytest.fixture
def recording(tmp_path, spin):
    return write_recording(tmp_path / "tumble.rrd", recording_id="test-run", name="box", **spin)


def test_mesh_is_static_with_its_counts(recording, spin):
    positions = read_static(recording, "/world/body/mesh", "Mesh3D:vertex_positions")
    triangles = read_static(recording, "/world/body/mesh", "Mesh3D:triangle_indices")
    normals = read_static(recording, "/world/body/mesh", "Mesh3D:vertex_normals")
    assert positions.shape == (8, 3) and normals.shape == (8, 3)
    assert triangles.shape == (12, 3)
    np.testing.assert_array_equal(triangles, spin["faces"])
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1, rtol=1e-6)


def test_quaternion_at_every_sample_scalar_last_float32(recording, spin):
    times, q_xyzw = read_column(recording, "/world/body", "Transform3D:quaternion")
    assert len(times) == len(spin["t"])
    np.testing.assert_array_equal(times, np.rint(spin["t"] * 1e9).astype(np.int64))
    assert q_xyzw.dtype == np.float64  # pylist of float32 values
    np.testing.assert_array_equal(q_xyzw.astype(np.float32), spin["q_part"][:, [1, 2, 3, 0]].astype(np.float32))


def test_omega_series_equals_input(recording, spin):
    times, omega = read_column(recording, "/world/body", "Scalars:scalars")
    np.testing.assert_array_equal(times, durations_ns(spin["t"]).astype(np.int64))
    np.testing.assert_array_equal(omega, spin["omega_part"].astype(np.float32))
    names = read_static(recording, "/world/body", "SeriesLines:names")
    assert list(names) == ["ω_x", "ω_y", "ω_z"]


@pytest.mark.parametrize(
    "entity, key",
    [("/plots/energy", "energy"), ("/plots/momentum", "angular_momentum_norm")],
)
def test_conserved_series_are_lossless_steps(recording, spin, entity, key):
    times, values = read_column(recording, entity, "Scalars:scalars")
    assert len(times) <= len(spin["t"])
    at = durations_ns(spin["t"]).astype(np.int64)
    np.testing.assert_array_equal(expand_steps(times, values, at), spin[key].astype(np.float32))


def test_errors_and_angular_momentum(recording, spin):
    _, errors = read_column(recording, "/plots/errors", "Scalars:scalars")
    expected = np.column_stack([spin["rel_energy_error"], spin["rel_momentum_error"]])
    np.testing.assert_array_equal(errors, expected.astype(np.float32))
    times, arrows = read_column(recording, "/world/angular_momentum", "Arrows3D:vectors")
    at = durations_ns(spin["t"]).astype(np.int64)
    shown = expand_steps(times, arrows, at)
    # drawn along L, scaled to the part's size (0.1 m box: arrow of 0.1-0.2 m)
    direction = spin["angular_momentum_inertial"] / np.linalg.norm(spin["angular_momentum_inertial"][0])
    length = np.linalg.norm(shown, axis=1)
    np.testing.assert_allclose(shown / length[:, None], direction, atol=1e-6)
    assert np.all((0.05 < length) & (length < 0.2))


def test_blueprint_has_3d_and_time_series_views(recording):
    classes = blueprint_view_classes(recording)
    assert "3D" in classes and "TimeSeries" in classes


def test_application_and_recording_ids(recording):
    (entry,) = RrdReader(recording).recordings()
    assert entry.application_id == "meshtumble"
    assert entry.recording_id == "test-run"


def test_rerun_verify_accepts_it(recording):
    result = subprocess.run(
        [rerun_executable(), "rrd", "verify", str(recording)],
        capture_output=True,
        text=True,
        env=rerun_env(),
        timeout=60,
    )
    output = result.stdout + result.stderr
    assert result.returncode == 0, output
    assert "1 file verified without error" in output  # exit 0 alone also means "0 files"
    validate_recording(recording)


def test_rerun_off_in_environment_still_writes_the_file(tmp_path, spin, monkeypatch):
    monkeypatch.setenv("RERUN", "off")
    path = write_recording(tmp_path / "off.rrd", recording_id="off", **spin)
    assert os.environ["RERUN"] == "off"  # restored
    times, _ = read_column(path, "/world/body", "Transform3D:quaternion")
    assert len(times) == len(spin["t"])
    assert blueprint_view_classes(path)


def test_never_overwrites_and_leaves_no_temporary_file(tmp_path, spin):
    path = tmp_path / "tumble.rrd"
    path.write_bytes(b"precious")
    with pytest.raises(MeshtumbleError, match="already exists"):
        write_recording(path, recording_id="x", **spin)
    assert path.read_bytes() == b"precious"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["tumble.rrd"]


def test_missing_folder_is_a_one_line_refusal(tmp_path, spin):
    with pytest.raises(MeshtumbleError, match="does not exist"):
        write_recording(tmp_path / "nope" / "tumble.rrd", recording_id="x", **spin)


def test_bad_shapes_are_refused_before_writing(tmp_path, spin):
    spin["omega_part"] = spin["omega_part"][:-1]
    with pytest.raises(ValueError, match="omega_part"):
        write_recording(tmp_path / "bad.rrd", recording_id="x", **spin)
    assert not list(tmp_path.iterdir())


def test_combined_recording_places_runs_side_by_side(tmp_path):
    runs = [dict(uniform_spin(n=200, seed=i), name=name) for i, name in
            enumerate(["min", "intermediate", "max"])]  # fmt: skip
    path = write_combined_recording(tmp_path / "all.rrd", runs, recording_id="combined")
    offsets = []
    for name, run in zip(["min", "intermediate", "max"], runs):
        times, q = read_column(path, f"/world/{name}/body", "Transform3D:quaternion")
        assert len(times) == 200
        np.testing.assert_array_equal(q, run["q_part"][:, [1, 2, 3, 0]].astype(np.float32))
        offsets.append(read_static(path, f"/world/{name}", "Transform3D:translation")[0])
        read_column(path, f"/plots/{name}/errors", "Scalars:scalars")
        assert list(read_static(path, f"/world/{name}/label", "Points3D:labels")) == [name]
    gaps = np.diff(np.array(offsets)[:, 0])
    assert np.all(gaps > 0.1)  # farther apart than the 0.1 m parts
    classes = blueprint_view_classes(path)
    # side by side each run shows ω and its relative errors (energy and |L| are read off those)
    assert classes.count("3D") == 1 and classes.count("TimeSeries") == 3 * 2
    validate_recording(path)


def test_simulate_run_folder_recording_matches_its_csv_files(tmp_path, capsys):
    """End to end: `meshtumble simulate` writes tumble.rrd whose attitude and ω rows are the
    quaternion.csv and omega.csv rows (as float32, scalar-last), with the part's mesh."""
    from meshtumble.cli import main
    from meshtumble.geometry import load_part

    assert main(["simulate", "t-handle", "--material", "titanium", "--duration", "3", "--out", str(tmp_path)]) == 0
    capsys.readouterr()
    (folder,) = tmp_path.iterdir()
    path = folder / "tumble.rrd"
    part = load_part("t-handle")
    assert read_static(path, "/world/body/mesh", "Mesh3D:vertex_positions").shape == part.vertices.shape
    assert read_static(path, "/world/body/mesh", "Mesh3D:triangle_indices").shape == part.faces.shape
    q_csv = np.loadtxt(folder / "quaternion.csv", delimiter=",", skiprows=1)
    omega_csv = np.loadtxt(folder / "omega.csv", delimiter=",", skiprows=1)
    times, q_xyzw = read_column(path, "/world/body", "Transform3D:quaternion")
    assert len(times) == len(q_csv) == 3001
    np.testing.assert_array_equal(times, durations_ns(q_csv[:, 0]).astype(np.int64))
    np.testing.assert_array_equal(q_xyzw.astype(np.float32), q_csv[:, [2, 3, 4, 1]].astype(np.float32))
    _, omega = read_column(path, "/world/body", "Scalars:scalars")
    np.testing.assert_array_equal(omega.astype(np.float32), omega_csv[:, 1:].astype(np.float32))
    assert {"3D", "TimeSeries"} <= set(blueprint_view_classes(path))
    verify = subprocess.run(
        [rerun_executable(), "rrd", "verify", str(path)], capture_output=True, text=True, env=rerun_env(), timeout=60
    )
    assert verify.returncode == 0 and "1 file verified without error" in verify.stdout + verify.stderr


def test_the_axes_colors_are_the_plots_and_the_moments_are_beyond_the_arrows(recording, spin):
    """ω_x, ω_y, ω_z red, green, blue as in the PNG plots (outputs.plots.AXIS_COLORS, packed RGBA);
    the principal axes' moments labelled past the arrows' tips (a label at an arrow's middle sat on
    the part), the min axis red, the intermediate green, the max blue."""
    from meshtumble.outputs.drawing import part_radius
    from meshtumble.outputs.plots import AXIS_COLORS

    packed = [int(AXIS_COLORS[a][1:] + "ff", 16) for a in "xyz"]
    assert list(read_static(recording, "/world/body", "SeriesLines:colors")) == packed
    arrows = read_static(recording, "/world/body/principal_axes", "Arrows3D:vectors")
    at = read_static(recording, "/world/body/principal_axes/labels", "Points3D:positions")
    radius = part_radius(spin["vertices"])
    np.testing.assert_allclose(np.linalg.norm(arrows, axis=1), 1.25 * radius, rtol=1e-6)
    np.testing.assert_allclose(np.linalg.norm(at, axis=1), 1.45 * radius, rtol=1e-6)
    labels = list(read_static(recording, "/world/body/principal_axes/labels", "Points3D:labels"))
    order = np.argsort(spin["principal_moments"])
    colors = list(read_static(recording, "/world/body/principal_axes/labels", "Points3D:colors"))
    assert [labels[k].split(":")[0] for k in order] == ["min", "intermediate", "max"]
    assert [colors[k] for k in order] == packed
