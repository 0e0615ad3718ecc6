"""``meshtumble materials`` through ``main(argv)``: the library as a table and as JSON."""

import json

from meshtumble.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_materials_command(capsys):
    code, out, _ = run(capsys, "materials")
    assert code == 0 and "Titanium" in out and "4510" in out


def test_the_table_prints_each_density_in_both_units(capsys):
    code, out, err = run(capsys, "materials")
    assert code == 0 and err == ""
    header, *rows = out.splitlines()
    assert header.split()[:3] == ["material", "g/cm³", "kg/m³"]
    titanium = next(row for row in rows if row.startswith("Titanium "))
    # the article's titanium: 4.51 g/cm³ = 4510 kg/m³ (docs/mass-properties.md §5)
    assert titanium.split()[1:3] == ["4.51", "4510"]
    water = next(row for row in rows if row.startswith("Water "))
    assert water.split()[1:3] == ["0.9982", "998.2"]  # CRC Handbook, water at 20 °C


def test_json_lists_every_material_with_its_density_aliases_and_source(capsys):
    code, out, err = run(capsys, "materials", "--json")
    assert code == 0 and err == ""
    data = json.loads(out)
    assert isinstance(data, list) and len(data) >= 13
    assert all(set(m) == {"name", "density_kg_m3", "aliases", "source"} for m in data)
    assert all(m["source"] and m["density_kg_m3"] > 0 for m in data)
    titanium = next(m for m in data if m["name"] == "Titanium")
    assert titanium["density_kg_m3"] == 4510.0 and "ti" in titanium["aliases"]
