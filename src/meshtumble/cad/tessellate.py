"""A part's solids as a triangle soup (``BRepMesh``) at a stated linear and angular deflection."""

from __future__ import annotations

import numpy as np

from ..errors import MeshtumbleError


def bounds(shapes) -> tuple[np.ndarray, np.ndarray]:
    """The corners (3,) and (3,) of the bounding box of ``shapes`` taken together (mm); zeros
    for shapes with no geometry."""
    from OCP.Bnd import Bnd_Box
    from OCP.BRepBndLib import BRepBndLib

    box = Bnd_Box()
    for shape in shapes:
        BRepBndLib.Add_s(shape, box, False)
    if box.IsVoid():
        return np.zeros(3), np.zeros(3)
    return np.array(box.CornerMin().Coord()), np.array(box.CornerMax().Coord())


def diagonal(shapes) -> float:
    """The diagonal of the bounding box of ``shapes`` taken together (mm)."""
    low, high = bounds(shapes)
    return float(np.linalg.norm(high - low))


#: what a face BRepMesh left without triangles is meshed again with, in turn: coarser angular
#: deflections (rad; a cone's face failed at 0.1 rad and meshed at 0.5), then Watson's algorithm
#: (BRepMesh's default) in place of Delabella's at each of those angles
RETRY_ANGLES = (0.25, 0.5)


def _parameters(linear: float, angular: float, delabella: bool):
    from OCP.IMeshTools import IMeshTools_MeshAlgoType, IMeshTools_Parameters

    parameters = IMeshTools_Parameters()
    parameters.Deflection = linear
    parameters.Angle = angular
    parameters.Relative = False
    # Delabella's Delaunay triangulation, not the default Watson's: on a plate of 100 holes
    # (its two planar faces bounded by 100 circles each) 0.35 s against 2.2 s, the same triangles
    if delabella:
        parameters.MeshAlgo = IMeshTools_MeshAlgoType.IMeshTools_MeshAlgoType_Delabella
    return parameters


def _faces(shape) -> list:
    from OCP.TopAbs import TopAbs_FACE
    from OCP.TopExp import TopExp_Explorer
    from OCP.TopoDS import TopoDS

    explorer, found = TopExp_Explorer(shape, TopAbs_FACE), []
    while explorer.More():
        found.append(TopoDS.Face(explorer.Current()))
        explorer.Next()
    return found


def _triangulation(face):
    from OCP.BRep import BRep_Tool
    from OCP.TopLoc import TopLoc_Location

    location = TopLoc_Location()
    triangulation = BRep_Tool.Triangulation_s(face, location)
    if triangulation is None or triangulation.NbTriangles() == 0:
        return None, location
    return triangulation, location


def _mesh(shape, parameters, where: str) -> None:
    from OCP.BRepMesh import BRepMesh_IncrementalMesh

    try:
        BRepMesh_IncrementalMesh(shape, parameters)
    except Exception as exc:  # Standard_Failure and its kin: one line, not a traceback
        raise MeshtumbleError(f"{where}: OpenCASCADE could not tessellate it ({type(exc).__name__})") from None


def _retry(faces: list, linear: float, angular: float, where: str) -> list[str]:
    """Mesh again each of ``faces`` that has no triangles (:data:`RETRY_ANGLES`, then Watson's
    algorithm); notes saying how, and naming (1-based) the faces no way meshes."""
    missing = [i for i, face in enumerate(faces) if _triangulation(face)[0] is None]
    notes = []
    tries = [(a, True) for a in RETRY_ANGLES if a > angular] + [
        (a, False) for a in (angular, *RETRY_ANGLES) if a >= angular
    ]
    for retry_angle, delabella in tries:
        if not missing:
            break
        for i in missing:
            _mesh(faces[i], _parameters(linear, retry_angle, delabella), where)
        meshed = [i for i in missing if _triangulation(faces[i])[0] is not None]
        if meshed:
            how = "Delabella's" if delabella else "Watson's"
            which = ", ".join(str(i + 1) for i in meshed)
            notes.append(
                f"BRepMesh left {len(meshed)} face{'s' if len(meshed) > 1 else ''} ({which}) without triangles "
                f"at {angular:.3g} rad: meshed by {how} algorithm at {retry_angle:.3g} rad"
            )
        missing = [i for i in missing if i not in meshed]
    if missing:  # the exact integrals need no triangles: the facets are open there, and said so
        which = ", ".join(str(i + 1) for i in missing[:10]) + (", ..." if len(missing) > 10 else "")
        notes.append(
            f"OpenCASCADE could not tessellate face{'s' if len(missing) > 1 else ''} {which} of {len(faces)} "
            f"(tried {angular:.3g} to {max(RETRY_ANGLES):g} rad, Delabella's and Watson's algorithms): "
            f"its facets leave {'them' if len(missing) > 1 else 'it'} out"
        )
    return notes


def tessellate(shape, linear: float, angular: float, where: str) -> tuple[np.ndarray, list[str], str]:
    """:func:`tessellate_with` Delabella's algorithm in a child process of its own, and with
    Watson's here when that crashes (BRepMesh's Delabella crashed with a segmentation fault on an
    Inventor 2021 part, extruder-idler-mmu2s.stp of Prusa's i3); the same arguments and result."""
    from .isolate import Crashed, risk, run_isolated

    try:
        return run_isolated(lambda: tessellate_with(shape, linear, angular, where, True), where)
    except Crashed:
        risk("OpenCASCADE's BRepMesh crashed tessellating it with Delabella's algorithm and with Watson's")
        triangles, notes, missing = tessellate_with(shape, linear, angular, where, False)
        risk("")
        note = "BRepMesh crashed with Delabella's algorithm: tessellated with Watson's"
        return triangles, [note, *notes], missing


def tessellate_with(
    shape, linear: float, angular: float, where: str, delabella: bool = True
) -> tuple[np.ndarray, list[str], str]:
    """Triangles (n, 3, 3) float64, mm, of ``shape``'s faces, wound outwards, notes on faces
    that had to be meshed again (:func:`_retry`), and the faces that have no triangles, as
    :func:`missing_faces` names them (``""``: none).

    Parameters
    ----------
    shape : TopoDS_Shape
        Solids oriented outwards, mm.
    linear : float
        Largest distance of a facet from its surface, mm.
    angular : float
        Largest angle between neighbouring facets' normals on a curved face, rad.
    where : str
        What a refusal names.
    delabella : bool
        Delabella's algorithm first (faster); else Watson's, BRepMesh's default.

    Raises
    ------
    MeshtumbleError
        If BRepMesh raises, or no face gets triangles. (A face no way meshes is left out, with a
        note: the facets are then open, and the mass properties the B-rep's all the same.)
    """
    from OCP.TopAbs import TopAbs_REVERSED

    from .ocp import matrix

    _mesh(shape, _parameters(linear, angular, delabella), where)
    faces = _faces(shape)
    notes = _retry(faces, linear, angular, where)
    pieces, missing = [], []
    for number, face in enumerate(faces, start=1):
        triangulation, location = _triangulation(face)
        if triangulation is None:  # left out, and said by _retry
            missing.append(number)
            continue
        nodes = np.array([triangulation.Node(i).Coord() for i in range(1, triangulation.NbNodes() + 1)])
        corners = np.array([triangulation.Triangle(i).Get() for i in range(1, triangulation.NbTriangles() + 1)]) - 1
        if not location.IsIdentity():
            placement = matrix(location)
            nodes = nodes @ placement[:3, :3].T + placement[:3, 3]
        if face.Orientation() == TopAbs_REVERSED:
            corners = corners[:, ::-1]
        pieces.append(nodes[corners])
    if not pieces:
        raise MeshtumbleError(f"{where}: no face to tessellate")
    return without_collapsed(np.concatenate(pieces)), notes, missing_faces(missing, len(faces))


def missing_faces(missing: list[int], faces: int) -> str:
    """``"face 11 of 93"``, ``"faces 1, 67, 68 of 1011"`` (the first ten named): the faces of a
    shape of ``faces`` faces numbered (1-based, in :func:`_faces`'s order) in ``missing``; ``""``
    when none."""
    if not missing:
        return ""
    which = ", ".join(str(i) for i in missing[:10]) + (f", ... ({len(missing)} in all)" if len(missing) > 10 else "")
    return f"face{'s' if len(missing) > 1 else ''} {which} of {faces}"


def without_collapsed(triangles: np.ndarray) -> np.ndarray:
    """``triangles`` (n, 3, 3) without those two of whose corners are the same point.

    BRepMesh closes a sphere's pole with such a triangle (its corners are nodes of the pole's
    degenerate edge, which all lie at the pole): it encloses nothing (its signed volume, a
    determinant with two equal rows, is exactly 0), and kept it made the pole a non-manifold
    vertex, "solids touch at an edge", in the mesh checks (found by tests/cad on a plain sphere).
    """
    a, b, c = triangles[:, 0], triangles[:, 1], triangles[:, 2]
    collapsed = (a == b).all(axis=1) | (b == c).all(axis=1) | (a == c).all(axis=1)
    return np.ascontiguousarray(triangles[~collapsed], dtype=np.float64)
