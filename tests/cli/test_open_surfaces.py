"""The options that give an open surface mass properties (--shell, --hull), on every command that
reads a part: one-line refusals, the method on the report's first line, ``--json``'s ``method`` and
``error_bound_rel``, config.toml and assembly ``[[part]]`` keys that ask for them again.
References: the polygonal tube's closed form (tests/geometry/test_shell.py), real open meshes of
the corpus (tests/data/corpus/SOURCES.tsv)."""

import csv
import json
import math
import shutil
import tomllib
from pathlib import Path

import numpy as np
import pytest
from surfacefiles import tube

from meshtumble.cli import main

CORPUS = Path(__file__).resolve().parents[1] / "data" / "corpus"
TEAPOT = str(CORPUS / "trimesh_teapot.stl")  # trimesh's teapot: six holes
DENSITY = ("--density", "1000 kg/m^3")


def analyze(capsys, *argv):
    code = main(["analyze", *argv, *DENSITY, "--json"])
    captured = capsys.readouterr()
    return code, (json.loads(captured.out) if code == 0 else captured.err)


def test_an_open_surface_is_refused_naming_the_options_that_help(capsys):
    assert main(["analyze", TEAPOT, *DENSITY]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "surface is not closed: 64 boundary edges in 6 holes" in err
    assert "; --fill-holes closes small holes, --shell THICKNESS takes it as a thin wall, --hull its convex hull" in err


def test_fill_holes_takes_a_size_or_none(capsys, tmp_path):
    code, err = analyze(capsys, TEAPOT, "--fill-holes")
    assert code == 2 and err.count("\n") == 1
    assert "--fill-holes 0.8 mm (1% of the part's diagonal): 6 of its 6 holes are wider" in err
    code, filled = analyze(capsys, TEAPOT, "--fill-holes", "39 mm")
    assert code == 0 and filled["method"] == "filled" and filled["mesh"]["closed"]
    assert 0 < filled["error_bound_rel"] < 1
    assert "filled 6 holes (rims up to 38.9 mm)" in filled["mesh"]["warnings"][0]
    code, err = analyze(capsys, "--fill-holes", TEAPOT)  # the size comes first: the part is taken for it
    assert code == 2 and "argument --fill-holes" in err and "not a number with a unit" in err


def test_hull_and_shell_say_their_method_on_the_first_line_and_in_json(capsys):
    code, hull = analyze(capsys, TEAPOT, "--hull")
    assert code == 0 and hull["method"] == "hull" and 0 < hull["error_bound_rel"] < 1  # over its holes fanned shut
    code, shell = analyze(capsys, TEAPOT, "--shell", "0.01 mm")
    assert code == 0 and shell["method"] == "shell" and 0 < shell["error_bound_rel"] < 1e-3
    assert shell["volume_m3"] == pytest.approx(shell["area_m2"] * 1e-5, rel=1e-12)  # t·A
    assert main(["analyze", TEAPOT, *DENSITY, "--shell", "0.01 mm"]) == 0
    first = capsys.readouterr().out.splitlines()[0]
    assert "solid: a thin wall on the surface (--shell), error bound" in first


@pytest.mark.parametrize(
    ("given", "said"),
    [
        (["--shell", "1"], "argument --shell: '1': --shell needs its unit"),
        (["--shell", "nan mm"], "argument --shell: 'nan mm': not a number with a unit"),
        (["--shell", "-1 mm"], "--shell must be a positive length"),
        (["--shell", "0 mm"], "--shell must be a positive length"),
        (["--shell", "1e400 mm"], "--shell must be a positive length"),
        (["--shell", "1 furlong"], "unknown unit 'furlong'"),
        (["--shell", "1e300 m"], "not a thin wall on this surface"),
        (["--hull", "--shell", "1 mm"], "--hull and --shell are different ways to make the solid: choose one"),
        (["--hull", "--union"], "--union and --hull are two ways to make the solid: choose one"),
        (["--fill-holes", "1 mm", "--shell", "1 mm"], "--shell and --fill-holes are different ways"),
        (["--fill-holes", "-2 mm"], "--fill-holes must be a positive length"),
    ],
)
def test_bad_surface_options_are_one_line_exit_2(capsys, given, said):
    assert main(["analyze", TEAPOT, *DENSITY, *given]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and said in err


def test_a_built_in_shape_is_a_solid_already(capsys):
    assert main(["analyze", "t-handle", "--hull"]) == 2
    assert "t-handle: --hull applies to files, not to a built-in shape" in capsys.readouterr().err


def write_tube(folder: Path) -> str:
    import trimesh

    vertices, faces = tube(20.0, 80.0, 16)  # mm
    path = folder / "tube.stl"
    trimesh.Trimesh(vertices, faces, process=False).export(path)
    return str(path)


def test_simulate_records_the_shell_and_its_config_runs_it_again(capsys, tmp_path):
    path = write_tube(tmp_path)
    run = ["--axis", "min", "--duration", "0.2", "--dt", "0.01", "--no-record", *DENSITY]
    assert main(["simulate", path, "--shell", "0.5 mm", "--out", str(tmp_path / "a"), *run]) == 0
    (folder,) = (tmp_path / "a").iterdir()
    settings = tomllib.loads((folder / "config.toml").read_text())
    assert settings["part"]["shell"] == f"{0.5e-3!r} m"
    mass = settings["mass_properties"]["mass_kg"]
    w = 2 * 20e-3 * math.sin(math.pi / 16)
    assert mass == pytest.approx(1000 * 0.5e-3 * 16 * w * 80e-3, rel=1e-12)  # ρ t A of its 16 strips
    capsys.readouterr()
    assert main(["simulate", "--config", str(folder / "config.toml"), "--out", str(tmp_path / "b"), "--no-record"]) == 0
    (again,) = (tmp_path / "b").iterdir()
    assert tomllib.loads((again / "config.toml").read_text())["mass_properties"]["mass_kg"] == mass
    np.testing.assert_array_equal(
        np.loadtxt(folder / "omega.csv", delimiter=",", skiprows=1),
        np.loadtxt(again / "omega.csv", delimiter=",", skiprows=1),
    )


def test_an_assembly_part_takes_the_same_keys(capsys, tmp_path):
    write_tube(tmp_path)
    shutil.copy(TEAPOT, tmp_path / "teapot.stl")
    toml = tmp_path / "a.toml"
    toml.write_text(
        '[[part]]\nfile = "tube.stl"\nshell = "0.5 mm"\ndensity = "1000 kg/m^3"\n'
        '[[part]]\nfile = "teapot.stl"\nhull = true\ndensity = "1000 kg/m^3"\ntranslate = [100, 0, 0]\n'
        '[[part]]\nname = "filled"\nfile = "teapot.stl"\nfill_holes = "39 mm"\ndensity = "1000 kg/m^3"\n'
    )
    code, result = analyze(capsys, str(toml))
    assert code == 0
    code, hull = analyze(capsys, TEAPOT, "--hull")
    code, filled = analyze(capsys, TEAPOT, "--fill-holes", "39 mm")
    w = 2 * 20e-3 * math.sin(math.pi / 16)
    shell = 1000 * 0.5e-3 * 16 * w * 80e-3
    assert result["mass_kg"] == pytest.approx(shell + hull["mass_kg"] + filled["mass_kg"], rel=1e-12)
    toml.write_text('[[part]]\nfile = "teapot.stl"\nfill_holes = true\ndensity = "1000 kg/m^3"\n')
    assert main(["analyze", str(toml), *DENSITY]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "a.toml: part 1: " in err and "teapot.stl: --fill-holes 0.8 mm (1% of" in err
    toml.write_text('[[part]]\nfile = "tube.stl"\nshell = "0.5 mm"\nhull = true\ndensity = "1000 kg/m^3"\n')
    assert main(["analyze", str(toml), *DENSITY]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "part 1: hull and shell: different ways to make the solid" in err
    for value, said in (("1", 'shell = 1: expected a length with its unit, e.g. "1.5 mm"'), ('"2"', "needs its unit")):
        toml.write_text(f'[[part]]\nfile = "tube.stl"\nshell = {value}\ndensity = "1000 kg/m^3"\n')
        assert main(["analyze", str(toml), *DENSITY]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and said in err
    assert main(["analyze", str(toml), *DENSITY, "--hull"]) == 2
    assert "--hull does not apply to an assembly TOML" in capsys.readouterr().err


def test_batch_analyses_every_file_with_the_shell(capsys, tmp_path):
    path = write_tube(tmp_path)
    out = tmp_path / "r.csv"
    assert main(["batch", path, TEAPOT, *DENSITY, "--shell", "0.01 mm", "--out", str(out), "--workers", "1"]) == 0
    rows = list(csv.DictReader(out.open()))
    assert [row["status"] for row in rows] == ["ok", "ok"]
    assert {row["method"] for row in rows} == {"shell"} and all(float(row["error_bound_rel"]) >= 0 for row in rows)


def test_a_robots_meshes_get_the_method_too(capsys):
    # the UR5's collision meshes (tests/data/robots/README.md): each link's computed mass is its
    # mesh's convex hull's (trimesh) in the material
    import trimesh

    robots = CORPUS.parent / "robots" / "ur5"
    argv = [str(robots / "urdf" / "ur5.urdf"), "--material", "al6061", "--geometry", "collision"]
    argv += ["--package-path", f"ur_description={robots}", "--hull", "--json"]
    assert main(["analyze", *argv]) == 0
    links = {link["name"]: link for link in json.loads(capsys.readouterr().out)["links"]}
    for name, mesh in (("shoulder_link", "shoulder"), ("wrist_3_link", "wrist3")):
        hull = trimesh.load(robots / "meshes" / "ur5" / "collision" / f"{mesh}.obj", force="mesh").convex_hull
        assert links[name]["computed"]["mass_kg"] == pytest.approx(2700.0 * hull.volume, rel=1e-9)


def test_solid_winding_on_every_surface_of_the_command_line(capsys, tmp_path):
    """--solid winding: its method in --json and on the first line, one-line refusals beside the
    other methods, the assembly key ``solid = "winding"`` and config.toml's record of it."""
    code, winding = analyze(capsys, TEAPOT, "--solid", "winding")
    assert code == 0 and winding["method"] == "winding" and 0 < winding["error_bound_rel"] < 0.5
    assert main(["analyze", TEAPOT, *DENSITY, "--solid", "winding"]) == 0
    assert "solid: where its winding number is at least ½ (--solid winding)" in capsys.readouterr().out.splitlines()[0]
    for given, said in (
        (["--solid", "winding", "--hull"], "--hull and --solid winding are different ways to make the solid"),
        (["--solid", "winding", "--union"], "--union and --solid winding are two ways to make the solid"),
        (["--solid", "exact"], "argument --solid: invalid choice: 'exact'"),
    ):
        assert main(["analyze", TEAPOT, *DENSITY, *given]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and said in err
    shutil.copy(TEAPOT, tmp_path / "teapot.stl")
    toml = tmp_path / "a.toml"
    toml.write_text('[[part]]\nfile = "teapot.stl"\nsolid = "winding"\ndensity = "1000 kg/m^3"\n')
    code, result = analyze(capsys, str(toml))
    assert code == 0 and result["mass_kg"] == pytest.approx(winding["mass_kg"], rel=1e-12)
    toml.write_text('[[part]]\nfile = "teapot.stl"\nsolid = "exact"\ndensity = "1000 kg/m^3"\n')
    assert main(["analyze", str(toml), *DENSITY]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "part 1: solid = 'exact': expected \"winding\"" in err
    run = ["--axis", "min", "--duration", "0.2", "--dt", "0.01", "--no-record", *DENSITY]
    assert main(["simulate", TEAPOT, "--solid", "winding", "--out", str(tmp_path / "r"), *run]) == 0
    (folder,) = (tmp_path / "r").iterdir()
    assert tomllib.loads((folder / "config.toml").read_text())["part"]["solid"] == "winding"
