"""A part made of rigid copies of one mesh (:attr:`Part.instances`): its mass properties from the
copies in closed form, and the whole mesh only for what draws or exports every triangle.

A STEP assembly placing one product a thousand times is one tessellation at a thousand
placements. Its surface integrals are those of the mesh moved to each placement and summed
(:func:`meshtumble.core.brep.moved_integrals`: about the moved reference the first moment is
``R f`` and the second ``R S Rᵀ``, exact for any orthogonal ``R``; :func:`summed_integrals` shifts
each to the common reference by the parallel-axis terms), so nothing is copied to integrate or to
report. The stages that need the soup (the recording, the video, the glTF, the exports, an
assembly placing the part) call :func:`expanded_part`; extents come from the copies of the
mesh's convex hull (:func:`part_points`), which has the same extremes in every direction.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..core import mesh
from ..core.brep import moved_integrals
from ..core.triangles import summed_integrals
from .part import Part


def instanced_part(part: Part, placements: np.ndarray) -> Part:
    """``part`` (one copy, checked) as the ``k`` copies at ``placements`` (k, 4, 4), m.

    Its ``integrals`` become the copies' summed (closed form), ``bodies`` ``k`` times its own;
    ``brep`` is left as given (the caller's, already of all copies).
    """
    placements = np.asarray(placements, dtype=np.float64)
    moved = [moved_integrals(part.integrals, p[:3, :3], p[:3, 3]) for p in placements]
    return dataclasses.replace(
        part, integrals=summed_integrals(moved), bodies=part.bodies * len(placements), instances=placements
    )


def copies(part: Part) -> int:
    """How many copies of its mesh ``part`` is (1 without :attr:`Part.instances`)."""
    return 1 if part.instances is None else len(part.instances)


def expanded_part(part: Part) -> Part:
    """``part`` with every copy's vertices and faces (mirroring placements rewound), no
    ``instances``; ``part`` itself when it has none. Its integrals are kept (the copies', which
    those of the expanded mesh equal to rounding)."""
    if part.instances is None:
        return part
    n = len(part.vertices)
    vertices = np.concatenate([part.vertices @ p[:3, :3].T + p[:3, 3] for p in part.instances])
    faces = np.concatenate([_wound(part.faces, p) + i * n for i, p in enumerate(part.instances)])
    return dataclasses.replace(part, vertices=vertices, faces=faces, instances=None)


def _wound(faces: np.ndarray, placement: np.ndarray) -> np.ndarray:
    return faces[:, ::-1] if np.linalg.det(placement[:3, :3]) < 0 else faces


def expanded_analysis(analysis):
    """``analysis`` (a :class:`meshtumble.massprops.Analysis`) with :func:`expanded_part` of its part."""
    if getattr(analysis.part, "instances", None) is None:
        return analysis
    return dataclasses.replace(analysis, part=expanded_part(analysis.part))


def part_points(part: Part) -> np.ndarray:
    """Points (N, 3), m, with the extremes of ``part`` in every direction: its vertices, or
    :func:`meshtumble.core.mesh.copies_extremes` of its copies."""
    return part.vertices if part.instances is None else mesh.copies_extremes(part.vertices, part.instances)
