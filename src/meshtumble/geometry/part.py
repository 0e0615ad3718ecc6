"""What the geometry stage hands on: :class:`Part`, a checked closed surface in metres with its
surface integrals."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ..core import mesh
from ..core.brep import BrepSummary
from ..core.triangles import SurfaceIntegrals, face_integrals


def surface_integrals(vertices: np.ndarray, faces: np.ndarray) -> SurfaceIntegrals:
    """Area, volume, first and second moments of a surface, about its bounding-box centre.

    Parameters
    ----------
    vertices : (V, 3) float64 array, m
    faces : (F, 3) int64 array

    Returns
    -------
    SurfaceIntegrals
        In metres (area m², volume m³, moments m⁴ and m⁵), ``reference`` the bounding-box centre.
    """
    low, high = mesh.bounding_box(vertices)
    return face_integrals(vertices, 0.5 * (low + high), faces=faces).integrals


@dataclass(frozen=True, eq=False)
class Part:
    """A closed triangle surface in metres, ready to integrate.

    Attributes
    ----------
    name : str
        The built-in shape's name, else the file stem.
    source : str
        The path as given, or ``"built-in"``.
    units : str
        Length unit of the source (a key of :data:`meshtumble.units.LENGTH_M`); reports print it.
    units_source : str
        Where ``units`` came from: ``"file"`` (declared by the file: 3MF ``unit``, glTF metres),
        ``"option"`` (given by the caller) or ``"default"`` (neither: mm).
    vertices : (V, 3) float64 array, m
    faces : (F, 3) int64 array
        Counter-clockwise seen from outside (winding fixed per body); degenerate faces removed.
    bodies : int
        Connected pieces (faces sharing vertices); their mass properties add.
    inverted_fixed : int
        Bodies whose winding was reversed.
    degenerate : int
        Zero-area triangles dropped.
    closed : bool
        Whether the surface passed the closed-surface test (always true unless loaded with
        ``allow_open=True``).
    warnings : tuple of str
        Sentences for the user about what may change a number, e.g. ``"reversed the winding of
        1 of 2 bodies"``.
    segments : int or None
        Tessellation of a built-in shape (``None`` for a mesh file), so a run can be repeated.
    integrals : SurfaceIntegrals
        Area, volume, first and second moments (m) of ``vertices[faces]``, keyword only: the
        checks sum them on the way (so ``massprops.analyze`` makes no second pass over the
        faces); :func:`surface_integrals` computes them for other vertices or faces (a
        ``dataclasses.replace`` that changes the surface must pass its own).
    brep : BrepSummary or None
        For a part read from a B-rep (STEP, IGES, BREP): its exact integrals (m) and how they
        and the tessellation ``vertices``/``faces`` were made; keyword only. Its mass properties
        come from these (:attr:`mass_integrals`), ``integrals`` then measure the tessellation.
    color : tuple of 3 float or None
        Its RGB color in [0, 1] where the file gives one (a STEP or IGES product's); keyword only.
    notes : tuple of str
        Routine repairs that change no number beyond round-off (a vertex weld within the
        tolerance, zero-area triangles dropped); keyword only. Reports print them as notes.
    overlap : float
        m³: the volume its mass properties count wrongly where its surfaces cross (counted
        volume − the solid's; positive: counted more than once, negative: a region wound inside
        out counted negatively); 0.0 when none; keyword only.
    method : str
        How the solid was made of the surface: ``"exact"`` (as it is), ``"united"`` (its
        crossings resolved, ``--union``), or an open surface's method; keyword only.
    error_bound_rel : float or None
        Bound of the relative error of its volume where ``method`` is not exact; keyword only.
    instances : (k, 4, 4) float64 array or None
        When given, the part is ``k`` rigid copies of ``vertices``/``faces`` (a product placed
        ``k`` times by a STEP assembly): copy ``i`` is the mesh at ``instances[i]`` (on column
        vectors, translation m); ``integrals``, ``brep``, ``bodies`` are those of all copies.
        What needs every triangle takes :func:`meshtumble.geometry.instances.expanded_part`;
        keyword only.
    """

    name: str
    source: str
    units: str
    vertices: np.ndarray = field(repr=False)
    faces: np.ndarray = field(repr=False)
    units_source: str = "default"
    bodies: int = 1
    inverted_fixed: int = 0
    degenerate: int = 0
    closed: bool = True
    warnings: tuple[str, ...] = ()
    segments: int | None = None
    integrals: SurfaceIntegrals = field(kw_only=True, repr=False)
    brep: BrepSummary | None = field(default=None, kw_only=True, repr=False)
    color: tuple[float, float, float] | None = field(default=None, kw_only=True, repr=False)
    notes: tuple[str, ...] = field(default=(), kw_only=True)
    overlap: float = field(default=0.0, kw_only=True)
    method: str = field(default="exact", kw_only=True)
    error_bound_rel: float | None = field(default=None, kw_only=True)
    instances: np.ndarray | None = field(default=None, kw_only=True, repr=False)

    @property
    def mass_integrals(self) -> SurfaceIntegrals:
        """The integrals its mass properties come from: the B-rep's if it has one (exact), else
        its surface's."""
        return self.integrals if self.brep is None else self.brep.integrals

    @cached_property
    def triangles(self) -> np.ndarray:
        """(F, 3, 3) float64 corners in metres, read-only, of every copy when the part has
        :attr:`instances`; computed once, then kept."""
        triangles = self.vertices[self.faces]
        if self.instances is not None:
            triangles = np.concatenate([mesh.placed_corners(triangles, placement) for placement in self.instances])
        triangles.setflags(write=False)
        return triangles
