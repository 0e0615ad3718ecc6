"""meshtumble.report: the printed numbers of a box, in every ``--report-units`` choice, are its closed
form converted by hand; ``--products positive`` flips the products' sign; the Part line says where
the length unit came from; the comparison table. Nothing expected is taken from meshtumble."""

import math
import re

import numpy as np
import pytest
import trimesh
from cubes import CUBE_FACES, CUBE_VERTICES

from meshtumble.compare import compare
from meshtumble.geometry import load_part
from meshtumble.massprops import analyze
from meshtumble.materials import resolve_material
from meshtumble.report import analysis_report, comparison_report

INCH = 0.0254  # m, exact
POUND = 0.45359237  # kg, exact
DENSITY = 1000.0  # kg/m³

# a 20 × 30 × 50 mm box with a corner at the origin (all lengths m, masses kg, inertia kg·m²)
A, B, C = 20e-3, 30e-3, 50e-3
MASS = DENSITY * A * B * C  # 0.03
CENTROID = np.array([A, B, C]) / 2
AT_COG = np.diag([MASS * (B**2 + C**2), MASS * (A**2 + C**2), MASS * (A**2 + B**2)]) / 12
# parallel axes: I_origin = I_cog + m (|c|² E − c cᵀ), tensor convention (products −∫ x y dm)
AT_ORIGIN = AT_COG + MASS * (CENTROID @ CENTROID * np.eye(3) - np.outer(CENTROID, CENTROID))

#: --report-units: (mass unit, kg per it, length unit or None for the part's own, m per it, inertia label)
SETS = {
    "kg-cm2": ("kg", 1.0, None, None, "kg·cm²", 1.0 * 0.01**2),
    "kg-mm2": ("kg", 1.0, "mm", 1e-3, "kg·mm²", 1.0 * 1e-3**2),
    "g-mm2": ("g", 1e-3, "mm", 1e-3, "g·mm²", 1e-3 * 1e-3**2),
    "kg-m2": ("kg", 1.0, "m", 1.0, "kg·m²", 1.0),
    "lb-in2": ("lb", POUND, "in", INCH, "lb·in²", POUND * INCH**2),
}


def write_box(path, vertices_mm):
    """A box from the unit cube's faces moved to ``vertices_mm`` (8, 3), as binary STL; integer
    millimetre corners are exact in float32."""
    trimesh.Trimesh(np.asarray(vertices_mm, float), CUBE_FACES, process=False).export(path)
    return path


@pytest.fixture(scope="module")
def box_stl(tmp_path_factory):
    return write_box(tmp_path_factory.mktemp("report") / "box.stl", CUBE_VERTICES * [20, 30, 50])


@pytest.fixture(scope="module")
def box(box_stl):
    return analyze(load_part(box_stl, units="mm"), resolve_material(None, "1000 kg/m^3"))


def six_figures(text: str, expected: float) -> None:
    """``text`` is ``expected`` to the report's six significant figures (or 0 for a zero)."""
    printed = float(text)
    if expected == 0:
        assert printed == 0, text
        return
    half_unit = 0.5 * 10 ** (math.floor(math.log10(abs(expected))) - 5)
    assert abs(printed - expected) <= half_unit * (1 + 1e-9), (text, expected)


def value(report: str, pattern: str) -> list[str]:
    match = re.search(pattern, report, re.M)
    assert match, pattern
    return list(match.groups())


def tensor_block(report: str, title: str) -> dict[str, str]:
    """Printed entries of the report's tensor block ``title``, e.g. {"Ixx": "0.085", "Iyx": ...}."""
    block = report.split(f"Inertial properties, {title}")[1].split("\n\n")[0]
    entries = block.split("\n", 1)[1]  # below the title line (which names Ixy in its convention)
    return dict(re.findall(r"(I[xyz]{2}) (\S+)", entries))


@pytest.mark.parametrize("choice", list(SETS))
def test_every_printed_number_is_the_closed_form_converted_by_hand(box, choice):
    mass_unit, kg, length, metres, inertia_label, kg_m2 = SETS[choice]
    length, metres = length or "mm", metres or 1e-3  # kg-cm2 keeps the part's own unit, mm here
    report = analysis_report(box, report_units=choice)
    assert f"Units: mass {mass_unit}, length {length}, inertia {inertia_label}" in report.splitlines()
    text, unit = value(report, r"^  Mass +(\S+) (\S+)$")
    assert unit == mass_unit
    six_figures(text, MASS / kg)
    text, unit = value(report, r"^  Area +(\S+) (\S+)$")
    assert unit == f"{length}²"
    six_figures(text, 2 * (A * B + B * C + A * C) / metres**2)
    text, unit = value(report, r"^  Volume +(\S+) (\S+)$")
    assert unit == f"{length}³"
    six_figures(text, A * B * C / metres**3)
    cog = value(report, r"Center of Gravity  X (\S+) (\S+)   Y (\S+) \S+   Z (\S+) \S+$")
    assert cog[1] == length
    for printed, exact in zip(cog[0:1] + cog[2:], CENTROID):
        six_figures(printed, exact / metres)
    assert f"Principal moments about the center of gravity ({inertia_label})" in report
    i1, i2, i3 = value(report, r"^  I1 (\S+)   I2 (\S+)   I3 (\S+)$")  # about the axes nearest x, y, z
    for printed, exact in zip((i1, i2, i3), np.diag(AT_COG)):
        six_figures(printed, exact / kg_m2)
    ascending = value(report, rf"^  Ascending +(\S+)   (\S+)   (\S+) {inertia_label};")
    for printed, exact in zip(ascending, np.sort(np.diag(AT_COG))):
        six_figures(printed, exact / kg_m2)
    radii = value(report, rf"radii of gyration (\S+)   (\S+)   (\S+) {length}$")
    for printed, exact in zip(radii, np.sqrt(np.sort(np.diag(AT_COG)) / MASS) / metres):
        assert float(printed) == pytest.approx(exact, rel=5e-5)  # five figures
    for title, tensor in (("Center of Gravity", AT_COG), ("Global (part origin)", AT_ORIGIN)):
        shown = tensor_block(report, title)
        assert set(shown) == {"Ixx", "Iyx", "Iyy", "Izx", "Izy", "Izz"}
        for key, printed in shown.items():
            i, j = "xyz".index(key[1]), "xyz".index(key[2])
            six_figures(printed, tensor[i, j] / kg_m2)


def test_positive_products_flip_the_sign_of_the_products_only(box):
    tensor = analysis_report(box, report_units="kg-mm2")
    positive = analysis_report(box, report_units="kg-mm2", products="positive")
    assert "products in the tensor convention, Ixy = -∫ x y dm" in tensor
    assert "products as the positive integral, Ixy = +∫ x y dm" in positive
    shown_tensor = tensor_block(tensor, "Global (part origin)")
    shown_positive = tensor_block(positive, "Global (part origin)")
    # by hand, kg·mm²: Ixy = −m cx cy = −0.03 · 10 · 15 = −4.5, Iyz = −11.25, Ixz = −7.5
    assert (shown_tensor["Iyx"], shown_tensor["Izy"], shown_tensor["Izx"]) == ("-4.5", "-11.25", "-7.5")
    assert (shown_positive["Iyx"], shown_positive["Izy"], shown_positive["Izx"]) == ("4.5", "11.25", "7.5")
    for key in ("Ixx", "Iyy", "Izz"):  # 34, 29, 13 in either convention
        assert shown_positive[key] == shown_tensor[key]
    assert (shown_tensor["Ixx"], shown_tensor["Iyy"], shown_tensor["Izz"]) == ("34", "29", "13")


def test_a_turned_box_prints_its_products_and_rotation_to_principal(tmp_path):
    """A 10 × 20 × 30 mm box turned about z by θ with cos θ = 4/5, sin θ = 3/5 (corners at whole
    millimetres): its tensor about the CoG is R diag(A, B, C) Rᵀ, so Ixx = (16A + 9B)/25,
    Iyy = (9A + 16B)/25 and the tensor product Ixy = 12 (A − B)/25; Inventor's I1 is A, about the
    10 mm edge's direction (4/5, 3/5, 0), the principal axis nearest x, at Rz = θ."""
    u, v, z = np.array([4, 3, 0]) / 5, np.array([-3, 4, 0]) / 5, np.array([0, 0, 1])
    corners = [(2 * x - 1) * 5 * u + (2 * y - 1) * 10 * v + w * 30 * z for x, y, w in CUBE_VERTICES]
    path = write_box(tmp_path / "turned.stl", np.round(corners))
    analysis = analyze(load_part(path, units="mm"), resolve_material(None, "1000 kg/m^3"))
    mass = 1000.0 * 10e-3 * 20e-3 * 30e-3  # kg
    a = mass * ((20e-3) ** 2 + (30e-3) ** 2) / 12 / 1e-6  # kg·mm² about the 10 mm edge: 0.65
    b = mass * ((10e-3) ** 2 + (30e-3) ** 2) / 12 / 1e-6  # 0.5
    c = mass * ((10e-3) ** 2 + (20e-3) ** 2) / 12 / 1e-6  # 0.25
    for products, sign in (("tensor", 1.0), ("positive", -1.0)):
        report = analysis_report(analysis, report_units="kg-mm2", products=products)
        shown = tensor_block(report, "Center of Gravity")
        six_figures(shown["Ixx"], (16 * a + 9 * b) / 25)  # 0.596
        six_figures(shown["Iyy"], (9 * a + 16 * b) / 25)  # 0.554
        six_figures(shown["Izz"], c)
        six_figures(shown["Iyx"], sign * 12 * (a - b) / 25)  # 0.072 in the tensor convention
        assert float(shown["Izx"]) == 0 and float(shown["Izy"]) == 0
    i1, i2, i3 = value(report, r"^  I1 (\S+)   I2 (\S+)   I3 (\S+)$")
    for printed, exact in zip((i1, i2, i3), (a, b, c)):
        six_figures(printed, exact)
    rx, ry, rz = value(report, r"Rotation to Principal  Rx (\S+) deg   Ry (\S+) deg   Rz (\S+) deg")
    assert float(rx) == 0 and float(ry) == 0
    assert float(rz) == pytest.approx(math.degrees(math.atan2(3, 4)), abs=0.005)  # 36.87, four figures


@pytest.mark.parametrize(
    "units, label",
    [(None, "lengths in mm (default)"), ("mm", "lengths in mm (--units)"), ("in", "lengths in in (--units)")],
)
def test_the_part_line_says_where_the_length_unit_came_from(box_stl, units, label):
    analysis = analyze(load_part(box_stl, units=units), resolve_material(None, "1000 kg/m^3"))
    first = analysis_report(analysis).splitlines()[0]
    assert first == f"Part               box  ({box_stl}; {label})"


def test_a_unit_declared_by_the_file_is_said_to_come_from_it(tmp_path):
    path = tmp_path / "box.3mf"  # trimesh writes 3MF in millimetres, and says so in the file
    trimesh.Trimesh(CUBE_VERTICES * [20.0, 30.0, 50.0], CUBE_FACES, process=False).export(path)
    assert 'unit="millimeter"' in trimesh.util.decompress(path.read_bytes(), "zip")["3D/3dmodel.model"].read().decode()
    analysis = analyze(load_part(path), resolve_material(None, "1000 kg/m^3"))
    report = analysis_report(analysis)
    assert "lengths in mm (from the file))" in report.splitlines()[0]
    six_figures(value(report, r"^  Mass +(\S+) kg$")[0], MASS)


def test_the_material_line(box):
    assert "Material           custom  (1 g/cm³; --density 1000 kg/m^3)" in analysis_report(box).splitlines()


def test_the_comparison_table(box, tmp_path):
    path = tmp_path / "ip.toml"
    # kg·cm² by hand: Ixx = 0.085 exactly, Iyy = 0.0725 exactly (written one digit off: 0.0726)
    path.write_text('[units]\ninertia = "kg-cm2"\n[center_of_gravity_inertia]\nIxx = "0.085"\nIyy = "0.0726"\n')
    table = comparison_report(compare(box, path)).splitlines()
    assert table[0] == ""
    assert table[1].startswith("Comparison with Inventor iProperties (agree: within half a unit")
    assert table[2].split() == ["quantity", "Inventor", "meshtumble", "rel.", "diff", "unit"]
    ixx, iyy = table[3].split(), table[4].split()
    assert ixx[:4] == ["Ixx", "at", "CoG", "0.085"] and float(ixx[4]) == pytest.approx(0.085, rel=1e-7)
    assert ixx[6:] == ["kg-cm2", "agrees", "(±0.0005)"] and abs(float(ixx[5])) < 1e-12
    assert iyy[:4] == ["Iyy", "at", "CoG", "0.0726"] and float(iyy[4]) == pytest.approx(0.0725, rel=1e-7)
    assert float(iyy[5]) == pytest.approx((0.0725 - 0.0726) / 0.0726, rel=5e-3)  # -1.38e-03
    assert iyy[6:] == ["kg-cm2", "DISAGREES", "(±5e-05)"]
    assert table[5] == "  1 of 2 agree"


def test_an_assembly_has_a_parts_table_above_the_totals():
    """Each part's mass, share of the total and centre of gravity, in the report's units (here
    kg and the assembly's mm); point masses listed as such."""
    import numpy as np
    from test_massprops_assembly import BODY, INSERT, INSERT_AT, two_boxes

    from meshtumble.assembly import PointMass
    from meshtumble.massprops import analyze_assembly
    from meshtumble.materials import find_material

    battery = PointMass("battery", 0.045, np.array([0.010, 0.0, 0.005]))
    lines = analysis_report(analyze_assembly(two_boxes([battery]))).splitlines()
    m1 = find_material("al6061").density * np.prod(BODY)
    m2 = find_material("steel").density * np.prod(INSERT)
    total = m1 + m2 + 0.045
    start = next(i for i, line in enumerate(lines) if line.startswith("Parts "))
    assert lines[start].split()[1:5] == ["2", "parts,", "1", "point"]
    assert start < lines.index("General Properties")
    body, insert, point = (lines[start + k].split() for k in (1, 2, 3))
    assert body[0] == "body" and body[1:3] == ["Aluminium", "6061"] and body[4] == "kg"
    assert float(body[3]) == pytest.approx(m1, rel=1e-5) and float(body[5]) == pytest.approx(100 * m1 / total, abs=0.05)
    assert body[7:] == ["CoG", "X", "0", "Y", "0", "Z", "0", "mm"]
    assert insert[:2] == ["insert", "Steel"] and float(insert[4]) == pytest.approx(100 * m2 / total, abs=0.05)
    assert [float(insert[k]) for k in (8, 10, 12)] == pytest.approx([1000 * c for c in INSERT_AT])
    assert point[:3] == ["battery", "point", "mass"] and float(point[3]) == pytest.approx(0.045)
    assert lines[lines.index("General Properties") + 1].split()[1] == f"{total:.6g}"
    assert "Material           mixed (2 materials) + 1 point mass" in lines[start - 3]
