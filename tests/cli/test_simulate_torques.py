"""``meshtumble simulate`` with --torque, --orbit-altitude and --damper: the run folder, its config
re-run exactly, the recording's torque arrow and damper series, the refusals."""

from __future__ import annotations

import json
import tomllib

import numpy as np
import pytest
from rrdfiles import read_column, read_static

from meshtumble.cli import main

ARTICLE = ["simulate", "t-handle", "--material", "titanium"]
DAMPED = [*ARTICLE, "--axis", "min", "--damper", "2e-6,2e-6", "--duration", "200", "--dt", "0.01"]


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def folders(path):
    return sorted(p for p in path.iterdir() if p.is_dir())


def test_a_damped_run_writes_its_plots_records_the_damper_and_re_runs_exactly(capsys, tmp_path):
    code, out, err = run(capsys, *DAMPED, "--out", str(tmp_path / "a"), "--json")
    assert code == 0, err
    assert "note: --method dop853: the exact solution is torque-free only" in err
    (folder,) = folders(tmp_path / "a")
    summary = json.loads(out)
    assert summary["method"] == "dop853" and summary["final_axis"] == "max"
    assert summary["final_axis_rate_fraction"] > 0.99 and summary["max_rel_momentum_balance_error"] < 1e-9
    assert {"energy.png", "damper.png", "tumble.rrd", "config.toml"} <= {p.name for p in folder.iterdir()}
    config = tomllib.loads((folder / "config.toml").read_text())["simulation"]
    assert (config["damper_inertia_kg_m2"], config["damper_damping_N_m_s"], config["method"]) == (2e-6, 2e-6, "dop853")
    # the recording: σ as a series (every sample where it changes, from 0), the energies, no torque arrow
    times, sigma = read_column(folder / "tumble.rrd", "/plots/damper", "Scalars:scalars")
    assert sigma.shape[1] == 3 and times[0] == 0 and np.all(sigma[0] == 0) and np.abs(sigma).max() > 0.1
    _, energies = read_column(folder / "tumble.rrd", "/plots/energy", "Scalars:scalars")
    assert energies.shape[1] == 2 and energies[-1, 1] > 0.5 * energies[0, 0]  # kinetic, dissipated
    # the polhode (ω's direction) goes from the min axis (part z) to the max axis (part y)
    polhode = read_static(folder / "tumble.rrd", "/world/body/polhode", "LineStrips3D:strips")[0]
    assert abs(polhode[0][2]) > 0.99 * np.linalg.norm(polhode[0]) and abs(polhode[-1][1]) > 0.99 * np.linalg.norm(
        polhode[-1]
    )

    code, out, err = run(
        capsys, "simulate", "--config", str(folder / "config.toml"), "--out", str(tmp_path / "b"), "--json"
    )
    assert code == 0, err and "note: --method" not in err  # the config names its method
    (again,) = folders(tmp_path / "b")
    rerun = json.loads(out)
    assert {k: v for k, v in rerun.items() if k not in ("wall_s", "run_folder")} == {
        k: v for k, v in summary.items() if k not in ("wall_s", "run_folder")
    }
    assert (again / "omega.csv").read_bytes() == (folder / "omega.csv").read_bytes()


def test_every_torque_model_at_once_is_recorded_and_re_run(capsys, tmp_path):
    argv = [*ARTICLE, "--method", "rk4", "--duration", "2", "--torque", "body:1e-6,0,0", "--torque", "body:0,2e-6,0"]
    argv += ["--torque", "inertial:0,0,3e-6", "--orbit-altitude", "500", "--damper", "1e-6,1e-6", "--no-record"]
    code, out, err = run(capsys, *argv, "--out", str(tmp_path / "a"), "--json")
    assert code == 0, err
    summary = json.loads(out)
    assert summary["models"] == ["body-torque", "inertial-torque", "gravity-gradient", "damper"]
    torques = summary["torques"]
    assert torques["body_N_m"] == [1e-6, 2e-6, 0.0]  # summed per frame
    assert torques["orbit_altitude_m"] == 500e3 and torques["orbit_period_s"] == pytest.approx(5676.98, abs=0.01)
    assert summary["max_rel_energy_balance_error"] < 1e-10 and summary["max_rel_momentum_balance_error"] < 1e-10
    (folder,) = folders(tmp_path / "a")
    config = tomllib.loads((folder / "config.toml").read_text())["simulation"]
    assert config["torque_body_N_m"] == [1e-6, 2e-6, 0.0] and config["torque_inertial_N_m"] == [0.0, 0.0, 3e-6]
    assert config["orbit_altitude_m"] == 500e3
    code, out, err = run(
        capsys, "simulate", "--config", str(folder / "config.toml"), "--out", str(tmp_path / "b"), "--json"
    )
    assert code == 0, err
    assert json.loads(out)["max_rel_energy_balance_error"] == summary["max_rel_energy_balance_error"]
    (again,) = folders(tmp_path / "b")
    assert (again / "omega.csv").read_bytes() == (folder / "omega.csv").read_bytes()


def test_a_torqued_run_records_its_torque_as_an_arrow(capsys, tmp_path):
    code, _, err = run(
        capsys, *ARTICLE, "--method", "rk4", "--duration", "1", "--torque", "inertial:0,0,1e-6", "--out", str(tmp_path)
    )
    assert code == 0, err
    (folder,) = folders(tmp_path)
    _, arrows = read_column(folder / "tumble.rrd", "/world/torque", "Arrows3D:vectors")
    # constant in the inertial frame (to the round-off of R(q) Rᵀ(q) τ), along +z, drawn at 1.2 part radii
    assert arrows[0][2] > 0 and np.abs(arrows - arrows[0]).max() < 1e-6 * arrows[0][2]


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (
            ["--method", "exact", "--damper", "1e-6,1e-6"],
            "--method exact: integrates torque-free equations only, not damper; use --method rk4 or dop853 or euler",
        ),
        (["--method", "splitting", "--damper", "1e-6,1e-6"], "not damper; use --method rk4 or dop853 or euler"),
        (
            ["--torque", "sideways:1,2,3"],
            "--torque 'sideways:1,2,3': expected FRAME:TX,TY,TZ with FRAME one of body, inertial (N·m)",
        ),
        (["--torque", "body:1,2"], "expected three finite numbers TX,TY,TZ"),
        (["--damper", "1e-6,-1"], "--damper C -1 N·m·s: must be in (0, 1e+12] N·m·s"),
        (["--damper", "1e-6"], "--damper '1e-6': expected J,C: two positive numbers (kg·m², N·m·s)"),
        (["--damper", "nan,1"], "--damper J nan: must be finite"),
        # issue 19: a stiff damper ran past 60 s for 1 s of motion; refused before work, with the bound
        (
            ["--damper", "1e-12,1e12", "--method", "dop853"],
            "stiff, its motion relative to the part decays at C(1/J + 1/I_min) = 1e+24 1/s",
        ),
        (
            ["--damper", "1e-300,1", "--method", "dop853"],
            "rate × duration = 2e+301, more than the 2e+05 its work may take",
        ),
        (["--damper", "1e12,1e12", "--method", "rk4"], "--method rk4 is unstable above a step of 2.785/rate"),
        (["--orbit-altitude", "-5"], "--orbit-altitude -5 km: must be in (0, 1e+06] km"),
        (["--torque", "body:1e13,0,0"], "--torque body component 1e+13 N·m: must be in [-1e+12, 1e+12] N·m"),
    ],
)
def test_bad_torque_options_are_refused_in_one_line(capsys, tmp_path, argv, message):
    code, out, err = run(capsys, *ARTICLE, *argv, "--out", str(tmp_path))
    assert code == 2 and out == "" and message in err and len(err.strip().splitlines()) == 1, err
    assert not list(tmp_path.iterdir())


def test_a_torque_free_config_re_run_with_a_damper_gets_dop853(capsys, tmp_path):
    code, _, err = run(capsys, *ARTICLE, "--duration", "0.5", "--no-record", "--out", str(tmp_path / "a"))
    assert code == 0, err
    (folder,) = folders(tmp_path / "a")
    code, out, err = run(
        capsys,
        "simulate",
        "--config",
        str(folder / "config.toml"),
        "--damper",
        "1e-6,1e-6",
        "--no-record",
        "--out",
        str(tmp_path / "b"),
        "--json",
    )
    assert code == 0, err and "--method dop853" in err
    assert json.loads(out)["method"] == "dop853"


def test_the_torqued_plots_writers_apply_to_torqued_runs_only(capsys, tmp_path):
    from meshtumble.geometry import load_part
    from meshtumble.massprops import analyze
    from meshtumble.materials import find_material
    from meshtumble.options import RunOptions
    from meshtumble.record import RunRecord
    from meshtumble.requests import OutputSpec
    from meshtumble.runs import simulate_part
    from meshtumble.writers import selected_writers

    code, _, err = run(
        capsys,
        *ARTICLE,
        "--method",
        "rk4",
        "--duration",
        "0.2",
        "--torque",
        "body:1e-7,0,0",
        "--no-record",
        "--out",
        str(tmp_path),
    )
    assert code == 0, err
    (folder,) = folders(tmp_path)
    assert "energy.png" in {p.name for p in folder.iterdir()} and "damper.png" not in {p.name for p in folder.iterdir()}
    # a torque-free run's writers and files stay what they were (Writer.applies)
    analysis = analyze(load_part("t-handle"), find_material("titanium"))
    options = RunOptions(axis="intermediate", duration=0.05).check()
    free = RunRecord.from_run(analysis, options, simulate_part(analysis, options))
    names = [writer.name for writer in selected_writers(OutputSpec(), free)]
    assert "energy" not in names and "damper" not in names and "summary" in names
