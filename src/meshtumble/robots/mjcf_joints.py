"""MJCF's ``<joint>`` and ``<freejoint>`` as a :class:`~meshtumble.robots.model.Joint`, read as
MuJoCo's compiler reads them: ``type`` (default hinge), ``axis`` (default z), ``pos``, ``range``
in the compiler's angle unit for a hinge (m for a slide), limited when ``limited="true"`` or,
``limited="auto"`` (the default), when a range is given; ``ref`` moves the range to the zero pose
(the joint's value there is ``ref``); ``damping``, ``frictionloss``, ``actuatorfrcrange``."""

from __future__ import annotations

import math

import numpy as np

from ..errors import MeshtumbleError
from .mjcf_xml import attributes
from .model import Joint
from .source import finite, floats

#: MJCF joint type -> the kind of :class:`Joint` (a hinge without a range is ``continuous``)
KINDS = {"hinge": "revolute", "slide": "prismatic", "ball": "ball", "free": "floating"}


def read_joint(element, active: str, offset: np.ndarray, where: str, context) -> Joint:
    """The joint ``element`` of a body, its class defaults applied, placed by ``offset`` (the
    ``<frame>`` elements between it and its body)."""
    if element.tag == "freejoint":
        return Joint(element.get("name") or "", "floating", np.array([0.0, 0.0, 1.0]))
    attrs = attributes(element, "joint", context.classes, active)
    name = attrs.get("name") or ""
    at = f"{where} joint {name!r}"
    kind = attrs.get("type", "hinge")
    if kind not in KINDS:
        raise MeshtumbleError(f"{at}: type {kind!r} is not an MJCF joint type")
    axis = finite(floats(attrs.get("axis"), 3, f"{at}: axis", (0, 0, 1)), f"{at}: axis")
    if not np.any(axis):
        raise MeshtumbleError(f"{at}: axis is zero")
    position = finite(floats(attrs.get("pos"), 3, f"{at}: pos", (0, 0, 0)), f"{at}: pos")
    rotation = offset[:3, :3]
    axis = rotation @ (axis / np.linalg.norm(axis))
    position = rotation @ position + offset[:3, 3]
    span = _range(attrs, kind, at, context.compiler.degrees)
    damping, friction = (_number(attrs, key, at) for key in ("damping", "frictionloss"))
    forces = attrs.get("actuatorfrcrange")
    effort = None if forces is None else float(np.max(np.abs(floats(forces, 2, f"{at}: actuatorfrcrange"))))
    joint_kind = "continuous" if kind == "hinge" and span is None else KINDS[kind]
    return Joint(name, joint_kind, axis, span, position, damping, friction, effort)


def _range(attrs: dict[str, str], kind: str, at: str, degrees: bool) -> tuple[float, float] | None:
    """The joint's limits about the zero pose, or None when it is not limited."""
    limited = attrs.get("limited", "auto")
    if limited == "false" or "range" not in attrs or kind == "free":
        return None
    if limited not in ("true", "auto"):
        raise MeshtumbleError(f"{at}: limited={limited!r}: expected true, false or auto")
    low, high = finite(floats(attrs["range"], 2, f"{at}: range"), f"{at}: range")
    if low == high == 0.0 and limited == "auto":
        return None
    angular = kind in ("hinge", "ball")
    factor = math.pi / 180.0 if angular and degrees else 1.0
    ref = _number(attrs, "ref", at) * factor
    return (float(low * factor - ref), float(high * factor - ref))


def _number(attrs: dict[str, str], key: str, at: str) -> float:
    return float(finite(floats(attrs.get(key), 1, f"{at}: {key}", (0.0,)), f"{at}: {key}")[0])
