"""What a robot description is read into: links, their declared inertials and their geometry,
each link placed in its parent's frame (SI: metres, kilograms, radians)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

#: the primitive shapes of URDF and MJCF, in closed form (:mod:`meshtumble.core.primitives`)
PRIMITIVES = ("box", "cylinder", "sphere", "capsule", "ellipsoid")


@dataclass(frozen=True, eq=False)
class Geometry:
    """One ``<visual>``/``<collision>`` of a URDF link or one ``<geom>`` of an MJCF body.

    Attributes
    ----------
    kind : str
        ``"mesh"`` or one of :data:`PRIMITIVES`.
    role : str
        ``"visual"`` or ``"collision"`` (MJCF: a geom that collides with nothing,
        ``contype="0" conaffinity="0"``, is visual).
    label : str
        How a message names it: its name, else its mesh file or kind and its position in the link.
    size : tuple of float
        A primitive's dimensions, m: box full edge lengths (3); cylinder and capsule radius and
        cylinder length; sphere radius; ellipsoid semi-axes (3). Empty for a mesh.
    pose : ndarray, shape (4, 4)
        Its frame in the link's frame (for a mesh, after ``scale``, MJCF's ``refpos``/``refquat`` included).
    mesh : Path or None
        The mesh file, resolved (None for a primitive, or when it could not be resolved).
    scale : ndarray, shape (3,)
        Of the mesh's coordinates, applied first (``<mesh scale>``).
    written : str
        The file name as the description writes it (``package://...``), for messages.
    problem : str or None
        Why it cannot be used (an unresolvable ``package://``, a missing file), found while reading.
    mass, density : float or None
        MJCF's ``mass``/``density`` of the geom when it is to be weighed by MuJoCo's own rule.
    counted : bool
        Whether MuJoCo would count it in the body's inertia (group in ``inertiagrouprange``, mass
        not zero); always true in a URDF.
    inline : tuple or None
        An MJCF mesh asset's own vertices (n, 3) and faces (m, 3) or None (MuJoCo then takes their
        convex hull), in the asset's coordinates before ``scale``; None for a mesh file.
    """

    kind: str
    role: str
    label: str
    pose: np.ndarray = field(repr=False)
    size: tuple[float, ...] = ()
    mesh: Path | None = None
    scale: np.ndarray = field(default_factory=lambda: np.ones(3), repr=False)
    written: str = ""
    problem: str | None = None
    mass: float | None = None
    density: float | None = None
    counted: bool = True
    inline: tuple | None = field(default=None, repr=False)


@dataclass(frozen=True, eq=False)
class Inertial:
    """A declared inertial, in the link's frame.

    Attributes
    ----------
    mass : float
        kg (as written: may be NaN or not positive, see ``problem``).
    com : ndarray, shape (3,)
        m, link frame.
    inertia : ndarray, shape (3, 3)
        About ``com``, link axes (the file's inertial frame rotated into them), kg·m², tensor convention.
    problem : str or None
        Why it is not a valid inertial (NaN, mass not positive, moments not those of a body).
    """

    mass: float
    com: np.ndarray
    inertia: np.ndarray
    problem: str | None = None


#: joint kinds, named as URDF names them (MJCF's hinge is ``revolute`` with a range, else
#: ``continuous``; slide ``prismatic``; free ``floating``; ball ``ball``)
JOINT_KINDS = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar", "ball")


@dataclass(frozen=True, eq=False)
class Joint:
    """The joint that moves a link relative to its parent, in the link's frame.

    Attributes
    ----------
    name : str
    kind : str
        One of :data:`JOINT_KINDS`.
    axis : ndarray, shape (3,)
        Unit axis in the link's frame (URDF's ``<axis>``, MJCF's ``axis``).
    range : tuple of float or None
        ``(lower, upper)`` about the zero pose (rad, or m for a prismatic joint); None: unlimited.
    position : ndarray, shape (3,)
        Where the axis passes, m, link frame (MJCF's joint ``pos``; a URDF joint's is the link's origin).
    damping, friction : float
        N·m·s/rad (N·s/m) and N·m (N): URDF's ``<dynamics damping friction>``, MJCF's ``damping``/``frictionloss``.
    effort : float or None
        URDF's ``<limit effort>`` (MJCF's ``actuatorfrcrange``, symmetric), N·m or N.
    """

    name: str
    kind: str
    axis: np.ndarray = field(default_factory=lambda: np.array([1.0, 0.0, 0.0]), repr=False)
    range: tuple[float, float] | None = None
    position: np.ndarray = field(default_factory=lambda: np.zeros(3), repr=False)
    damping: float = 0.0
    friction: float = 0.0
    effort: float | None = None


@dataclass(frozen=True, eq=False)
class Link:
    """A URDF link or an MJCF body.

    Attributes
    ----------
    name : str
    parent : str or None
        The parent link's name (None for a root, or a body of MJCF's world).
    pose : ndarray, shape (4, 4)
        Its frame in the parent's (the joint's ``<origin>``; MJCF's body ``pos``/orientation) at the zero pose.
    inertial : Inertial or None
        As declared (None: the file declares none).
    geometries : tuple of Geometry
    element : object
        Its XML element (lxml), for the export.
    joints : tuple of Joint
        What moves it relative to its parent (URDF: one, ``fixed`` included; MJCF: its body's
        joints, none for a body welded to its parent).
    """

    name: str
    parent: str | None
    pose: np.ndarray = field(repr=False)
    inertial: Inertial | None
    geometries: tuple[Geometry, ...] = ()
    element: Any = field(default=None, repr=False, compare=False)
    joints: tuple[Joint, ...] = ()


@dataclass(frozen=True, eq=False)
class Robot:
    """A robot description read.

    Attributes
    ----------
    name : str
    format : str
        ``"urdf"`` or ``"mjcf"``.
    source : Path
        The file.
    links : tuple of Link
        In the order of the file (MJCF: depth first); every parent precedes its children.
    document : object
        The parsed XML tree (lxml ``_ElementTree``; MJCF's with its includes expanded), for the export.
    mesh_references : tuple of (element, attribute, Path or None)
        Every XML attribute that names a mesh file and the file it resolved to, for the export.
    """

    name: str
    format: str
    source: Path
    links: tuple[Link, ...]
    document: Any = field(repr=False, compare=False)
    mesh_references: tuple = field(default=(), repr=False, compare=False)

    def link(self, name: str) -> Link:
        """The link called ``name``; a one-line refusal listing some names if there is none."""
        from ..errors import MeshtumbleError

        for link in self.links:
            if link.name == name:
                return link
        shown = ", ".join(repr(link.name) for link in self.links[:8]) + (", ..." if len(self.links) > 8 else "")
        raise MeshtumbleError(f"{self.source}: no link named {name!r} (links: {shown})")

    def world_poses(self) -> dict[str, np.ndarray]:
        """Each link's (4, 4) pose in the root's frame at the zero pose (forward kinematics)."""
        poses: dict[str, np.ndarray] = {}
        for link in self.links:  # parents first
            base = np.eye(4) if link.parent is None else poses[link.parent]
            poses[link.name] = base @ link.pose
        return poses
