"""MJCF bodies against MuJoCo's own compiler (the independent reference): a file of meshes (mm
with scale 0.001, refpos/refquat, meshdir, an include, default classes, degrees) and of every
primitive, its bodies' mass, centre of mass and full tensor from MuJoCo's body_mass, body_ipos,
body_inertia and body_iquat."""

from __future__ import annotations

import numpy as np
import pytest
from robotfiles import box_inertia, box_stl, mjcf_model, mujoco_body

from meshtumble.robots import audit_description

mujoco = pytest.importorskip("mujoco")

SIZE = (0.25, 0.125, 0.5)


def test_bodies_match_mujoco(tmp_path):
    path = mjcf_model(tmp_path)
    model = mujoco.MjModel.from_xml_path(str(path))
    robot, rows, _ = audit_description(path)
    assert [r.link.name for r in rows] == ["meshes", "prims", "framed"]
    for row in rows:
        mass, ipos, inertia = mujoco_body(model, row.link.name)
        assert row.mass_source == "geom densities (MuJoCo's rule)"
        assert row.computed.mass == pytest.approx(mass, rel=1e-9)
        np.testing.assert_allclose(row.computed.com, ipos, atol=1e-9)
        np.testing.assert_allclose(row.computed.inertia, inertia, atol=1e-9 * np.abs(inertia).max())
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    poses = robot.world_poses()
    for row in rows:
        body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, row.link.name)
        np.testing.assert_allclose(poses[row.link.name][:3, 3], data.xpos[body], atol=1e-12)
        np.testing.assert_allclose(poses[row.link.name][:3, :3], data.xmat[body].reshape(3, 3), atol=1e-12)


def test_declared_inertial_is_compared(tmp_path):
    assets = tmp_path / "assets"
    assets.mkdir()
    box_stl(assets / "b.stl", SIZE, scale=0.001)
    tensor = box_inertia(2.0, SIZE)
    full = " ".join(repr(float(v)) for v in (*np.diag(tensor), 0.0, 0.0, 0.0))
    path = tmp_path / "declared.xml"
    path.write_text(
        f"""<mujoco><compiler angle="radian" meshdir="assets"/>
  <asset><mesh file="b.stl" scale="0.001 0.001 0.001"/></asset>
  <worldbody>
    <body name="right"><inertial pos="0 0 0" mass="2" fullinertia="{full}"/><geom type="mesh" mesh="b"/></body>
    <body name="wrong"><inertial pos="0 0 0.1" mass="2" diaginertia="1 1 1"/><geom type="mesh" mesh="b"/></body>
  </worldbody></mujoco>"""
    )
    _, rows, _ = audit_description(path)
    right, wrong = rows
    assert right.mass_source == "declared mass" and right.verdict == "agrees"
    assert right.errors["inertia_rel_error"] < 1e-9
    assert wrong.errors["com_error_m"] == pytest.approx(0.1)
    assert wrong.verdict.startswith("disagrees")
