"""MJCF (MuJoCo): one body with a ``<freejoint/>``, its ``<inertial>`` at the centre of mass.

MuJoCo's ``fullinertia`` is the inertia matrix M in the order M11 M22 M33 M12 M13 M23 (its XML
reference), so the products are the tensor convention's, ``M12 = −∫ x y dm``. The compiler infers
nothing from the meshes (``inertiafromgeom="false"``), and the free joint is not re-aligned with the
principal axes (``align="false"``): the body frame stays the part's frame, the one in which MuJoCo
reports the free joint's angular velocity (``qvel[3:6]``). Gravity is zero: a body in space, as
meshtumble simulates it.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np

from .model import RigidBody
from .xmltext import CONVENTION, comment_text, number, numbers, xml_text

#: MuJoCo's compiler refuses a full inertia whose smallest eigenvalue is below mjEPS (kg·m²), and a
#: moving body's mass or a mesh's volume below mjMINVAL (kg, m³): its src/user/user_util.h, mjtype.h
MUJOCO_MIN_INERTIA = 1e-14
MUJOCO_MIN_VALUE = 1e-15


def mujoco_problems(body: RigidBody) -> list[str]:
    """Why MuJoCo's compiler would refuse ``body`` (empty: it compiles): moments, mass or a mesh's
    volume below its minimums, which SI values of a part under about 0.3 mm reach."""
    problems = []
    smallest = float(np.linalg.eigvalsh(body.inertia)[0])
    if smallest < MUJOCO_MIN_INERTIA:
        problems.append(
            f"smallest principal moment {smallest:.4g} kg·m² is below MuJoCo's minimum {MUJOCO_MIN_INERTIA:g}"
        )
    if body.mass < MUJOCO_MIN_VALUE:
        problems.append(f"mass {body.mass:.4g} kg is below MuJoCo's minimum {MUJOCO_MIN_VALUE:g}")
    for mesh in body.meshes:
        corners = mesh.triangles
        volume = float(np.einsum("ij,ij->i", corners[:, 0], np.cross(corners[:, 1], corners[:, 2])).sum() / 6.0)
        if volume < MUJOCO_MIN_VALUE:
            problems.append(f"mesh {mesh.name!r} encloses {volume:.4g} m³, below MuJoCo's minimum {MUJOCO_MIN_VALUE:g}")
    return problems


def mjcf_text(body: RigidBody, mesh_files: list[str], header: str) -> str:
    """The MJCF document of ``body``, its meshes read from ``mesh_files`` (beside it, in order)."""
    root = ET.Element("mujoco", model=body.name)
    root.append(ET.Comment(comment_text(header)))
    root.append(ET.Comment(comment_text(CONVENTION)))
    ET.SubElement(root, "compiler", angle="radian", inertiafromgeom="false")
    option = ET.SubElement(root, "option", gravity="0 0 0", integrator="RK4")
    if body.timestep is not None:  # a run's: its sample spacing
        option.set("timestep", number(body.timestep))
    asset = ET.SubElement(root, "asset")
    for mesh, file in zip(body.meshes, mesh_files):
        ET.SubElement(asset, "mesh", name=mesh.name, file=file)
    world = ET.SubElement(root, "worldbody")
    link = ET.SubElement(world, "body", name=body.name, pos="0 0 0")
    ET.SubElement(link, "freejoint", name=f"{body.name}_free", align="false")
    e = body.inertia_entries()
    ET.SubElement(
        link,
        "inertial",
        pos=numbers(body.centroid),
        mass=number(body.mass),
        fullinertia=numbers([e[k] for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")]),
    )
    for mesh in body.meshes:
        ET.SubElement(link, "geom", name=mesh.name, type="mesh", mesh=mesh.name, rgba=numbers((*mesh.color, 1.0)))
    if body.omega0 is not None:  # a run's initial state: load key 0 (simulate's "Load key", mj_resetDataKeyframe)
        keyframe = ET.SubElement(root, "keyframe")
        ET.SubElement(keyframe, "key", name="run", time="0", qpos="0 0 0 1 0 0 0", qvel=numbers(body.free_velocity()))
    return xml_text(root)
