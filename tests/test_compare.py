"""--compare: the printed precision decides agreement; units and sign conventions are honoured.

Every expected value is independent of meshtumble: the article's printed Inventor values
(*Tumbling Through Space*, docs/mass-properties.md §5) or the closed form of a box written in the test.
"""

import math
from decimal import ROUND_FLOOR, Decimal
from pathlib import Path

import pytest
import trimesh
from cubes import CUBE_FACES, CUBE_VERTICES

from meshtumble.compare import compare
from meshtumble.errors import MeshtumbleError
from meshtumble.geometry import load_part
from meshtumble.massprops import analyze
from meshtumble.materials import find_material, resolve_material

INCH = 0.0254  # m, exact
POUND = 0.45359237  # kg, exact

# the article's T-handle as Inventor printed it (kg·cm², about the CoG; products printed as 0)
ARTICLE = {"Ixx": "0.299", "Iyy": "0.408", "Izz": "0.116", "Ixy": "0.000", "Iyz": "0.000", "Ixz": "0.000"}

# a 20 × 30 × 50 mm box with a corner at the origin, 1000 kg/m³: every property in closed form
EDGES_MM = (20.0, 30.0, 50.0)
BOX_MASS = 1000.0 * 20e-3 * 30e-3 * 50e-3  # kg (0.03)
BOX_VOLUME_MM3 = 20.0 * 30.0 * 50.0
BOX_AREA_MM2 = 2 * (20.0 * 30.0 + 30.0 * 50.0 + 20.0 * 50.0)
BOX_CENTROID_MM = (10.0, 15.0, 25.0)
# about the centroid: Ixx = m (b² + c²) / 12 ..., kg·mm²; the products vanish
BOX_AT_COG_KG_MM2 = {
    "Ixx": BOX_MASS * (30.0**2 + 50.0**2) / 12,  # 8.5
    "Iyy": BOX_MASS * (20.0**2 + 50.0**2) / 12,  # 7.25
    "Izz": BOX_MASS * (20.0**2 + 30.0**2) / 12,  # 3.25
}
# about the origin, parallel axes: Ixx + m (cy² + cz²) ...; tensor products Ixy = -m cx cy ..., kg·mm²
_cx, _cy, _cz = BOX_CENTROID_MM
BOX_AT_ORIGIN_KG_MM2 = {
    "Ixx": BOX_AT_COG_KG_MM2["Ixx"] + BOX_MASS * (_cy**2 + _cz**2),  # 34
    "Iyy": BOX_AT_COG_KG_MM2["Iyy"] + BOX_MASS * (_cx**2 + _cz**2),  # 29
    "Izz": BOX_AT_COG_KG_MM2["Izz"] + BOX_MASS * (_cx**2 + _cy**2),  # 13
    "Ixy": -BOX_MASS * _cx * _cy,  # -4.5
    "Iyz": -BOX_MASS * _cy * _cz,  # -11.25
    "Ixz": -BOX_MASS * _cx * _cz,  # -7.5
}


@pytest.fixture(scope="module")
def t_handle():
    return analyze(load_part("t-handle"), find_material("titanium"))


@pytest.fixture(scope="module")
def box(tmp_path_factory):
    """The analysis of the box, written as STL (whole millimetres: exact in float32)."""
    path = tmp_path_factory.mktemp("box") / "box.stl"
    trimesh.Trimesh(CUBE_VERTICES * EDGES_MM, CUBE_FACES, process=False).export(path)
    return analyze(load_part(path, units="mm"), resolve_material(None, "1000 kg/m^3"))


def write(tmp_path, text):
    path = tmp_path / "ip.toml"
    path.write_text(text)
    return path


def toml_value(value) -> str:
    """``value`` as written in a comparison file: a string keeps its digits, a number is bare."""
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value)


@pytest.mark.parametrize(
    "value, tolerance",
    [
        ("0.299", 0.0005),
        ("0.2990", 0.00005),
        ("0", 0.5),
        ("0.000", 0.0005),
        (0.001, 0.0005),  # a plain number counts to its shortest decimal form
        ("1.5e-3", 0.00005),
        ("12", 0.5),
        ("1.20E+2", 0.5),
        (47, 0.5),
    ],
)
def test_half_a_unit_in_the_last_printed_digit(t_handle, value, tolerance, tmp_path):
    path = write(tmp_path, f"[center_of_gravity_inertia]\nIxx = {toml_value(value)}\n")
    (row,) = compare(t_handle, path)
    assert row.tolerance == pytest.approx(tolerance, rel=1e-12)
    assert row.printed == (value if isinstance(value, str) else repr(value))


@pytest.mark.parametrize("value", ["abc", "nan", "inf", True, [1]])
def test_non_numbers_are_refused(t_handle, value, tmp_path):
    written = "[1]" if isinstance(value, list) else toml_value(value)
    path = write(tmp_path, f"[center_of_gravity_inertia]\nIxx = {written}\n")
    with pytest.raises(MeshtumbleError) as info:
        compare(t_handle, path)
    message = str(info.value)
    assert message.startswith(f"{path}: Ixx at CoG") and "\n" not in message


def by_quantity(analysis, path):
    return {r.quantity: r for r in compare(analysis, path)}


def test_the_article_values_agree(t_handle):
    rows = compare(t_handle, Path(__file__).resolve().parents[1] / "shapes" / "t_handle.iproperties.toml")
    assert len(rows) == 6 and all(r.agrees for r in rows)
    assert {r.quantity: r.printed for r in rows} == {f"{k} at CoG": v for k, v in ARTICLE.items()}
    assert all(r.unit == "kg-cm2" and r.tolerance == pytest.approx(0.0005) for r in rows)


@pytest.mark.parametrize("key", ["Ixx", "Iyy", "Izz"])
def test_the_article_values_one_unit_off_in_their_last_digit_disagree(t_handle, tmp_path, key):
    printed = Decimal(ARTICLE[key])
    for shifted in (printed - Decimal("0.001"), printed + Decimal("0.001")):
        text = f'[units]\ninertia = "kg-cm2"\n[center_of_gravity_inertia]\n{key} = "{shifted}"\n'
        assert not by_quantity(t_handle, write(tmp_path, text))[f"{key} at CoG"].agrees, shifted


def test_the_box_agrees_with_its_closed_form_in_si_and_mm(box, tmp_path):
    cog = ", ".join(f'"{c:.3f}"' for c in BOX_CENTROID_MM)
    text = (
        '[units]\nlength = "mm"\nmass = "kg"\ninertia = "kg-mm2"\n[general]\n'
        f'mass = "{BOX_MASS:.6f}"\nvolume = "{BOX_VOLUME_MM3:.3f}"\narea = "{BOX_AREA_MM2:.3f}"\n'
        f"center_of_gravity = [{cog}]\n"
        "[center_of_gravity_inertia]\n"
        + "".join(f'{k} = "{v:.6f}"\n' for k, v in BOX_AT_COG_KG_MM2.items())
        + 'Ixy = "0.000000"\nIyz = "0.000000"\nIxz = "0.000000"\n[global_inertia]\n'
        + "".join(f'{k} = "{v:.6f}"\n' for k, v in BOX_AT_ORIGIN_KG_MM2.items())
    )
    rows = compare(box, write(tmp_path, text))
    assert len(rows) == 18 and all(r.agrees for r in rows), [
        (r.quantity, r.printed, r.ours) for r in rows if not r.agrees
    ]


@pytest.mark.parametrize(
    "section, key, exact",
    [
        ("center_of_gravity_inertia", "Iyy", "7.25"),  # kg·mm², m (a² + c²) / 12
        ("center_of_gravity_inertia", "Izz", "3.25"),
        ("global_inertia", "Ixy", "-4.5"),  # -m cx cy
        ("global_inertia", "Iyz", "-11.25"),  # -m cy cz
    ],
)
def test_half_a_unit_off_agrees_and_more_disagrees(box, tmp_path, section, key, exact):
    """The box's closed form is a decimal with one digit more than printed: the printed values on
    either side of it are exactly half a unit off and agree; one unit further they do not."""
    exact = Decimal(exact)
    unit = Decimal(1).scaleb(exact.as_tuple().exponent + 1)  # one digit less than the exact value
    low = (exact / unit).to_integral_value(ROUND_FLOOR) * unit
    label = f"{key} at {'CoG' if section.startswith('center') else 'origin'}"
    cases = {low: True, low + unit: True, low - unit: False, low + 2 * unit: False}
    cases[exact.quantize(unit / 10) + unit / 10] = False  # one unit off at the exact precision
    for printed, agrees in cases.items():
        text = f'[units]\ninertia = "kg-mm2"\n[{section}]\n{key} = "{printed}"\n'
        row = by_quantity(box, write(tmp_path, text))[label]
        assert row.agrees is agrees, (printed, row.ours, row.tolerance)


def test_one_digit_off_disagrees(t_handle, tmp_path):
    path = write(tmp_path, '[units]\ninertia = "kg-cm2"\n[center_of_gravity_inertia]\nIxx = "0.298"\nIyy = "0.408"\n')
    rows = {r.quantity: r for r in compare(t_handle, path)}
    assert not rows["Ixx at CoG"].agrees and rows["Iyy at CoG"].agrees


def bracket(value: float) -> tuple[str, str, str]:
    """Three decimals of one precision around ``value``: one 0.3-0.45 of a unit in their last digit
    from it (agrees), one 0.55-0.7 of a unit from it (disagrees, just over half a unit), and one
    1.3-1.45 units from it (one unit off the first: disagrees)."""
    exact = Decimal(value)
    for digits in range(3, 13):
        unit = Decimal(1).scaleb(math.floor(math.log10(abs(value))) - digits + 1)
        low = (exact / unit).to_integral_value(ROUND_FLOOR) * unit
        f = float((exact - low) / unit)
        if 0.3 < f < 0.45:
            return str(low), str(low + unit), str(low - unit)
        if 0.55 < f < 0.7:
            return str(low + unit), str(low), str(low + 2 * unit)
    raise AssertionError(f"no precision brackets {value!r}")


# the box in inches and pounds, converted by hand from its closed form
BOX_IN_LB = {
    "mass": BOX_MASS / POUND,  # lb
    "volume": BOX_VOLUME_MM3 * 1e-9 / INCH**3,  # in³
    "area": BOX_AREA_MM2 * 1e-6 / INCH**2,  # in²
    "center of gravity x": BOX_CENTROID_MM[0] * 1e-3 / INCH,  # in
    "Izz at CoG": BOX_AT_COG_KG_MM2["Izz"] * 1e-6 / (POUND * INCH**2),  # lb·in²
    "Ixz at origin": BOX_AT_ORIGIN_KG_MM2["Ixz"] * 1e-6 / (POUND * INCH**2),
}


def test_units_are_converted(box, tmp_path):
    """Inches and pounds: the box's closed form converted by hand, at a precision where half a unit
    in the last digit decides."""
    near, far, off = {}, {}, {}
    for quantity, value in BOX_IN_LB.items():
        near[quantity], far[quantity], off[quantity] = bracket(value)

    def text(values):
        cy, cz = (f"{c * 1e-3 / INCH:.8f}" for c in BOX_CENTROID_MM[1:])
        return (
            '[units]\nlength = "in"\nmass = "lb"\n[general]\n'
            f'mass = "{values["mass"]}"\nvolume = "{values["volume"]}"\narea = "{values["area"]}"\n'
            f'center_of_gravity = ["{values["center of gravity x"]}", "{cy}", "{cz}"]\n'
            f'[center_of_gravity_inertia]\nIzz = "{values["Izz at CoG"]}"\n'
            f'[global_inertia]\nIxz = "{values["Ixz at origin"]}"\n'
        )

    rows = by_quantity(box, write(tmp_path, text(near)))
    assert len(rows) == 8 and all(r.agrees for r in rows.values()), [
        (r.quantity, r.printed, r.ours) for r in rows.values()
    ]
    assert rows["Izz at CoG"].unit == "lb-in2" and rows["mass"].unit == "lb" and rows["volume"].unit == "in^3"
    for quantity in BOX_IN_LB:  # ours is the closed form converted: 1e-12 relative
        assert rows[quantity].ours == pytest.approx(BOX_IN_LB[quantity], rel=1e-12)
    for wrong in (far, off):
        rows = by_quantity(box, write(tmp_path, text(wrong)))
        assert not any(rows[q].agrees for q in BOX_IN_LB), [(q, rows[q].printed, rows[q].ours) for q in BOX_IN_LB]


def test_positive_products_flip_the_sign(box, tmp_path):
    # the box lies in the first octant: ∫xz dm = m cx cz > 0, so the tensor Ixz = -m cx cz < 0
    # and the positive-convention Ixz = +m cx cz; both in kg·m², by hand
    ixz = -BOX_MASS * (BOX_CENTROID_MM[0] * 1e-3) * (BOX_CENTROID_MM[2] * 1e-3)
    assert ixz == pytest.approx(-7.5e-6)
    text = '[units]\nlength = "m"\ninertia = "kg-m2"\nproducts = "{}"\n[global_inertia]\nIxz = "{:.6e}"\n'
    positive = compare(box, write(tmp_path, text.format("positive", -ixz)))
    tensor = compare(box, write(tmp_path, text.format("tensor", ixz)))
    assert positive[0].agrees and tensor[0].agrees
    assert positive[0].ours == pytest.approx(-ixz, rel=1e-12) and tensor[0].ours == pytest.approx(ixz, rel=1e-12)
    assert not compare(box, write(tmp_path, text.format("positive", ixz)))[0].agrees
    assert not compare(box, write(tmp_path, text.format("tensor", -ixz)))[0].agrees
    # the moments are not products: their sign is the same in either convention
    ixx = BOX_AT_ORIGIN_KG_MM2["Ixx"] * 1e-6
    moment = '[units]\nlength = "m"\ninertia = "kg-m2"\nproducts = "{}"\n[global_inertia]\nIxx = "{:.6e}"\n'
    assert all(compare(box, write(tmp_path, moment.format(c, ixx)))[0].agrees for c in ("tensor", "positive"))


@pytest.mark.parametrize(
    "text, message",
    [
        ("this is = not toml [", "not valid TOML"),
        ('[units]\nlength = "furlong"\n[center_of_gravity_inertia]\nIxx = "1"\n', "length"),
        ("[center_of_gravity_inertia]\nIqq = 1\n", "Iqq"),
        ('[general]\ncenter_of_gravity = ["1", "2"]\n', "three"),
        ("[units]\n", "no values"),
        ('units = "mm"\n', "units must be a table"),
        ("global_inertia = 3\n", "global_inertia must be a table"),
    ],
)
def test_bad_reference_files_are_refused_naming_the_file(t_handle, tmp_path, text, message):
    path = write(tmp_path, text)
    with pytest.raises(MeshtumbleError, match=message) as info:
        compare(t_handle, path)
    assert str(path) in str(info.value)


def test_missing_reference_file(t_handle, tmp_path):
    missing = tmp_path / "nope.toml"
    with pytest.raises(MeshtumbleError) as info:
        compare(t_handle, missing)
    assert str(info.value) == f"{missing}: no such file"  # one line, naming the file


def test_unreadable_reference_file_is_refused(t_handle, tmp_path, monkeypatch):
    import errno
    import os

    path = write(tmp_path, '[center_of_gravity_inertia]\nIxx = "0.299"\n')
    real_open = os.open

    def denied(file, *args, **kwargs):  # the loader opens with os.open (O_NONBLOCK)
        if str(file) == str(path):
            raise PermissionError(errno.EACCES, "Permission denied", str(file))
        return real_open(file, *args, **kwargs)

    monkeypatch.setattr(os, "open", denied)
    with pytest.raises(MeshtumbleError, match="cannot read: Permission denied"):
        compare(t_handle, path)


def test_an_assembly_compares_on_its_total(tmp_path):
    """Inventor reports an assembly's iProperties for the whole: --compare checks the totals
    (the two boxes' closed forms, by hand in test_massprops_assembly), printed to 6 digits."""
    from test_massprops_assembly import steiner, two_boxes, two_boxes_by_hand

    from meshtumble.massprops import analyze_assembly

    mass, volume, area, centroid, inertia = two_boxes_by_hand()
    origin = inertia + steiner(mass, centroid)

    def printed(value):
        return f'"{Decimal(f"{value:.6g}")}"'

    def tensor(t):  # kg·mm², tensor convention
        keys = {"Ixx": (0, 0), "Iyy": (1, 1), "Izz": (2, 2), "Ixy": (0, 1), "Iyz": (1, 2), "Ixz": (0, 2)}
        return "".join(f"{k} = {printed(t[i, j] * 1e6)}\n" for k, (i, j) in keys.items())

    text = (
        '[units]\nlength = "mm"\nmass = "kg"\ninertia = "kg-mm2"\n[general]\n'
        f"mass = {printed(mass)}\nvolume = {printed(volume * 1e9)}\narea = {printed(area * 1e6)}\n"
        f"center_of_gravity = [{', '.join(printed(c * 1e3) for c in centroid)}]\n"
        f"[center_of_gravity_inertia]\n{tensor(inertia)}[global_inertia]\n{tensor(origin)}"
    )
    rows = compare(analyze_assembly(two_boxes()), write(tmp_path, text))
    assert len(rows) == 18 and all(r.agrees for r in rows), [(r.quantity, r.printed, r.ours) for r in rows]
    # one unit off in the last printed digit of the total mass disagrees
    shown = Decimal(f"{mass:.6g}")
    off = shown + Decimal(1).scaleb(shown.as_tuple().exponent)
    worse = text.replace(f"mass = {printed(mass)}", f'mass = "{off}"')
    assert not by_quantity(analyze_assembly(two_boxes()), write(tmp_path, worse))["mass"].agrees
