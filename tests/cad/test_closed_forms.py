"""Exact B-rep mass properties of STEP (and IGES, BREP) files written by OpenCASCADE in the test,
against closed forms by hand (:mod:`cad.stepfiles`: a box's V = abc and J = V/12·diag(b² + c², ...),
a cylinder's V = πr²h and J = diag(V(3r² + h²)/12, ·, V r²/2), a rotation's R J Rᵀ, the
parallel-axis theorem), to 1e-9 relative; and the tessellation of each against the B-rep,
integrated by trimesh, equal to the reported ``tessellation_error`` and under 1e-2."""

import numpy as np
import pytest
from cad.reason import OCP_MISSING

pytest.importorskip("OCP", reason=OCP_MISSING)

from cad import stepfiles as sf
from cad.meshcheck import assert_tessellation_agrees
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

MM = sf.MM
RTOL = 1e-9

#: the rotated, translated box: [0, 10]×[0, 20]×[0, 30] mm + (1, 2, 3) mm, turned 0.7 rad about
#: (1, 2, 3), then moved by (5, −7, 11) mm; its three moments differ, so the tensor is full
BOX_MM, CORNER_MM = (10.0, 20.0, 30.0), (1.0, 2.0, 3.0)
AXIS, ANGLE, SHIFT_MM = (1.0, 2.0, 3.0), 0.7, (5.0, -7.0, 11.0)


def rotated_box():
    """The OCP solid (mm) and its closed form (SI)."""
    shape = sf.moved(sf.box(*BOX_MM, CORNER_MM), sf.trsf(AXIS, ANGLE, SHIFT_MM))
    exact = sf.box_exact(*(np.array(BOX_MM) * MM), np.array(CORNER_MM) * MM)
    return shape, exact.moved(sf.rotation_matrix(AXIS, ANGLE), np.array(SHIFT_MM) * MM)


def assert_exact(data: dict, exact: sf.Exact, rtol: float = RTOL):
    """``analyze --json`` against a closed form: volume, area, mass = ρV, centroid, the full central
    tensor (products to rtol of its largest entry), the tensor at the origin (parallel axis) and
    the principal moments (the eigenvalues of ρJ, by numpy from the closed-form tensor)."""
    density = data["material"]["density_kg_m3"]
    assert data["volume_m3"] == pytest.approx(exact.volume, rel=rtol)
    assert data["area_m2"] == pytest.approx(exact.area, rel=rtol)
    assert data["mass_kg"] == pytest.approx(density * exact.volume, rel=rtol)
    scale = max(np.abs(exact.centroid).max(), exact.volume ** (1 / 3))  # a length: a zero centroid has none
    np.testing.assert_allclose(data["centroid_m"], exact.centroid, rtol=rtol, atol=rtol * scale)
    central = density * exact.inertia
    np.testing.assert_allclose(data["inertia_centroid_kg_m2"], central, rtol=rtol, atol=rtol * np.abs(central).max())
    origin = density * exact.origin_inertia()
    np.testing.assert_allclose(data["inertia_origin_kg_m2"], origin, rtol=rtol, atol=rtol * np.abs(origin).max())
    moments = np.linalg.eigvalsh(central)
    np.testing.assert_allclose(data["principal_moments_kg_m2"], moments, rtol=rtol, atol=rtol * moments.max())


def assert_brep_block(data: dict, solids: int, faces: int):
    brep = data["brep"]
    assert brep["method"] == "brep"
    assert (brep["solids"], brep["faces"]) == (solids, faces)
    assert 0 < brep["tolerance"] <= 1e-6
    assert 0 <= brep["error_estimate"] <= brep["tolerance"]  # what was asked of BRepGProp, reached
    assert brep["linear_deflection_m"] > 0 and brep["angular_deflection_rad"] > 0
    assert data["units_source"] == "file"


def test_rotated_translated_box(tmp_path, analyze):
    shape, exact = rotated_box()
    path = sf.write_step(tmp_path / "box.step", shape)
    data = analyze(path)
    assert data["units"] == "mm"
    assert_brep_block(data, solids=1, faces=6)
    # the closed form's own principal moments: V/12 (b² + c², a² + c², a² + b²), kept by a rotation
    a, b, c = np.array(BOX_MM) * MM
    by_hand = np.sort(a * b * c / 12 * np.array([b * b + c * c, a * a + c * c, a * a + b * b]))
    np.testing.assert_allclose(data["principal_moments_kg_m2"], data["material"]["density_kg_m3"] * by_hand, rtol=RTOL)
    assert abs(exact.inertia[0, 1]) > 0.1 * exact.inertia[0, 0]  # products of inertia really tested
    assert_exact(data, exact)
    assert data["mesh"]["closed"] and data["mesh"]["bodies"] == 1
    assert_tessellation_agrees(path, data)


def test_the_same_solid_as_stp_iges_and_brep(tmp_path, analyze):
    """``.stp``, ``.iges``/``.igs`` and OCCT's ``.brep`` (mm) give the same exact values."""
    shape, exact = rotated_box()
    files = [
        sf.write_step(tmp_path / "box.stp", shape),
        sf.write_iges(tmp_path / "box.iges", shape),
        sf.write_iges(tmp_path / "box.igs", shape),
        sf.write_brep(tmp_path / "box.brep", shape),
    ]
    for path in files:
        data = analyze(path)
        assert data["brep"]["solids"] == 1, path
        assert_exact(data, exact)


@pytest.mark.parametrize(
    ("r", "h", "base"),
    [(7.0, 25.0, (3.0, -4.0, 2.0)), (50.0, 2.0, (0.0, 0.0, 0.0)), (1.0, 100.0, (0.0, 0.0, -50.0))],
    ids=["cylinder", "flat-disk", "thin-rod"],
)
def test_cylinder_is_exact_not_faceted(tmp_path, analyze, r, h, base):
    """Radius r, height h (mm) along z from ``base``: V = πr²h, J = diag(V(3r² + h²)/12, same, Vr²/2).
    (The flat disk is where BRepGProp's adaptive integration is least accurate on Ixx, Iyy.)"""
    path = sf.write_step(tmp_path / "cylinder.step", sf.cylinder(r, h, base))
    data = analyze(path)
    exact = sf.cylinder_exact(r * MM, h * MM, np.array(base) * MM)
    assert data["volume_m3"] == pytest.approx(np.pi * (r * MM) ** 2 * h * MM, rel=RTOL)
    assert_exact(data, exact)
    assert_brep_block(data, solids=1, faces=3)  # lateral face (one, with its seam) and two disks
    measured = assert_tessellation_agrees(path, data)
    assert measured["volume"] < 0  # a polygon inscribed in the circle: the mesh is smaller, the B-rep is not


@pytest.mark.parametrize(
    ("shape", "exact", "faces"),
    [
        (
            lambda: sf.sphere(12.0, (4.0, -5.0, 6.0)),
            lambda: sf.sphere_exact(12 * MM, np.array([4.0, -5.0, 6.0]) * MM),
            1,
        ),
        (lambda: sf.torus(20.0, 4.0), lambda: sf.torus_exact(20 * MM, 4 * MM), 1),
        (lambda: sf.cone(9.0, 30.0), lambda: sf.cone_exact(9 * MM, 30 * MM), 2),
    ],
    ids=["sphere", "torus", "cone"],
)
def test_curved_solids_are_exact(tmp_path, analyze, shape, exact, faces):
    """A sphere (its poles are degenerate edges), a torus (doubly periodic) and a cone (an apex): the
    closed forms in :mod:`cad.stepfiles` (V = 4πr³/3, 2π²Rr², πr²h/3 ...) to 1e-9."""
    path = sf.write_step(tmp_path / "curved.step", shape())
    data = analyze(path)
    assert_exact(data, exact())
    assert_brep_block(data, solids=1, faces=faces)
    assert_tessellation_agrees(path, data)


def test_box_with_a_cylindrical_hole(tmp_path, analyze):
    """Box 40×30×20 mm minus a through hole r = 6 mm along z at (15, 12) mm (BRepAlgoAPI_Cut): the box's
    integrals minus the cylinder's; area = box − 2πr² (the two disks cut out) + 2πrh (the bore)."""
    r, h = 6.0, 20.0
    shape = sf.cut(sf.box(40.0, 30.0, h), sf.cylinder(r, h + 2.0, (15.0, 12.0, -1.0)))
    path = sf.write_step(tmp_path / "holed.step", shape)
    data = analyze(path)
    solid_box = sf.box_exact(40 * MM, 30 * MM, h * MM)
    hole = sf.cylinder_exact(r * MM, h * MM, (15 * MM, 12 * MM, 0.0))
    exact = sf.combined((solid_box, 1), (hole, -1))
    area = solid_box.area - 2 * np.pi * (r * MM) ** 2 + 2 * np.pi * r * MM * h * MM
    exact = sf.Exact(exact.volume, area, exact.centroid, exact.inertia)
    assert_exact(data, exact)
    assert_brep_block(data, solids=1, faces=7)
    assert_tessellation_agrees(path, data)


def test_two_disjoint_solids_in_one_compound(tmp_path, analyze):
    """Two boxes, 10×20×30 mm at the origin and 5×5×40 mm at (50, 0, −10) mm: totals by the
    parallel-axis theorem about their common centroid."""
    shape = sf.compound(sf.box(10, 20, 30), sf.box(5, 5, 40, (50, 0, -10)))
    path = sf.write_step(tmp_path / "two.step", shape)
    data = analyze(path)
    exact = sf.combined(
        (sf.box_exact(10 * MM, 20 * MM, 30 * MM), 1), (sf.box_exact(5 * MM, 5 * MM, 40 * MM, (50 * MM, 0, -10 * MM)), 1)
    )
    assert_exact(data, exact)
    assert_brep_block(data, solids=2, faces=12)
    assert data["mesh"]["bodies"] == 2
    assert_tessellation_agrees(path, data)


@pytest.mark.parametrize(
    ("unit", "name"), [("INCH", "in"), ("M", "m"), ("CM", "cm"), ("FT", "ft"), ("UM", "um")], ids=str.lower
)
def test_a_file_in_other_units_gives_the_same_si_values(tmp_path, analyze, unit, name):
    """The rotated box written with ``write.step.unit`` INCH (coordinates / 25.4 in the file, a
    CONVERSION_BASED_UNIT 'INCH'), M, CM, FT, UM: ``units`` is the file's, every SI value the mm file's."""
    shape, exact = rotated_box()
    other = sf.write_step(tmp_path / f"box_{name}.step", shape, unit=unit)
    if unit == "INCH":
        assert "CONVERSION_BASED_UNIT('INCH'" in other.read_text().upper().replace(" ", "")
    in_mm = analyze(sf.write_step(tmp_path / "box_mm.step", shape))
    data = analyze(other)
    assert (data["units"], data["units_source"]) == (name, "file")
    for key in ("volume_m3", "area_m2", "mass_kg", "centroid_m", "inertia_centroid_kg_m2", "principal_moments_kg_m2"):
        values, reference = np.array(data[key]), np.array(in_mm[key])
        np.testing.assert_allclose(values, reference, rtol=RTOL, atol=RTOL * np.abs(reference).max(), err_msg=key)
    assert_exact(data, exact)
    assert_tessellation_agrees(other, data)


def test_an_iges_file_in_inches(tmp_path, analyze):
    """IGES declares its unit in the global section (4HINCH): ``units == "in"``, SI values exact. IGES
    writes 9 significant digits, so the box is one the inch file holds exactly: 1×2×3 in, corner
    (1, −2, 3) in (a rotated one would be rounded to ~1e-9 in the file itself)."""
    inch = 25.4  # mm
    shape = sf.box(1 * inch, 2 * inch, 3 * inch, (1 * inch, -2 * inch, 3 * inch))
    path = sf.write_iges(tmp_path / "box_in.igs", shape, unit="IN")
    assert "4HINCH" in path.read_text()
    data = analyze(path)
    assert (data["units"], data["units_source"]) == ("in", "file")
    i = sf.INCH
    assert_exact(data, sf.box_exact(1 * i, 2 * i, 3 * i, (1 * i, -2 * i, 3 * i)))
    assert_tessellation_agrees(path, data)


@pytest.mark.parametrize("distance_mm", [1e4, 1e5, 1e6], ids=["10m", "100m", "1km"])
def test_a_part_far_from_the_origin_is_exact(tmp_path, analyze, distance_mm):
    """The 10×20×30 mm box with its corner at d·(1, −2, 0.5), d up to 1 km (a bracket placed in a
    ship's or a building's coordinates): the file's coordinates are exact (1000010 mm has 13
    digits), so is the closed form; the central tensor must not be lost to the ~d² of the
    moments about the origin (the mesh path keeps 1e-12 there; BRepGProp integrates about the
    origin, so the solid is best integrated moved near it)."""
    corner = distance_mm * np.array([1.0, -2.0, 0.5])
    path = sf.write_step(tmp_path / "far.step", sf.box(10, 20, 30, corner))
    data = analyze(path)
    assert_exact(data, sf.box_exact(10 * MM, 20 * MM, 30 * MM, corner * MM))


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    sides=st.tuples(*[st.floats(0.5, 80.0)] * 3),
    axis=st.tuples(*[st.floats(-1.0, 1.0)] * 3).filter(lambda v: np.linalg.norm(v) > 0.1),
    angle=st.floats(-np.pi, np.pi),
    shift=st.tuples(*[st.floats(-200.0, 200.0)] * 3),
)
def test_any_placed_box_is_exact(tmp_path, analyze, sides, axis, angle, shift):
    """Invariant (hypothesis): a box of any sides (0.5–80 mm), turned about any axis and moved up to
    200 mm, is exact to 1e-9 against V = abc, J = R (V/12 diag(b² + c², ...)) Rᵀ, c = R m + t."""
    shape = sf.moved(sf.box(*sides), sf.trsf(axis, angle, shift))
    path = sf.write_step(tmp_path / "random.step", shape)
    exact = sf.box_exact(*(np.array(sides) * MM)).moved(sf.rotation_matrix(axis, angle), np.array(shift) * MM)
    assert_exact(analyze(path), exact)


@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    radius=st.floats(1.0, 50.0),
    height=st.floats(1.0, 80.0),
    axis=st.tuples(*[st.floats(-1.0, 1.0)] * 3).filter(lambda v: np.linalg.norm(v) > 0.1),
    angle=st.floats(-np.pi, np.pi),
    shift=st.tuples(*[st.floats(-1000.0, 1000.0)] * 3),
)
def test_any_placed_cylinder_is_exact(tmp_path, analyze, radius, height, axis, angle, shift):
    """Invariant (hypothesis): a cylinder of any proportions (a flat disk to a thin rod), turned about
    any axis and moved up to 1 m, is exact to 1e-9 against V = πr²h, J = R diag(V(3r² + h²)/12, ·, Vr²/2) Rᵀ.
    (Sizes ≥ 1 mm within 1 m: STEP's 13-digit reals then hold the geometry to ~1e-10 of its size.)"""
    shape = sf.moved(sf.cylinder(radius, height), sf.trsf(axis, angle, shift))
    path = sf.write_step(tmp_path / "random.step", shape)
    exact = sf.cylinder_exact(radius * MM, height * MM).moved(sf.rotation_matrix(axis, angle), np.array(shift) * MM)
    assert_exact(analyze(path), exact)


def test_a_plate_of_many_holes_has_its_area_the_same_beside_or_here(tmp_path, analyze, monkeypatch):
    """A 100×60×5 mm plate drilled with 6×10 holes r = 2 mm: its area integrated in a second
    process (from 0 faces on) and in this one (never) both give the closed form, to the same digits."""
    from meshtumble.cad import solids

    r, h = 2.0, 5.0
    shape = sf.box(100.0, 60.0, h)
    centres = [(10.0 + 9.0 * i, 10.0 + 8.0 * j) for i in range(10) for j in range(6)]
    for x, y in centres:
        shape = sf.cut(shape, sf.cylinder(r, h + 2.0, (x, y, -1.0)))
    assert len(sf.faces(shape)) >= 66
    path = sf.write_step(tmp_path / "plate.step", shape)
    plate = sf.box_exact(100 * MM, 60 * MM, h * MM)
    holes = [(sf.cylinder_exact(r * MM, h * MM, (x * MM, y * MM, 0.0)), -1) for x, y in centres]
    exact = sf.combined((plate, 1), *holes)
    n = len(centres)
    area = plate.area - n * 2 * np.pi * (r * MM) ** 2 + n * 2 * np.pi * r * MM * h * MM
    areas = []
    for beside_from in (0, 10**9):
        monkeypatch.setattr(solids, "AREA_BESIDE_FACES", beside_from)
        data = analyze(path)
        assert_exact(data, sf.Exact(exact.volume, area, exact.centroid, exact.inertia))
        areas.append(data["area_m2"])
    assert areas[0] == areas[1]
