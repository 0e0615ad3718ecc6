"""The colors of a STEP assembly's products (XCAF): read, reported per part, and used by the
run's recording instead of the palette; a product without one keeps its palette color."""

from __future__ import annotations

import pytest
from cad.reason import OCP_MISSING

pytest.importorskip("OCP", reason=OCP_MISSING)

import numpy as np
from OCP.BRepPrimAPI import BRepPrimAPI_MakeBox, BRepPrimAPI_MakeCylinder
from OCP.gp import gp_Trsf, gp_Vec
from OCP.Quantity import Quantity_Color, Quantity_TypeOfColor
from OCP.STEPCAFControl import STEPCAFControl_Writer
from OCP.STEPControl import STEPControl_StepModelType
from OCP.TCollection import TCollection_ExtendedString
from OCP.TDataStd import TDataStd_Name
from OCP.TDocStd import TDocStd_Document
from OCP.TopLoc import TopLoc_Location
from OCP.XCAFApp import XCAFApp_Application
from OCP.XCAFDoc import XCAFDoc_ColorType, XCAFDoc_DocumentTool

from meshtumble.cad.ocp import quiet

#: the plate's color as written (RGB in [0, 1]); STEP stores it as three reals
PLATE_RGB = (0.8, 0.25, 0.1)


def colored_assembly(path) -> None:
    """A plate (10 × 20 × 30 mm, colored) at x = 100 mm and a pin (r 5, h 40 mm, no color)."""
    with quiet():
        document = TDocStd_Document(TCollection_ExtendedString("MDTV-XCAF"))
        XCAFApp_Application.GetApplication_s().InitDocument(document)
        shapes = XCAFDoc_DocumentTool.ShapeTool_s(document.Main())
        colors = XCAFDoc_DocumentTool.ColorTool_s(document.Main())
        assembly = shapes.NewShape()
        TDataStd_Name.Set_s(assembly, TCollection_ExtendedString("bracket"))
        plate = shapes.AddShape(BRepPrimAPI_MakeBox(10, 20, 30).Shape(), False)
        TDataStd_Name.Set_s(plate, TCollection_ExtendedString("plate"))
        pin = shapes.AddShape(BRepPrimAPI_MakeCylinder(5, 40).Shape(), False)
        TDataStd_Name.Set_s(pin, TCollection_ExtendedString("pin"))
        rgb = Quantity_Color(*PLATE_RGB, Quantity_TypeOfColor.Quantity_TOC_RGB)
        colors.SetColor(plate, rgb, XCAFDoc_ColorType.XCAFDoc_ColorSurf)
        shift = gp_Trsf()
        shift.SetTranslation(gp_Vec(100, 0, 0))
        shapes.AddComponent(assembly, plate, TopLoc_Location(shift))
        shapes.AddComponent(assembly, pin, TopLoc_Location(gp_Trsf()))
        shapes.UpdateAssemblies()
        writer = STEPCAFControl_Writer()
        writer.SetColorMode(True)
        assert writer.Transfer(document, STEPControl_StepModelType.STEPControl_AsIs)
        writer.Write(str(path))


def test_a_products_color_is_reported_per_part(tmp_path, analyze):
    path = tmp_path / "bracket.step"
    colored_assembly(path)
    parts = {p["name"]: p for p in analyze(path, "--material-map", "*=steel")["parts"]}
    assert set(parts) == {"plate", "pin"}
    np.testing.assert_allclose(parts["plate"]["color_rgb"], PLATE_RGB, atol=1e-6)
    assert "color_rgb" not in parts["pin"]


def test_the_recording_shows_a_product_in_its_own_color(tmp_path):
    from meshtumble.massprops import analyze_part
    from meshtumble.materials import find_material
    from meshtumble.record import PART_PALETTE, assembly_pieces
    from meshtumble.requests import PartSpec

    path = tmp_path / "bracket.step"
    colored_assembly(path)
    analysis = analyze_part(PartSpec(str(path), material_map="*=steel"), find_material("steel"))
    parts, _ = assembly_pieces(analysis)
    color = {p.name: np.asarray(p.color) for p in parts}
    np.testing.assert_array_equal(color["plate"], np.round(np.array(PLATE_RGB) * 255).astype(np.uint8))
    np.testing.assert_array_equal(color["pin"], PART_PALETTE[1])  # no color in the file: the palette's
