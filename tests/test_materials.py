import pytest

from meshtumble.errors import MeshtumbleError
from meshtumble.materials import MATERIALS, find_material, parse_density, resolve_material


def test_titanium_reproduces_the_article_density():
    assert find_material("titanium").density == 4510.0


@pytest.mark.parametrize(
    "name",
    [
        "Titanium",
        "TITANIUM",
        "ti",
        "Ti-6Al-4V",
        "ti64",
        "aluminum 6061",
        "Aluminium_6061",
        "stainless",
        "brass",
        "copper",
        "ABS",
        "pla",
        "nylon",
        "polycarbonate",
        "delrin",
        "water",
        "steel",
    ],
)
def test_names_and_aliases_are_case_insensitive(name):
    assert find_material(name) in MATERIALS


def test_every_material_names_its_source():
    assert all(m.source and m.density > 0 for m in MATERIALS)
    assert len({m.name.lower() for m in MATERIALS}) == len(MATERIALS)


def test_unknown_name_suggests_the_closest():
    with pytest.raises(MeshtumbleError, match="did you mean Titanium"):
        find_material("titanum")


@pytest.mark.parametrize(
    "text, kg_m3",
    [
        ("4.51 g/cm^3", 4510.0),
        ("4510 kg/m^3", 4510.0),
        ("4.51g/cm³", 4510.0),
        ("0.163 lb/in^3", 0.163 * 0.45359237 / 0.0254**3),
        ("1e3 kg/m3", 1000.0),
        ("62.4 lb/ft^3", 62.4 * 16.01846337396),
    ],
)
def test_density_with_units(text, kg_m3):
    assert parse_density(text) == pytest.approx(kg_m3, rel=1e-9)


@pytest.mark.parametrize("text", ["", "abc", "4.51 furlongs", "-3 g/cm^3", "0 kg/m^3", "1e999 kg/m^3"])
def test_bad_density_is_refused(text):
    with pytest.raises(MeshtumbleError, match="--density"):
        parse_density(text)


@pytest.mark.parametrize(
    "text, spellings",
    [
        ("2.7", "'2.7 g/cm^3' or '2700 kg/m^3'"),  # aluminium, most likely g/cm³
        ("4510", "'4.51 g/cm^3' or '4510 kg/m^3'"),  # denser than any element in g/cm³: kg/m³
    ],
)
def test_a_bare_number_is_refused_with_both_spellings(text, spellings):
    """Today's silent kg/m³ made '--density 2.7' a part 1000 times too light."""
    with pytest.raises(MeshtumbleError) as info:
        parse_density(text)
    assert str(info.value) == f"--density {text!r}: give a unit, e.g. {spellings}"


def test_suggestions_name_each_material_once():
    # "aluminium 606" is close to three keys of one material: "aluminium 6061", "aluminum 6061", "aluminium"
    with pytest.raises(MeshtumbleError) as info:
        find_material("aluminium 606")
    message = str(info.value)
    assert message.count("Aluminium 6061") == 1 and "did you mean Aluminium 6061" in message


def test_density_overrides_the_library_value_and_a_material_is_required():
    assert resolve_material("titanium", "4.43 g/cm^3").density == pytest.approx(4430.0)
    assert resolve_material(None, "1000 kg/m^3").name == "custom"
    with pytest.raises(MeshtumbleError, match="no material"):
        resolve_material(None, None)
