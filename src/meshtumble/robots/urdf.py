"""URDF in: links with their ``<inertial>``, ``<visual>`` and ``<collision>``, placed by the joints.

URDF's ``<inertia ixx ixy ixz iyy iyz izz>`` are the entries of the tensor (``ixy = −∫ x y dm``)
about the inertial ``<origin>``, in its axes (``rpy``); they are rotated here into the link's
axes. Geometry lengths are metres; ``<mesh scale>`` multiplies the mesh file's coordinates,
which are read as metres (``units_source`` "description").
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from ..core.frames import from_rpy, pose
from ..core.inertia import physical_violation
from ..errors import MeshtumbleError
from .model import JOINT_KINDS, Geometry, Inertial, Joint, Link, Robot
from .source import finite, floats, nan_free, parse_xml, resolve_mesh


def origin_pose(element, where: str) -> np.ndarray:
    """The (4, 4) pose of an ``<origin xyz rpy>`` child of ``element`` (identity if absent)."""
    origin = element.find("origin") if element is not None else None
    if origin is None:
        return np.eye(4)
    xyz = finite(floats(origin.get("xyz"), 3, f"{where}: <origin xyz>", (0, 0, 0)), f"{where}: <origin xyz>")
    rpy = finite(floats(origin.get("rpy"), 3, f"{where}: <origin rpy>", (0, 0, 0)), f"{where}: <origin rpy>")
    return pose(from_rpy(rpy), xyz)


def read_inertial(element, where: str) -> Inertial | None:
    """The link's declared ``<inertial>`` in its axes, its problems said (None if it has none)."""
    inertial = element.find("inertial")
    if inertial is None:
        return None
    frame = origin_pose(inertial, f"{where} <inertial>")
    mass_element = inertial.find("mass")
    mass = float(floats(None if mass_element is None else mass_element.get("value"), 1, f"{where}: <mass value>")[0])
    entries = inertial.find("inertia")
    names = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
    if entries is None:
        raise MeshtumbleError(f"{where}: <inertial> without <inertia>")
    xx, xy, xz, yy, yz, zz = (float(floats(entries.get(n), 1, f"{where}: <inertia {n}>")[0]) for n in names)
    tensor = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
    rotation = frame[:3, :3]
    return declared(mass, frame[:3, 3].copy(), rotation @ tensor @ rotation.T)


def declared(mass: float, com: np.ndarray, inertia: np.ndarray) -> Inertial:
    """An :class:`Inertial` with its problem (NaN, mass, not a physical tensor) said."""
    problem = nan_free(mass, com, inertia)
    if problem is None:
        violation = physical_violation(np.linalg.eigvalsh(0.5 * (inertia + inertia.T)))
        if violation is not None:
            problem = f"declared tensor is not physical ({violation})"
    return Inertial(mass, com, inertia, problem)


def read_geometry(element, role: str, index: int, where: str, base: Path, packages: Mapping[str, Path]) -> Geometry:
    """One ``<visual>`` or ``<collision>``."""
    label = element.get("name") or f"{role} {index}"
    at = f"{where} {role} {label!r}"
    frame = origin_pose(element, at)
    shape = element.find("geometry")
    child = None if shape is None else next((c for c in shape if isinstance(c.tag, str)), None)
    if child is None:
        return Geometry("none", role, label, frame, problem="<geometry> is empty")
    kind = str(child.tag)
    if kind == "mesh":
        written = child.get("filename") or ""
        scale = finite(floats(child.get("scale"), 3, f"{at}: <mesh scale>", (1, 1, 1)), f"{at}: <mesh scale>")
        mesh, problem = resolve_mesh(written, base, packages)
        if problem is None and not np.all(scale != 0):
            problem = f"<mesh scale> {child.get('scale')!r} has a zero"
        return Geometry("mesh", role, label, frame, mesh=mesh, scale=scale, written=written, problem=problem)
    sizes = {
        "box": lambda: tuple(floats(child.get("size"), 3, f"{at}: <box size>")),
        "cylinder": lambda: (_one(child, "radius", at), _one(child, "length", at)),
        "capsule": lambda: (_one(child, "radius", at), _one(child, "length", at)),
        "sphere": lambda: (_one(child, "radius", at),),
    }
    if kind not in sizes:
        return Geometry(kind, role, label, frame, problem=f"<{kind}> is not a URDF geometry")
    size = tuple(float(v) for v in sizes[kind]())
    bad = None if all(np.isfinite(size)) and min(size) > 0 else f"<{kind}> dimensions {size} are not positive"
    return Geometry(kind, role, label, frame, size=size, problem=bad)


def _one(element, name: str, where: str) -> float:
    return float(floats(element.get(name), 1, f"{where}: <{element.tag} {name}>")[0])


def read_urdf(path: Path, packages: Mapping[str, Path]) -> Robot:
    """The :class:`Robot` of a URDF file (links parents-first from the joint tree).

    Raises
    ------
    MeshtumbleError
        One line naming the file and the link or joint: a link defined twice, a joint naming an
        unknown link, a link with two parents, a joint cycle, a malformed number.
    """
    document = parse_xml(path)
    root = document.getroot()
    if root.tag != "robot":
        raise MeshtumbleError(f"{path}: root element <{root.tag}>, not a URDF <robot>")
    base = path.parent
    elements: dict[str, Any] = {}
    for element in root.findall("link"):
        name = element.get("name")
        if not name:
            raise MeshtumbleError(f"{path}: a <link> without a name")
        if name in elements:
            raise MeshtumbleError(f"{path}: link {name!r} is defined twice")
        elements[name] = element
    parents = _joint_tree(root, elements, path)
    links, references = [], []
    for name in _parents_first(elements, parents, path):
        element = elements[name]
        where = f"{path}: link {name!r}"
        geometries = []
        for role in ("visual", "collision"):
            for index, item in enumerate(element.findall(role), start=1):
                geometry = read_geometry(item, role, index, where, base, packages)
                geometries.append(geometry)
                if geometry.kind == "mesh":
                    references.append((item.find("geometry").find("mesh"), "filename", geometry.mesh))
        parent, joint_pose, joint = parents.get(name, (None, np.eye(4), None))
        moves = () if joint is None else (joint,)
        inertial = read_inertial(element, where)
        links.append(Link(name, parent, joint_pose, inertial, tuple(geometries), element, moves))
    return Robot(root.get("name") or path.stem, "urdf", path, tuple(links), document, tuple(references))


def _joint_tree(root, elements: dict, path: Path) -> dict[str, tuple[str, np.ndarray, Joint]]:
    """{child link: (parent link, joint origin pose, joint)}."""
    parents: dict[str, tuple[str, np.ndarray, Joint]] = {}
    for joint in root.findall("joint"):
        name = joint.get("name") or "(unnamed)"
        ends = []
        for end in ("parent", "child"):
            item = joint.find(end)
            link = None if item is None else item.get("link")
            if link is None:
                raise MeshtumbleError(f"{path}: joint {name!r} has no <{end} link>")
            if link not in elements:
                raise MeshtumbleError(f"{path}: joint {name!r} names {end} link {link!r}, which is not defined")
            ends.append(link)
        parent, child = ends
        if child in parents:
            raise MeshtumbleError(f"{path}: link {child!r} has two parent joints (a joint cycle or a duplicate joint)")
        where = f"{path}: joint {name!r}"
        parents[child] = (parent, origin_pose(joint, where), read_joint(joint, name, where))
    return parents


def read_joint(element, name: str, where: str) -> Joint:
    """A URDF ``<joint>``'s kind, axis (default x), limits and dynamics."""
    kind = element.get("type") or ""
    if kind not in JOINT_KINDS or kind == "ball":
        raise MeshtumbleError(f"{where}: type {kind!r} is not a URDF joint type")
    axis_element = element.find("axis")
    text = None if axis_element is None else axis_element.get("xyz")
    axis = finite(floats(text, 3, f"{where}: <axis xyz>", (1, 0, 0)), f"{where}: <axis xyz>")
    if not np.any(axis):
        raise MeshtumbleError(f"{where}: <axis xyz> is zero")
    limit, dynamics = element.find("limit"), element.find("dynamics")
    span, effort = None, None
    if limit is not None:
        if kind in ("revolute", "prismatic") and ("lower" in limit.attrib or "upper" in limit.attrib):
            low, high = (_attribute(limit, n, where, 0.0) for n in ("lower", "upper"))
            span = (low, high)
        effort = _attribute(limit, "effort", where, None)
    damping, friction = (
        (0.0, 0.0) if dynamics is None else (_attribute(dynamics, n, where, 0.0) for n in ("damping", "friction"))
    )
    return Joint(name, kind, axis / np.linalg.norm(axis), span, np.zeros(3), damping, friction, effort)


def _attribute(element, name: str, where: str, default):
    """A finite number attribute of ``element`` (``default`` when absent)."""
    if element.get(name) is None:
        return default
    value = float(floats(element.get(name), 1, f"{where}: <{element.tag} {name}>")[0])
    return float(finite(np.array([value]), f"{where}: <{element.tag} {name}>")[0])


def _parents_first(elements: dict, parents: dict, path: Path) -> list[str]:
    """Link names, each after its parent (file order among siblings); a joint cycle refused."""
    children: dict[str, list[str]] = {}
    for child, (parent, _, _) in parents.items():
        children.setdefault(parent, []).append(child)
    order: list[str] = []
    for root in (name for name in elements if name not in parents):
        stack = [root]
        while stack:
            name = stack.pop()
            order.append(name)
            stack.extend(reversed(children.get(name, [])))
    if len(order) < len(elements):
        stuck = next(name for name in elements if name not in set(order))
        raise MeshtumbleError(f"{path}: link {stuck!r} is in a joint cycle (no root above it)")
    return order
