"""``strict`` in an assembly TOML (issue 21, issue 20's leftover): ``[[part]] strict = true``, the
file-wide ``strict`` (every part's default, a part's own overriding it) and ``--strict`` (every part,
whatever its key says) refuse a part as ``analyze --strict`` refuses the file: any crossing of its
surfaces or overlap of its bodies. A scene file's objects under ``--strict`` likewise.

Reference: two 10 mm cubes, the second moved 5 mm along x, cross in a 5×10×10 mm box: 500 mm³
counted twice (by hand); one cube alone is 1000 mm³."""

from __future__ import annotations

import json

import numpy as np
import pytest
from cubes import cube_soup
from partfiles import write

from meshtumble.assembly import load_toml
from meshtumble.cli import main
from meshtumble.materials import find_material

MM3 = 1e-9
PART = '[[part]]\nfile = "{file}"\nmaterial = "al6061"\n'


@pytest.fixture
def crossing(folder):
    """``two.stl`` beside the cubes: two 10 mm cubes sharing 500 mm³."""
    write(folder / "two.stl", np.concatenate([cube_soup(size=10.0), cube_soup(offset=(5, 0, 0), size=10.0)]))
    return folder / "two.stl"


def test_a_part_that_crosses_loads_with_its_warning_when_not_strict(crossing, toml):
    assembly = load_toml(toml(PART.format(file="two.stl")))
    part = assembly.components[0].part
    assert part.mass_integrals.volume == pytest.approx(2000 * MM3, rel=1e-12)  # summed, as asked: and said
    assert any("surfaces cross" in w and "500 mm³" in w for w in part.warnings)


def test_a_strict_part_is_refused_naming_its_key(crossing, refusal):
    message = refusal(PART.format(file="two.stl") + "strict = true\n")
    assert message.startswith("part 1: ")
    assert "surfaces cross" in message and "500 mm³" in message and "refused (strict = true in part 1)" in message


def test_the_file_wide_key_is_every_parts_default_and_a_part_overrides_it(crossing, toml, refusal):
    message = refusal("strict = true\n" + PART.format(file="two.stl"))
    assert "refused (strict = true in part 1)" in message
    kept = load_toml(toml("strict = true\n" + PART.format(file="two.stl") + "strict = false\n"))
    assert kept.components[0].part.mass_integrals.volume == pytest.approx(2000 * MM3, rel=1e-12)


def test_a_file_loaded_once_is_strict_when_any_entry_placing_it_asks(crossing, refusal):
    """The two entries share one load: the second's key refuses it, and the refusal names that entry."""
    text = PART.format(file="two.stl") + PART.format(file="two.stl") + 'name = "again"\nstrict = true\n'
    assert "refused (strict = true in part 2 'again')" in refusal(text)


def test_the_command_lines_strict_makes_every_part_strict(crossing, refusal):
    message = refusal(PART.format(file="two.stl") + "strict = false\n", strict=True)
    assert "refused (--strict)" in message


def test_a_strict_part_that_does_not_cross_has_the_same_numbers(folder, toml):
    plain = load_toml(toml(PART.format(file="cube.stl"))).components[0].part
    strict = load_toml(toml(PART.format(file="cube.stl") + "strict = true\n", name="s.toml"), strict=True)
    part = strict.components[0].part
    assert part.mass_integrals.volume == pytest.approx(1000 * MM3, rel=1e-12)  # the cube, by hand
    assert np.array_equal(part.vertices, plain.vertices) and part.warnings == plain.warnings


@pytest.mark.parametrize("value", ['"yes"', "1", "0", "[true]", "{}"])
def test_strict_must_be_true_or_false(folder, refusal, value):
    assert refusal(PART.format(file="cube.stl") + f"strict = {value}\n") == (
        f"part 1: strict: expected true or false, got {_python(value)!r}"
    )
    assert refusal(f"strict = {value}\n" + PART.format(file="cube.stl")) == (
        f"strict: expected true or false, got {_python(value)!r}"
    )


def _python(toml_value: str):
    import tomllib

    return tomllib.loads(f"v = {toml_value}")["v"]


def test_analyze_and_simulate_refuse_an_assembly_under_strict_and_write_nothing(crossing, toml, tmp_path, capsys):
    path = toml(PART.format(file="two.stl"))
    out = tmp_path / "run"
    for argv in (["analyze", str(path), "--strict"], ["simulate", str(path), "--strict", "--out", str(out)]):
        assert main(argv) == 2
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and "Traceback" not in err
        assert f"{path}: part 1: " in err and "refused (--strict)" in err
    assert not out.exists()
    assert main(["analyze", str(path), "--json"]) == 0  # without it: measured and warned
    assert json.loads(capsys.readouterr().out)["volume_m3"] == pytest.approx(2000 * MM3, rel=1e-12)


def _obj(objects) -> str:
    lines, n = [], 0
    for name, soup in objects:
        lines.append(f"o {name}")
        for triangle in soup:
            lines += ["v " + " ".join(repr(float(x)) for x in corner) for corner in triangle]
            lines.append(f"f {n + 1} {n + 2} {n + 3}")
            n += 3
    return "\n".join(lines) + "\n"


def test_a_scene_objects_crossing_is_refused_under_strict(tmp_path, capsys):
    """A scene of two objects, ``A`` the two crossing cubes: --strict refuses naming ``A`` (before, it
    was not passed to the scene's objects)."""
    two = np.concatenate([cube_soup(size=10.0), cube_soup(offset=(5, 0, 0), size=10.0)])
    path = tmp_path / "scene.obj"
    path.write_text(_obj([("A", two), ("B", cube_soup(offset=(30, 0, 0), size=10.0))]))
    from meshtumble.assembly.scene import load_scene

    material = (("*", find_material("al6061")),)
    assert load_scene(path, material).components[0].part.mass_integrals.volume == pytest.approx(2000 * MM3)
    assert main(["analyze", str(path), "--material-map", "*=al6061", "--strict"]) == 2
    err = capsys.readouterr().err.strip()
    assert "object 'A'" in err and "refused (--strict)" in err and len(err.splitlines()) == 1
