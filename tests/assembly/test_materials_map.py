"""Tests of meshtumble.assembly.materials_map: ``--material-map`` parsed, its refusals one line
naming the entry, first match wins."""

from __future__ import annotations

import pytest

from meshtumble.assembly import match_material, parse_material_map
from meshtumble.assembly.materials_map import MAX_MAP_ENTRIES, as_material_map
from meshtumble.errors import MeshtumbleError
from meshtumble.materials import find_material

STEEL, ALUMINIUM = find_material("steel"), find_material("al6061")


def test_parse_in_order():
    assert parse_material_map("insert*=steel, *=al6061") == (("insert*", STEEL), ("*", ALUMINIUM))
    assert parse_material_map(" bolt? = Stainless ") == (("bolt?", find_material("stainless")),)


def test_density_entries():
    ((pattern, material),) = parse_material_map("foam*=30 kg/m^3")
    assert pattern == "foam*" and material.density == 30.0 and material.name == "custom"
    assert material.source == "--material-map foam*=30 kg/m^3"


@pytest.mark.parametrize(
    "text, expected",
    [
        ("", "--material-map '': give pattern=material pairs"),
        ("  ", "--material-map '  ': give pattern=material pairs"),
        ("steel", "--material-map 'steel': expected pattern=material"),
        ("=steel", "--material-map '=steel': empty pattern before '='"),
        ("a*=", "--material-map 'a*=': no material after '='"),
        ("a*=unobtainium", "--material-map 'a*=unobtainium': unknown material 'unobtainium'"),
        ("a*=2.7", "--material-map 'a*=2.7': give a unit, e.g. '2.7 g/cm^3'"),
        ("a*=2.7 g/furlong", "--material-map 'a*=2.7 g/furlong': unknown unit"),
        ("a*=-1 g/cm^3", "--material-map 'a*=-1 g/cm^3': must be positive"),
        ("a=steel," * MAX_MAP_ENTRIES + "b=al", f"more than the {MAX_MAP_ENTRIES} allowed"),
    ],
)
def test_refusals(text, expected):
    with pytest.raises(MeshtumbleError) as info:
        parse_material_map(text)
    assert "\n" not in str(info.value)
    assert expected in str(info.value)


def test_first_match_wins_case_sensitive():
    material_map = parse_material_map("insert*=steel,*=al6061")
    assert match_material(material_map, "insert-1") == STEEL
    assert match_material(material_map, "Insert-1") == ALUMINIUM  # fnmatchcase on every platform
    assert match_material(parse_material_map("insert*=steel"), "body") is None
    assert match_material(parse_material_map("[ab]?=steel"), "a1") == STEEL


def test_as_material_map():
    assert as_material_map(None) is None and as_material_map("") is None
    parsed = parse_material_map("*=steel")
    assert as_material_map("*=steel") == parsed and as_material_map(parsed) == parsed
