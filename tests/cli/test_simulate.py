"""``meshtumble simulate`` through ``main(argv)``: the run folder, re-running its config, refusals."""

import csv
import json
import math
import tomllib

import numpy as np
import pytest
from runcases import SUMMARY_KEYS

from meshtumble.cli import main

ARTICLE = ["simulate", "t-handle", "--material", "titanium"]


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def only_folder(out_dir):
    (folder,) = [p for p in out_dir.iterdir()]
    return folder


def test_run_folder_holds_every_file_with_the_right_columns_and_rows(capsys, tmp_path):
    code, out, err = run(capsys, *ARTICLE, "--axis", "x", "--duration", "2", "--out", str(tmp_path), "--json")
    assert code == 0, err
    folder = only_folder(tmp_path)
    assert folder.name.startswith("t-handle_x_")
    names = {p.name for p in folder.iterdir()}
    assert names == {
        "config.toml",
        "omega.csv",
        "quaternion.csv",
        "omega.png",
        "quaternion.png",
        "part.png",
        "summary.json",
        "tumble.rrd",
        "tumble.glb",
    }
    with open(folder / "omega.csv") as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["t_s", "wx_rad_s", "wy_rad_s", "wz_rad_s"] and len(rows) == 2002
    with open(folder / "quaternion.csv") as f:
        q_rows = list(csv.reader(f))
    assert q_rows[0] == ["t_s", "qw", "qx", "qy", "qz"] and len(q_rows) == 2002
    q = np.array(q_rows[1:], dtype=float)
    np.testing.assert_allclose(np.linalg.norm(q[:, 1:], axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose(q[:, 0], np.arange(2001) * 1e-3, atol=1e-12)
    summary = json.loads(out, parse_constant=pytest.fail)
    assert summary.pop("run_folder") == str(folder.resolve())  # --json says where, absolutely
    assert summary == json.loads((folder / "summary.json").read_text())
    assert list(summary) == SUMMARY_KEYS
    assert summary["samples"] == 2001 and summary["dt_s"] == 0.001 and summary["nearest_axis"] == "intermediate"
    assert not summary["stable"] and summary["max_rel_energy_error"] < 1e-13
    assert not any(p.name.startswith(".") for p in tmp_path.iterdir())  # no temporary left


def test_config_reruns_the_same_simulation(capsys, tmp_path):
    first, second = tmp_path / "a", tmp_path / "b"
    assert (
        run(
            capsys,
            *ARTICLE,
            "--axis",
            "min",
            "--duration",
            "1",
            "--dt",
            "0.01",
            "--method",
            "rk4",
            "--out",
            str(first),
            "--no-record",
        )[0]
        == 0
    )
    config = only_folder(first) / "config.toml"
    settings = tomllib.loads(config.read_text())
    assert settings["simulation"]["method"] == "rk4" and settings["material"]["density_kg_m3"] == 4510.0
    assert "meshtumble_version" in settings and len(settings["mass_properties"]["principal_moments_kg_m2"]) == 3
    assert run(capsys, "simulate", "--config", str(config), "--out", str(second), "--no-record")[0] == 0
    a = np.loadtxt(only_folder(first) / "omega.csv", delimiter=",", skiprows=1)
    b = np.loadtxt(only_folder(second) / "omega.csv", delimiter=",", skiprows=1)
    np.testing.assert_array_equal(a, b)


def test_two_runs_in_the_same_second_get_distinct_folders(capsys, tmp_path):
    for _ in range(2):
        assert run(capsys, *ARTICLE, "--duration", "0.1", "--out", str(tmp_path), "--no-record")[0] == 0
    assert len(list(tmp_path.iterdir())) == 2


def test_omega_vector_and_jpg_plots(capsys, tmp_path):
    code, _, _ = run(
        capsys,
        *ARTICLE,
        "--omega",
        "0.1,4,0.1",
        "--duration",
        "0.5",
        "--out",
        str(tmp_path),
        "--no-record",
        "--plot-format",
        "jpg",
    )
    assert code == 0
    folder = only_folder(tmp_path)
    assert folder.name.startswith("t-handle_omega_") and (folder / "omega.jpg").exists()
    first = np.loadtxt(folder / "omega.csv", delimiter=",", skiprows=1, max_rows=1)
    np.testing.assert_allclose(first[1:], [0.1, 4.0, 0.1], atol=1e-14)


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--method", "leapfrog"], "--method"),
        (["--axis", "w"], "--axis"),
        (["--dt", "0"], "--dt"),
        (["--dt", "-1"], "--dt"),
        (["--duration", "0"], "--duration"),
        (["--dt", "2", "--duration", "1"], "longer than"),
        (["--duration", "1e12"], "samples"),
        (["--omega", "nan,1,2"], "--omega"),
        (["--omega", "1,2"], "--omega"),
        (["--spin", "inf"], "--spin"),
    ],
)
def test_bad_options_are_one_line_exit_2_and_leave_nothing(capsys, tmp_path, extra, message):
    code, out, err = run(capsys, *ARTICLE, "--out", str(tmp_path / "out"), *extra)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and message in err and "Traceback" not in err
    assert not (tmp_path / "out").exists()  # refused before anything, even the folder, is made


def test_unwritable_out_is_refused(capsys, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    code, _, err = run(capsys, *ARTICLE, "--out", str(blocker / "sub"))
    assert code == 2 and "cannot create" in err and len(err.strip().splitlines()) == 1


def test_failure_while_writing_is_one_line_and_leaves_no_run_folder(capsys, tmp_path, monkeypatch):
    import errno

    from meshtumble import writers

    def disk_full(path, *args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device", str(path))

    monkeypatch.setattr(writers, "plot_series", disk_full)
    code, out, err = run(capsys, *ARTICLE, "--duration", "0.1", "--out", str(tmp_path), "--no-record")
    assert code == 2 and out == "" and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1 and "omega.png: No space left on device" in err
    assert list(tmp_path.iterdir()) == []


def test_diverging_run_is_refused_before_anything_is_written(capsys, tmp_path):
    code, _, err = run(
        capsys, *ARTICLE, "--method", "euler", "--spin", "1e4", "--duration", "2", "--out", str(tmp_path / "out")
    )
    assert code == 2 and "diverged" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists()


def test_config_keeps_the_segments_and_command_line_overrides_it(capsys, tmp_path):
    first, second = tmp_path / "a", tmp_path / "b"
    assert (
        run(capsys, *ARTICLE, "--segments", "24", "--duration", "0.5", "--out", str(first), "--no-record", "--json")[0]
        == 0
    )
    config = only_folder(first) / "config.toml"
    assert tomllib.loads(config.read_text())["part"]["segments"] == 24
    code, out, err = run(
        capsys, "simulate", "--config", str(config), "--method", "rk4", "--out", str(second), "--no-record", "--json"
    )
    assert code == 0 and "warning" not in err
    rerun = json.loads(out)
    original = json.loads((only_folder(first) / "summary.json").read_text())
    assert rerun["method"] == "rk4" and rerun["samples"] == original["samples"]
    assert rerun["principal_moments_kg_m2"] == original["principal_moments_kg_m2"]  # 24 segments again


@pytest.mark.parametrize(
    "edit, message",
    [
        (("duration = 0.5", 'duration = "long"'), "duration"),
        (('source = "t-handle"', "source = 3"), "source"),
        (("density_kg_m3 = 4510.0", 'density_kg_m3 = "heavy"'), "density_kg_m3"),
        (("[simulation]", "[simulation]\nomega = [1, 2]"), "omega"),
    ],
)
def test_bad_config_is_refused_in_one_line_naming_it(capsys, tmp_path, edit, message):
    assert run(capsys, *ARTICLE, "--duration", "0.5", "--out", str(tmp_path / "a"), "--no-record")[0] == 0
    config = only_folder(tmp_path / "a") / "config.toml"
    text = config.read_text()
    assert edit[0] in text
    config.write_text(text.replace(edit[0], edit[1]))
    code, out, err = run(capsys, "simulate", "--config", str(config), "--out", str(tmp_path / "b"))
    assert code == 2 and out == "" and str(config) in err and message in err
    assert len(err.strip().splitlines()) == 1 and not (tmp_path / "b").exists()


def test_config_of_a_changed_part_warns(capsys, tmp_path):
    assert run(capsys, *ARTICLE, "--duration", "0.5", "--out", str(tmp_path / "a"), "--no-record")[0] == 0
    config = only_folder(tmp_path / "a") / "config.toml"
    code, _, err = run(
        capsys, "simulate", "--config", str(config), "--segments", "16", "--out", str(tmp_path / "b"), "--no-record"
    )
    assert code == 0 and "principal moments differ" in err


def test_splitting_conserves_and_euler_drifts_as_the_article(capsys, tmp_path):
    code, out, _ = run(
        capsys,
        *ARTICLE,
        "--axis",
        "x",
        "--duration",
        "20",
        "--method",
        "euler",
        "--out",
        str(tmp_path / "e"),
        "--no-record",
        "--json",
    )
    euler = json.loads(out)
    code2, out2, _ = run(
        capsys,
        *ARTICLE,
        "--axis",
        "x",
        "--duration",
        "20",
        "--method",
        "splitting",
        "--out",
        str(tmp_path / "s"),
        "--no-record",
        "--json",
    )
    splitting = json.loads(out2)
    assert code == code2 == 0
    assert euler["max_rel_energy_error"] > 1e-3  # forward Euler gains energy: the article's flaw
    assert splitting["max_rel_energy_error"] < 1e-6
    assert math.isclose(euler["energy_J"], splitting["energy_J"], rel_tol=1e-12)


def torus_stl(path):
    """A torus turned off the part axes: float32 corners leave I1, I2 unequal by ~5e-9."""
    import trimesh
    from scipy.spatial.transform import Rotation

    torus = trimesh.creation.torus(major_radius=20, minor_radius=5, major_sections=128, minor_sections=64)
    turn = np.eye(4)
    turn[:3, :3] = Rotation.from_euler("xyz", [17, 29, 41], degrees=True).as_matrix()
    torus.apply_transform(turn)
    torus.export(path)
    return str(path)


def test_a_torus_precesses_instead_of_flipping(capsys, tmp_path):
    """Before: "unstable, flips every 33.35 s" (its 1e-8 noise read as I1 < I2 < I3)."""
    part = torus_stl(tmp_path / "torus.stl")
    code, out, err = run(
        capsys,
        "simulate",
        part,
        "--material",
        "steel",
        "--duration",
        "100",
        "--dt",
        "0.01",
        "--out",
        str(tmp_path / "a"),
        "--no-record",
        "--json",
    )
    assert code == 0, err
    summary = json.loads(out)
    assert summary["symmetry"] == "axisymmetric" and summary["stable"]
    assert summary["flips"] == 0 and summary["flip_interval_s"] is None
    # docs/stability.md §4: Ω = (I3 − I1)/I1 · ω3, the moments from the torus's own analysis
    moments = np.array(summary["principal_moments_kg_m2"])
    omega3 = (
        np.array(summary["omega0_rad_s"])
        @ np.array(
            tomllib.loads((only_folder(tmp_path / "a") / "config.toml").read_text())["mass_properties"][
                "principal_axes"
            ]
        ).T
    )[2]
    assert omega3 == pytest.approx(0.1, rel=1e-12)  # the --perturb about the symmetry (max) axis
    assert summary["precession_rate_rad_s"] == pytest.approx((moments[2] - moments[0]) / moments[0] * 0.1, rel=1e-12)
    assert moments[0] == moments[1]  # symmetrised within the tolerance before simulating
    code, out, _ = run(
        capsys, "simulate", part, "--material", "steel", "--duration", "1", "--out", str(tmp_path / "b"), "--no-record"
    )
    assert code == 0 and "unstable" not in out and "free precession" in out and "arbitrary" in out
    # --symmetry-tol 0 asks for exact equality: the noise then reads as an intermediate axis again
    code, out, _ = run(
        capsys,
        "simulate",
        part,
        "--material",
        "steel",
        "--duration",
        "100",
        "--dt",
        "0.01",
        "--out",
        str(tmp_path / "c"),
        "--no-record",
        "--json",
        "--symmetry-tol",
        "0",
    )
    strict = json.loads(out)
    assert not strict["stable"] and strict["flip_interval_s"] == pytest.approx(
        math.pi / summary["precession_rate_rad_s"], rel=1e-3
    )


def test_config_keeps_the_symmetry_tolerance(capsys, tmp_path):
    part = torus_stl(tmp_path / "torus.stl")
    assert (
        run(
            capsys,
            "simulate",
            part,
            "--material",
            "steel",
            "--duration",
            "0.5",
            "--symmetry-tol",
            "0",
            "--out",
            str(tmp_path / "a"),
            "--no-record",
        )[0]
        == 0
    )
    config = only_folder(tmp_path / "a") / "config.toml"
    recorded = tomllib.loads(config.read_text())["mass_properties"]
    assert recorded["symmetry"] == "asymmetric" and recorded["symmetry_tolerance"] == 0.0
    code, out, _ = run(
        capsys, "simulate", "--config", str(config), "--out", str(tmp_path / "b"), "--no-record", "--json"
    )
    assert code == 0 and json.loads(out)["symmetry"] == "asymmetric"
