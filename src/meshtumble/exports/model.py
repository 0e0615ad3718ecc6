"""What every export format writes: one rigid body, its inertial block and its meshes.

:func:`rigid_body` turns an :class:`meshtumble.massprops.Analysis` into a :class:`RigidBody`: the
body frame is the part's own frame (its file's origin and axes; an assembly's frame for an
assembly), the inertial block sits at the centre of mass with the centroidal tensor in body axes,
and each part keeps its own mesh (vertices in metres, body frame). Products of inertia are in the
tensor convention, ``Ixy = −∫ x y dm``: the off-diagonal entries of the inertia matrix, which is
what MJCF's ``fullinertia``, URDF's and SDF's ``ixy``, ``ixz``, ``iyz`` hold.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from ..massprops import Analysis


@dataclass(frozen=True, eq=False)
class BodyMesh:
    """One mesh of the body.

    Attributes
    ----------
    name : str
        Safe ASCII name, unique in the body (also the mesh file's stem).
    label : str
        The part's own name (shown where a format allows free text).
    vertices : (V, 3) float64 array, m
        Body frame.
    faces : (F, 3) int64 array
        Counter-clockwise seen from outside.
    color : (3,) float
        RGB in [0, 1].
    """

    name: str
    label: str
    vertices: np.ndarray = field(repr=False)
    faces: np.ndarray = field(repr=False)
    color: tuple[float, ...] = (0.62, 0.66, 0.72)

    @property
    def triangles(self) -> np.ndarray:
        """(F, 3, 3) corners, m."""
        return self.vertices[self.faces]


@dataclass(frozen=True, eq=False)
class RigidBody:
    """One rigid body as the export formats describe it, SI, body frame = the part's frame.

    Attributes
    ----------
    name : str
        Safe ASCII name of the model and its body.
    label : str
        The part's or assembly's own name.
    mass : float, kg
    centroid : (3,) float, m
        Centre of mass in the body frame (the inertial block's origin).
    inertia : (3, 3) float, kg·m²
        Centroidal inertia tensor in body axes, tensor convention (``inertia[0, 1] = −∫ x y dm``).
    meshes : tuple of BodyMesh
        The part's mesh, or each part's of an assembly, in its order.
    material : str
        What it is made of (a comment in the model file).
    timestep : float or None
        s: the run's sample spacing, for a body exported from a run folder (the model's step).
    omega0 : (3,) float or None
        rad/s, body (part) axes: the run's initial angular velocity, its centre of mass at rest
        (the model's initial state, a MuJoCo keyframe); None: a body at rest.
    """

    name: str
    label: str
    mass: float
    centroid: np.ndarray
    inertia: np.ndarray
    meshes: tuple[BodyMesh, ...]
    material: str = ""
    timestep: float | None = None
    omega0: np.ndarray | None = None

    def free_velocity(self) -> np.ndarray:
        """(6,) the free joint's velocity at t = 0 (MuJoCo's ``qvel``): the body origin's linear
        velocity, m/s, world axes (= body axes at t = 0), and ω, rad/s, body axes. The centre of
        mass is at rest, so the origin moves as ω × (0 − c) = c × ω."""
        omega = np.zeros(3) if self.omega0 is None else np.asarray(self.omega0, dtype=float)
        return np.concatenate([np.cross(self.centroid, omega), omega])

    def inertia_entries(self) -> dict[str, float]:
        """``ixx, iyy, izz, ixy, ixz, iyz``: the matrix entries (tensor convention), kg·m²."""
        i = self.inertia
        keys = {"ixx": (0, 0), "iyy": (1, 1), "izz": (2, 2), "ixy": (0, 1), "ixz": (0, 2), "iyz": (1, 2)}
        return {key: float(i[index]) for key, index in keys.items()}


def safe_name(text: str, fallback: str = "part") -> str:
    """``text`` with every character but ASCII letters, digits, ``-`` and ``_`` made ``_``
    (a name that any XML consumer and any file system takes); ``fallback`` if nothing is left."""
    safe = "".join(c if c.isascii() and (c.isalnum() or c in "-_") else "_" for c in text).strip("_")
    return safe or fallback


def unique_names(names: list[str]) -> list[str]:
    """:func:`safe_name` of each, told apart by ``_2``, ``_3`` in order where two coincide."""
    out: list[str] = []
    for name in names:
        base, n = safe_name(name), 1
        while (base if n == 1 else f"{base}_{n}") in out:
            n += 1
        out.append(base if n == 1 else f"{base}_{n}")
    return out


def rigid_body(analysis: Analysis) -> RigidBody:
    """The :class:`RigidBody` of ``analysis`` (a :class:`meshtumble.massprops.Analysis`).

    A part: its mesh as loaded (metres, its file's frame). An assembly: each component's mesh,
    already placed in assembly coordinates, with its palette color; point masses add to the
    inertial block only (they have no mesh).
    """
    from ..cad.facets import warn_untessellated
    from ..geometry.instances import expanded_analysis
    from ..outputs import PART_COLOR
    from ..record import palette_color, run_name

    warn_untessellated(analysis, "the exported meshes")
    analysis = expanded_analysis(analysis)  # every copy of an instanced part
    p = analysis.properties
    assembly = analysis.assembly
    if assembly is None:
        part = analysis.part
        pieces = [(part.name, part.vertices, part.faces, tuple(PART_COLOR))]
    else:
        pieces = [
            (c.name, c.part.vertices, c.part.faces, tuple(float(x) / 255.0 for x in palette_color(index)))
            for index, c in enumerate(assembly.components)
        ]
    names = unique_names([piece[0] for piece in pieces])
    meshes = tuple(
        BodyMesh(name, label, np.asarray(v, dtype=float), np.asarray(f, dtype=np.int64), color)
        for name, (label, v, f, color) in zip(names, pieces)
    )
    label = run_name(analysis)
    return RigidBody(
        name=safe_name(label),
        label=label,
        mass=float(p.mass),
        centroid=np.asarray(p.centroid, dtype=float),
        inertia=_symmetric(np.asarray(p.inertia_centroid, dtype=float)),
        meshes=meshes,
        material=analysis.material.name,
    )


def _symmetric(tensor: np.ndarray) -> np.ndarray:
    """``tensor`` made exactly symmetric (its products are summed in either order, differing in
    the last bits); the formats write one triangle of it."""
    return 0.5 * (tensor + tensor.T)
