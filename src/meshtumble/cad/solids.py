"""A part's solids, checked and integrated exactly (``BRepGProp``).

What is not a closed solid is dealt with as the mesh checks deal with open or inverted surfaces:
a shell that does not close, or faces that bound nothing, are refused (the mass properties of an
open surface mean nothing); a closed shell outside any solid is made a solid (with a note); a solid
whose faces point inwards (negative volume) is turned round (with a warning, as a mesh's
inverted body is).
"""

from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.brep import BrepSummary, integrals_from_properties
from ..core.triangles import summed_integrals
from ..errors import MeshtumbleError
from ..outputs.beside import started


@dataclass(frozen=True, eq=False)
class CheckedSolids:
    """A part's solids ready to integrate and mesh.

    Attributes
    ----------
    solids : list of TopoDS_Solid
        Oriented outwards, mm.
    compound : TopoDS_Compound
        The same solids as one shape (what is tessellated).
    faces : int
        B-rep faces of the solids.
    warnings : tuple of str
    volumes : tuple of float
        Each solid's volume, mm³, once integrated (empty before).
    """

    solids: list
    compound: Any
    faces: int
    warnings: tuple[str, ...] = ()
    volumes: tuple[float, ...] = ()


def _explore(shape, kind, avoid=None) -> list:
    from OCP.TopExp import TopExp_Explorer

    explorer = TopExp_Explorer(shape, kind) if avoid is None else TopExp_Explorer(shape, kind, avoid)
    found = []
    while explorer.More():
        found.append(explorer.Current())
        explorer.Next()
    return found


def _free_edges(shell) -> int:
    """Edges of ``shell`` bounding one face only (seams and degenerate edges aside)."""
    from OCP.ShapeAnalysis import ShapeAnalysis_Shell
    from OCP.TopAbs import TopAbs_EDGE

    analysis = ShapeAnalysis_Shell()
    analysis.LoadShells(shell)
    analysis.CheckOrientedShells(shell, True)  # its result is about misoriented edges; True: free ones too
    return len(_explore(analysis.FreeEdges(), TopAbs_EDGE)) if analysis.HasFreeEdges() else 0


def count_faces(shape) -> int:
    """The faces of ``shape`` (each time a face is used; cheap: no geometry is evaluated)."""
    from OCP.TopAbs import TopAbs_FACE

    return len(_explore(shape, TopAbs_FACE))


def check_solids(shape, where: str) -> CheckedSolids:
    """The solids of ``shape``; closed free shells made solids; open ones and free faces refused.

    Raises
    ------
    MeshtumbleError
        ``"<where>: <cause>"``: an open shell (with its count of free edges), faces that bound no
        shell, or no solid at all.
    """
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeSolid
    from OCP.TopAbs import TopAbs_FACE, TopAbs_SHELL, TopAbs_SOLID
    from OCP.TopoDS import TopoDS

    notes: list[str] = []
    solids = [TopoDS.Solid(s) for s in _explore(shape, TopAbs_SOLID)]
    empty = sum(1 for s in solids if count_faces(s) == 0)
    if empty and empty < len(solids):  # one with no face at all encloses nothing: left out, said
        solids = [s for s in solids if count_faces(s) > 0]
        notes.append(f"skipped {empty} empty solid{'s' if empty > 1 else ''} (no faces)")
    for index, solid in enumerate(solids):
        for shell in _explore(solid, TopAbs_SHELL):
            free = _free_edges(shell)
            if free:
                raise MeshtumbleError(
                    f"{where}: solid {index + 1} of {len(solids)} is bounded by an open shell "
                    f"({free} free edge{'s' if free > 1 else ''}): not a closed solid"
                )
    free_shells = [TopoDS.Shell(s) for s in _explore(shape, TopAbs_SHELL, TopAbs_SOLID)]
    for index, shell in enumerate(free_shells):
        free = _free_edges(shell)
        if free:
            raise MeshtumbleError(
                f"{where}: shell {index + 1} of {len(free_shells)} is open "
                f"({free} free edge{'s' if free > 1 else ''}): not a closed solid (its mass properties mean nothing)"
            )
        solids.append(BRepBuilderAPI_MakeSolid(shell).Solid())
    if free_shells:
        notes.append(
            f"made solids of {len(free_shells)} closed shell{'s' if len(free_shells) > 1 else ''} outside any solid"
        )
    free_faces = _explore(shape, TopAbs_FACE, TopAbs_SHELL)
    if free_faces:
        raise MeshtumbleError(
            f"{where}: {len(free_faces)} face{'s' if len(free_faces) > 1 else ''} outside any shell: "
            f"an open surface, not a closed solid"
        )
    if not solids:
        raise MeshtumbleError(f"{where}: holds no solid (no closed shell)")
    faces = sum(count_faces(s) for s in solids)
    return CheckedSolids(solids, compound_of(solids), faces, tuple(notes))


#: the coarsest spacing of float64 coordinates taken, as a fraction of a solid's size: farther
#: from the origin its corners are rounded by more (a 10 mm box 1e15 mm away, where coordinates are
#: 0.125 mm apart, "enclosed no volume")
RESOLUTION = 1e-6


def _properties(shape, tolerance: float) -> tuple[float, float, np.ndarray, np.ndarray, float]:
    """Volume, area, centre of mass, inertia about it (unit density) and the estimated relative
    error of ``shape`` (mm), by BRepGProp's adaptive integration.

    BRepGProp integrates ``∫ r rᵀ dV`` about the origin and then shifts to the centre of mass, so a
    solid far from the origin loses the digits of that distance (found by tests/cad: a box 1 km
    away, 1.5e-6 off; a location or the GProp reference point does not help). A solid farther from
    the origin than its own size is integrated as a copy moved to its bounding-box centre.
    """
    from OCP.BRepBuilderAPI import BRepBuilderAPI_Transform
    from OCP.BRepGProp import BRepGProp
    from OCP.gp import gp_Trsf, gp_Vec
    from OCP.GProp import GProp_GProps

    from .tessellate import bounds

    low, high = bounds([shape])
    middle = 0.5 * (low + high)
    shift = np.zeros(3)
    if np.linalg.norm(middle) > np.linalg.norm(high - low):
        shift = middle
        move = gp_Trsf()
        move.SetTranslation(gp_Vec(*(-shift)))
        shape = BRepBuilderAPI_Transform(shape, move, True).Shape()  # the geometry itself, copied

    def area() -> tuple[float, float]:
        area_props = GProp_GProps()
        area_error = BRepGProp.SurfaceProperties_s(shape, area_props, tolerance)
        return area_props.Mass(), float(area_error)

    # a solid of many faces has its area integrated in a child process while its volume is here
    # (Ventilator.stp: 6.6 s of area beside 7.4 s of volume)
    beside = _face_count(shape) >= AREA_BESIDE_FACES and hasattr(os, "fork")
    pending = started(area) if beside else None
    volume_props = GProp_GProps()
    try:
        error = BRepGProp.VolumeProperties_s(shape, volume_props, tolerance)
    except BaseException:
        if pending is not None:
            pending.stop()
        raise
    surface, area_error = pending.result() if pending is not None else area()
    m = volume_props.MatrixOfInertia()
    inertia = np.array([[m.Value(i, j) for j in (1, 2, 3)] for i in (1, 2, 3)])
    centre = np.array(volume_props.CentreOfMass().Coord()) + shift
    return volume_props.Mass(), surface, centre, inertia, max(float(error), area_error)


#: faces from which a solid's area is integrated in a second process, beside its volume
AREA_BESIDE_FACES = 100


def _face_count(shape) -> int:
    """The faces of ``shape``."""
    from OCP.TopAbs import TopAbs_FACE
    from OCP.TopExp import TopExp_Explorer

    explorer, count = TopExp_Explorer(shape, TopAbs_FACE), 0
    while explorer.More():
        count += 1
        explorer.Next()
    return count


def compound_of(solids: list):
    """The solids as one ``TopoDS_Compound``."""
    from OCP.BRep import BRep_Builder
    from OCP.TopoDS import TopoDS_Compound

    compound = TopoDS_Compound()
    builder = BRep_Builder()
    builder.MakeCompound(compound)
    for solid in solids:
        builder.Add(compound, solid)
    return compound


def _voids_inward(solid, tolerance: float) -> tuple[Any, int]:
    """``solid`` with each inner shell wound against its outer one (a solid's other shells are
    its voids), and how many were turned. A void wound like the outer shell adds its volume
    instead of taking it away (found by a hostile try-out: 1216 mm³ for 784)."""
    from OCP.BRep import BRep_Builder
    from OCP.BRepGProp import BRepGProp
    from OCP.GProp import GProp_GProps
    from OCP.TopAbs import TopAbs_SHELL
    from OCP.TopoDS import TopoDS_Solid

    shells = _explore(solid, TopAbs_SHELL)
    if len(shells) < 2:
        return solid, 0
    volumes = []
    for shell in shells:
        props = GProp_GProps()
        BRepGProp.VolumeProperties_s(shell, props, tolerance)
        volumes.append(props.Mass())
    outer = int(np.argmax(np.abs(volumes)))
    wrong = {i for i, v in enumerate(volumes) if i != outer and np.sign(v) == np.sign(volumes[outer])}
    if not wrong:
        return solid, 0
    rebuilt, builder = TopoDS_Solid(), BRep_Builder()
    builder.MakeSolid(rebuilt)
    for i, shell in enumerate(shells):
        builder.Add(rebuilt, shell.Reversed() if i in wrong else shell)
    return rebuilt, len(wrong)


def fuse(checked: CheckedSolids, where: str) -> CheckedSolids:
    """The solids of ``checked`` fused into one (``--union``: overlapping solids counted once),
    checked again; ``checked`` itself when it holds one solid."""
    if len(checked.solids) < 2:
        return checked
    from OCP.BRepAlgoAPI import BRepAlgoAPI_Fuse

    result = checked.solids[0]
    for solid in checked.solids[1:]:
        fusion = BRepAlgoAPI_Fuse(result, solid)
        fusion.Build()
        if not fusion.IsDone():
            raise MeshtumbleError(f"{where}: --union: OpenCASCADE could not fuse its solids")
        result = fusion.Shape()
    fused = check_solids(result, where)
    note = f"--union: fused {len(checked.solids)} solids into {len(fused.solids)}"
    return CheckedSolids(fused.solids, fused.compound, fused.faces, (*checked.warnings, *fused.warnings, note))


def integrate(checked: CheckedSolids, where: str, tolerance: float) -> tuple[BrepSummary, CheckedSolids]:
    """The exact integrals of ``checked``'s solids (mm), voids and inverted solids turned round first.

    Returns
    -------
    BrepSummary
        In mm; deflections zero (the tessellation sets them).
    CheckedSolids
        ``checked`` with its inverted solids reversed and its outward voids turned in (and a
        warning saying how many of each).
    """
    from OCP.TopoDS import TopoDS

    solids, parts, errors, turned, voids = [], [], [], 0, 0
    for solid in checked.solids:
        solid, inward = _voids_inward(solid, tolerance)
        voids += inward
        volume, area, centre, inertia, error = _properties(solid, tolerance)
        if not np.isfinite(volume) or volume == 0.0:
            raise MeshtumbleError(f"{where}: a solid encloses no volume ({volume:.4g} mm³)")
        if volume < 0:  # faces oriented inwards: the same solid turned round
            solid = TopoDS.Solid(solid.Reversed())
            volume, area, centre, inertia, error = _properties(solid, tolerance)
            turned += 1
        solids.append(solid)
        parts.append(integrals_from_properties(volume, area, centre, inertia))
        errors.append(error)
    notes = list(checked.warnings)
    if turned:
        notes.append(f"reversed the orientation of {turned} of {len(solids)} solid{'s' if len(solids) > 1 else ''}")
    if voids:
        notes.append(
            f"turned {voids} void{'s' if voids > 1 else ''} wound like {'their' if voids > 1 else 'its'} solid's "
            f"outer shell inward (a solid's inner shells are voids)"
        )
    volumes = tuple(p.volume for p in parts)
    if turned or voids:
        checked = CheckedSolids(solids, compound_of(solids), checked.faces, tuple(notes), volumes)
    else:
        checked = dataclasses.replace(checked, volumes=volumes)
    summary = BrepSummary(
        integrals=summed_integrals(parts),
        solids=len(solids),
        faces=checked.faces,
        tolerance=tolerance,
        error=max(errors),
        linear_deflection=0.0,
        angular_deflection=0.0,
    )
    return summary, checked
