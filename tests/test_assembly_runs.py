"""Runs of an assembly (issue 10, item 5): one rigid body, each part its own colored mesh in the
recording, point masses as points, the run folder and config named for the assembly.

The analysis is built here by hand from :mod:`meshtumble.assembly.model`: two boxes of different
densities (one rotated 90° about z and moved) and a point mass, the totals summed by hand (each
box's centroid tensor m/12·diag(b²+c², a²+c², a²+b²), rotated as R I Rᵀ and shifted by the
parallel-axis theorem to the total centroid).
"""

from __future__ import annotations

import json
import tomllib

import numpy as np
import pytest
from partfiles import write
from rrdfiles import box, entity_paths, read_static
from runcases import short

from meshtumble import runs
from meshtumble.assembly.model import Assembly, Component, PointMass
from meshtumble.core.triangles import properties_from_totals
from meshtumble.geometry import load_part
from meshtumble.massprops import Analysis
from meshtumble.materials import Material
from meshtumble.record import PART_PALETTE, RunRecord
from meshtumble.requests import OutputSpec
from meshtumble.writers import run_title

SIZES = {"body": (0.10, 0.05, 0.02), "insert": (0.03, 0.02, 0.01)}
DENSITIES = {"body": 2700.0, "insert": 7850.0}
#: the insert's placement: 90° about z, then moved
ROTATION = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
TRANSLATION = np.array([0.03, 0.01, 0.015])
BATTERY = (0.045, np.array([-0.04, 0.02, 0.0]))


def soup(vertices, faces):
    return vertices[faces]


def box_inertia(mass, size):
    a, b, c = size
    return mass / 12 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])


def shifted(mass, d):
    return mass * (d @ d * np.eye(3) - np.outer(d, d))


@pytest.fixture
def assembly_analysis(tmp_path):
    """The hand-made analysis of the assembly, and the merged part's file."""
    body_v, faces = box(SIZES["body"])
    insert_v, _ = box(SIZES["insert"])
    insert_v = insert_v @ ROTATION.T + TRANSLATION
    write(tmp_path / "body.stl", soup(body_v, faces))
    write(tmp_path / "insert.stl", soup(insert_v, faces))
    write(tmp_path / "merged.stl", np.concatenate([soup(body_v, faces), soup(insert_v, faces)]))
    (tmp_path / "bracket.toml").write_text("# stands for the assembly file\n")
    body, insert = (load_part(str(tmp_path / f"{n}.stl"), units="m") for n in ("body", "insert"))
    merged = load_part(str(tmp_path / "merged.stl"), units="m")
    materials = {n: Material(n + " metal", d, "test") for n, d in DENSITIES.items()}
    assembly = Assembly(
        name="bracket",
        source=str(tmp_path / "bracket.toml"),
        units="m",
        components=(
            Component("body", body, materials["body"]),
            Component("insert", insert, materials["insert"], rotation=ROTATION, translation=TRANSLATION),
        ),
        point_masses=(PointMass("battery", BATTERY[0], BATTERY[1]),),
    )
    masses = {n: DENSITIES[n] * np.prod(SIZES[n]) for n in SIZES}
    centroids = {"body": np.zeros(3), "insert": TRANSLATION}
    tensors = {"body": box_inertia(masses["body"], SIZES["body"])}
    tensors["insert"] = ROTATION @ box_inertia(masses["insert"], SIZES["insert"]) @ ROTATION.T
    total = sum(masses.values()) + BATTERY[0]
    centroid = (sum(masses[n] * centroids[n] for n in SIZES) + BATTERY[0] * BATTERY[1]) / total
    inertia = sum(tensors[n] + shifted(masses[n], centroids[n] - centroid) for n in SIZES)
    inertia = inertia + shifted(BATTERY[0], BATTERY[1] - centroid)
    volume = sum(np.prod(s) for s in SIZES.values())
    area = sum(2 * (a * b + b * c + a * c) for a, b, c in SIZES.values())
    properties = properties_from_totals(total, volume, area, centroid, inertia)
    mix = Material("body metal + insert metal", total / volume, "test")
    analysis = Analysis(part=merged, material=mix, properties=properties, assembly=assembly)
    return analysis, (body_v, insert_v, faces)


def test_the_record_holds_each_part_and_point_mass_in_the_part_frame(assembly_analysis):
    analysis, (body_v, insert_v, faces) = assembly_analysis
    options = short()
    record = RunRecord.from_run(analysis, options, runs.simulate_part(analysis, options))
    centroid = analysis.properties.centroid
    assert record.name == "bracket" and record.is_assembly
    assert [(p.name, p.start, p.stop, p.material, p.density) for p in record.parts] == [
        ("body", 0, 12, "body metal", 2700.0),
        ("insert", 12, 24, "insert metal", 7850.0),
    ]
    np.testing.assert_array_equal(record.parts[0].color, PART_PALETTE[0])
    np.testing.assert_array_equal(record.parts[1].color, PART_PALETTE[1])
    assert not np.array_equal(PART_PALETTE[0], PART_PALETTE[1])
    for part, placed in zip(record.parts, (body_v, insert_v)):
        vertices, local = record.part_faces(part)
        np.testing.assert_allclose(vertices[local], (placed - centroid)[faces], rtol=0, atol=1e-9)  # float32 STL
    (battery,) = record.point_masses
    assert battery.name == "battery" and battery.mass == BATTERY[0]
    np.testing.assert_allclose(battery.at, BATTERY[1] - centroid, rtol=0, atol=1e-17)
    colors = record.face_colors()
    assert colors.shape == (24, 3) and (colors[:12] == PART_PALETTE[0]).all() and (colors[12:] == PART_PALETTE[1]).all()
    assert run_title(record) == "bracket (2 parts: body metal, insert metal, 1 point mass)"


def test_a_run_of_the_assembly_is_the_run_of_its_merged_mesh_with_the_same_totals(tmp_path, assembly_analysis):
    analysis, _ = assembly_analysis
    single = Analysis(part=analysis.part, material=analysis.material, properties=analysis.properties)
    ours = runs.run_part(analysis, short(), OutputSpec(folder=str(tmp_path / "a"), record=False))
    theirs = runs.run_part(single, short(), OutputSpec(folder=str(tmp_path / "m"), record=False))
    np.testing.assert_array_equal(ours.record.omega_part, theirs.record.omega_part)
    np.testing.assert_array_equal(ours.record.q_part, theirs.record.q_part)
    assert not theirs.record.is_assembly and theirs.record.parts == ()


def test_the_recording_shows_each_part_in_its_color_and_the_point_masses_as_points(tmp_path, assembly_analysis):
    analysis, (body_v, insert_v, faces) = assembly_analysis
    result = runs.run_part(analysis, short(), OutputSpec(folder=str(tmp_path)))
    assert result.path.name.startswith("bracket_intermediate_")
    path = result.path / "tumble.rrd"
    paths = entity_paths(path)
    assert {"/world/body/parts/body", "/world/body/parts/insert", "/world/body/point_masses"} <= paths
    assert "/world/body/mesh" not in paths
    centroid = analysis.properties.centroid
    for index, (name, placed) in enumerate((("body", body_v), ("insert", insert_v))):
        entity = f"/world/body/parts/{name}"
        positions = read_static(path, entity, "Mesh3D:vertex_positions")
        triangles = read_static(path, entity, "Mesh3D:triangle_indices")
        np.testing.assert_allclose(positions[triangles], (placed - centroid)[faces], atol=1e-7)
        albedo = int(read_static(path, entity, "Mesh3D:albedo_factor")[0])
        r, g, b = PART_PALETTE[index]
        assert albedo == (int(r) << 24) | (int(g) << 16) | (int(b) << 8) | 0xFF
    points = read_static(path, "/world/body/point_masses", "Points3D:positions")
    np.testing.assert_allclose(points, [BATTERY[1] - centroid], atol=1e-7)
    assert list(read_static(path, "/world/body/point_masses", "Points3D:labels")) == ["battery: 0.045 kg"]


def test_the_config_of_an_assembly_records_its_file_and_each_parts_material(tmp_path, assembly_analysis):
    analysis, _ = assembly_analysis
    steel = Material("Steel", 7850.0, "test")
    result = runs.run_part(analysis, short(), OutputSpec(folder=str(tmp_path), record=False), default_material=steel)
    config = tomllib.loads((result.path / "config.toml").read_text())
    assert config["part"]["source"] == str((tmp_path / "bracket.toml").resolve())
    assert config["part"]["name"] == "bracket" and len(config["part"]["sha256"]) == 64
    assert config["material"] == {"name": "Steel", "density_kg_m3": 7850.0}  # the default, not the mix
    table = config["assembly"]
    assert table["parts"] == ["body", "insert"] and table["densities_kg_m3"] == [2700.0, 7850.0]
    assert table["point_masses"] == ["battery"] and table["point_masses_kg"] == [0.045]
    assert table["files"] == [str((tmp_path / f"{n}.stl").resolve()) for n in ("body", "insert")]
    from meshtumble.config import read_run_config

    assert read_run_config(result.path / "config.toml").assembly == table


def write_assembly(folder, body_material='material = "al6061"\n'):
    """An assembly TOML of the two boxes (mm) and the battery; the body's material as given."""
    body_v, faces = box(SIZES["body"])
    insert_v, _ = box(SIZES["insert"])
    write(folder / "body.stl", soup(body_v * 1000, faces))
    write(folder / "insert.stl", soup(insert_v * 1000, faces))
    x, y, z = (float(v) for v in TRANSLATION * 1000)
    bx, by, bz = (float(v) for v in BATTERY[1] * 1000)
    (folder / "bracket.toml").write_text(
        'name = "bracket"\n[units]\nlength = "mm"\n\n'
        f'[[part]]\nname = "body"\nfile = "body.stl"\nunits = "mm"\n{body_material}\n'
        f'[[part]]\nname = "insert"\nfile = "insert.stl"\nunits = "mm"\nmaterial = "steel"\n'
        f"translate = [{x!r}, {y!r}, {z!r}]\nrotate_deg = [0, 0, 90]\n\n"
        f'[[point_mass]]\nname = "battery"\nmass = "45 g"\nat = [{bx!r}, {by!r}, {bz!r}]\n'
    )
    return folder / "bracket.toml"


def simulate(capsys, *argv):
    """``simulate ... --json``: (its summary, what it wrote on standard error)."""
    from meshtumble.cli import main

    assert main(["simulate", *argv, "--duration", "0.05", "--no-record", "--json"]) == 0
    captured = capsys.readouterr()
    return json.loads(captured.out), captured.err


def test_simulate_an_assembly_and_rerun_its_config_exactly(tmp_path, capsys):
    """End to end: a part without a material takes --material; the re-run's [material] is that
    default, so the per-part materials (and the moments) come back exactly, whatever --config's
    [material] would say of the mix."""
    toml = write_assembly(tmp_path, body_material="")
    first, _ = simulate(capsys, str(toml), "--material", "titanium", "--out", str(tmp_path / "out"))
    folder = tmp_path / "out" / first["run_folder"].rsplit("/", 1)[-1]
    assert folder.name.startswith("bracket_")
    config = tomllib.loads((folder / "config.toml").read_text())
    assert config["material"]["name"] == "Titanium"
    assert config["assembly"]["materials"] == ["Titanium", "Steel"]
    again, err = simulate(capsys, "--config", str(folder / "config.toml"), "--out", str(tmp_path / "again"))
    np.testing.assert_allclose(again["principal_moments_kg_m2"], first["principal_moments_kg_m2"], rtol=1e-12)
    assert err == ""  # no warning: the same assembly


def test_simulate_an_assembly_matches_the_hand_totals(tmp_path, capsys, assembly_analysis):
    analysis, _ = assembly_analysis
    (tmp_path / "asm").mkdir()
    toml = write_assembly(tmp_path / "asm", body_material=f'density = "{DENSITIES["body"]} kg/m^3"\n')
    summary, _ = simulate(capsys, str(toml), "--out", str(tmp_path / "out"))
    # the TOML's insert is steel, 7850 kg/m³, as the hand analysis's
    np.testing.assert_allclose(summary["principal_moments_kg_m2"], analysis.properties.principal_moments, rtol=1e-7)


def test_a_rerun_warns_when_a_parts_file_changed(tmp_path, capsys):
    toml = write_assembly(tmp_path)
    first, _ = simulate(capsys, str(toml), "--out", str(tmp_path / "out"))
    config = tmp_path / "out" / first["run_folder"].rsplit("/", 1)[-1] / "config.toml"
    (tmp_path / "insert.stl").write_bytes((tmp_path / "insert.stl").read_bytes()[:-2] + b"\x01\x00")
    from meshtumble.cli import main

    assert main(["simulate", "--config", str(config), "--out", str(tmp_path / "again")]) != 0
    assert "insert.stl changed since the run" in capsys.readouterr().err


def test_the_study_of_an_assembly_shows_its_parts_in_every_run_of_the_combined_recording(tmp_path, assembly_analysis):
    from meshtumble.study import run_study

    analysis, _ = assembly_analysis
    study = run_study(analysis, {"min": short("min"), "max": short("max")}, OutputSpec(folder=str(tmp_path)))
    assert study.combined.parent.name.startswith("bracket_study_")
    paths = entity_paths(study.combined)
    for run in ("min_axis", "max_axis"):
        assert {f"/world/{run}/body/parts/body", f"/world/{run}/body/parts/insert"} <= paths
        assert f"/world/{run}/body/point_masses" in paths and f"/world/{run}/body/mesh" not in paths


def test_the_video_colors_each_part_in_its_palette_color(tmp_path, assembly_analysis):
    """Seen from the default view at rest, the brightest pixels of each hue are the parts':
    blue (the body, palette 0) and orange (the insert, palette 1), no grey part color."""
    import imageio.v2 as imageio

    from meshtumble.video import render_run

    analysis, _ = assembly_analysis
    options = at_rest()
    record = RunRecord.from_run(analysis, options, runs.simulate_part(analysis, options))
    path = render_run(tmp_path / "a.mp4", record, fps=4, size=(320, 240))
    with imageio.get_reader(path) as reader:
        frame = next(iter(reader)).astype(int)
    r, g, b = frame[..., 0], frame[..., 1], frame[..., 2]
    blue = (b > r + 60) & (b > g + 20)
    orange = (r > b + 80) & (g > b + 20)
    assert blue.sum() > 500 and orange.sum() > 20


def at_rest():
    """Options of a quarter second at (nearly) rest: the parts stay where the default view shows them."""
    from meshtumble.options import RunOptions

    return RunOptions(omega=(0.0, 0.0, 1e-9), duration=0.25).check()


def test_simulate_names_the_assemblys_parts_in_its_summary(tmp_path, capsys):
    from meshtumble.cli import main

    toml = write_assembly(tmp_path)
    assert main(["simulate", str(toml), "--duration", "0.05", "--no-record", "--out", str(tmp_path / "out")]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert (
        lines[-1] == "assembly        bracket: body (Aluminium 6061), insert (Steel); point masses battery (0.045 kg)"
    )


def test_an_assembly_whose_parts_all_name_their_material_reruns_without_any(tmp_path, capsys):
    toml = write_assembly(tmp_path)
    first, _ = simulate(capsys, str(toml), "--out", str(tmp_path / "out"))
    config = tmp_path / "out" / first["run_folder"].rsplit("/", 1)[-1] / "config.toml"
    assert "material" not in tomllib.loads(config.read_text())  # no default was given
    again, err = simulate(capsys, "--config", str(config), "--out", str(tmp_path / "again"))
    np.testing.assert_allclose(again["principal_moments_kg_m2"], first["principal_moments_kg_m2"], rtol=1e-12)
    assert err == ""


def test_a_rerun_with_another_default_warns_that_a_parts_density_changed(tmp_path, capsys):
    toml = write_assembly(tmp_path, body_material="")
    first, _ = simulate(capsys, str(toml), "--material", "titanium", "--out", str(tmp_path / "out"))
    config = tmp_path / "out" / first["run_folder"].rsplit("/", 1)[-1] / "config.toml"
    _, err = simulate(capsys, "--config", str(config), "--material", "copper", "--out", str(tmp_path / "again"))
    assert "part 'body' is Copper (8960.0 kg/m³), recorded Titanium (4510.0 kg/m³)" in err


@pytest.mark.parametrize(
    "edit, message",
    [
        (("densities_kg_m3 = [", "densities_kg_m3 = [-1.0, "), "densities_kg_m3: 3 entries for 2 parts"),
        (("point_masses_kg = [0.045]", "point_masses_kg = [0.0]"), "point_masses_kg = [0.0]: expected positive"),
        (("parts = [", "parts = [1, "), "parts = [1, 'body', 'insert']: expected a list of names"),
        (('files_sha256 = ["', 'files_sha256 = ["abc'), "files_sha256: 'abc"),
        (("[assembly]", "[assembly]\ncolor = 1"), "unknown key 'color'"),
    ],
)
def test_a_bad_assembly_table_is_refused_naming_the_file_and_key(tmp_path, assembly_analysis, edit, message):
    from meshtumble.config import read_run_config
    from meshtumble.errors import MeshtumbleError

    analysis, _ = assembly_analysis
    result = runs.run_part(analysis, short(), OutputSpec(folder=str(tmp_path / "out"), record=False))
    text = (result.path / "config.toml").read_text()
    assert edit[0] in text
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace(edit[0], edit[1], 1))
    with pytest.raises(MeshtumbleError) as caught:
        read_run_config(bad)
    assert str(caught.value).startswith(f"{bad}: [assembly]") and message in str(caught.value)


def test_a_scene_file_read_with_a_material_map_reruns_with_the_same_map(tmp_path, capsys):
    from pathlib import Path

    scene = Path(__file__).parent / "data" / "corpus" / "trimesh_pyramids.3mf"
    given = "Pyramid_labeled*=steel,*=pla"
    first, _ = simulate(capsys, str(scene), "--material-map", given, "--out", str(tmp_path / "out"))
    config = tmp_path / "out" / first["run_folder"].rsplit("/", 1)[-1] / "config.toml"
    data = tomllib.loads(config.read_text())
    assert data["part"]["material_map"] == given and "material" not in data
    assert set(data["assembly"]["materials"]) == {"Steel", "PLA"}
    again, err = simulate(capsys, "--config", str(config), "--out", str(tmp_path / "again"))
    np.testing.assert_allclose(again["principal_moments_kg_m2"], first["principal_moments_kg_m2"], rtol=1e-12)
    assert err == ""
