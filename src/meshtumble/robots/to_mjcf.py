"""A description (read from a URDF) written as an MJCF, the way MuJoCo's own URDF reader
builds its model: each link a ``<body>`` at its joint's origin, the root fixed to the world (a
root named ``world`` without geometry is the world body itself), a revolute joint a limited
hinge, a continuous one an unlimited hinge, a prismatic one a slide, a floating one a free
joint; ``<dynamics damping friction>`` as ``damping``/``frictionloss``, ``<limit effort>`` as
``actuatorfrcrange``. Visual geometry collides with nothing and weighs nothing
(``contype="0" conaffinity="0" group="1" density="0"``), collision geometry is group 0. Each
link's inertial is written explicitly (``pos``, ``mass``, ``fullinertia``); a link without one
is left to MuJoCo's rule (its collision geoms at 1000 kg/m³), as MuJoCo reads the URDF itself.
Angles in radians.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from ..core import quaternion
from ..exports.xmltext import comment_text, number, numbers
from .carry import MUJOCO_MESHES, counted, not_carried_line
from .model import Geometry, Inertial, Joint, Link, Robot

#: joint kind -> MJCF joint type (fixed: no joint, the body welded to its parent)
MJCF_TYPES = {"revolute": "hinge", "continuous": "hinge", "prismatic": "slide", "floating": "free", "ball": "ball"}


def mjcf_document(
    robot: Robot, inertials: dict[str, Inertial | None], meshes: dict[Path, str], notes: list[str], copied: bool
) -> ET.Element:
    """The ``<mujoco>`` element of ``robot`` (``notes`` gets the one line of what it cannot hold).

    Parameters
    ----------
    inertials : dict
        {link: the inertial to write, or None}.
    meshes : dict
        {resolved mesh file: the file name to write}.
    copied : bool
        Whether the meshes are copies in ``meshes/`` (the compiler's ``meshdir``).
    """
    root = ET.Element("mujoco", model=robot.name)
    root.append(ET.Comment(comment_text(f"written by meshtumble from {robot.source.name}; inertials computed")))
    compiler = ET.SubElement(root, "compiler", angle="radian", autolimits="true")
    if copied:
        compiler.set("meshdir", "meshes")
    lost: list[str] = []
    assets, names = _assets(robot, meshes)
    if len(assets):
        root.append(assets)
    world = ET.SubElement(root, "worldbody")
    children: dict[str | None, list[Link]] = {}
    for link in robot.links:
        children.setdefault(link.parent, []).append(link)
    for top in children.get(None, []):
        if top.name == "world" and not top.geometries and top.inertial is None:
            for link in children.get(top.name, []):
                _body(world, link, children, inertials, names, lost, from_world=True)
        else:
            _body(world, top, children, inertials, names, lost, from_world=True)
    line = not_carried_line(robot, "mjcf", [*_urdf_extras(robot), *lost])
    if line:
        notes.append(line)
        root.insert(1, ET.Comment(comment_text(line)))
    return root


def _assets(robot: Robot, meshes: dict[Path, str]) -> tuple[ET.Element, dict[tuple, str]]:
    """``<asset>`` with one ``<mesh>`` per (file, scale) the geometry uses, and {(file, scale): its name}."""
    assets = ET.Element("asset")
    named: dict[tuple, str] = {}
    for link in robot.links:
        for g in link.geometries:
            if g.kind != "mesh" or g.mesh is None or g.mesh.suffix.lower() not in MUJOCO_MESHES:
                continue
            key = (g.mesh.resolve(), tuple(g.scale))
            if key in named:
                continue
            base = Path(meshes[key[0]]).stem or "mesh"
            name, n = base, 1
            while name in named.values():
                n += 1
                name = f"{base}_{n}"
            named[key] = name
            attrs = {"name": name, "file": meshes[key[0]]}
            if not np.all(g.scale == 1.0):
                attrs["scale"] = numbers(g.scale)
            ET.SubElement(assets, "mesh", attrs)
    return assets, named


def _pose_attrs(pose: np.ndarray) -> dict[str, str]:
    attrs = {}
    if np.any(pose[:3, 3] != 0):
        attrs["pos"] = numbers(pose[:3, 3])
    if not np.array_equal(pose[:3, :3], np.eye(3)):
        attrs["quat"] = numbers(quaternion.from_rotation_matrix(pose[:3, :3]))
    return attrs


def _body(parent_element, link: Link, children, inertials, names, lost: list[str], from_world: bool) -> None:
    body = ET.SubElement(parent_element, "body", {"name": link.name, **_pose_attrs(link.pose)})
    inertial = inertials.get(link.name)
    if inertial is not None:
        t = inertial.inertia
        full = (t[0, 0], t[1, 1], t[2, 2], t[0, 1], t[0, 2], t[1, 2])
        ET.SubElement(
            body, "inertial", pos=numbers(inertial.com), mass=number(inertial.mass), fullinertia=numbers(full)
        )
    elif link.geometries:
        lost.append("links without an inertial (MuJoCo weighs their collision geoms at 1000 kg/m³)")
    for joint in link.joints:
        _joint(body, joint, link, from_world, lost)
    for g in link.geometries:
        _geom(body, g, names, lost, link.name)
    for child in children.get(link.name, []):
        _body(body, child, children, inertials, names, lost, from_world=False)


def _joint(body, joint: Joint, link: Link, from_world: bool, lost: list[str]) -> None:
    if joint.kind == "fixed":
        lost.append("fixed joints' names (MJCF welds the bodies)")
        return
    if joint.kind == "planar" or (joint.kind == "floating" and not from_world):
        lost.append(f"{joint.kind} joint {joint.name!r} (welded: MJCF has none below the world)")
        return
    if joint.kind == "floating":
        ET.SubElement(body, "freejoint", name=joint.name)
        return
    attrs = {"name": joint.name, "type": MJCF_TYPES[joint.kind], "axis": numbers(joint.axis)}
    if np.any(joint.position != 0):
        attrs["pos"] = numbers(joint.position)
    if joint.range is not None:
        attrs["range"] = numbers(joint.range)
    if joint.damping:
        attrs["damping"] = number(joint.damping)
    if joint.friction:
        attrs["frictionloss"] = number(joint.friction)
    if joint.effort:
        attrs["actuatorfrcrange"] = numbers((-abs(joint.effort), abs(joint.effort)))
    ET.SubElement(body, "joint", attrs)


#: a primitive's MJCF ``size`` from its dimensions (MJCF halves the box's edges and the lengths)
SIZES = {
    "box": lambda s: (s[0] / 2, s[1] / 2, s[2] / 2),
    "cylinder": lambda s: (s[0], s[1] / 2),
    "capsule": lambda s: (s[0], s[1] / 2),
    "sphere": lambda s: (s[0],),
    "ellipsoid": lambda s: tuple(s),
}


def _geom(body, g: Geometry, names: dict[tuple, str], lost: list[str], link: str) -> None:
    attrs: dict[str, str] = {}  # no names: MJCF wants them unique, a URDF's repeat from link to link
    if g.role == "visual":
        attrs.update(contype="0", conaffinity="0", group="1", density="0")
    if g.kind == "mesh":
        if g.mesh is None or g.problem is not None:
            lost.append(f"{g.role} meshes not found")
            return
        if g.mesh.suffix.lower() not in MUJOCO_MESHES:
            lost.append(f"{g.mesh.suffix} meshes (MuJoCo reads STL, OBJ, MSH)")
            return
        attrs.update(type="mesh", mesh=names[(g.mesh.resolve(), tuple(g.scale))])
    elif g.kind in SIZES and g.problem is None:
        attrs.update(type=g.kind, size=numbers(SIZES[g.kind](g.size)))
    else:
        lost.append(f"unusable {g.kind} geometry")
        return
    ET.SubElement(body, "geom", {**attrs, **_pose_attrs(g.pose)})


def _urdf_extras(robot: Robot) -> list[str]:
    """What of a URDF the MJCF does not hold: transmissions, Gazebo and ros2_control blocks,
    mimic joints, velocity limits, safety controllers, calibrations, materials."""
    root = robot.document.getroot() if robot.format == "urdf" else None
    if root is None:
        return []
    joints = root.findall("joint")
    items = counted(
        [
            (len(root.findall("transmission")), "transmission"),
            (len(root.findall("gazebo")), "<gazebo> block"),
            (len(root.findall("ros2_control")), "<ros2_control> block"),
            (sum(j.find("mimic") is not None for j in joints), "mimic joint"),
            (sum(j.find("safety_controller") is not None for j in joints), "safety controller"),
            (sum(j.find("calibration") is not None for j in joints), "calibration"),
            (
                sum(1 for j in joints if (j.find("limit") is not None and "velocity" in j.find("limit").attrib)),
                "velocity limit",
            ),
            (len(root.findall(".//material")), "material (color)"),
        ]
    )
    if root.find("mujoco") is not None:
        items.append("the <mujoco> compiler hints")
    return items
