"""The stages that need triangles say which B-rep faces their triangles lack (issue 21, item 1):
``analyze`` gives the B-rep's exact values with a warning; the recording, glTF, video and part
picture (one entry point, :func:`meshtumble.record.part_frame_mesh`) and the model exports
(:func:`meshtumble.exports.model.rigid_body`) each name the missing face themselves.

BRepMesh is made to leave a chosen face without triangles whatever it is asked, as it left face
11 of an Inventor 2021 part (Prusa's extruder-idler.stp, GPL, not committed: the cone faces that
fail in the survey are all in GPL/LGPL files); the child processes inherit the patch (forks).
The faces are counted by hand: a cylinder has 3 (its side, then its two caps), a box 6."""

from __future__ import annotations

import math
import warnings

import pytest
from cad.reason import OCP_MISSING

pytest.importorskip("OCP", reason=OCP_MISSING)

from cad import stepfiles as sf

from meshtumble.cli import main

MM3 = 1e-9
LACKS = "lack face 1 of 3 (OpenCASCADE could not tessellate it"


@pytest.fixture
def first_face_fails(monkeypatch):
    """BRepMesh leaves the first face it meets without triangles: the first of each product (each is
    tessellated in a child process of its own, which starts with the list empty)."""
    from meshtumble.cad import tessellate

    real, first = tessellate._triangulation, []

    def failing(face):
        if not first:
            first.append(face)
        return (None, real(face)[1]) if face.IsSame(first[0]) else real(face)

    monkeypatch.setattr(tessellate, "_triangulation", failing)


def _stderr(capsys, argv) -> list[str]:
    assert main(argv) == 0
    return capsys.readouterr().err.strip().splitlines()


def test_a_run_folder_and_an_export_name_the_missing_face(tmp_path, first_face_fails, capsys):
    path = sf.write_step(tmp_path / "cyl.step", sf.cylinder(5, 10))
    run = ["simulate", str(path), "--material", "steel", "--duration", "0.05", "--out", str(tmp_path / "runs")]
    said = [line for line in _stderr(capsys, run) if LACKS in line]
    assert said == [
        f"meshtumble: warning: {path}: the recording, glTF, video and part picture {LACKS}: the surface drawn "
        "is open there; the mass properties are the B-rep's, exact)"
    ]
    export = ["export", str(path), "--material", "steel", "--format", "mjcf", "--out", str(tmp_path / "ex")]
    assert [line for line in _stderr(capsys, export) if "the exported meshes " + LACKS in line]


def test_a_study_says_it_once(tmp_path, first_face_fails, capsys):
    path = sf.write_step(tmp_path / "cyl.step", sf.cylinder(5, 10))
    argv = ["tumble", str(path), "--material", "steel", "--duration", "0.05", "--out", str(tmp_path / "t")]
    assert len([line for line in _stderr(capsys, argv) if LACKS in line]) == 1


def test_analyze_gives_the_exact_values_and_no_stage_warning(tmp_path, first_face_fails, analyze):
    """analyze draws nothing: its own warnings name the face, its numbers are πr²h (by hand)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no UntessellatedWarning
        found = analyze(sf.write_step(tmp_path / "cyl.step", sf.cylinder(5, 10)))
    assert found["volume_m3"] == pytest.approx(math.pi * 25 * 10 * MM3, rel=1e-12)
    assert any("could not tessellate face 1 of 3" in w for w in found["mesh"]["warnings"])


def test_the_part_of_a_file_and_the_component_of_an_assembly_are_named(tmp_path, first_face_fails):
    """A file of two products (the first face of each fails): each part is named; the file as an
    assembly TOML's component: the component too. The warning is a UntessellatedWarning."""
    from meshtumble.cad.facets import UntessellatedWarning, untessellated
    from meshtumble.massprops import analyze_part
    from meshtumble.materials import find_material
    from meshtumble.record import part_frame_mesh
    from meshtumble.requests import PartSpec

    parts = [("pin", sf.cylinder(5, 10), sf.trsf()), ("block", sf.box(10, 10, 10), sf.trsf(translation_mm=(20, 0, 0)))]
    path = sf.write_assembly(tmp_path / "two.step", parts)
    steel = find_material("steel")
    analysis = analyze_part(PartSpec(source=str(path)), steel)
    assert untessellated(analysis) == ("part 'pin': face 1 of 3", "part 'block': face 1 of 6")
    with pytest.warns(UntessellatedWarning, match="lack part 'pin': face 1 of 3; part 'block': face 1 of 6 .*them"):
        part_frame_mesh(analysis)
    toml = tmp_path / "a.toml"
    toml.write_text('[[part]]\nname = "pins"\nfile = "two.step"\nmaterial = "steel"\n')
    assembly = analyze_part(PartSpec(source=str(toml)), None)
    assert untessellated(assembly) == ("'pins': part 'pin': face 1 of 3", "'pins': part 'block': face 1 of 6")


def test_a_mesh_and_a_whole_tessellation_say_nothing(tmp_path, analyze):
    from meshtumble.cad.facets import untessellated
    from meshtumble.massprops import analyze_part
    from meshtumble.materials import find_material
    from meshtumble.requests import PartSpec

    path = sf.write_step(tmp_path / "cyl.step", sf.cylinder(5, 10))
    assert untessellated(analyze_part(PartSpec(source=str(path)), find_material("steel"))) == ()
    assert untessellated(analyze_part(PartSpec(source="t-handle"), None)) == ()


def test_more_than_ten_faces_are_counted():
    from meshtumble.cad.tessellate import missing_faces

    assert missing_faces([], 6) == ""
    assert missing_faces([3], 6) == "face 3 of 6"
    assert missing_faces(list(range(1, 13)), 93) == "faces 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, ... (12 in all) of 93"
