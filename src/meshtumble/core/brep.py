"""What an exact B-rep integration gives, as numbers: :class:`BrepSummary`, and the moves of a
:class:`~meshtumble.core.triangles.SurfaceIntegrals` that a part's placement and unit apply.

OpenCASCADE's ``BRepGProp`` integrates the solid itself (its surfaces, not a tessellation): it
returns the volume, the area, the centre of mass and the matrix of inertia about it for unit
density. :func:`integrals_from_properties` turns those into the same :class:`SurfaceIntegrals` a
triangle mesh gives, so everything after the reader (units, placements, assemblies, materials)
treats both alike. No OpenCASCADE here: numpy in, frozen dataclasses out.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from .triangles import SurfaceIntegrals, summed_integrals


def integrals_from_properties(
    volume: float, area: float, centroid: np.ndarray, inertia_centroid: np.ndarray
) -> SurfaceIntegrals:
    """The integrals of a solid from its unit-density mass properties, about its centroid.

    Parameters
    ----------
    volume : float
        L³.
    area : float
        L².
    centroid : (3,) array, L
    inertia_centroid : (3, 3) array, L⁵
        ``∫ (r·r E − r rᵀ) dV`` about the centroid (unit density; tensor convention, the diagonal
        positive, ``Ixy = −∫ x y dV``).

    Returns
    -------
    SurfaceIntegrals
        ``reference`` the centroid, ``first`` zero, ``second = ∫ r rᵀ dV = tr(I)/2·E − I``.
    """
    inertia = np.asarray(inertia_centroid, dtype=np.float64)
    inertia = 0.5 * (inertia + inertia.T)
    second = 0.5 * np.trace(inertia) * np.eye(3) - inertia
    return SurfaceIntegrals(
        reference=np.array(centroid, dtype=np.float64),
        area=float(area),
        volume=float(volume),
        first=np.zeros(3),
        second=second,
    )


def scaled_integrals(integrals: SurfaceIntegrals, factor: float) -> SurfaceIntegrals:
    """``integrals`` of the solid scaled by ``factor`` about the origin (a change of length unit):
    lengths × f, area × f², volume × f³, first moments × f⁴, second × f⁵."""
    f = float(factor)
    return SurfaceIntegrals(
        integrals.reference * f, integrals.area * f**2, integrals.volume * f**3, integrals.first * f**4,
        integrals.second * f**5,
    )  # fmt: skip


def moved_integrals(integrals: SurfaceIntegrals, rotation: np.ndarray, translation: np.ndarray) -> SurfaceIntegrals:
    """``integrals`` of the solid moved by ``p -> R p + t`` (exact): about the moved reference
    ``R c + t`` the volume and area are unchanged, the first moment is ``R f``, the second ``R S Rᵀ``.

    Parameters
    ----------
    integrals : SurfaceIntegrals
    rotation : (3, 3) array
        R, a proper rotation.
    translation : (3,) array
        t, in the integrals' length unit.
    """
    rotation = np.asarray(rotation, dtype=np.float64)
    return SurfaceIntegrals(
        rotation @ integrals.reference + np.asarray(translation, dtype=np.float64),
        integrals.area,
        integrals.volume,
        rotation @ integrals.first,
        rotation @ integrals.second @ rotation.T,
    )


@dataclass(frozen=True)
class BrepSummary:
    """A part's exact integrals from its B-rep, and how they and its tessellation were made.

    Attributes
    ----------
    integrals : SurfaceIntegrals
        Exact (to ``error``) volume integrals of the solids, in a length unit L (the reader's: the
        file's unit; metres on a :class:`~meshtumble.geometry.Part`).
    solids : int
        Solids integrated (summed).
    faces : int
        B-rep faces of those solids.
    tolerance : float
        Relative tolerance asked of the adaptive Gauss integration (per face, on the volume).
    error : float
        The integration's own estimate of the relative error it reached, for the whole part.
    linear_deflection : float
        Largest distance (L) of the tessellation from the surfaces it stands for.
    angular_deflection : float
        Largest angle (rad) between the normals of neighbouring facets of a curved face.
    overlap : float
        L³: the volume this part's solids share with one another and with the solids of the
        parts before it in its file (pairwise common volumes, exact), counted twice in
        ``integrals``; 0.0 when none overlap (summed over parts, it is the file's).
    untessellated : tuple of str
        The faces its tessellation lacks (BRepMesh gave them no triangles), one entry per part,
        e.g. ``"face 11 of 93"`` or ``"part 'Mount': faces 1, 67 of 1011"``; empty when it has
        them all. The integrals are exact all the same; what needs triangles says so.
    """

    integrals: SurfaceIntegrals
    solids: int
    faces: int
    tolerance: float
    error: float
    linear_deflection: float
    angular_deflection: float
    overlap: float = 0.0
    untessellated: tuple[str, ...] = ()

    #: what the JSON's ``brep.method`` says
    method: ClassVar[str] = "brep"

    def scaled(self, factor: float) -> BrepSummary:
        """The same summary with lengths multiplied by ``factor`` (a change of unit)."""
        return dataclasses.replace(
            self,
            integrals=scaled_integrals(self.integrals, factor),
            linear_deflection=self.linear_deflection * factor,
            overlap=self.overlap * float(factor) ** 3,
        )

    def moved(self, rotation: np.ndarray, translation: np.ndarray) -> BrepSummary:
        """The same summary for the solid moved by ``p -> R p + t`` (:func:`moved_integrals`)."""
        return dataclasses.replace(self, integrals=moved_integrals(self.integrals, rotation, translation))


def combined(summaries: list[BrepSummary] | tuple[BrepSummary, ...]) -> BrepSummary:
    """Several parts' summaries taken together (one length unit): integrals summed, counts
    added, the loosest tolerance, error and deflections kept."""
    return BrepSummary(
        integrals=summed_integrals([s.integrals for s in summaries]),
        solids=sum(s.solids for s in summaries),
        faces=sum(s.faces for s in summaries),
        tolerance=max(s.tolerance for s in summaries),
        error=max(s.error for s in summaries),
        linear_deflection=max(s.linear_deflection for s in summaries),
        angular_deflection=max(s.angular_deflection for s in summaries),
        overlap=sum(s.overlap for s in summaries),
        untessellated=tuple(dict.fromkeys(entry for s in summaries for entry in s.untessellated)),
    )


#: how far a tessellation's volume may lie from its B-rep's, in units of area × linear deflection
#: (each facet lies within the deflection of its surface, so the volumes differ by at most about
#: A·δ; OpenCASCADE checks the deflection at sample points, hence the margin)
GAP_FACTOR = 10.0


def tessellation_gap(mesh_volume: float, brep: BrepSummary) -> float | None:
    """The relative difference of a tessellation's volume from its B-rep's when it exceeds what the
    deflection allows (``GAP_FACTOR · A · δ``, and 1e-9 of the volume for rounding), else None.

    A B-rep whose faces are missing, repeated or turned the wrong way integrates to a volume its
    own facets (checked and repaired as a mesh) do not enclose: this is how that is found.

    Parameters
    ----------
    mesh_volume : float
        L³, of the checked tessellation.
    brep : BrepSummary
        In the same length unit.
    """
    exact = brep.integrals.volume
    allowed = GAP_FACTOR * brep.integrals.area * brep.linear_deflection + 1e-9 * abs(exact)
    gap = mesh_volume - exact
    if abs(gap) <= allowed:
        return None
    return gap / exact if exact else float("inf")
