"""meshtumble.config: a run's config.toml read back gives the same typed requests; unknown keys are
refused with the nearest known one; the command line overrides the config; the part-changed checks."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
from cubes import cube_soup

from meshtumble.cli import main
from meshtumble.config import CONFIG_KEYS, RunConfig, material_of_config, read_run_config, run_request
from meshtumble.core.tolerances import WELD_TOLERANCE
from meshtumble.errors import MeshtumbleError
from meshtumble.materials import find_material
from meshtumble.options import RunOptions
from meshtumble.requests import PartSpec
from meshtumble.unchanged import MOMENTS_CHANGED_RTOL, check_part_file, moments_changed


def write_ascii_stl(path: Path, triangles) -> Path:
    lines = ["solid cube"]
    for triangle in triangles:
        lines += [
            "facet normal 0 0 0",
            "outer loop",
            *(f"vertex {float(x)!r} {float(y)!r} {float(z)!r}" for x, y, z in triangle),
        ]
        lines += ["endloop", "endfacet"]
    path.write_text("\n".join([*lines, "endsolid cube", ""]))
    return path


def simulate(tmp_path: Path, *argv: str) -> Path:
    """Run ``meshtumble simulate`` with a short duration; return the run folder's config.toml."""
    out = tmp_path / "out"
    before = set(out.iterdir()) if out.exists() else set()
    assert main(["simulate", *argv, "--duration", "0.05", "--no-record", "--out", str(out)]) == 0
    (folder,) = set(out.iterdir()) - before
    return folder / "config.toml"


@pytest.fixture(scope="module")
def t_handle_config(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("t")
    return simulate(tmp, "t-handle", "--material", "titanium", "--axis", "max", "--spin", "3", "--segments", "48")


@pytest.fixture
def cube_config(tmp_path):
    part = write_ascii_stl(tmp_path / "cube.stl", cube_soup(size=20.0))
    return part, simulate(tmp_path, str(part), "--density", "2700 kg/m^3", "--omega", "0.1,2,0.3", "--method", "rk4")


def test_a_config_read_back_gives_the_same_requests(t_handle_config, capsys):
    capsys.readouterr()
    config = read_run_config(t_handle_config)
    assert config.path == str(t_handle_config) and config.notes == () and config.sha256 is None
    request = run_request(config)
    # the weld tolerance used (the default) is recorded, so a re-run welds alike whatever the default becomes
    assert request.part == PartSpec(source="t-handle", units="mm", segments=48, weld_tol=WELD_TOLERANCE)
    assert request.material == find_material("titanium")
    assert request.options == RunOptions(axis="max", spin=3.0, duration=0.05)
    assert request.recorded_sha256 is None and request.config is config


def test_a_part_files_config_keeps_its_path_hash_and_custom_density(cube_config):
    part, path = cube_config
    config = read_run_config(path)
    assert config.part == str(part.resolve()) and len(config.sha256) == 64
    request = run_request(config)
    assert request.part.source == str(part.resolve()) and request.recorded_sha256 == config.sha256
    assert request.material.density == 2700.0 and request.material.name == "custom"
    assert request.options == RunOptions(omega=(0.1, 2.0, 0.3), duration=0.05, method="rk4")
    assert check_part_file(request) == []  # unchanged


def test_the_command_line_overrides_the_config(t_handle_config):
    config = read_run_config(t_handle_config)
    request = run_request(config, segments=64, material="steel", options={"method": "splitting"}, symmetry_tol=0.0)
    assert request.part.segments == 64 and request.material.name == "Steel"
    assert request.options.method == "splitting" and request.options.axis == "max" and request.options.spin == 3.0
    assert request.symmetry_tol == 0.0
    other = run_request(config, source="other.stl")
    assert other.part == PartSpec(source="other.stl") and other.recorded_sha256 is None  # nothing of the config's part


def test_an_axis_on_the_command_line_replaces_the_configs_omega(cube_config):
    config = read_run_config(cube_config[1])
    assert run_request(config, options={"axis": "min"}).options.omega is None
    assert run_request(config, options={"axis": "min", "omega": (1.0, 0.0, 0.0)}).options.omega == (1.0, 0.0, 0.0)


def test_without_a_config_the_defaults_and_the_checks_apply():
    request = run_request(material="titanium")
    assert request.part == PartSpec() and request.options == RunOptions() and request.config is None
    assert run_request().material.source.startswith("the shape's default")  # the T-handle's own
    with pytest.raises(MeshtumbleError, match=r"part\.stl: no material"):
        run_request(source="part.stl")  # a file has none
    with pytest.raises(MeshtumbleError, match="--method 'rk5'"):
        run_request(material="nope", options={"method": "rk5"})  # the run options are checked first


def test_the_material_is_the_library_name_only_at_the_library_density(t_handle_config):
    config = read_run_config(t_handle_config)
    assert material_of_config(config) == ("Titanium", None)
    assert material_of_config(dataclasses.replace(config, density=4000.0)) == (None, "4000.0 kg/m^3")
    assert material_of_config(dataclasses.replace(config, material="unobtainium")) == (None, "4510.0 kg/m^3")


@pytest.mark.parametrize(
    "edit, message",
    [
        (("duration = ", "duraton = "), "[simulation]: unknown key 'duraton' (did you mean 'duration'?)"),
        (("[material]", "[materail]"), "unknown key 'materail' (did you mean 'material'?)"),
        (("method = ", "mehtod = "), "unknown key 'mehtod' (did you mean 'method'?)"),
        (('method = "exact"', 'method = "rk5"'), "--method 'rk5': choose from"),
        (("spin = 3.0", 'spin = "3"'), "[simulation] spin = '3': expected a number"),
        (("segments = 48", "segments = 2"), "[part] segments 2: must be in [3, 65536]"),
        (("density_kg_m3 = 4510.0", "density_kg_m3 = -1.0"), "[material] --density -1 kg/m³: must be above 0"),
    ],
)
def test_bad_configs_are_refused_naming_the_file_and_key(t_handle_config, tmp_path, edit, message):
    text = t_handle_config.read_text()
    assert edit[0] in text
    path = tmp_path / "config.toml"
    path.write_text(text.replace(edit[0], edit[1], 1))
    with pytest.raises(MeshtumbleError) as caught:
        read_run_config(path)
    assert str(caught.value).startswith(str(path)) and message in str(caught.value)


def test_config_keys_are_those_a_run_writes(t_handle_config):
    import tomllib

    data = tomllib.loads(t_handle_config.read_text())
    assert set(data) == set(CONFIG_KEYS[""]) - {"assembly", "robot"}  # [assembly]: an assembly's; [robot]: a link's
    for table in ("part", "material", "mass_properties", "simulation"):
        assert set(data[table]) <= set(CONFIG_KEYS[table])


def test_a_changed_part_file_is_refused_or_warned(cube_config):
    part, path = cube_config
    part.write_text(part.read_text().replace("solid cube", "solid cube2", 1))
    request = run_request(read_run_config(path))
    with pytest.raises(MeshtumbleError) as caught:
        check_part_file(request)
    message = str(caught.value)
    assert message.startswith(f"{path}: the part {part.resolve()} changed since the run (sha256 ")
    assert message.endswith("; --allow-changed-part runs it anyway")
    (warning,) = check_part_file(request, allow_changed=True)
    assert warning.endswith("running it as --allow-changed-part asks") and "changed since the run" in warning
    part.unlink()
    with pytest.raises(MeshtumbleError, match=r"cube\.stl"):
        check_part_file(request)


def test_changed_principal_moments_are_a_warning(t_handle_config):
    config = read_run_config(t_handle_config)
    request = run_request(config)
    moments = config.principal_moments
    assert moments_changed(request, moments) == []
    assert moments_changed(request, [m * (1 + MOMENTS_CHANGED_RTOL / 2) for m in moments]) == []
    (warning,) = moments_changed(request, [moments[0] * 1.01, *moments[1:]])
    assert warning.startswith(f"{t_handle_config}: principal moments differ from the recorded ones by 9.9e-03")
    assert moments_changed(run_request(material="ti"), moments) == []  # no config: nothing to compare


def test_a_relative_source_is_read_beside_the_config_with_a_note(cube_config, tmp_path):
    part, path = cube_config
    moved = tmp_path / "moved"
    moved.mkdir()
    (moved / "cube.stl").write_bytes(part.read_bytes())
    text = path.read_text().replace(f'"{part.resolve()}"', '"cube.stl"')
    config_path = moved / "config.toml"
    config_path.write_text(text)
    config = read_run_config(config_path)
    assert config.part == str(moved / "cube.stl")
    (note,) = config.notes
    assert "is relative (a config from an earlier meshtumble)" in note and "relative to the config's folder" in note
    assert isinstance(config, RunConfig)


def test_the_rerun_checks_have_one_home():
    from meshtumble import config, unchanged

    for name in ("check_part_file", "moments_changed", "assembly_changed", "MOMENTS_CHANGED_RTOL"):
        assert hasattr(unchanged, name) and not hasattr(config, name)
