"""The command line on robot descriptions: analyze --json's shape, simulate --link, the refusals."""

from __future__ import annotations

import json

import numpy as np
import pytest
from robotfiles import box_stl, mjcf_model

from meshtumble.cli import main

URDF = """<robot name="two">
  <link name="a">
    <inertial><origin xyz="0 0 0.1"/><mass value="2"/>
    <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/></inertial>
    <visual><origin xyz="0 0 0.1"/><geometry><mesh filename="box.stl" scale="0.001 0.001 0.001"/></geometry></visual>
    <collision><geometry><sphere radius="0.1"/></geometry></collision>
  </link>
  <link name="b"><visual><geometry><capsule radius="0.05" length="0.2"/></geometry></visual></link>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 0.3"/></joint>
</robot>"""


@pytest.fixture
def robot(tmp_path):
    box_stl(tmp_path / "box.stl", (0.25, 0.125, 0.5), scale=0.001)
    path = tmp_path / "two.urdf"
    path.write_text(URDF)
    return path


def run_json(capsys, args) -> dict:
    assert main(args) == 0
    return json.loads(capsys.readouterr().out)


def test_analyze_json_links(robot, capsys):
    out = run_json(capsys, ["analyze", str(robot), "--json"])
    assert out["units_source"] == "description" and out["format"] == "urdf"
    a, b = out["links"]
    for key in (
        "name",
        "geometry",
        "method",
        "declared",
        "computed",
        "mass_rel_error",
        "com_error_m",
        "inertia_rel_error",
    ):
        assert key in a
    for key in ("mass_kg", "com_m", "inertia_kg_m2"):
        assert key in a["declared"] and key in a["computed"]
    assert (
        a["geometry"] == "visual"
        and a["built_from"] == "mesh"
        and a["method"] == "exact"
        and a["computed"]["mass_kg"] == 2.0
    )
    assert b["computed"] is None and "no declared mass" in b["reason"]
    assert b["mass_rel_error"] is None and b["com_error_m"] is None and b["inertia_rel_error"] is None
    collision = run_json(capsys, ["analyze", str(robot), "--json", "--geometry", "collision"])
    sphere = collision["links"][0]
    assert sphere["built_from"] == "sphere" and sphere["method"] == "exact"
    np.testing.assert_allclose(np.diag(sphere["computed"]["inertia_kg_m2"]), 0.4 * 2.0 * 0.01, rtol=1e-12)


def test_material_map_by_link(robot, capsys):
    out = run_json(capsys, ["analyze", str(robot), "--json", "--material-map", "b=steel", "--density", "1 g/cm^3"])
    a, b = out["links"]
    capsule = np.pi * 0.05**2 * 0.2 + 4 / 3 * np.pi * 0.05**3
    assert b["computed"]["mass_kg"] == pytest.approx(7850 * capsule, rel=1e-12)
    assert a["computed"]["mass_kg"] == pytest.approx(1000 * 0.25 * 0.125 * 0.5, rel=1e-12)
    assert a["mass_rel_error"] == pytest.approx(a["computed"]["mass_kg"] / 2.0 - 1, rel=1e-12)


def test_simulate_link(robot, tmp_path, capsys):
    out = run_json(
        capsys,
        [
            "simulate",
            str(robot),
            "--link",
            "a",
            "--duration",
            "0.05",
            "--no-record",
            "--no-gltf",
            "--out",
            str(tmp_path / "runs"),
            "--json",
        ],
    )
    analysis = run_json(capsys, ["analyze", str(robot), "--json"])["links"][0]["computed"]
    expected = np.linalg.eigvalsh(np.array(analysis["inertia_kg_m2"]))
    np.testing.assert_allclose(sorted(out["principal_moments_kg_m2"]), expected, rtol=1e-12)


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        ([], "give --link NAME"),
        (["--link", "zz"], "no link named 'zz'"),
        (["--link", "b"], "link 'b': cannot be tumbled: no declared mass"),
        (["--units", "mm", "--link", "a"], "--units does not apply to a robot description"),
    ],
)
def test_simulate_refusals(robot, tmp_path, capsys, extra, message):
    assert main(["simulate", str(robot), "--out", str(tmp_path / "runs"), *extra]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
    assert not (tmp_path / "runs").exists() or not any((tmp_path / "runs").iterdir())


def test_mjcf_analyze_text(tmp_path, capsys):
    path = mjcf_model(tmp_path)
    assert main(["analyze", str(path)]) == 0
    out = capsys.readouterr().out
    assert "MJCF" in out and "meshes" in out and "Total computed" in out
