"""A STEP file whose contexts declare two length units (issue 21, item 1): read as OpenCASCADE
reads it, each representation's geometry scaled by its own context's unit, and the report names
the unit OpenCASCADE applied to the solids and the other one.

Found on a real file: Inventor 2013's 11752.stp (pythonocc-demos, LGPL, not committed) declares
inch for its product's placement-only SHAPE_REPRESENTATION and its ADVANCED_BREP_SHAPE_REPRESENTATION,
mm for its MECHANICAL_DESIGN_GEOMETRIC_PRESENTATION_REPRESENTATION (styles); OpenCASCADE's vertices
span 25.4× the file's numbers (inch applied). The files here are OpenCASCADE-written boxes with a
second context added as text; the reference is the closed form of the box in the unit its solid's
context declares (by hand)."""

from __future__ import annotations

import re

import pytest
from cad.reason import OCP_MISSING

pytest.importorskip("OCP", reason=OCP_MISSING)

from cad import stepfiles as sf

MM3 = 1e-9
INCH = 25.4


def _context(first: int, length: str) -> str:
    """A 3D context #first+3 of length unit #first (``length`` its complex entity's text), with its
    own angle units and uncertainty."""
    n = first
    return (
        f"#{n} = {length};\n"
        f"#{n + 1} = ( NAMED_UNIT(*) PLANE_ANGLE_UNIT() SI_UNIT($,.RADIAN.) );\n"
        f"#{n + 2} = ( NAMED_UNIT(*) SI_UNIT($,.STERADIAN.) SOLID_ANGLE_UNIT() );\n"
        f"#{n + 4} = UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE(1.E-07),#{n},'distance_accuracy_value','');\n"
        f"#{n + 3} = ( GEOMETRIC_REPRESENTATION_CONTEXT(3) GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((#{n + 4})) "
        f"GLOBAL_UNIT_ASSIGNED_CONTEXT((#{n},#{n + 1},#{n + 2})) REPRESENTATION_CONTEXT('','') );\n"
    )


MM_UNIT = "( LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT(.MILLI.,.METRE.) )"


def _inch(first: int) -> str:
    """An inch (#first+12, defined from mm) and a context #first+3 of it."""
    n = first
    return (
        f"#{n + 10} = {MM_UNIT};\n#{n + 11} = LENGTH_MEASURE_WITH_UNIT(LENGTH_MEASURE(25.4),#{n + 10});\n"
        f"#{n + 12} = DIMENSIONAL_EXPONENTS(1.,0.,0.,0.,0.,0.,0.);\n"
        + _context(n, f"( CONVERSION_BASED_UNIT('INCH',#{n + 11}) LENGTH_UNIT() NAMED_UNIT(#{n + 12}) )")
    )


def _placement_representation(first: int, context: int) -> str:
    """A SHAPE_REPRESENTATION holding only a placement (as 11752.stp's product has), in ``context``."""
    n = first
    return (
        f"#{n} = CARTESIAN_POINT('',(0.,0.,0.));\n#{n + 1} = AXIS2_PLACEMENT_3D('',#{n},$,$);\n"
        f"#{n + 2} = SHAPE_REPRESENTATION('',(#{n + 1}),#{context});\n"
    )


def _added(path, text: str, first: bool = False):
    step = path.read_text()
    if first:
        path.write_text(step.replace("DATA;\n", "DATA;\n" + text, 1))
    else:
        path.write_text(step.replace("ENDSEC;\nEND-ISO", text + "ENDSEC;\nEND-ISO", 1))
    return path


def test_a_solid_in_inches_beside_a_context_in_mm_is_read_in_inches(tmp_path, analyze):
    """11752.stp's case: the solid's context in inch, another in mm holding no solid."""
    path = sf.write_step(tmp_path / "box.step", sf.box(10, 20, 30), unit="INCH")
    _added(path, _context(9001, MM_UNIT) + _placement_representation(9101, 9004))
    found = analyze(path)
    assert found["units"] == "in" and found["units_source"] == "file"
    assert found["volume_m3"] == pytest.approx(6000 * MM3, rel=1e-12)  # the writer's mm box, read back
    (note,) = [w for w in found["mesh"]["warnings"] if "length units" in w]
    assert note.startswith("the file declares 2 length units: OpenCASCADE applied in, the unit of the ")
    assert "mm is declared by representations that hold no solid" in note and note.endswith("reported in in")


@pytest.mark.parametrize("first", [True, False])
def test_a_solid_in_mm_beside_a_context_in_inches_is_read_in_mm(tmp_path, analyze, first):
    """The other way round, the inch context before or after the solid's in the file."""
    path = sf.write_step(tmp_path / "box.step", sf.box(10, 20, 30))
    _added(path, _inch(9001) + _placement_representation(9101, 9004), first=first)
    found = analyze(path)
    assert found["units"] == "mm" and found["volume_m3"] == pytest.approx(6000 * MM3, rel=1e-12)
    (note,) = [w for w in found["mesh"]["warnings"] if "length units" in w]
    assert "OpenCASCADE applied mm" in note and "in is declared by representations that hold no solid" in note


def test_two_solids_in_two_units_are_each_scaled_by_their_own(tmp_path, analyze):
    """Two 10 mm cube products; the second's ADVANCED_BREP_SHAPE_REPRESENTATION moved into an inch
    context: its numbers are read as inches, 25.4³ × 1000 mm³ (by hand), the first's as mm."""
    parts = [("a", sf.box(10, 10, 10), sf.trsf()), ("b", sf.box(10, 10, 10), sf.trsf(translation_mm=(20, 0, 0)))]
    path = sf.write_assembly(tmp_path / "two.step", parts)
    text = path.read_text()
    *_, last = re.finditer(r"(ADVANCED_BREP_SHAPE_REPRESENTATION\('',\([^)]*\),)#\d+\);", text)
    path.write_text(text[: last.start()] + last.group(1) + "#9004);" + text[last.end() :])
    _added(path, _inch(9001))
    found = analyze(path)
    assert found["volume_m3"] == pytest.approx((1000 + 1000 * INCH**3) * MM3, rel=1e-12)
    assert found["units"] == "mm"
    assert any("its solids' representations declare 2 length units (mm, in), each solid scaled" in w
               for w in found["mesh"]["warnings"])  # fmt: skip


def test_one_unit_in_several_contexts_says_nothing(tmp_path, analyze):
    """Two contexts both in mm (Inventor 2021 writes two; its cm is only a derived unit's): no note."""
    path = sf.write_step(tmp_path / "box.step", sf.box(10, 20, 30))
    _added(path, _context(9001, MM_UNIT) + _placement_representation(9101, 9004))
    found = analyze(path)
    assert found["units"] == "mm" and not [w for w in found["mesh"]["warnings"] if "unit" in w]
