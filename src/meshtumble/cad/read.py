"""A CAD file to its parts: the product structure (XCAF) of STEP and IGES files, with names,
placements and colors, or the one shape of a BREP file; and the length unit the file declares.

Every shape comes out in millimetres (OpenCASCADE converts the file's unit to its session unit);
:attr:`CadFile.unit` says which unit the file declared, so the reader can give lengths in it.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import MeshtumbleError
from ..units import LENGTH_M
from . import CAD_FORMATS, MAX_FACES
from .isolate import risk
from .loadcheck import judge, load_failures
from .ocp import matrix, quiet, require
from .stepunits import AppliedUnits, applied_units, check_units
from .workload import check_workload

#: STEP and IGES unit names (lower case, as OpenCASCADE reports them) → keys of LENGTH_M
UNIT_NAMES = {
    "millimetre": "mm", "millimeter": "mm", "mm": "mm",
    "centimetre": "cm", "centimeter": "cm", "cm": "cm",
    "metre": "m", "meter": "m", "m": "m",
    "micrometre": "um", "micrometer": "um", "micron": "um", "um": "um",
    "inch": "in", "in": "in",
    "foot": "ft", "ft": "ft",
}  # fmt: skip

#: IGES global-section unit flags (IGES 5.3, parameter 14) → keys of LENGTH_M
IGES_UNIT_FLAGS = {1: "in", 2: "mm", 4: "ft", 6: "m", 8: "um", 10: "cm"}

#: most parts (leaf instances) one file may hold, checked before any is meshed
MAX_PARTS = 10_000


@dataclass(frozen=True, eq=False)
class CadPart:
    """One placed part of a CAD file.

    Attributes
    ----------
    name : str
        The product's name (the part's, not the instance's), else the instance's, else ``part<i>``.
    shape : TopoDS_Shape
        Its shape, placed (the product structure's locations applied), millimetres.
    placement : (4, 4) float64 array
        The placement of the part in the file (on column vectors, translation in mm).
    color : tuple of 3 float or None
        Its RGB color in [0, 1], if the file gives one.
    product : TopoDS_Shape or None
        The product's shape, unplaced (``shape`` is it at ``location``); None: ``shape`` itself.
    location : TopLoc_Location or None
        Where the product is placed (``placement`` as OpenCASCADE's location).
    key : str
        The same for every placement of one product (its label in the document).
    """

    name: str
    shape: Any
    placement: np.ndarray
    color: tuple[float, float, float] | None = None
    product: Any = None
    location: Any = None
    key: str = ""


@dataclass(frozen=True, eq=False)
class CadFile:
    """What a CAD file holds.

    Attributes
    ----------
    parts : tuple of CadPart
        The leaf parts of the product structure (one for a file without one).
    unit : str or None
        The length unit the file declares (a key of :data:`meshtumble.units.LENGTH_M`), None when
        the format declares none (BREP) or it is not one meshtumble names (its shapes are still in mm).
    assembly : bool
        Whether the file has a product structure of more than one part instance.
    warnings : tuple of str
    """

    parts: tuple[CadPart, ...]
    unit: str | None
    assembly: bool = False
    warnings: tuple[str, ...] = ()


def read_cad(path: Path) -> CadFile:
    """The parts of a STEP, IGES or BREP file (suffix decides), shapes in millimetres.

    Raises
    ------
    MeshtumbleError
        ``"<path>: <cause>"``: OpenCASCADE not installed, a file it cannot parse, no shape in it.
    """
    kind = CAD_FORMATS[path.suffix.lower()]
    require(path, kind)
    with open(path, "rb") as stream:
        head = stream.read(4096)
    if not head.strip():
        raise MeshtumbleError(f"{path}: empty file")
    if kind == "STEP" and not head.lstrip(b"\xef\xbb\xbf \t\r\n").upper().startswith(b"ISO-10303-21"):
        raise MeshtumbleError(f"{path}: not a STEP file (it does not begin with ISO-10303-21;)")
    with quiet():
        if kind == "BREP":
            return _read_brep(path)
        return _read_xcaf(path, kind)


def _read_brep(path: Path) -> CadFile:
    from OCP.BRep import BRep_Builder
    from OCP.BRepTools import BRepTools
    from OCP.TopoDS import TopoDS_Shape

    shape = TopoDS_Shape()
    try:
        ok = BRepTools.Read_s(shape, str(path), BRep_Builder())
    except Exception as exc:  # OCCT raises Standard_Failure subclasses on a malformed file
        raise MeshtumbleError(f"{path}: not a readable BREP file ({type(exc).__name__})") from None
    if not ok or shape.IsNull():
        raise MeshtumbleError(f"{path}: not a readable BREP file (OpenCASCADE read no shape)")
    return CadFile((CadPart(path.stem, shape, np.eye(4)),), None)


def _read_xcaf(path: Path, kind: str) -> CadFile:
    from OCP.IFSelect import IFSelect_ReturnStatus
    from OCP.TCollection import TCollection_ExtendedString
    from OCP.TDocStd import TDocStd_Document
    from OCP.XCAFApp import XCAFApp_Application
    from OCP.XCAFDoc import XCAFDoc_DocumentTool

    if kind == "STEP":
        from OCP.STEPCAFControl import STEPCAFControl_Reader as Reader
    else:
        from OCP.IGESCAFControl import IGESCAFControl_Reader as Reader
    document = TDocStd_Document(TCollection_ExtendedString("MDTV-XCAF"))
    XCAFApp_Application.GetApplication_s().InitDocument(document)
    reader = Reader()
    reader.SetNameMode(True)
    reader.SetColorMode(True)
    try:
        status = reader.ReadFile(str(path))
    except Exception as exc:
        raise MeshtumbleError(f"{path}: not a readable {kind} file ({type(exc).__name__})") from None
    if status != IFSelect_ReturnStatus.IFSelect_RetDone:
        raise MeshtumbleError(
            f"{path}: not a readable {kind} file (OpenCASCADE: {status.name.removeprefix('IFSelect_')})"
        )
    work_session = reader.Reader().WS() if kind == "STEP" else reader.WS()
    failures = load_failures(work_session, work_session.Model())
    applied = None
    if kind == "STEP":
        check_units(path, work_session.Model())
        check_workload(path, work_session.Model(), MAX_FACES)
        applied = applied_units(path, work_session.Model())
    unit, notes = _declared_unit(reader, kind) if applied is None else _applied_unit(applied)
    if failures:  # if the translation crashes (it did on a dangling reference), this is why
        more = f" (and {len(failures) - 1} more)" if len(failures) > 1 else ""
        risk(f"a broken {kind} file: {failures[0].said}{more}")
    try:
        transferred = reader.Transfer(document)
    except Exception as exc:
        raise MeshtumbleError(f"{path}: OpenCASCADE could not translate its shapes ({type(exc).__name__})") from None
    risk("")  # translated: a crash from here on is not the load check's
    if failures:  # judged by what the translation made of the file
        notes += judge(path, kind, failures, work_session.Model(), work_session.TransferReader().TransientProcess())
    if not transferred:
        raise MeshtumbleError(f"{path}: OpenCASCADE could not translate its shapes")
    shapes = XCAFDoc_DocumentTool.ShapeTool_s(document.Main())
    colors = XCAFDoc_DocumentTool.ColorTool_s(document.Main())
    parts: list[CadPart] = []
    _walk_free_shapes(path, shapes, colors, parts)
    if not parts:
        raise MeshtumbleError(f"{path}: holds no shape")
    assembly = len(parts) > 1
    return CadFile(tuple(parts), unit, assembly, tuple(notes))


def _declared_unit(reader, kind: str) -> tuple[str | None, list[str]]:
    """The length unit the file declares (a key of LENGTH_M, or None) and notes about it."""
    names: list[str] = []
    if kind == "STEP":
        from OCP.OCP.collections import Sequence_TCollection_AsciiString as Names

        lengths, angles, solid_angles = Names(), Names(), Names()
        reader.Reader().FileUnits(lengths, angles, solid_angles)
        names = [lengths.Value(i).ToCString() for i in range(1, lengths.Length() + 1)]
    else:
        try:
            flag = reader.IGESModel().GlobalSection().UnitFlag()
            names = [IGES_UNIT_FLAGS.get(int(flag), f"IGES unit flag {flag}")]
        except Exception:  # an older binding without the global section: the shapes are still in mm
            names = []
    found = list(dict.fromkeys(UNIT_NAMES.get(n.strip().lower(), n) for n in names))
    if not found:
        return None, []
    if len(found) > 1:
        return "mm", [
            f"the file declares several length units ({', '.join(found)}); converted by OpenCASCADE, reported in mm"
        ]
    unit = found[0]
    if unit not in LENGTH_M:  # the shapes are in mm all the same (OpenCASCADE converted them)
        return "mm", [f"the file declares its lengths in {unit!r}; converted by OpenCASCADE, reported in mm"]
    return unit, []


def _unit_name(mm: float) -> str:
    """A length unit of ``mm`` millimetres: its key of LENGTH_M, else ``"<mm> mm"``."""
    found = [key for key, metres in LENGTH_M.items() if abs(metres * 1e3 - mm) <= 1e-9 * mm]
    return found[0] if found else f"{mm:.6g} mm"


def _applied_unit(applied: AppliedUnits) -> tuple[str, list[str]]:
    """The length unit reported for a STEP file whose contexts declare several
    (:func:`~meshtumble.cad.stepunits.applied_units`): the one OpenCASCADE applied to its solids,
    and a note naming it and the others (found in Inventor 2013's 11752.stp: inch declared for
    the product's placement-only representation, mm for its solid; ``FileUnits`` said inch)."""
    solids, others = [_unit_name(mm) for mm in applied.solids], [_unit_name(mm) for mm in applied.others]
    rest = (
        f"; {' and '.join(others)} {'is' if len(others) == 1 else 'are'} declared by representations that hold "
        f"no solid (placements, presentation), applied to nothing measured"
        if others
        else ""
    )
    if len(solids) == 1 and solids[0] in LENGTH_M:
        unit = solids[0]
        return unit, [
            f"the file declares {len(solids) + len(others)} length units: OpenCASCADE applied {unit}, the unit "
            f"of the representations holding its solids, to its shapes{rest}; lengths reported in {unit}"
        ]
    if len(solids) > 1:
        said = f"its solids' representations declare {len(solids)} length units ({', '.join(solids)}), each solid "
        said += "scaled by OpenCASCADE by its own"
    else:
        said = f"its solids' representations declare {solids[0]}" if solids else "no solid's representation declares"
        said += " a length unit" if not solids else ""
    return "mm", [f"{said}{rest}; lengths reported in mm"]


def _name(label) -> str | None:
    from OCP.TDataStd import TDataStd_Name

    attribute = TDataStd_Name()
    if label.FindAttribute(TDataStd_Name.GetID_s(), attribute):
        text = attribute.Get().ToExtString().strip()
        return text or None
    return None


def _color(colors, labels) -> tuple[float, float, float] | None:
    from OCP.Quantity import Quantity_Color
    from OCP.XCAFDoc import XCAFDoc_ColorType

    color = Quantity_Color()
    for label in labels:
        for kind in (XCAFDoc_ColorType.XCAFDoc_ColorGen, XCAFDoc_ColorType.XCAFDoc_ColorSurf):
            if colors.GetColor_s(label, kind, color):
                return (color.Red(), color.Green(), color.Blue())
    return None


def _walk_free_shapes(path: Path, shapes, colors, parts: list[CadPart]) -> None:
    """Append every leaf part of the document's free shapes to ``parts``, placed."""
    from OCP.OCP.collections import Sequence_TDF_Label
    from OCP.TCollection import TCollection_AsciiString
    from OCP.TDF import TDF_Label, TDF_Tool
    from OCP.TopLoc import TopLoc_Location

    def walk(label, location, instance, depth: int) -> None:
        if depth > 64:
            raise MeshtumbleError(f"{path}: its product structure nests more than 64 levels deep")
        if shapes.IsAssembly_s(label):
            components = Sequence_TDF_Label()
            shapes.GetComponents_s(label, components)
            for i in range(1, components.Length() + 1):
                component = components.Value(i)
                referred = TDF_Label()
                if not shapes.GetReferredShape_s(component, referred):
                    continue
                walk(referred, location.Multiplied(shapes.GetLocation_s(component)), component, depth + 1)
            return
        if len(parts) >= MAX_PARTS:
            raise MeshtumbleError(f"{path}: more than {MAX_PARTS} parts")
        shape = shapes.GetShape_s(label)
        if shape.IsNull():
            return
        name = _name(label) or (None if instance is None else _name(instance)) or f"part{len(parts) + 1}"
        labels = [label] if instance is None else [instance, label]
        placed = shape.Moved(location) if not location.IsIdentity() else shape
        key = TCollection_AsciiString()
        TDF_Tool.Entry_s(label, key)
        color = _color(colors, labels)
        parts.append(CadPart(name, placed, matrix(location), color, shape, location, key.ToCString()))

    free = Sequence_TDF_Label()
    shapes.GetFreeShapes(free)
    for i in range(1, free.Length() + 1):
        walk(free.Value(i), TopLoc_Location(), None, 0)
