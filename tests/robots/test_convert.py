"""``export ROBOT --format`` of the other format: a URDF written as an MJCF and an MJCF as a URDF.

The independent reader is MuJoCo, which compiles both formats: the converted model holds the
same kinematic tree (bodies, their poses at qpos0, joint axes, anchors, ranges, damping) as
MuJoCo's own reading of the source, and the same inertials as MuJoCo's reading of the corrected
description in the source's format; what the other format cannot hold is said in one line."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from robotfiles import assert_same_bodies, box_stl, geoms_in_world, mujoco_body, with_mujoco_hints

from meshtumble.cli import main
from meshtumble.robots import audit_description, load_robot
from meshtumble.robots.export import export_description

mujoco = pytest.importorskip("mujoco")

DATA = Path(__file__).parents[1] / "data" / "robots"
ALLEGRO = DATA / "allegro" / "right_hand.xml"

URDF = """<robot name="arm">
  <mujoco><compiler discardvisual="false" fusestatic="false" strippath="false"/></mujoco>
  <link name="base">
    <inertial><mass value="2"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual><origin xyz="0.1 0 0.2" rpy="0.3 0.2 0.1"/><geometry>
    <mesh filename="parts/box.stl" scale="0.001 0.001 0.001"/></geometry></visual>
    <collision><origin xyz="0 0 0.1"/><geometry><box size="0.3 0.2 0.1"/></geometry></collision>
  </link>
  <link name="upper">
    <inertial><origin xyz="0 0 0.3" rpy="0.1 0 0"/><mass value="0.5"/>
    <inertia ixx="0.1" ixy="0.01" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <visual><origin xyz="0 0.1 0.3" rpy="0 1 0"/><geometry><cylinder radius="0.05" length="0.3"/></geometry></visual>
    <collision><origin xyz="0 0 0.2" rpy="0.5 0 0"/>
    <geometry><capsule radius="0.04" length="0.2"/></geometry></collision>
  </link>
  <link name="slider">
    <inertial><mass value="0.25"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <visual><origin xyz="0.02 0 0"/><geometry><sphere radius="0.05"/></geometry></visual>
  </link>
  <link name="spin">
    <inertial><mass value="0.3"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision><origin xyz="0 0 0.05" rpy="0 0 0.7"/><geometry><mesh filename="parts/box_m.stl"/></geometry></collision>
  </link>
  <link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="upper"/><origin xyz="0 0 0.5" rpy="0 0 0.5"/>
    <axis xyz="0 1 1"/><limit lower="-1.2" upper="2.5" effort="30" velocity="2"/>
    <dynamics damping="0.7" friction="0.2"/>
  </joint>
  <joint name="j2" type="prismatic"><parent link="upper"/><child link="slider"/><origin xyz="0 0 0.6" rpy="0.2 0.3 0"/>
    <axis xyz="1 0 0"/><limit lower="-0.1" upper="0.25" effort="100" velocity="1"/></joint>
  <joint name="j3" type="continuous"><parent link="slider"/><child link="spin"/><origin xyz="0.1 0 0"/>
    <axis xyz="0 0 1"/><dynamics damping="0.1"/></joint>
  <joint name="j4" type="fixed"><parent link="spin"/><child link="tool"/><origin xyz="0 0 0.2" rpy="3.0 0 0"/></joint>
  <transmission name="t1"><type>transmission_interface/SimpleTransmission</type></transmission>
  <gazebo reference="upper"><material>Gazebo/Red</material></gazebo>
</robot>"""


def arm(tmp_path) -> Path:
    parts = tmp_path / "parts"
    parts.mkdir()
    box_stl(parts / "box.stl", (0.25, 0.125, 0.5), scale=0.001)
    box_stl(parts / "box_m.stl", (0.1, 0.05, 0.04), offset=(0.01, 0.02, 0.0))
    path = tmp_path / "arm.urdf"
    path.write_text(URDF)
    return path


def compiled(path: Path):
    return mujoco.MjModel.from_xml_path(str(path))


def assert_geoms_equal(a, b):
    left, right = geoms_in_world(a), geoms_in_world(b)
    assert [g[:3] for g in left] == [g[:3] for g in right]
    for one, other in zip(left, right):
        np.testing.assert_allclose(one[3], other[3], atol=1e-9, err_msg=str(one[:3]))


@pytest.mark.parametrize("copy", [False, True], ids=["referenced", "copied"])
def test_urdf_as_mjcf_is_mujocos_own_reading_of_it(tmp_path, copy):
    """The MJCF's tree, joints and geometry equal MuJoCo's reading of the URDF itself; its
    inertials equal MuJoCo's reading of the corrected URDF, and meshtumble's computed ones."""
    path = arm(tmp_path)
    robot, rows, _ = audit_description(path)
    converted = export_description(robot, rows, "mjcf", tmp_path / "out", copy_meshes=copy)
    corrected = export_description(robot, rows, "urdf", tmp_path / "out")
    mjcf = compiled(converted.model)
    assert_same_bodies(compiled(path), mjcf, inertials=False)
    assert_geoms_equal(compiled(path), mjcf)
    assert_same_bodies(compiled(corrected.model), mjcf, inertials=True)
    for row in rows:
        if row.computed is not None:
            mass, ipos, inertia = mujoco_body(mjcf, row.link.name)
            assert mass == pytest.approx(row.computed.mass, rel=1e-12)
            np.testing.assert_allclose(ipos, row.computed.com, atol=1e-12)
            np.testing.assert_allclose(inertia, row.computed.inertia, atol=1e-9 * np.abs(inertia).max())
    (line,) = converted.not_carried
    assert "1 transmission" in line and "1 <gazebo> block" in line and "2 velocity limits" in line
    assert (converted.folder / "meshes" / "box.stl").is_file() == copy


def test_mjcf_as_urdf_is_the_same_model_in_mujoco(tmp_path):
    """The Allegro hand (Menagerie) as a URDF: MuJoCo compiles it into the tree, joints and
    geometry of the MJCF; its inertials equal MuJoCo's reading of the corrected MJCF (explicit
    inertials: exact mesh moments, not MuJoCo's default convex hulls)."""
    robot, rows, _ = audit_description(ALLEGRO)
    converted = export_description(robot, rows, "urdf", tmp_path / "out")
    corrected = export_description(robot, rows, "mjcf", tmp_path / "out")
    urdf = compiled(converted.model)
    assert_same_bodies(compiled(ALLEGRO), urdf, inertials=False)
    assert_geoms_equal(compiled(ALLEGRO), urdf)
    assert_same_bodies(compiled(corrected.model), urdf, inertials=True)
    (line,) = converted.not_carried
    assert "16 actuators" in line and "5 contact pair/exclusions" in line and "capsules written as <capsule>" in line


MOVED = """<mujoco model="moved">
  <compiler angle="degree"/>
  <default><joint damping="0.3"/><default class="wide"><joint range="-100 80"/></default></default>
  <worldbody>
    <body name="a" pos="0.1 0.2 0.3" euler="10 20 30">
      <joint name="ja" class="wide" pos="0.05 -0.02 0.1" axis="0 1 1"/>
      <geom type="box" size="0.1 0.05 0.2" pos="0.1 0 0"/>
      <geom type="cylinder" size="0.03 0.1" pos="0 0.1 0" euler="0 90 0"/>
      <body name="b" pos="0 0 0.5" quat="0.9 0.1 0.3 -0.2">
        <joint name="jb" type="slide" pos="0.2 0 0" axis="1 0 0" range="-0.1 0.3" frictionloss="0.05"/>
        <geom type="sphere" size="0.04" pos="0.1 0.1 0"/>
        <body name="c" pos="0.3 0 0">
          <inertial pos="0.01 0 0" mass="0.2" diaginertia="0.001 0.002 0.003"/>
          <joint name="jc" pos="0 0 0.1" axis="1 0 0"/>
          <geom type="box" size="0.02 0.02 0.02"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>"""


def test_joint_off_the_body_origin_moves_the_urdf_frame(tmp_path):
    """An MJCF joint ``pos`` off its body's origin: the URDF link's frame sits at the joint, so
    MuJoCo's world COMs, joint anchors and axes agree at qpos0 and at another pose."""
    path = tmp_path / "moved.xml"
    path.write_text(MOVED)
    robot, rows, _ = audit_description(path)
    converted = export_description(robot, rows, "urdf", tmp_path / "out")
    corrected = export_description(robot, rows, "mjcf", tmp_path / "out")
    assert_same_bodies(compiled(path), compiled(converted.model), inertials=False, frames=False)
    source, urdf = compiled(corrected.model), compiled(converted.model)
    assert_same_bodies(source, urdf, inertials=True, frames=False)
    pose = {"ja": 0.7, "jb": 0.12, "jc": -1.1}
    data = []
    for model in (source, urdf):
        d = mujoco.MjData(model)
        for name, value in pose.items():
            d.qpos[model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)]] = value
        mujoco.mj_forward(model, d)
        data.append({n: d.xipos[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, n)].copy() for n in "abc"})
    for name in "abc":
        np.testing.assert_allclose(data[0][name], data[1][name], atol=1e-12, err_msg=name)


def test_what_urdf_cannot_hold_is_said_in_one_line(tmp_path, capsys):
    path = tmp_path / "odd.xml"
    path.write_text(
        """<mujoco><worldbody><geom type="plane" size="1 1 1"/><light pos="0 0 1"/>
  <body name="free"><freejoint name="f"/><geom type="ellipsoid" size="0.1 0.2 0.3"/>
    <body name="two" pos="0 0 1"><joint name="h1"/><joint name="h2" axis="1 0 0"/><geom size="0.1"/>
      <site name="s"/><body name="knob" pos="0 0 0.5"><joint name="b" type="ball"/><geom size="0.05"/></body>
    </body></body></worldbody>
  <tendon><fixed name="t"><joint joint="h1" coef="1"/></fixed></tendon>
  <equality><joint joint1="h1" joint2="h2"/></equality><actuator><motor joint="h1"/></actuator></mujoco>"""
    )
    code = main(["export", str(path), "--format", "urdf", "--out", str(tmp_path / "out"), "--json"])
    out, err = capsys.readouterr()
    assert code == 0
    lines = [line for line in err.splitlines() if "not carried" in line]
    assert len(lines) == 1
    for said in (
        "1 actuator",
        "1 tendon",
        "1 equality constraint",
        "1 site",
        "2 world-body elements",
        "ellipsoid geoms",
        "joint 'h2'",
        "ball joint 'b'",
    ):
        assert said in lines[0], said
    written = json.loads(out)
    assert written["converted_from"] == "mjcf" and written["not_carried"] == [lines[0].split("note: ", 1)[1]]
    urdf = compiled(Path(written["model"]))
    assert urdf.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE  # the free joint hangs from a world link
    assert {mujoco.mj_id2name(urdf, mujoco.mjtObj.mjOBJ_JOINT, i) for i in range(urdf.njnt)} == {"f", "h1"}


def test_round_trips_keep_the_description(tmp_path):
    """UR5 URDF -> MJCF -> URDF and Allegro MJCF -> URDF -> MJCF: links, joints and poses come back."""
    ur5 = DATA / "ur5" / "urdf" / "ur5.urdf"
    packages = {"ur_description": DATA / "ur5"}
    robot, rows, _ = audit_description(ur5, packages=packages, geometry="collision")
    mjcf = export_description(robot, rows, "mjcf", tmp_path / "a")
    again, rows_again, _ = audit_description(mjcf.model, geometry="collision")
    back = export_description(again, rows_again, "urdf", tmp_path / "b")
    final = load_robot(back.model)
    first, last = robot.world_poses(), final.world_poses()
    assert set(last) == set(first) - {"world"}  # the world link is MuJoCo's world body
    for name in last:
        np.testing.assert_allclose(last[name], first[name], atol=1e-12, err_msg=name)
    joints = {link.name: link.joints for link in robot.links}
    for link in final.links[1:]:  # the root has no joint
        (joint,) = link.joints
        (origin,) = joints[link.name]
        assert (joint.kind, joint.range, joint.effort) == (origin.kind, origin.range, origin.effort)
        assert joint.name == origin.name or joint.kind == "fixed"  # MJCF welds bodies: no fixed joint names
        np.testing.assert_allclose(joint.axis, origin.axis, atol=1e-15)
    computed = {r.link.name: r.computed for r in rows}
    for link in final.links:
        if computed.get(link.name) is not None and link.inertial is not None:
            np.testing.assert_allclose(link.inertial.inertia, computed[link.name].inertia, atol=1e-15)
    hand, hand_rows, _ = audit_description(ALLEGRO)
    urdf = export_description(hand, hand_rows, "urdf", tmp_path / "c")
    twice, twice_rows, _ = audit_description(urdf.model)
    mjcf_again = export_description(twice, twice_rows, "mjcf", tmp_path / "d")
    assert_same_bodies(compiled(urdf.model), compiled(mjcf_again.model), inertials=True)
    assert_same_bodies(compiled(ALLEGRO), compiled(mjcf_again.model), inertials=False)


def test_conversion_never_overwrites_and_refuses_other_formats(tmp_path, capsys):
    path = arm(tmp_path)
    args = ["export", str(path), "--format", "mjcf", "--out", str(tmp_path / "out")]
    assert main(args) == 0 and main(args) == 0
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["arm_mjcf", "arm_mjcf_2"]
    capsys.readouterr()
    assert main([*args[:3], "sdf", *args[4:]]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "is exported as urdf or mjcf" in err


def test_mujoco_hints_helper_reads_the_ur5(tmp_path):
    """MuJoCo reading the UR5 URDF itself (collision meshes, fixed links kept) and the MJCF
    converted from it: the same tree, joints and collision geometry."""
    import shutil

    folder = tmp_path / "ur5"
    shutil.copytree(DATA / "ur5", folder)
    meshes = folder / "meshes" / "ur5" / "collision"
    source = with_mujoco_hints(
        folder / "urdf" / "ur5.urdf", meshdir=str(meshes), strippath="true", fusestatic="false", discardvisual="true"
    )
    robot, rows, _ = audit_description(source, packages={"ur_description": folder}, geometry="collision")
    converted = export_description(robot, rows, "mjcf", tmp_path / "out")
    assert_same_bodies(compiled(source), compiled(converted.model), inertials=False)
    assert_geoms_equal(compiled(source), compiled(converted.model))
