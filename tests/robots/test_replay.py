"""``simulate --config`` of a link's run: the ``[robot]`` table records the link and how the
description was read (geometry, package paths, material, union), and the re-run reads it again:
the same mass properties and the same motion, bit for bit; a changed description or mesh is
said; a config edited into nonsense is refused in one line naming the file."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from robotfiles import box_stl

from meshtumble.cli import main
from meshtumble.tomlfile import read_toml

URDF = """<robot name="two">
  <link name="a">
    <inertial><origin xyz="0 0 0.1"/><mass value="2"/>
    <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/></inertial>
    <visual><origin xyz="0 0 0.1"/><geometry><mesh filename="package://parts/box.stl"/></geometry></visual>
    <visual><origin xyz="0.1 0 0.1"/><geometry><mesh filename="package://parts/box.stl"/></geometry></visual>
    <collision><geometry><sphere radius="0.1"/></geometry></collision>
  </link>
</robot>"""

RUN = ["--duration", "0.05", "--no-gltf", "--no-record", "--json"]


@pytest.fixture
def robot(tmp_path):
    parts = tmp_path / "parts"
    parts.mkdir()
    box_stl(parts / "box.stl", (0.25, 0.125, 0.5))
    path = tmp_path / "two.urdf"
    path.write_text(URDF)
    return path


def run(capsys, args) -> dict:
    code = main(args)
    out, err = capsys.readouterr()
    assert code == 0, err
    return json.loads(out)


@pytest.mark.parametrize(
    "reading",
    [[], ["--union"], ["--geometry", "collision", "--material", "steel"], ["--density", "1234 kg/m^3"]],
    ids=["declared", "union", "collision-steel", "density"],
)
def test_a_link_run_replays_from_its_config(robot, tmp_path, capsys, reading):
    packages = ["--package-path", f"parts={tmp_path / 'parts'}"]
    first = run(capsys, ["simulate", str(robot), "--link", "a", *packages, *reading, "--out", str(tmp_path), *RUN])
    folder = Path(first["run_folder"])
    config = read_toml(folder / "config.toml")
    assert config["robot"]["link"] == "a" and config["robot"]["package_paths"] == [f"parts={tmp_path / 'parts'}"]
    assert config["part"]["source"] == str(robot.resolve())
    again = run(capsys, ["simulate", "--config", str(folder / "config.toml"), "--out", str(tmp_path), *RUN])
    for key in ("principal_moments_kg_m2", "omega0_rad_s", "energy_J", "angular_momentum_kg_m2_s", "samples"):
        assert again[key] == first[key], key
    replayed = read_toml(Path(again["run_folder"]) / "config.toml")
    assert replayed["mass_properties"] == config["mass_properties"] and replayed["robot"] == config["robot"]
    np.testing.assert_array_equal(
        np.loadtxt(folder / "omega.csv", delimiter=",", skiprows=1),
        np.loadtxt(Path(again["run_folder"]) / "omega.csv", delimiter=",", skiprows=1),
    )
    if "--union" in reading:
        assert config["part"]["union"] is True  # the two overlapping boxes united, and again
    if "--material" in reading:
        assert config["robot"]["material"] == "Steel" and config["robot"]["geometry"] == "collision"


def test_replay_overrides_and_changes(robot, tmp_path, capsys):
    packages = ["--package-path", f"parts={tmp_path / 'parts'}"]
    first = run(capsys, ["simulate", str(robot), "--link", "a", *packages, "--out", str(tmp_path), *RUN])
    config = Path(first["run_folder"]) / "config.toml"
    longer = run(capsys, ["simulate", "--config", str(config), "--out", str(tmp_path), *RUN[2:], "--duration", "0.1"])
    assert longer["principal_moments_kg_m2"] == first["principal_moments_kg_m2"] and longer["duration_s"] == 0.1
    box_stl(tmp_path / "parts" / "box.stl", (0.25, 0.125, 0.75))  # a mesh changed: the moments say it
    assert main(["simulate", "--config", str(config), "--out", str(tmp_path), *RUN]) == 0
    assert "principal moments differ from the recorded ones" in capsys.readouterr().err
    robot.write_text(URDF.replace('value="2"', 'value="3"'))  # the description changed: refused
    assert main(["simulate", "--config", str(config), "--out", str(tmp_path), *RUN]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"the part {robot.resolve()} changed since the run" in err


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        ('link = "a"', "no link named 'zz'"),
        ("geometry", "geometry = 'sideways': expected visual or collision"),
        ("material", "material and material_density_kg_m3 go together"),
        ("density", "--density -1"),
        ("unknown", "[robot]"),
    ],
    ids=["unknown-link", "geometry", "material-alone", "density", "unknown-key"],
)
def test_edited_robot_tables_are_refused(robot, tmp_path, capsys, edit, message):
    packages = ["--package-path", f"parts={tmp_path / 'parts'}"]
    first = run(capsys, ["simulate", str(robot), "--link", "a", *packages, "--out", str(tmp_path), *RUN])
    config = Path(first["run_folder"]) / "config.toml"
    text = config.read_text()
    replacement = {
        'link = "a"': 'link = "zz"',
        "geometry": 'link = "a"\ngeometry = "sideways"',
        "material": 'link = "a"\nmaterial = "Steel"',
        "density": 'link = "a"\nmaterial = "Steel"\nmaterial_density_kg_m3 = -1',
        "unknown": 'link = "a"\nlinks = 3',
    }[edit]
    config.write_text(text.replace('link = "a"', replacement))
    assert main(["simulate", "--config", str(config), "--out", str(tmp_path / "again"), *RUN]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err
    assert not (tmp_path / "again").exists()
