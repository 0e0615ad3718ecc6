"""``export`` of a robot description: the corrected file compiled by MuJoCo (the independent
reader), its bodies' mass, COM and tensor equal to meshtumble's computed ones to 1e-9; meshes
referenced or copied; never overwriting; everything else kept (the other format: test_convert.py)."""

from __future__ import annotations

import numpy as np
import pytest
from robotfiles import box_inertia, box_stl, mjcf_model, mujoco_body

from meshtumble.cli import main
from meshtumble.robots import audit_description, load_robot
from meshtumble.robots.audit import MassRule
from meshtumble.robots.export import export_description

mujoco = pytest.importorskip("mujoco")

SIZE = (0.25, 0.125, 0.5)

URDF = """<robot name="arm">
  <mujoco><compiler discardvisual="false" fusestatic="false" balanceinertia="false"/></mujoco>
  <link name="base">
    <inertial><mass value="2"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual><origin xyz="0.1 0 0.2" rpy="0.3 0.2 0.1"/><geometry>
    <mesh filename="package://parts/box.stl" scale="0.001 0.001 0.001"/></geometry></visual>
  </link>
  <link name="tip">
    <inertial><origin xyz="0 0 0.3"/><mass value="0.5"/>
    <inertia ixx="0.1" ixy="0.01" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <visual><origin xyz="0 0.1 0.3" rpy="0 1 0"/><geometry><cylinder radius="0.05" length="0.3"/></geometry></visual>
  </link>
  <link name="empty"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="tip"/><origin xyz="0 0 0.5" rpy="0 0 0.5"/>
  <axis xyz="0 0 1"/></joint>
  <joint name="j2" type="fixed"><parent link="tip"/><child link="empty"/><origin xyz="0 0 0.5"/><axis xyz="0 0 1"/>
  </joint>
</robot>"""


def urdf_robot(tmp_path):
    parts = tmp_path / "parts"
    parts.mkdir()
    box_stl(parts / "box.stl", SIZE, scale=0.001)
    path = tmp_path / "arm.urdf"
    path.write_text(URDF)
    return path, {"parts": parts}


def assert_matches_mujoco(model_path, rows, names):
    model = mujoco.MjModel.from_xml_path(str(model_path))
    for row in rows:
        if row.link.name not in names:
            continue
        mass, ipos, inertia = mujoco_body(model, row.link.name)
        assert mass == pytest.approx(row.computed.mass, rel=1e-9)
        np.testing.assert_allclose(ipos, row.computed.com, atol=1e-9)
        np.testing.assert_allclose(inertia, row.computed.inertia, rtol=0, atol=1e-9 * np.abs(inertia).max())


@pytest.mark.parametrize("copy", [False, True], ids=["referenced", "copied"])
def test_urdf_export_compiles_in_mujoco(tmp_path, copy):
    path, packages = urdf_robot(tmp_path)
    robot, rows, _ = audit_description(path, packages=packages)
    done = export_description(robot, rows, "urdf", tmp_path / "out", copy_meshes=copy)
    assert done.replaced == ("base", "tip") and done.kept == (("empty", "no geometry and no declared inertial"),)
    assert_matches_mujoco(done.model, rows, {"base", "tip"})
    np.testing.assert_allclose(rows[0].computed.inertia[:2, :2], rows[0].computed.inertia[:2, :2].T)
    again = load_robot(done.model)  # what was written reads back as the computed inertials
    for row, link in zip(rows, again.links[:2]):
        np.testing.assert_array_equal(link.inertial.inertia, row.computed.inertia)
    assert (done.folder / "meshes" / "box.stl").is_file() == copy
    assert [j.get("name") for j in again.document.getroot().findall("joint")] == ["j1", "j2"]


def test_mjcf_export_compiles_in_mujoco(tmp_path):
    path = mjcf_model(tmp_path)
    robot, rows, _ = audit_description(path, rule=MassRule(None))
    done = export_description(robot, rows, "mjcf", tmp_path / "out", copy_meshes=True)
    assert_matches_mujoco(done.model, rows, {r.link.name for r in rows})
    assert sorted(p.name for p in done.meshes) == ["box_m.stl", "box_mm.stl"]


def test_export_never_overwrites(tmp_path):
    path, packages = urdf_robot(tmp_path)
    args = [
        "export",
        str(path),
        "--format",
        "urdf",
        "--out",
        str(tmp_path / "out"),
        "--package-path",
        f"parts={packages['parts']}",
    ]
    assert main(args) == 0 and main(args) == 0
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["arm_urdf", "arm_urdf_2"]


def test_declared_mass_is_kept_by_default(tmp_path):
    """The export keeps each link's declared mass (the default rule); the tensor is the box's."""
    path, packages = urdf_robot(tmp_path)
    _, rows, _ = audit_description(path, packages=packages)
    base = rows[0]
    assert base.computed.mass == 2.0
    from robotfiles import rpy_matrix

    r = rpy_matrix(0.3, 0.2, 0.1)
    np.testing.assert_allclose(base.computed.inertia, r @ box_inertia(2.0, SIZE) @ r.T, atol=1e-12)
