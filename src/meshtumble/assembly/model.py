"""What an assembly is once loaded: placed parts with their materials, and point masses.

Everything in SI and in assembly coordinates: a part's vertices are already placed
(``p -> R p + t``), so its surface integrals are those of the placed surface and the assembly's
totals are plain sums (the tensor about the assembly origin is additive; the centroid tensor
follows by the parallel-axis theorem). Products of inertia in the tensor convention.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..geometry import Part
from ..materials import Material


@dataclass(frozen=True, eq=False)
class Component:
    """One placed part of an assembly.

    Attributes
    ----------
    name : str
        Unique within the assembly.
    part : Part
        The checked surface, vertices in assembly coordinates (m), already placed.
    material : Material
        What it is made of. For a mass override, ``density`` is the given mass over the part's
        volume and ``source`` says so (as Inventor's override).
    rotation : ndarray, shape (3, 3)
        R of the placement ``p -> R p + t`` (proper rotation, det +1).
    translation : ndarray, shape (3,)
        t of the placement, m.
    mass_override : float or None
        The mass given instead of a material, kg.
    """

    name: str
    part: Part
    material: Material
    rotation: np.ndarray = field(default_factory=lambda: np.eye(3), repr=False)
    translation: np.ndarray = field(default_factory=lambda: np.zeros(3), repr=False)
    mass_override: float | None = None


@dataclass(frozen=True, eq=False)
class PointMass:
    """A concentrated mass (a battery, a fastener too small to mesh).

    Attributes
    ----------
    name : str
    mass : float
        kg, positive.
    at : ndarray, shape (3,)
        Position in assembly coordinates, m.
    """

    name: str
    mass: float
    at: np.ndarray


@dataclass(frozen=True, eq=False)
class Assembly:
    """Placed components and point masses, taken together as one rigid body.

    Attributes
    ----------
    name : str
        The assembly's name (the TOML's ``name``, else the file stem).
    source : str
        The assembly file (TOML or scene file) it was read from.
    units : str
        The assembly's length unit (for positions in its file and in reports).
    components : tuple of Component
    point_masses : tuple of PointMass
    warnings : tuple of str
        What holds for the assembly as a whole: parts that overlap (:mod:`.overlaps`).
    """

    name: str
    source: str
    units: str
    components: tuple[Component, ...]
    point_masses: tuple[PointMass, ...] = ()
    warnings: tuple[str, ...] = ()

    def merged_vertices_faces(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """All components' meshes as one: vertices (V, 3) m, faces (F, 3), and the component
        index of each vertex (V,) (for colors in recordings)."""
        vertices, faces, owner, offset = [], [], [], 0
        for index, component in enumerate(self.components):
            v, f = component.part.vertices, component.part.faces
            vertices.append(v)
            faces.append(f + offset)
            owner.append(np.full(len(v), index, dtype=np.int64))
            offset += len(v)
        if not vertices:
            return np.empty((0, 3)), np.empty((0, 3), dtype=np.int64), np.empty(0, dtype=np.int64)
        return np.concatenate(vertices), np.concatenate(faces), np.concatenate(owner)
