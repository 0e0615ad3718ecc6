"""One rule for every subcommand (issue 22 item 1): the material, the shared options, negative
numbers, ``--json`` argument errors, ``replay`` of any folder, ``export`` of a run folder (played
by MuJoCo), and the Python API's in-memory meshes."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from meshtumble.cli import main
from meshtumble.errors import MeshtumbleError

DATA = Path(__file__).resolve().parents[1] / "data"
CUBE = str(DATA / "readers" / "unit_cube.STL")


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize(
    "argv",
    [
        ["analyze", CUBE],
        ["simulate", CUBE, "--duration", "0.1"],
        ["tumble", CUBE, "--duration", "0.1"],
        ["export", CUBE, "--format", "mjcf"],
        ["sweep", CUBE, "--directions", "10", "--workers", "1"],
        ["batch", CUBE, "--out", "table.csv", "--workers", "1"],
    ],
)
def test_a_file_without_a_material_is_refused_by_every_command(capsys, tmp_path, monkeypatch, argv):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(capsys, *argv, *(["--out", tmp_path / "runs"] if argv[0] in ("simulate", "tumble") else []))
    assert code == 2 and out == ""
    assert (
        err
        == f"meshtumble: error: {CUBE}: no material: give --material NAME or --density VALUE" + err.split("VALUE", 1)[1]
    )
    assert err.count("\n") == 1 and list(tmp_path.iterdir()) == []  # nothing written


def test_a_built_in_shape_uses_its_own_material_and_says_so(capsys):
    code, out, _ = run(capsys, "analyze", "t-handle")
    assert code == 0 and "Material           Titanium  (4.51 g/cm³; the shape's default;" in out
    code, out, _ = run(capsys, "analyze", "explorer-1", "--json")
    found = json.loads(out)
    # NSSDCA's 13.97 kg for the exact cylinder; the 512-gon inscribed in it has 2.5e-5 less volume
    assert found["material"]["source"].startswith("the shape's default")
    assert math.isclose(found["mass_kg"], 13.97, rel_tol=1e-4)


def test_simulate_prints_the_material(capsys, tmp_path):
    code, out, _ = run(capsys, "simulate", "--duration", "0.1", "--out", tmp_path, "--no-record", "--no-gltf")
    assert code == 0 and "material        Titanium, 4510 kg/m³ (the shape's default;" in out


def test_negative_numbers_are_values(capsys):
    spaced = run(capsys, "analyze", "t-handle", "--about", "-1,0,0", "--json")
    joined = run(capsys, "analyze", "t-handle", "--about=-1,0,0", "--json")
    assert spaced[0] == joined[0] == 0 and json.loads(spaced[1]) == json.loads(joined[1])


def test_argument_errors_under_json_are_json_too(capsys):
    code, out, err = run(capsys, "analyze", "t-handle", "--json", "--units", "parsec")
    assert code == 2 and json.loads(out)["error"].startswith("argument --units: invalid choice")
    assert "(see meshtumble analyze --help)" in json.loads(out)["error"] and err.count("\n") == 1


def test_batch_takes_the_part_options_of_analyze():
    from meshtumble.cli import build_parser

    parser = build_parser()
    args = parser.parse_args(
        ["batch", "x.stl", "--out", "t.csv", "--units", "in", "--union", "--material-map", "*=steel", "--json"]
    )
    assert args.units == "in" and args.union and args.material_map == "*=steel" and args.json
    with pytest.raises(SystemExit):
        parser.parse_args(["batch", "x.stl", "--out", "t.csv", "--units", "parsec"])  # a choice, as everywhere


def test_replay_finds_the_one_recording_of_a_folder(tmp_path):
    from meshtumble.replay import resolve_target

    (tmp_path / "polhodes.rrd").write_bytes(b"x")
    assert resolve_target(tmp_path) == tmp_path / "polhodes.rrd"
    (tmp_path / "other.rrd").write_bytes(b"x")
    with pytest.raises(MeshtumbleError, match="holds 2 recordings"):
        resolve_target(tmp_path)


def test_an_empty_export_html_is_refused_for_what_it_is(capsys, tmp_path, monkeypatch):
    from meshtumble.cli import replay

    class Args:
        target = str(tmp_path)
        export_html = ""
        web = False

    (tmp_path / "a.rrd").write_bytes(b"")
    # the check of the recording is not what is tried
    monkeypatch.setattr(replay, "validate_recording", lambda path: path)
    with pytest.raises(MeshtumbleError, match="--export-html '': give the name of a new folder"):
        replay.run(Args())


def test_a_run_folder_exported_to_mujoco_plays_the_same_motion(capsys, tmp_path):
    """MuJoCo (an independent integrator, RK4 at the run's own timestep) started from the exported
    keyframe follows the run's omega.csv (the exact solution) through a flip, its centre of mass at rest."""
    mujoco = pytest.importorskip("mujoco")
    assert run(capsys, "simulate", "--duration", "5", "--out", tmp_path, "--no-record", "--no-gltf")[0] == 0
    (folder,) = tmp_path.glob("t-handle_intermediate_*")
    assert run(capsys, "export", folder, "--format", "mjcf", "--out", tmp_path)[0] == 0
    model = mujoco.MjModel.from_xml_path(str(tmp_path / "t-handle_mjcf" / "t-handle.xml"))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    reference = np.loadtxt(folder / "omega.csv", delimiter=",", skiprows=1)
    assert model.opt.timestep == 0.001
    centre = data.xipos[1].copy()
    omega = [data.qvel[3:6].copy()]
    drift = 0.0
    for _ in range(len(reference) - 1):
        mujoco.mj_step(model, data)
        omega.append(data.qvel[3:6].copy())
        drift = max(drift, float(np.abs(data.xipos[1] - centre).max()))
    assert np.abs(np.array(omega) - reference[:, 1:]).max() < 1e-9  # rad/s, of |ω| = 4
    assert np.ptp(reference[:, 1]) > 7  # ω_x went from +4 to −4: a flip was followed
    assert drift < 1e-9  # m


def test_export_of_a_folder_without_a_config_is_refused(capsys, tmp_path):
    code, _, err = run(capsys, "export", tmp_path, "--format", "mjcf", "--out", tmp_path)
    assert code == 2 and err.count("\n") == 1 and list(tmp_path.iterdir()) == []


def test_the_api_takes_a_trimesh_arrays_or_a_path():
    """Mass against the closed form ρ·a·b·c of a box (10 × 20 × 30 mm, steel 7850 kg/m³)."""
    import trimesh

    import meshtumble

    box = trimesh.creation.box((10.0, 20.0, 30.0))
    expected = 7850.0 * 6000e-9
    assert math.isclose(meshtumble.analyze(box, "steel", units="mm").properties.mass, expected, rel_tol=1e-12)
    pair = (box.vertices, box.faces)
    assert math.isclose(
        meshtumble.analyze(pair, density="7.85 g/cm^3", units="mm").properties.mass, expected, rel_tol=1e-12
    )
    in_m = meshtumble.analyze(pair, "steel", units="m").properties.mass
    assert math.isclose(in_m, expected * 1e9, rel_tol=1e-12)
    assert meshtumble.analyze("t-handle").material.name == "Titanium"
    with pytest.raises(MeshtumbleError, match="no material"):
        meshtumble.analyze(box)
    with pytest.raises(MeshtumbleError, match="indexes a vertex"):
        meshtumble.load_part((box.vertices, box.faces + 100), units="mm")
    with pytest.raises(MeshtumbleError, match="expected a path"):
        meshtumble.load_part(42)
    assert "give units=" in meshtumble.load_part(box).warnings[0]
