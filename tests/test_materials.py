import pytest

from meshtumble.errors import MeshtumbleError
from meshtumble.materials import MATERIALS, find_material, parse_density, resolve_material


def test_titanium_reproduces_the_article_density():
    assert find_material("titanium").density == 4510.0


@pytest.mark.parametrize("name", ["Titanium", "TITANIUM", "ti", "Ti-6Al-4V", "ti64", "aluminum 6061",
                                  "Aluminium_6061", "stainless", "brass", "copper", "ABS", "pla",
                                  "nylon", "polycarbonate", "delrin", "water", "steel"])
def test_names_and_aliases_are_case_insensitive(name):
    assert find_material(name) in MATERIALS


def test_every_material_names_its_source():
    assert all(m.source and m.density > 0 for m in MATERIALS)
    assert len({m.name.lower() for m in MATERIALS}) == len(MATERIALS)


def test_unknown_name_suggests_the_closest():
    with pytest.raises(MeshtumbleError, match="did you mean Titanium"):
        find_material("titanum")


@pytest.mark.parametrize("text, kg_m3", [
    ("4.51 g/cm^3", 4510.0), ("4510 kg/m^3", 4510.0), ("4510", 4510.0), ("4.51g/cm³", 4510.0),
    ("0.163 lb/in^3", 0.163 * 0.45359237 / 0.0254**3), ("1e3 kg/m3", 1000.0), ("62.4 lb/ft^3", 62.4 * 16.01846337396),
])
def test_density_with_units(text, kg_m3):
    assert parse_density(text) == pytest.approx(kg_m3, rel=1e-9)


@pytest.mark.parametrize("text", ["", "abc", "4.51 furlongs", "-3 g/cm^3", "0 kg/m^3", "1e999 kg/m^3"])
def test_bad_density_is_refused(text):
    with pytest.raises(MeshtumbleError, match="--density"):
        parse_density(text)


def test_density_overrides_the_library_value_and_a_material_is_required():
    assert resolve_material("titanium", "4.43 g/cm^3").density == pytest.approx(4430.0)
    assert resolve_material(None, "1000").name == "custom"
    with pytest.raises(MeshtumbleError, match="no material"):
        resolve_material(None, None)
