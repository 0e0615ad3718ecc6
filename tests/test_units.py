"""meshtumble.units: the unit factors against their definitions, the report unit sets, refusals.

Definitions (exact by the 1959 international yard and pound agreement): 1 in = 0.0254 m,
1 ft = 12 in, 1 lb = 0.45359237 kg; the SI prefixes micro, milli, centi, gram = 1e-3 kg.
"""

import pytest

from meshtumble.errors import MeshtumbleError
from meshtumble.units import (
    INERTIA_KG_M2,
    LENGTH_M,
    MASS_KG,
    REPORT_UNITS,
    inertia_label,
    length_scale,
    length_unit,
)

INCH = 0.0254  # m, exact
FOOT = 12 * INCH  # m
POUND = 0.45359237  # kg, exact

METRES = {"um": 1e-6, "mm": 1e-3, "cm": 1e-2, "m": 1.0, "in": INCH, "ft": FOOT}
KILOGRAMS = {"kg": 1.0, "g": 1e-3, "lb": POUND}


def test_length_factors_are_their_definitions():
    assert set(LENGTH_M) == set(METRES)
    for unit, metres in METRES.items():
        assert LENGTH_M[unit] == pytest.approx(metres, rel=1e-15), unit
    assert LENGTH_M["ft"] == pytest.approx(0.3048, rel=1e-15)  # the foot's own definition


def test_mass_factors_are_their_definitions():
    assert set(MASS_KG) == set(KILOGRAMS)
    for unit, kilograms in KILOGRAMS.items():
        assert MASS_KG[unit] == pytest.approx(kilograms, rel=1e-15), unit


@pytest.mark.parametrize(
    "unit, mass, length",
    [
        ("kg-mm2", "kg", "mm"),
        ("kg-cm2", "kg", "cm"),
        ("kg-m2", "kg", "m"),
        ("g-mm2", "g", "mm"),
        ("lb-in2", "lb", "in"),
    ],
)
def test_inertia_factors_are_mass_times_length_squared(unit, mass, length):
    assert INERTIA_KG_M2[unit] == pytest.approx(KILOGRAMS[mass] * METRES[length] ** 2, rel=1e-15)


def test_every_inertia_unit_is_listed():
    assert set(INERTIA_KG_M2) == {"kg-mm2", "kg-cm2", "kg-m2", "g-mm2", "lb-in2"}
    # 1 lb·in² = 0.45359237 · 0.0254² kg·m² = 2.9263965...e-4 kg·m² (NIST SP 811, B.8: 2.926 397 E-04)
    assert INERTIA_KG_M2["lb-in2"] == pytest.approx(2.926397e-4, abs=5e-11)


@pytest.mark.parametrize(
    "choice, mass, length, inertia",
    [
        ("kg-cm2", "kg", None, "kg-cm2"),  # Inventor's: lengths stay in the part's own unit
        ("kg-mm2", "kg", "mm", "kg-mm2"),
        ("g-mm2", "g", "mm", "g-mm2"),
        ("kg-m2", "kg", "m", "kg-m2"),
        ("lb-in2", "lb", "in", "lb-in2"),
    ],
)
def test_report_units_are_consistent_sets(choice, mass, length, inertia):
    units = REPORT_UNITS[choice]
    assert (units.mass, units.length, units.inertia) == (mass, length, inertia)
    assert units.inertia in INERTIA_KG_M2 and units.mass in MASS_KG
    if units.length is not None:  # the inertia unit is the set's mass times its length squared
        assert INERTIA_KG_M2[units.inertia] == pytest.approx(MASS_KG[mass] * LENGTH_M[length] ** 2, rel=1e-15)
    assert units.length_for("in") == (length or "in")
    assert units.line("ft") == (
        f"Units: mass {mass}, length {length or 'ft'}, inertia {inertia.replace('2', '²').replace('-', '·')}"
    )


def test_report_units_choices():
    assert list(REPORT_UNITS) == ["kg-cm2", "kg-mm2", "g-mm2", "kg-m2", "lb-in2"]
    assert REPORT_UNITS["lb-in2"].line("mm") == "Units: mass lb, length in, inertia lb·in²"
    assert REPORT_UNITS["kg-cm2"].line("mm") == "Units: mass kg, length mm, inertia kg·cm²"


@pytest.mark.parametrize(
    "unit, label", [("kg-cm2", "kg·cm²"), ("lb-in2", "lb·in²"), ("g-mm2", "g·mm²"), ("kg-m2", "kg·m²")]
)
def test_inertia_label(unit, label):
    assert inertia_label(unit) == label


@pytest.mark.parametrize("unit", list(METRES))
def test_length_scale_and_unit_accept_the_known_units(unit):
    assert length_unit(unit) == unit
    assert length_scale(unit) == pytest.approx(METRES[unit], rel=1e-15)


@pytest.mark.parametrize("unit", ["furlong", "MM", "inch", "", "m2", " mm"])
def test_unknown_length_units_are_refused_naming_the_unit_and_the_choices(unit):
    for function in (length_unit, length_scale):
        with pytest.raises(MeshtumbleError) as info:
            function(unit)
        message = str(info.value)
        assert repr(unit) in message and "\n" not in message
        choices = message[message.index("choose from") :]
        assert all(known in choices.replace(",", " ").replace(")", " ").split() for known in METRES), message
