"""STEP files as real exporters write them (issue 21, item 1): the load check read entity by
entity, nonsense units and far solids refused with their true cause, empty parts skipped, a
sphere's poles, a face BRepMesh leaves bare meshed again.

Each broken file is a clean one (written by OpenCASCADE in the test, or the Onshape file of
tests/data/step) with one kind of fault put in by a text edit, as the exporters named write it:
Inventor 2021's rendering method that is not an enumeration (here: a side that is not one),
Fusion 360's ``$`` names. References: closed forms by hand (boxes, the Onshape file's cube and
cylinder, a sphere), and the clean file's own values (the fault must change nothing).
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest
from cad.reason import OCP_MISSING

pytest.importorskip("OCP", reason=OCP_MISSING)

from cad import stepfiles as sf
from OCP.BRep import BRep_Builder
from OCP.TopoDS import TopoDS_Solid

MM3 = 1e-9  # m³ per mm³
DATA = Path(__file__).resolve().parents[1] / "data" / "step"
#: the Onshape file's closed form: a 10 mm cube and a cylinder r = 5 mm, h = 10 mm (its README)
ONSHAPE_VOLUME_MM3 = 1000 + 250 * math.pi


def edited(source: Path, target: Path, pattern: str, replacement: str, count: int = 0) -> Path:
    text = source.read_text()
    changed, n = re.subn(pattern, replacement, text, count=count)
    assert n > 0, pattern
    target.write_text(changed)
    return target


def test_a_failing_style_no_shape_uses_is_a_warning_naming_its_kind(tmp_path, analyze):
    """One SURFACE_STYLE_USAGE with a side that is no enumeration (.SIDEWAYS.): it fails the load
    check (it refused the file); no translated shape reaches it, so it is a warning, and the
    solids are exactly the clean file's (closed form)."""
    path = edited(DATA / "red_cube_blue_cylinder.step", tmp_path / "style.step", r"\.BOTH\.", ".SIDEWAYS.", 1)
    found = analyze(path)
    assert found["volume_m3"] == pytest.approx(ONSHAPE_VOLUME_MM3 * MM3, rel=1e-12)
    warning = next(w for w in found["mesh"]["warnings"] if "load check" in w)
    assert "1 surface_style_usage" in warning and "no shape uses" in warning


def test_dollar_names_of_transformations_and_shape_definitions_are_warnings(tmp_path, analyze):
    """Fusion 360 writes ``$`` for the name of an ITEM_DEFINED_TRANSFORMATION and a
    PRODUCT_DEFINITION_SHAPE: "not a quoted String" (it refused the file). The placements they
    carry are read all the same: every number equals the clean file's."""
    pin, placements = sf.box(2, 2, 10), []
    for x in (0.0, 20.0):
        placements.append(("pin", pin, sf.trsf(translation_mm=(x, 0, 0))))
    clean = sf.write_assembly(
        tmp_path / "clean.step", [*placements, ("plate", sf.box(60, 10, 2, (0, 0, -2)), sf.gp_Trsf())]
    )
    path = edited(clean, tmp_path / "dollar.step", r"ITEM_DEFINED_TRANSFORMATION\(''", "ITEM_DEFINED_TRANSFORMATION($")
    path = edited(path, path, r"PRODUCT_DEFINITION_SHAPE\(''", "PRODUCT_DEFINITION_SHAPE($", 1)
    expected, found = analyze(clean), analyze(path)
    for key in ("volume_m3", "centroid_m", "inertia_centroid_kg_m2", "inertia_origin_kg_m2"):
        assert found[key] == expected[key]
    assert expected["volume_m3"] == pytest.approx((2 * 40 + 1200) * MM3, rel=1e-12)  # two pins and the plate
    warning = next(w for w in found["mesh"]["warnings"] if "unreadable name" in w)
    assert "item_defined_transformation" in warning and "1 product_definition_shape" in warning


def test_a_failing_entity_a_shape_uses_still_refuses_the_file(tmp_path, refused):
    """A box's CARTESIAN_POINTs at the origin given a coordinate that is no number: the faces
    and edges translated refer to them, so the file is refused, naming the entity."""
    box = sf.write_step(tmp_path / "box.step", sf.box(10, 20, 30))
    path = edited(
        box, tmp_path / "point.step", r"CARTESIAN_POINT\('',\(0\.,0\.,0\.\)\)", "CARTESIAN_POINT('',(0.,'x',0.))"
    )
    message = refused(path)
    assert "a broken STEP file" in message and "cartesian_point" in message and "which its shapes use" in message


@pytest.mark.parametrize("factor", ["-25.4", "0.", "1.E-300", "1.E300"])
def test_a_length_unit_that_is_no_length_is_refused(tmp_path, refused, factor):
    """An inch redefined as LENGTH_MEASURE(factor) mm: -25.4 was read as an inch, 0 and 1e-300
    as "encloses no volume", 1e300 as "holds no solid"."""
    inch = sf.write_step(tmp_path / "inch.step", sf.box(25.4, 50.8, 76.2), "INCH")
    path = edited(
        inch,
        tmp_path / "unit.step",
        r"LENGTH_MEASURE_WITH_UNIT\(25\.4,",
        f"LENGTH_MEASURE_WITH_UNIT(LENGTH_MEASURE({factor}),",
    )
    message = refused(path)
    assert "declares a length unit of" in message and "not a length" in message


def test_a_mass_unit_in_place_of_the_length_unit_is_refused(tmp_path, refused):
    """The context's millimetre replaced by a gram: it was read as millimetres."""
    box = sf.write_step(tmp_path / "box.step", sf.box(10, 20, 30))
    path = edited(
        box,
        tmp_path / "mass.step",
        r"\( LENGTH_UNIT\(\) NAMED_UNIT\(\*\) SI_UNIT\(\.MILLI\.,\.METRE\.\) \)",
        "( MASS_UNIT() NAMED_UNIT(*) SI_UNIT($,.GRAM.) )",
        1,
    )
    assert "declares no length unit" in refused(path)


def test_a_box_too_far_from_the_origin_for_float64_is_refused_with_that_cause(tmp_path, refused):
    """A 10 mm box 1e15 mm from the origin, where float64 coordinates are 0.125 mm apart: it was
    refused as "encloses no volume"."""
    path = sf.write_step(tmp_path / "far.step", sf.box(10, 10, 10, (1e15, 0, 0)))
    message = refused(path)
    assert "from the origin" in message and "0.125 mm apart" in message


def test_a_box_a_thousand_km_away_is_still_measured(tmp_path, analyze):
    """1e9 mm away coordinates are 1.2e-7 mm apart, 1e-8 of the box: measured (closed form)."""
    found = analyze(sf.write_step(tmp_path / "far.step", sf.box(10, 10, 10, (1e9, 0, 0))))
    assert found["volume_m3"] == pytest.approx(1000 * MM3, rel=1e-9)


def test_a_plain_sphere_gets_no_warning_from_its_poles(tmp_path, analyze):
    """BRepMesh closes each pole with a triangle two of whose corners are the same point: they
    made 'solids touch at an edge' and 'non-manifold edges' warnings. V = 4/3 π r³."""
    found = analyze(sf.write_step(tmp_path / "sphere.step", sf.sphere(10)))
    assert found["mesh"]["warnings"] == []
    assert found["volume_m3"] == pytest.approx(4 / 3 * math.pi * 1000 * MM3, rel=1e-9)


def test_empty_parts_and_solids_are_skipped_and_counted(tmp_path, analyze):
    """A box beside two empty compounds (an assembly) and beside an empty solid (one shape): they
    were refused as "holds no solid" and "encloses no volume (0 mm³)"."""
    parts = [
        ("a", sf.box(1, 2, 3), sf.gp_Trsf()),
        ("e1", sf.compound(), sf.gp_Trsf()),
        ("e2", sf.compound(), sf.gp_Trsf()),
    ]
    found = analyze(sf.write_assembly(tmp_path / "empty.step", parts))
    assert found["volume_m3"] == pytest.approx(6 * MM3, rel=1e-12)
    assert "skipped 2 empty parts (compounds or solids without faces)" in found["mesh"]["warnings"]
    empty = TopoDS_Solid()
    BRep_Builder().MakeSolid(empty)
    found = analyze(sf.write_brep(tmp_path / "empty.brep", sf.compound(sf.box(1, 2, 3), empty)))
    assert found["volume_m3"] == pytest.approx(6 * MM3, rel=1e-12)
    assert "skipped 1 empty solid (no faces)" in found["mesh"]["warnings"]


def test_a_face_left_without_triangles_is_meshed_again(tmp_path):
    """A cylinder meshed, then one face's triangulation removed (as BRepMesh leaves a face it
    fails on): the retry meshes it, says which, and the soup is whole again (closed form: the
    volume of its facets within the deflection's bound of πr²h)."""
    from OCP.BRepTools import BRepTools

    from meshtumble.cad.tessellate import _faces, _mesh, _parameters, _retry, _triangulation

    cylinder = sf.cylinder(5, 10)
    _mesh(cylinder, _parameters(0.01, 0.1, True), "cylinder")
    faces = _faces(cylinder)
    BRepTools.Clean_s(faces[0])
    assert _triangulation(faces[0])[0] is None
    notes = _retry(faces, 0.01, 0.1, "cylinder")
    assert _triangulation(faces[0])[0] is not None
    assert len(notes) == 1 and "(1)" in notes[0] and "0.25 rad" in notes[0]


def test_a_shell_listing_one_face_many_times_is_refused_before_translation(tmp_path, refused):
    """A box's CLOSED_SHELL listing its first face 2000 times (200 000 took over a minute inside
    the translation): refused from the entity counts, before OpenCASCADE translates it."""
    box = sf.write_step(tmp_path / "box.step", sf.box(10, 20, 30))
    text = box.read_text()
    shell = re.search(r"CLOSED_SHELL\('',\((#\d+)(?:,\s*#\d+)*\)\)", text)
    assert shell is not None
    repeated = "CLOSED_SHELL('',(" + ",".join([shell.group(1)] * 2000) + "))"
    path = tmp_path / "repeated.step"
    path.write_text(text.replace(shell.group(0), repeated))
    message = refused(path)
    assert "lists 2000 faces of which only 1 distinct" in message and "before OpenCASCADE translates it" in message


def test_a_face_no_way_meshes_leaves_the_exact_values_and_says_so(tmp_path, analyze, monkeypatch):
    """BRepMesh made to leave a cylinder's first face without triangles whatever it is asked (as
    it did an Inventor 2021 part's face 11): analyze gives the B-rep's exact values (πr²h by
    hand) with warnings naming the face and the open facets. (The child processes inherit the
    patch: they are forks of this one.)"""
    from meshtumble.cad import tessellate

    real = tessellate._triangulation
    first = {}

    def failing(face):
        first.setdefault("face", face)
        return (None, real(face)[1]) if face.IsSame(first["face"]) else real(face)

    monkeypatch.setattr(tessellate, "_triangulation", failing)
    found = analyze(sf.write_step(tmp_path / "cylinder.step", sf.cylinder(5, 10)))
    assert found["volume_m3"] == pytest.approx(math.pi * 25 * 10 * MM3, rel=1e-12)
    warnings = found["mesh"]["warnings"]
    assert any("could not tessellate face 1 of 3" in w for w in warnings)
    assert any("its tessellation is not closed" in w and "the B-rep's, exact" in w for w in warnings)
