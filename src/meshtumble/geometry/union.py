"""``--union``: overlapping solids merged by manifold3d's boolean union.

:func:`united` returns the merged surface; :func:`~meshtumble.geometry.checks.checked_part`, which
called it, checks that surface again from scratch and :func:`noted` adds what the union did to the
checked part's warnings.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from ..errors import MeshtumbleError
from ..units import LENGTH_M
from .part import Part


@dataclass(frozen=True)
class United:
    """The surface :func:`united` made.

    Attributes
    ----------
    vertices : (V, 3) float64 array, m
    faces : (F, 3) int64 array
        Wound outwards.
    bodies : int
        How many bodies were united.
    volume_before : float, m³
        Their volumes added body by body (what the union replaces).
    """

    vertices: np.ndarray
    faces: np.ndarray
    bodies: int
    volume_before: float


def united(vertices, faces, labels, body_volumes, nesting, windings, *, where) -> United:
    """The surface of the part with its overlapping solids merged by manifold3d's boolean union
    (``--union``), to be checked again from scratch.

    Each body becomes the region it bounds, wound outwards; a body's region is united with the
    regions of the bodies inside it wound the same way and loses those wound against it
    (recursively, so a solid inside a cavity stays solid); the outermost regions are united.

    Parameters
    ----------
    vertices : (V, 3) float64 array, m
    faces : (F, 3) int64 array
    labels : (F,) int array
        Body of each face.
    body_volumes : (B,) float64 array, m³
        Signed volume of each body (negative: wound inwards).
    nesting, windings
        :func:`~meshtumble.core.nesting.body_nesting` and
        :func:`~meshtumble.core.nesting.interpret_windings` of the bodies.
    where : str
        What a refusal names.
    """
    import manifold3d

    count = len(body_volumes)
    children: list[list[int]] = [[] for _ in range(count)]
    for body, parent in enumerate(nesting.parent):
        if parent >= 0:
            children[parent].append(body)
    order = np.argsort(labels, kind="stable")
    starts = np.searchsorted(labels[order], np.arange(count + 1))
    regions = []
    for body in range(count):
        body_faces = faces[order[starts[body] : starts[body + 1]]]
        if body_volumes[body] < 0:
            body_faces = body_faces[:, [0, 2, 1]]
        used, local = np.unique(body_faces, return_inverse=True)
        solid = manifold3d.Manifold(
            manifold3d.Mesh64(
                vert_properties=np.ascontiguousarray(vertices[used], dtype=np.float64),
                tri_verts=np.ascontiguousarray(local.reshape(-1, 3), dtype=np.uint64),
            )
        )
        status = solid.status()
        if status != manifold3d.Error.NoError:
            raise MeshtumbleError(
                f"{where}: cannot --union: body {body + 1} of {count} is not a "
                f"valid solid for manifold3d ({status.name})"
            )
        regions.append(solid)

    def region(body: int):
        result = regions[body]
        for child in children[body]:
            if windings.overlapping[child]:
                result = result + region(child)
        for child in children[body]:
            if windings.cavity[child]:
                result = result - region(child)
        return result

    roots = [region(int(root)) for root in np.flatnonzero(nesting.parent < 0)]
    whole = roots[0]
    for other in roots[1:]:
        whole = whole + other
    merged = whole.to_mesh64()
    new_vertices = np.asarray(merged.vert_properties, dtype=np.float64)[:, :3]
    new_faces = np.asarray(merged.tri_verts, dtype=np.int64)
    return United(np.ascontiguousarray(new_vertices), new_faces, count, float(np.sum(np.abs(body_volumes))))


def noted(part: Part, union: United, warnings) -> Part:
    """``part``, the checked surface of ``union``, with the warnings before the union (``warnings``),
    a note of what the union did, and its own warnings, in that order."""
    unit_length = LENGTH_M[part.units]
    note = (
        f"united {union.bodies} bodies with manifold3d's boolean union (--union): volume "
        f"{union.volume_before / unit_length**3:.6g} {part.units}³ counted body by body, "
        f"{part.integrals.volume / unit_length**3:.6g} {part.units}³ united"
    )
    return dataclasses.replace(part, warnings=(*warnings, note, *part.warnings))
