"""Hostile and extreme input (issue 8, items 1, 2, 3 and 5): special files, bounded costs, finite
results, configs that re-run anywhere. Every refusal is one line, exit 2, no traceback, nothing
written; every accepted run's ``--json`` is strict JSON."""

from __future__ import annotations

import json
import os
import re
import socket
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest

from meshtumble import limits as opts
from meshtumble.cli import main
from meshtumble.errors import MeshtumbleError
from meshtumble.readers import read_mesh

SIM = ["simulate", "t-handle", "--material", "titanium", "--segments", "24"]


def strict_json(text: str):
    """json.loads that fails the test on NaN or Infinity (not JSON)."""
    return json.loads(text, parse_constant=lambda c: pytest.fail(f"non-JSON constant {c} in output"))


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def refused(capsys, tmp_path, *argv, message: str):
    """Run ``argv`` with ``--out`` in tmp_path/out and check it is a clean one-line refusal."""
    out_dir = tmp_path / "out"
    code, out, err = run(capsys, *argv, *(["--out", out_dir] if argv[0] == "simulate" else []))
    assert code == 2, (out, err)
    assert out == "" and "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and len(lines[0].replace(str(tmp_path), "")) < 250, err  # short, paths aside
    assert message in lines[0], lines[0]
    assert not out_dir.exists()  # refused before anything, even the folder, is made
    return lines[0]


# ------------------------------------------------------------------- 1. special files


@pytest.fixture
def specials(tmp_path):
    """A FIFO, a directory, a symlink loop, a socket, each with a part and a config suffix."""
    made = {}
    for suffix in (".stl", ".toml"):
        fifo = tmp_path / f"fifo{suffix}"
        os.mkfifo(fifo)
        folder = tmp_path / f"folder{suffix}"
        folder.mkdir()
        loop = tmp_path / f"loop{suffix}"
        os.symlink(loop.name, loop)
        made[suffix] = {"a FIFO": fifo, "a directory": folder, "too many levels of symbolic links": loop}
    sock = socket.socket(socket.AF_UNIX)
    sock.bind(str(tmp_path / "sock.stl"))
    made[".stl"]["a socket"] = tmp_path / "sock.stl"
    yield made
    sock.close()


@pytest.mark.parametrize("kind", ["a FIFO", "a directory", "too many levels of symbolic links", "a socket"])
def test_read_mesh_refuses_special_files_at_once(specials, kind):
    path = specials[".stl"][kind]
    with pytest.raises(MeshtumbleError, match=re.escape(kind)) as error:
        read_mesh(path)  # a FIFO would block here forever if it were opened
    assert str(error.value).startswith(str(path))


@pytest.mark.parametrize("kind", ["a FIFO", "a directory", "too many levels of symbolic links"])
def test_config_special_files_are_refused_in_one_line(capsys, tmp_path, specials, kind):
    refused(capsys, tmp_path, "simulate", "--config", specials[".toml"][kind], message=kind)


def test_dev_zero_as_config_is_refused_without_reading(capsys, tmp_path):
    refused(capsys, tmp_path, "simulate", "--config", "/dev/zero", message="/dev/zero: is a character device")


def test_fifo_as_part_is_refused_by_the_cli(capsys, tmp_path, specials):
    refused(
        capsys,
        tmp_path,
        "analyze",
        specials[".stl"]["a FIFO"],
        "--material",
        "steel",
        message="is a FIFO, not a regular mesh file",
    )


def test_config_larger_than_the_cap_is_refused_before_reading(capsys, tmp_path, monkeypatch):
    big = tmp_path / "big.toml"
    big.write_text("# padding\n" * 150_000)  # 1.5 MB of comments: valid TOML, too large
    real_open = os.open
    opened = []
    monkeypatch.setattr(os, "open", lambda p, *a, **k: (opened.append(str(p)), real_open(p, *a, **k))[1])
    refused(capsys, tmp_path, "simulate", "--config", big, message="larger than the 1 MB")
    assert str(big) not in opened  # the size is checked before the file is opened


# ------------------------------------------------------------------- 2. bounded costs, one place


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--dt", "5e-324"], "--dt 4.941e-324 s: must be at least 1e-12 s"),
        (["--duration", "1e308", "--dt", "1e-10"], "--duration 1e+308 s"),
        (["--dt", "1e-300"], "--dt 1e-300 s"),
        (["--duration", "1e11", "--dt", "1e-3"], "samples"),
        (["--spin", "1e10"], "--spin 1e+10 rad/s: must be in [-1e+09, 1e+09]"),
        (["--spin=-1e300"], "--spin -1e+300"),
        (["--perturb", "1e300"], "--perturb 1e+300"),
        (["--omega", "1e300,0,0"], "--omega component 1e+300"),
        (["--rtol", "-1"], "--rtol -1: must be in [1e-15, 0.1]"),
        (["--rtol", "0"], "--rtol 0"),
        (["--rtol", "10"], "--rtol 10"),
        (["--rtol", "nan"], "--rtol nan"),
        (["--segments", "100000000"], "segments 1e+08: must be in [3, 65536]"),
        (["--segments", "2"], "segments 2: must be in [3, 65536]"),
    ],
)
def test_extreme_options_are_refused_with_short_messages(capsys, tmp_path, extra, message):
    line = refused(capsys, tmp_path, *SIM, *extra, message=message)
    assert not re.search(r"\d{12}", line)  # never a line of hundreds of digits


def test_spin_times_duration_is_bounded_by_the_flip_times_it_would_list(capsys, tmp_path, monkeypatch):
    # 1e9 rad/s for 20 s about the intermediate axis: ~2.7e8 flips of the exact solution
    monkeypatch.setattr(opts, "available_memory", lambda: 4_000_000_000)
    line = refused(capsys, tmp_path, *SIM, "--spin", "1e9", message="flips (spin × duration")
    assert "GB, more than 50% of the 4 GB available" in line


def test_a_fast_stable_spin_lists_no_flips_and_is_not_refused_for_them(capsys, tmp_path, monkeypatch):
    monkeypatch.setattr(opts, "available_memory", lambda: 4_000_000_000)
    code, out, err = run(
        capsys,
        *SIM,
        "--spin",
        "1e9",
        "--axis",
        "max",
        "--duration",
        "1",
        "--no-record",
        "--out",
        tmp_path / "out",
        "--json",
    )
    assert code == 0, err
    summary = strict_json(out)
    assert summary["stable"] and summary["flips"] == 0


def test_memory_estimate_counts_samples_flips_segments_and_triangles():
    one = opts.estimate_memory(samples=1)
    assert one == opts.BYTES_PER_SAMPLE
    assert opts.estimate_memory(samples=10, flips=5, segments=2, triangles=3) == (
        10 * opts.BYTES_PER_SAMPLE + 5 * opts.BYTES_PER_FLIP + 2 * opts.BYTES_PER_SEGMENT + 3 * opts.BYTES_PER_TRIANGLE
    )


def test_memory_check_names_the_figure_and_the_limit(monkeypatch):
    monkeypatch.setattr(opts, "available_memory", lambda: 2_000_000_000)
    with pytest.raises(MeshtumbleError, match=r"^x: needs about 1\.5 GB, more than 50% of the 2 GB available$"):
        opts.check_memory("x", 1.5e9)
    opts.check_memory("x", 0.9e9)  # within: no refusal


def test_available_memory_respects_an_address_space_limit():
    code = (
        "import resource; resource.setrlimit(resource.RLIMIT_AS, (3_000_000_000, resource.RLIM_INFINITY)); "
        "from meshtumble.limits import available_memory; print(available_memory())"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert 0 < int(out) < 3_000_000_000


def test_dop853_work_is_bounded(capsys, tmp_path):
    refused(
        capsys,
        tmp_path,
        *SIM,
        "--method",
        "dop853",
        "--spin",
        "1e6",
        "--duration",
        "1",
        message="rad, more than the 2e+05 rad it may",
    )


def test_same_checks_for_config_values(capsys, tmp_path):
    config = first_config(capsys, tmp_path)
    text = config.read_text()
    cases = {
        "rtol = -1.0": (r"\nrtol = .*", "\nrtol = -1.0", "--rtol -1: must be in"),
        "dt tiny": (r"\ndt = .*", "\ndt = 5e-324", "--dt 4.941e-324 s"),
        "spin huge": (r"\nspin = .*", "\nspin = 1e300", "--spin 1e+300"),
        "dt text": (r"\ndt = .*", '\ndt = "fast"', "dt = 'fast': expected a number"),
        "moments text": (
            r"principal_moments_kg_m2 = .*",
            'principal_moments_kg_m2 = ["a", "b", "c"]',
            "principal_moments_kg_m2 = ['a', 'b', 'c']: expected three positive numbers",
        ),
        "two moments": (
            r"principal_moments_kg_m2 = .*",
            "principal_moments_kg_m2 = [1e-6, 2e-6]",
            "expected three positive numbers",
        ),
        "segments huge": (r"\nsegments = .*", "\nsegments = 100000000", "[part] segments 1e+08: must be in"),
        "density": (r"density_kg_m3 = .*", "density_kg_m3 = -1.0", "--density -1 kg/m³"),
    }
    for name, (pattern, replacement, message) in cases.items():
        bad = tmp_path / f"{name.replace(' ', '_')}.toml"
        changed = re.sub(pattern, replacement, text, count=1)
        assert changed != text, name
        bad.write_text(changed)
        refused(capsys, tmp_path, "simulate", "--config", bad, message=message)


# ------------------------------------------------------------------- 3. finite results


@pytest.mark.parametrize("density", ["1e-320 kg/m^3", "1e300 kg/m^3"])
def test_densities_whose_mass_under_or_overflows_are_refused(capsys, tmp_path, density):
    code, out, _err = run(capsys, "analyze", "t-handle", "--segments", "24", "--density", density, "--json")
    assert code == 2
    message = strict_json(out)["error"]
    assert "gives a mass of" in message and "check the density" in message


def test_analyze_json_is_strict_json(capsys):
    code, out, _ = run(capsys, "analyze", "t-handle", "--segments", "24", "--material", "titanium", "--json")
    assert code == 0
    assert strict_json(out)["mass_kg"] > 0


@pytest.mark.parametrize("method", ["exact", "splitting", "rk4", "euler"])
def test_fast_spins_give_finite_json_or_a_refusal(capsys, tmp_path, method):
    code, out, _err = run(
        capsys,
        *SIM,
        "--spin",
        "1e8",
        "--duration",
        "0.05",
        "--method",
        method,
        "--no-record",
        "--out",
        tmp_path / "out",
        "--json",
    )
    data = strict_json(out)
    if code == 0:
        assert all(np.isfinite(data[k]) for k in ("energy_J", "max_rel_energy_error", "max_momentum_angle_rad"))
        summary = strict_json(Path(data["run_folder"], "summary.json").read_text())
        assert summary["energy_J"] == data["energy_J"]
    else:
        assert code == 2 and "error" in data and not (tmp_path / "out").exists()


def test_a_run_whose_diagnostics_overflow_is_refused_before_writing(capsys, tmp_path, monkeypatch):
    from meshtumble import runs
    from meshtumble.dynamics import Simulation

    real = Simulation.summary
    monkeypatch.setattr(Simulation, "summary", lambda self: {**real(self), "energy_J": float("inf")})
    code, _out, err = run(capsys, *SIM, "--duration", "0.1", "--no-record", "--out", tmp_path / "out")
    assert code == 2 and "energy_J is not finite" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists()
    assert runs.check_finite_summary({"a": 1.0, "b": [1.0, 2.0]}, "x") is None


def test_dop853_failure_is_one_line(capsys, tmp_path, monkeypatch):
    from meshtumble.core import integrators

    def fail(*args, **kwargs):
        raise RuntimeError("DOP853 failed: Required step size is less than spacing between numbers.")

    monkeypatch.setattr(integrators, "integrate", fail)
    refused(
        capsys,
        tmp_path,
        *SIM,
        "--method",
        "dop853",
        "--duration",
        "0.1",
        message="--method dop853: DOP853 failed: Required step size",
    )


# ------------------------------------------------------------------- 5. configs that re-run anywhere


def first_config(capsys, tmp_path, *argv) -> Path:
    """Run the t-handle once (or ``argv``) and return its config.toml."""
    first = tmp_path / "first"
    code, out, err = run(capsys, *(argv or SIM), "--duration", "0.2", "--no-record", "--out", first, "--json")
    assert code == 0, err
    folder = Path(strict_json(out)["run_folder"])
    assert folder.is_absolute() and folder.parent == first.resolve()
    return folder / "config.toml"


@pytest.fixture
def part_file(tmp_path, capsys):
    path = tmp_path / "parts" / "part.stl"
    path.parent.mkdir()
    assert main(["shape", "t-handle", "--segments", "24", "--out", str(path)]) == 0
    capsys.readouterr()
    return path


def test_config_records_the_absolute_path_and_hash_and_reruns_from_anywhere(capsys, tmp_path, part_file, monkeypatch):
    import hashlib

    monkeypatch.chdir(part_file.parent)
    config = first_config(capsys, tmp_path, "simulate", "part.stl", "--material", "steel")
    recorded = tomllib.loads(config.read_text())["part"]
    assert recorded["source"] == str(part_file.resolve())
    assert recorded["sha256"] == hashlib.sha256(part_file.read_bytes()).hexdigest()
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    code, out, err = run(capsys, "simulate", "--config", config, "--no-record", "--out", "o", "--json")
    assert code == 0, err
    assert strict_json(out)["run_folder"].startswith(str(elsewhere.resolve() / "o"))


def test_a_changed_part_is_refused_unless_allowed(capsys, tmp_path, part_file):
    config = first_config(capsys, tmp_path, "simulate", part_file, "--material", "steel")
    data = part_file.read_bytes()
    part_file.write_bytes(b"another header".ljust(80) + data[80:])  # the same solid, other bytes
    line = refused(capsys, tmp_path, "simulate", "--config", config, message="changed since the run")
    assert "--allow-changed-part" in line and str(part_file.resolve()) in line
    code, _, err = run(
        capsys, "simulate", "--config", config, "--allow-changed-part", "--no-record", "--out", tmp_path / "b"
    )
    assert code == 0 and "changed since the run" in err  # warned, then run


def test_an_old_config_with_a_relative_source_reads_it_beside_the_config(capsys, tmp_path, part_file, monkeypatch):
    config = first_config(capsys, tmp_path, "simulate", part_file, "--material", "steel")
    text = re.sub(r'source = ".*"', 'source = "part.stl"', config.read_text())
    old = part_file.parent / "old.toml"
    old.write_text(re.sub(r"\nsha256 = .*", "", text))  # as an earlier meshtumble wrote it
    monkeypatch.chdir(tmp_path)  # not where part.stl is
    code, _out, err = run(capsys, "simulate", "--config", old, "--no-record", "--out", tmp_path / "o")
    assert code == 0, err
    assert "relative" in err and str(part_file.parent) in err


@pytest.mark.parametrize(
    "table, key, near",
    [("simulation", "duraton", "duration"), ("part", "sorce", "source"), ("material", "densty_kg_m3", "density_kg_m3")],
)
def test_unknown_config_keys_are_refused_with_the_nearest_one(capsys, tmp_path, table, key, near):
    config = first_config(capsys, tmp_path)
    bad = tmp_path / "bad.toml"
    bad.write_text(config.read_text().replace(f"[{table}]\n", f"[{table}]\n{key} = 1\n"))
    refused(
        capsys,
        tmp_path,
        "simulate",
        "--config",
        bad,
        message=f"[{table}]: unknown key {key!r} (did you mean {near!r}?)",
    )


@pytest.mark.parametrize(
    "text, message",
    [
        ('[genral]\nmass = "0.052"\n', "unknown key 'genral' (did you mean 'general'?)"),
        ('[general]\nmas = "0.052"\n', "[general]: unknown key 'mas' (did you mean 'mass'?)"),
        (
            '[units]\nlenght = "mm"\n[general]\nmass = "0.052"\n',
            "[units]: unknown key 'lenght' (did you mean 'length'?)",
        ),
    ],
)
def test_unknown_keys_in_compare_files_are_refused(capsys, tmp_path, text, message):
    path = tmp_path / "ref.toml"
    path.write_text(text)
    line = refused(
        capsys,
        tmp_path,
        "analyze",
        "t-handle",
        "--segments",
        "24",
        "--material",
        "titanium",
        "--compare",
        path,
        message=message,
    )
    assert line.startswith(f"meshtumble: error: {path}")
