"""A description (read from an MJCF) written as a URDF: each body a ``<link>``, each body's
joint the ``<joint>`` to its parent (a body without one a ``fixed`` joint; a hinge with a range
``revolute``, without ``continuous``; a slide ``prismatic``; a free joint ``floating``).

A URDF joint's axis passes through its child link's origin; an MJCF joint ``pos`` off the body's
origin therefore moves that link's frame to the joint (same axes): its geometry, inertial and
children are written relative to the moved frame, so every point is where it was. The world body's
children hang from a ``world`` link when there are several of them, or the one is placed off the
origin or has a joint (MuJoCo's URDF reader takes a link named ``world`` as its world body). Each link's
inertial is the computed one (the declared one where none was computed), at its centre of mass,
``rpy="0 0 0"``. A ``<mujoco>`` element keeps MuJoCo's reader from merging fixed links, dropping
visuals and stripping the mesh paths.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from ..core.frames import pose, to_rpy
from ..exports.xmltext import comment_text, number, numbers
from .carry import counted, not_carried_line
from .model import Geometry, Inertial, Joint, Link, Robot

#: the URDF geometry of each primitive from its dimensions (capsule: URDF has none; MuJoCo's
#: reader and some others take ``<capsule radius length>``)
SHAPES = {
    "box": lambda s: {"size": numbers(s)},
    "cylinder": lambda s: {"radius": number(s[0]), "length": number(s[1])},
    "capsule": lambda s: {"radius": number(s[0]), "length": number(s[1])},
    "sphere": lambda s: {"radius": number(s[0])},
}


def urdf_document(
    robot: Robot, inertials: dict[str, Inertial | None], meshes: dict[Path, str], notes: list[str], copied: bool
) -> ET.Element:
    """The ``<robot>`` element of ``robot`` (``notes`` gets the one line of what it cannot hold);
    ``inertials`` {link: to write, or None}, ``meshes`` {resolved file: file name to write}."""
    root = ET.Element("robot", name=robot.name)
    root.append(ET.Comment(comment_text(f"written by meshtumble from {robot.source.name}; inertials computed")))
    ET.SubElement(
        ET.SubElement(root, "mujoco"), "compiler", fusestatic="false", discardvisual="false", strippath="false"
    )
    lost: list[str] = []
    moved = {link.name: _shift(link) for link in robot.links}
    tops = [link for link in robot.links if link.parent is None]
    world = len(tops) > 1 or any(_off_origin(link) or link.joints for link in tops)
    if world:
        ET.SubElement(root, "link", name="world")
    names: set[str] = set()
    for link in robot.links:
        element = ET.SubElement(root, "link", name=link.name)
        _inertial(element, inertials.get(link.name), moved[link.name])
        for role in ("visual", "collision"):
            for g in (g for g in link.geometries if g.role == role):
                _geometry(element, g, moved[link.name], meshes, lost, link.name)
    for link in robot.links:
        parent = link.parent or ("world" if world else None)
        if parent is not None:
            root.append(_joint(link, parent, moved, names, lost))
    line = not_carried_line(robot, "urdf", [*_mjcf_extras(robot), *lost])
    if line:
        notes.append(line)
        root.insert(1, ET.Comment(comment_text(line)))
    return root


def _carried(link: Link) -> Joint | None:
    """The joint written for ``link`` (its first; URDF has one per link)."""
    return link.joints[0] if link.joints else None


def _shift(link: Link) -> np.ndarray:
    """Where the link's URDF frame sits in its body's (its joint's ``pos``; zero without one)."""
    joint = _carried(link)
    return np.zeros(3) if joint is None or joint.kind in ("fixed", "floating") else np.asarray(joint.position, float)


def _off_origin(link: Link) -> bool:
    return not np.array_equal(link.pose, np.eye(4))


def _origin(parent, placement: np.ndarray) -> None:
    """An ``<origin xyz rpy>`` child of ``parent`` for a (4, 4) pose (none for the identity)."""
    if np.array_equal(placement, np.eye(4)):
        return
    ET.SubElement(parent, "origin", xyz=numbers(placement[:3, 3]), rpy=numbers(to_rpy(placement[:3, :3])))


def _inertial(element, inertial: Inertial | None, shift: np.ndarray) -> None:
    if inertial is None:
        return
    block = ET.SubElement(element, "inertial")
    ET.SubElement(block, "origin", xyz=numbers(inertial.com - shift), rpy="0 0 0")
    ET.SubElement(block, "mass", value=number(inertial.mass))
    t = inertial.inertia
    entries = {"ixx": t[0, 0], "ixy": t[0, 1], "ixz": t[0, 2], "iyy": t[1, 1], "iyz": t[1, 2], "izz": t[2, 2]}
    ET.SubElement(block, "inertia", {k: number(v) for k, v in entries.items()})


def _geometry(element, g: Geometry, shift: np.ndarray, meshes: dict[Path, str], lost: list[str], link: str) -> None:
    if g.kind == "mesh" and g.inline is not None:
        lost.append("meshes given by their vertices (a URDF names mesh files)")
        return
    if g.kind == "mesh" and (g.mesh is None or g.problem is not None):
        lost.append(f"{g.role} meshes not found")
        return
    if g.kind != "mesh" and (g.kind not in SHAPES or g.problem is not None):
        lost.append(f"{g.kind} geoms (URDF has no {g.kind})" if g.problem is None else f"unusable {g.kind} geoms")
        return
    if g.kind == "capsule":
        lost.append("capsules written as <capsule> (not URDF's own: MuJoCo reads it, urdfdom does not)")
    item = ET.SubElement(element, g.role)
    _origin(item, pose(None, -shift) @ g.pose)
    shape = ET.SubElement(item, "geometry")
    if g.kind == "mesh":
        assert g.mesh is not None
        attrs = {"filename": meshes[g.mesh.resolve()]}
        if not np.all(g.scale == 1.0):
            attrs["scale"] = numbers(g.scale)
        ET.SubElement(shape, "mesh", attrs)
    else:
        ET.SubElement(shape, g.kind, SHAPES[g.kind](g.size))


def _joint(link: Link, parent: str, moved: dict[str, np.ndarray], names: set[str], lost: list[str]) -> ET.Element:
    """The ``<joint>`` from ``parent`` to ``link``: its origin the body's pose between the moved frames."""
    joint = _carried(link)
    for extra in link.joints[1:]:
        lost.append(f"joint {extra.name!r} (body {link.name!r} has {len(link.joints)} joints; URDF one per link)")
    kind = "fixed" if joint is None else joint.kind
    if kind == "ball":
        lost.append(f"ball joint {joint.name!r} (URDF has none: written fixed)")  # type: ignore[union-attr]
        kind = "fixed"
    if kind == "floating" and link.parent is not None:
        lost.append(f"free joint {joint.name!r} below the world (written fixed)")  # type: ignore[union-attr]
        kind = "fixed"
    name = (joint.name if joint is not None and kind != "fixed" else "") or f"{parent}_to_{link.name}"
    while name in names:
        name += "_"
    names.add(name)
    element = ET.Element("joint", name=name, type=kind)
    ET.SubElement(element, "parent", link=parent)
    ET.SubElement(element, "child", link=link.name)
    shift_parent = moved.get(link.parent, np.zeros(3)) if link.parent else np.zeros(3)
    _origin(element, pose(None, -shift_parent) @ link.pose @ pose(None, moved[link.name]))
    if joint is None or kind in ("fixed", "floating"):
        return element
    ET.SubElement(element, "axis", xyz=numbers(joint.axis))
    _limit(element, joint, kind, lost)
    if joint.damping or joint.friction:
        ET.SubElement(element, "dynamics", damping=number(joint.damping), friction=number(joint.friction))
    return element


def _limit(element, joint: Joint, kind: str, lost: list[str]) -> None:
    """``<limit>``: the range, and effort and velocity, which URDF wants and MJCF does not keep."""
    if joint.range is None and joint.effort is None:
        if kind == "prismatic":
            lost.append(f"prismatic joint {joint.name!r} without a range (URDF wants <limit>; MuJoCo reads none)")
        return
    attrs = {"effort": number(joint.effort or 0.0), "velocity": "0"}
    if joint.range is not None:
        attrs.update(lower=number(joint.range[0]), upper=number(joint.range[1]))
    lost.append("joint velocity limits (MJCF has none: written 0)")
    ET.SubElement(element, "limit", attrs)


def _mjcf_extras(robot: Robot) -> list[str]:
    """What of an MJCF the URDF does not hold: actuators, tendons, equality constraints, sensors,
    sites, contact pairs and exclusions, keyframes, the world body's own geoms, cameras and lights,
    materials and textures, joint armature and stiffness."""
    root = robot.document.getroot() if robot.format == "mjcf" else None
    if root is None:
        return []

    def inside(tag: str) -> int:
        return sum(len([c for c in block if isinstance(c.tag, str)]) for block in root.findall(tag))

    scene = sum(
        1 for world in root.findall("worldbody") for c in world if isinstance(c.tag, str) and c.tag not in ("body",)
    )
    return counted(
        [
            (inside("actuator"), "actuator"),
            (inside("tendon"), "tendon"),
            (inside("equality"), "equality constraint"),
            (inside("sensor"), "sensor"),
            (len(root.findall(".//worldbody//site")), "site"),
            (inside("contact"), "contact pair/exclusion"),
            (len(root.findall(".//keyframe/key")), "keyframe"),
            (scene, "world-body element (floor, light, camera)"),
            (len(root.findall(".//body/camera")) + len(root.findall(".//body/light")), "body camera/light"),
            (len(root.findall(".//asset/material")) + len(root.findall(".//asset/texture")), "material/texture"),
            (len(root.xpath(".//joint[@armature or @stiffness]")), "joint armature/stiffness setting"),
        ]
    )
