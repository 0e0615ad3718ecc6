"""Tests of meshtumble.assembly.spec: every key of the assembly TOML, and every refusal one line
naming the TOML, the entry and the key."""

from __future__ import annotations

import numpy as np
import pytest

from meshtumble.assembly import MAX_ENTRIES, parse_mass, read_assembly_toml
from meshtumble.errors import MeshtumbleError
from meshtumble.materials import find_material
from meshtumble.tomlfile import MAX_TOML_BYTES

BODY = '[[part]]\nname = "body"\nfile = "cube.stl"\nmaterial = "steel"\n'


def part(**keys) -> str:
    """A ``[[part]]`` named insert of small.stl in aluminium, with ``keys`` (TOML values) added or
    replaced (None removes a key)."""
    table = {"name": '"insert"', "file": '"small.stl"', "material": '"al6061"', **keys}
    return "[[part]]\n" + "".join(f"{k} = {v}\n" for k, v in table.items() if v is not None)


def test_every_key_read(toml):
    path = toml(
        'name = "bracket"\n[units]\nlength = "cm"\n'
        + BODY
        + 'units = "in"\ntranslate = [1, 2, 3]\nrotate_deg = [0, 0, 90]\n'
        + part(material=None, density='"2.5 g/cm^3"')
        + part(name='"weight"', file='"cube.stl"', material=None, mass='"125 g"')
        + '[[part]]\nname = "handle"\nshape = "T-Handle"\ndiameter = 2\nstem_length = 8\nsegments = 16\n'
        + 'material = "ti"\n'
        + '[[point_mass]]\nname = "battery"\nmass = "45 g"\nat = [1, 0, 0.5]\n'
        + '[[point_mass]]\nmass = "1 lb"\nat = [0, 0, 0]\n'
    )
    spec = read_assembly_toml(path)
    assert (spec.name, spec.units, spec.path) == ("bracket", "cm", path)
    body, insert, weight, handle = spec.parts
    assert body.name == "body" and body.file == path.parent / "cube.stl" and body.units == "in"
    assert body.material == find_material("steel") and body.mass is None
    np.testing.assert_allclose(body.translation, [0.01, 0.02, 0.03])  # cm
    np.testing.assert_allclose(body.rotation, [[0, -1, 0], [1, 0, 0], [0, 0, 1]], atol=1e-15)
    assert (
        insert.material.density == 2500.0 and insert.material.name == "custom" and str(path) in insert.material.source
    )
    np.testing.assert_array_equal(insert.rotation, np.eye(3))
    np.testing.assert_array_equal(insert.translation, np.zeros(3))
    assert weight.material is None and weight.mass == pytest.approx(0.125) and weight.mass_text == "125 g"
    assert handle.shape == "t-handle" and handle.file is None and handle.segments == 16
    assert handle.dimensions == pytest.approx({"diameter": 0.02, "stem_length": 0.08})  # cm -> m
    (battery, b_mass, b_at), (unnamed, u_mass, u_at) = spec.point_masses
    np.testing.assert_array_equal(u_at, np.zeros(3))
    assert (battery, unnamed) == ("battery", "point mass 2")
    assert b_mass == pytest.approx(0.045) and u_mass == pytest.approx(0.45359237)
    np.testing.assert_allclose(b_at, [0.01, 0, 0.005])


def test_defaults(toml):
    path = toml("[[part]]\nfile = 'cube.stl'\n[[part]]\nshape = 't-handle'\n", name="plain.toml")
    spec = read_assembly_toml(path, segments=24)
    assert (spec.name, spec.units) == ("plain", "mm")  # the TOML's stem; mm
    cube, handle = spec.parts
    assert (cube.name, handle.name) == ("cube", "t-handle")  # the file's stem, the shape's name
    assert cube.material is None and cube.mass is None and cube.units is None
    assert handle.segments == 24 and handle.dimensions == {}


@pytest.mark.parametrize(
    "text, expected",
    [
        ('nmae = "x"\n' + BODY, "unknown key 'nmae' (did you mean 'name'?)"),
        ('[units]\nlenght = "mm"\n' + BODY, "[units]: unknown key 'lenght' (did you mean 'length'?)"),
        ('units = "mm"\n' + BODY, "units: expected a table [units]"),
        ('[units]\nlength = "furlong"\n' + BODY, "[units]: length 'furlong': unknown length unit"),
        ("name = 3\n" + BODY, "name: expected a non-empty string, got 3"),
        (BODY + "densty = '1 g/cm^3'\n", "part 1 'body': unknown key 'densty' (did you mean 'density'?)"),
        (BODY + "translation = [0, 0, 0]\n", "part 1 'body': unknown key 'translation' (did you mean 'translate'?)"),
        (BODY + "diameter = 3\n", "part 1 'body': unknown key 'diameter'"),  # a shape's key on a file
        (BODY + "segments = 16\n", "part 1 'body': unknown key 'segments'"),
        (part(file=None, shape='"t-handle"', diamter=3), "part 1 'insert': unknown key 'diamter' (did you mean"),
        (part(file=None, shape='"sphere"'), "part 1 'insert': shape 'sphere': not a built-in shape (known: t-handle"),
        (part(shape='"t-handle"'), "part 1 'insert': give exactly one of file and shape"),
        (part(file=None), "part 1 'insert': give exactly one of file and shape"),
        (part(density='"1 g/cm^3"'), "part 1 'insert': material and density both given; give one of"),
        (part(mass='"1 g"'), "part 1 'insert': material and mass both given"),
        (part(material=None, mass='"1 g"', density='"1 g/cm^3"'), "part 1 'insert': density and mass both given"),
        (part(file='"missing.stl"'), "part 1 'insert': file 'missing.stl': no such file ("),
        (part(file='"."'), "part 1 'insert': file '.': is a directory, not a regular mesh file ("),
        (part(file='"other.toml"'), "part 1 'insert': file 'other.toml': an assembly TOML cannot be a part of another"),
        (part(file="3"), "part 1 'insert': file: expected a path relative to the TOML, got 3"),
        (part(material='"unobtainium"'), "part 1 'insert': material: unknown material 'unobtainium'"),
        (part(material="7"), "part 1 'insert': material: expected a string, got 7"),
        (part(material=None, density='"2.7"'), "part 1 'insert': density '2.7': give a unit, e.g. '2.7 g/cm^3'"),
        (part(material=None, density="2700"), "part 1 'insert': density '2700': give a unit"),
        (part(material=None, density='"2.7 g/furlong"'), "part 1 'insert': density '2.7 g/furlong': unknown unit"),
        (part(material=None, density='"-2.7 g/cm^3"'), "part 1 'insert': density '-2.7 g/cm^3': must be positive"),
        (part(material=None, mass='"0 g"'), "part 1 'insert': mass '0 g': must be positive and finite"),
        (part(material=None, mass='"-5 kg"'), "part 1 'insert': mass '-5 kg': must be positive and finite"),
        (part(material=None, mass='"nan g"'), "part 1 'insert': mass 'nan g': must be positive and finite"),
        (part(material=None, mass='"inf kg"'), "part 1 'insert': mass 'inf kg': must be positive and finite"),
        (part(material=None, mass='"1e400 kg"'), "part 1 'insert': mass '1e400 kg': must be positive and finite"),
        (part(material=None, mass='"125"'), "part 1 'insert': mass '125': give a unit (kg, g, lb)"),
        (part(material=None, mass="125"), "part 1 'insert': mass 125: give a unit"),
        (part(material=None, mass='"125 stone"'), "part 1 'insert': mass '125 stone': unknown unit 'stone'"),
        (part(material=None, mass='"heavy"'), "part 1 'insert': mass 'heavy': expected a number and a unit"),
        (part(material=None, mass="true"), "part 1 'insert': mass True: expected a number and a unit"),
        (part(units='"furlong"'), "part 1 'insert': units 'furlong': unknown length unit"),
        (part(translate="[1, 2]"), "part 1 'insert': translate: expected 3 numbers [x, y, z], got 2 values"),
        (part(translate="5"), "part 1 'insert': translate: expected 3 numbers [x, y, z], got 5"),
        (part(translate='[1, "2", 3]'), "part 1 'insert': translate: expected a finite number, got '2'"),
        (part(translate="[1, true, 3]"), "part 1 'insert': translate: expected a finite number, got True"),
        (part(translate="[nan, 0, 0]"), "part 1 'insert': translate: expected a finite number, got nan"),
        (part(translate="[1e70, 0, 0]"), "part 1 'insert': translate: [1e+70, 0, 0] is out of range"),
        (part(rotate_deg="[0, 0, 0, 0]"), "part 1 'insert': rotate_deg: expected 3 numbers [x, y, z], got 4 values"),
        (part(rotate_deg="[0, inf, 0]"), "part 1 'insert': rotate_deg: expected a finite number, got inf"),
        (part(name='""'), "part 1 '': name: expected a non-empty string, got ''"),
        (part(name="1"), "part 1: name: expected a non-empty string, got 1"),
        # a live terminal escape in the parts table, and names longer than any folder name (hostile try-out)
        (
            part(name='"x\\u001b[31mRED"'),
            "part 1 'x\\x1b[31mRED': name 'x\\x1b[31mRED': control characters are not allowed",
        ),
        (part(name='"' + "n" * 201 + '"'), "name: 201 characters, more than the 200 allowed"),
        (part(file=None, shape='"t-handle"', segments=2), "part 1 'insert': segments: expected a whole number of at"),
        (part(file=None, shape='"t-handle"', segments="true"), "part 1 'insert': segments: expected a whole number"),
        (part(file=None, shape='"t-handle"', diameter='"2"'), "part 1 'insert': diameter: expected a finite number"),
        (BODY + part(name='"body"'), "part 2 'body': name 'body': already the name of part 1 'body'"),
        (BODY + '[[point_mass]]\nname = "body"\nmass = "1 g"\nat = [0, 0, 0]\n', "point_mass 1 'body': name 'body':"),
        ("[[part]]\nfile = 'cube.stl'\n" * 2, "part 2: name 'cube': already the name of part 1"),
        (
            BODY + '[[point_mass]]\nmas = "1 g"\nat = [0, 0, 0]\n',
            "point_mass 1: unknown key 'mas' (did you mean 'mass'?)",
        ),
        (BODY + '[[point_mass]]\nname = "b"\nat = [0, 0, 0]\n', "point_mass 1 'b': mass: missing"),
        (BODY + '[[point_mass]]\nname = "b"\nmass = "1 g"\n', "point_mass 1 'b': at: missing"),
        (BODY + '[[point_mass]]\nname = "b"\nmass = "0 g"\nat = [0, 0, 0]\n', "point_mass 1 'b': mass '0 g': must be"),
        (BODY + '[[point_mass]]\nname = "b"\nmass = "1 g"\nat = [0, 0]\n', "point_mass 1 'b': at: expected 3 numbers"),
        ('[part]\nfile = "cube.stl"\n', "part: expected [[part]] tables (an array of tables)"),
        ('part = ["cube.stl"]\n', "part: expected [[part]] tables"),
        ('name = "empty"\n', "no [[part]] and no [[point_mass]]: an assembly needs at least one"),
        ("[[part]\n", "not valid TOML"),
    ],
)
def test_refusals(refusal, text, expected):
    assert expected in refusal(text)


def test_refusals_come_before_loading(refusal, monkeypatch):
    """A bad second entry is refused before the first is loaded."""
    import meshtumble.assembly.loading as load

    monkeypatch.setattr(load, "load_part", lambda *a, **k: pytest.fail("loaded a part"))
    assert "part 2 'insert': material: unknown material" in refusal(BODY + part(material='"unobtainium"'))


def test_too_many_entries_refused_first(refusal):
    """More than MAX_ENTRIES parts and point masses: refused before any entry is checked (the part's
    file is missing, and that is not what is said)."""
    masses = '[[point_mass]]\nmass="1 g"\nat=[0,0,0]\n' * MAX_ENTRIES
    message = refusal(part(file='"missing.stl"') + masses)
    assert f"1 parts and {MAX_ENTRIES} point masses, more than the {MAX_ENTRIES} an assembly may have" in message


def test_size_limit(refusal):
    """The TOML is read by tomlfile.read_toml, with its size limit."""
    message = refusal(BODY + "#" * MAX_TOML_BYTES + "\n")
    assert f"larger than the {MAX_TOML_BYTES / 1e6:.4g} MB a TOML file may be" in message


def test_no_material_refused_without_a_default(refusal):
    message = refusal(part(material=None))
    assert message == "part 1 'insert': no material: give material, density or mass (or --material or --density)"


@pytest.mark.parametrize(
    "text, kg", [("125 g", 0.125), ("0.2 kg", 0.2), ("2 lb", 0.90718474), ("1e3 g", 1.0), (".5kg", 0.5)]
)
def test_parse_mass(text, kg):
    assert parse_mass(text) == pytest.approx(kg, rel=1e-15)


def test_parse_mass_refusal_is_one_line():
    with pytest.raises(MeshtumbleError, match=r"^mass '': expected a number and a unit"):
        parse_mass("")
