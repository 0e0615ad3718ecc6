"""Shared pieces of the robot-description tests: meshes of known closed forms written as STL,
the closed-form inertials they must give, and MuJoCo's compiled inertia as a full tensor."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import trimesh
from meshfiles import binary_stl


def box_stl(path: Path, size, scale: float = 1.0, offset=(0.0, 0.0, 0.0)) -> Path:
    """A box of full edge lengths ``size`` (m) centred at ``offset`` (m), written in units of ``scale`` m."""
    box = trimesh.creation.box(extents=np.asarray(size, float))
    path.write_bytes(binary_stl((box.triangles + np.asarray(offset)) / scale))
    return path


def cylinder_stl(path: Path, radius: float, length: float, sections: int = 256, scale: float = 1.0) -> Path:
    """A closed polygonal prism of ``sections`` sides inscribed in the cylinder (m), along z, centred."""
    cylinder = trimesh.creation.cylinder(radius=radius, height=length, sections=sections)
    path.write_bytes(binary_stl(cylinder.triangles / scale))
    return path


def box_inertia(mass: float, size) -> np.ndarray:
    """Closed form: ``m/12 diag(b² + c², a² + c², a² + b²)`` (an independent textbook formula)."""
    a, b, c = size
    return mass / 12.0 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])


def prism_inertia(mass: float, radius: float, length: float, sections: int) -> np.ndarray:
    """The inscribed regular ``sections``-gon prism, closed form: the polygon's polar moment
    ``n R⁴ sin(2π/n)(2 + cos(2π/n))/12`` over its area ``n R² sin(2π/n)/2``."""
    t = 2 * np.pi / sections
    per_area = radius**2 * (2 + np.cos(t)) / 6.0  # Izz / m of the prism
    across = mass * (per_area / 2 + length**2 / 12.0)
    return np.diag([across, across, mass * per_area])


def rpy_matrix(r: float, p: float, y: float) -> np.ndarray:
    """URDF's rpy written out independently (scipy: extrinsic x, y, z)."""
    from scipy.spatial.transform import Rotation

    return Rotation.from_euler("xyz", [r, p, y]).as_matrix()


def mujoco_body(model, name: str):
    """(mass, ipos, full inertia about the COM in body axes) of a compiled MuJoCo body."""
    import mujoco

    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
    rotation = np.zeros(9)
    mujoco.mju_quat2Mat(rotation, model.body_iquat[body])
    r = rotation.reshape(3, 3)
    return float(model.body_mass[body]), model.body_ipos[body].copy(), r @ np.diag(model.body_inertia[body]) @ r.T


def inertia_attrs(tensor: np.ndarray) -> str:
    """URDF's ``<inertia>`` attributes of a tensor."""
    t = np.asarray(tensor, dtype=float).tolist()
    return (
        f'ixx="{t[0][0]!r}" ixy="{t[0][1]!r}" ixz="{t[0][2]!r}" iyy="{t[1][1]!r}" iyz="{t[1][2]!r}" izz="{t[2][2]!r}"'
    )


#: the bodies of :func:`mjcf_model` (in an included file)
BODIES = """
<body name="meshes" pos="0.1 0.2 0.3" euler="10 20 30">
  <geom class="heavy" type="mesh" mesh="box_mm" pos="0.05 0 0" euler="30 -40 50"/>
  <geom type="mesh" mesh="box_ref" density="500"/>
  <body name="prims" pos="0 0 1" axisangle="1 1 0 35">
    <geom type="box" size="0.1 0.05 0.2" pos="0.3 0 0" quat="0.9 0.1 0.3 -0.2"/>
    <geom type="cylinder" size="0.05 0.15" pos="0 0.3 0" zaxis="1 1 1"/>
    <geom type="sphere" size="0.07" pos="0 0 -0.2"/>
    <geom type="capsule" fromto="0 0 0 0.2 0.1 0.3" size="0.04"/>
    <geom type="ellipsoid" size="0.05 0.08 0.12" euler="5 15 25" density="2700"/>
    <geom type="box" size="0.01 0.01 0.01" group="4" mass="0"/>
  </body>
  <frame pos="0 0 -1" euler="0 0 90">
    <body name="framed" pos="0.5 0 0"><geom type="capsule" size="0.03 0.1" xyaxes="0 1 0 -1 0 1"/></body>
  </frame>
</body>
"""


def mjcf_model(tmp_path):
    """An MJCF of meshes and every primitive, read through every feature of its compiler."""
    size = (0.25, 0.125, 0.5)
    assets = tmp_path / "assets"
    assets.mkdir()
    box_stl(assets / "box_mm.stl", size, scale=0.001)
    box_stl(assets / "box_m.stl", size, offset=(0.5, -0.25, 0.125))
    (tmp_path / "bodies.xml").write_text(f"<mujoco><worldbody>{BODIES}</worldbody></mujoco>")
    path = tmp_path / "model.xml"
    path.write_text(
        """<mujoco model="m">
  <compiler angle="degree" meshdir="assets"/>
  <default><geom density="1200"/><default class="heavy"><geom density="7800"/></default></default>
  <asset>
    <mesh name="box_mm" file="box_mm.stl" scale="0.001 0.001 0.001"/>
    <mesh name="box_ref" file="box_m.stl" refpos="0.1 0.2 0.3" refquat="0.8 0.2 -0.4 0.3"/>
  </asset>
  <include file="bodies.xml"/>
</mujoco>"""
    )
    return path


def with_mujoco_hints(path: Path, **compiler: str) -> Path:
    """A copy of the URDF ``path`` beside it whose ``<mujoco><compiler>`` (MuJoCo's URDF extension)
    has ``compiler``'s attributes: how MuJoCo is asked to read it (keep fixed links, visuals, paths)."""
    from lxml import etree

    tree = etree.parse(str(path))
    root = tree.getroot()
    for old in root.findall("mujoco"):
        root.remove(old)
    etree.SubElement(etree.SubElement(root, "mujoco"), "compiler", compiler)
    target = path.with_name(path.stem + "_hinted.urdf")
    tree.write(str(target))
    return target


def _names(model, kind, count):
    import mujoco

    return {mujoco.mj_id2name(model, kind, i): i for i in range(count)}


def _matrix(quat) -> np.ndarray:
    import mujoco

    out = np.zeros(9)
    mujoco.mju_quat2Mat(out, np.asarray(quat, float))
    return out.reshape(3, 3)


def assert_same_bodies(a, b, *, inertials: bool, frames: bool = True, atol: float = 1e-9):
    """Two compiled MuJoCo models hold the same bodies (by name): parent, pose in the parent
    (``frames``), joints (type, axis and anchor in the world, range, limits, damping, friction
    loss, force range) and, with ``inertials``, mass and, at qpos0, the COM and full tensor in the world."""
    import mujoco

    body, joint = mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_JOINT
    bodies_a, bodies_b = _names(a, body, a.nbody), _names(b, body, b.nbody)
    assert set(bodies_a) == set(bodies_b)
    data_a, data_b = mujoco.MjData(a), mujoco.MjData(b)
    mujoco.mj_forward(a, data_a)
    mujoco.mj_forward(b, data_b)
    for name, i in bodies_a.items():
        j = bodies_b[name]
        parents = (mujoco.mj_id2name(a, body, a.body_parentid[i]), mujoco.mj_id2name(b, body, b.body_parentid[j]))
        assert parents[0] == parents[1], name
        if frames:
            np.testing.assert_allclose(a.body_pos[i], b.body_pos[j], atol=atol, err_msg=name)
            np.testing.assert_allclose(_matrix(a.body_quat[i]), _matrix(b.body_quat[j]), atol=atol, err_msg=name)
            np.testing.assert_allclose(data_a.xpos[i], data_b.xpos[j], atol=atol, err_msg=name)
        if inertials:
            assert abs(a.body_mass[i] - b.body_mass[j]) <= 1e-9 * max(a.body_mass[i], 1e-300), name
            np.testing.assert_allclose(data_a.xipos[i], data_b.xipos[j], atol=atol, err_msg=name)
            world = [
                x.reshape(3, 3) @ np.diag(m.body_inertia[k]) @ x.reshape(3, 3).T
                for x, m, k in ((data_a.ximat[i], a, i), (data_b.ximat[j], b, j))
            ]
            scale = max(np.abs(world[0]).max(), 1e-300)
            np.testing.assert_allclose(world[0], world[1], atol=atol * scale, err_msg=name)
    joints_a, joints_b = _names(a, joint, a.njnt), _names(b, joint, b.njnt)
    assert set(joints_a) == set(joints_b)
    for name, i in joints_a.items():
        j = joints_b[name]
        assert a.jnt_type[i] == b.jnt_type[j] and a.jnt_limited[i] == b.jnt_limited[j], name
        np.testing.assert_allclose(data_a.xaxis[i], data_b.xaxis[j], atol=atol, err_msg=name)
        np.testing.assert_allclose(data_a.xanchor[i], data_b.xanchor[j], atol=atol, err_msg=name)
        np.testing.assert_allclose(a.jnt_range[i], b.jnt_range[j], atol=atol, err_msg=name)
        np.testing.assert_allclose(a.jnt_actfrcrange[i], b.jnt_actfrcrange[j], atol=atol, err_msg=name)
        dof_a, dof_b = a.jnt_dofadr[i], b.jnt_dofadr[j]
        assert a.dof_damping[dof_a] == b.dof_damping[dof_b], name
        assert a.dof_frictionloss[dof_a] == b.dof_frictionloss[dof_b], name


def geoms_in_world(model) -> list[tuple]:
    """Each geom at qpos0 as (body name, type, size, world position), sorted: what a conversion must
    keep of the geometry (MuJoCo's mesh geoms sit at their mesh's centroid, so equal meshes placed
    alike are at the same point)."""
    import mujoco

    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    out = []
    for g in range(model.ngeom):
        body = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, model.geom_bodyid[g])
        out.append((body, int(model.geom_type[g]), tuple(np.round(model.geom_size[g], 9)), data.geom_xpos[g].copy()))
    return sorted(out, key=lambda t: (t[0], t[1], t[2], tuple(np.round(t[3], 7))))
