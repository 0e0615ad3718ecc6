"""What a hostile try-out of the command line found (issue 22 item 4), kept: globs and folder
links, the scheduler and worker bounds, tables that are not ours, the hash of what was analyzed,
edited configs, long names, folder modes, the initial ω as given, and the misleading causes."""

import os
import shutil
import socket
import stat
import threading
from pathlib import Path

import pytest

from meshtumble.cli import main
from meshtumble.errors import MeshtumbleError

DATA = Path(__file__).resolve().parents[1] / "data"
CUBE = DATA / "readers" / "unit_cube.STL"


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_a_glob_does_not_follow_folder_links(tmp_path, monkeypatch):
    """Two links to '.' made glob's '**' list 2^depth paths and grow; the walk lists each file once."""
    from meshtumble.batch.files import expand_paths, glob_files

    (tmp_path / "parts" / "sub").mkdir(parents=True)
    shutil.copy(CUBE, tmp_path / "parts" / "a.stl")
    shutil.copy(CUBE, tmp_path / "parts" / "sub" / "b.stl")
    (tmp_path / "parts" / ".hidden.stl").write_bytes(b"")
    os.symlink(".", tmp_path / "parts" / "loop")
    os.symlink("..", tmp_path / "parts" / "sub" / "up")
    monkeypatch.chdir(tmp_path)
    assert expand_paths(["parts/**/*.stl"]) == ["parts/a.stl", "parts/sub/b.stl"]
    assert glob_files("parts/*.stl") == ["parts/a.stl"]  # '*' stays within a folder, hides dot files
    assert glob_files(str(tmp_path / "p*" / "**" / "b.stl")) == [str(tmp_path / "parts" / "sub" / "b.stl")]


@pytest.mark.parametrize("address", ["http://x:y:z", "tcp://x:y:z", "tcp://host", "tcp://::1:80", "tcp://h:0", "x"])
def test_a_bad_scheduler_address_is_one_line(address):
    from meshtumble.batch.cluster import check_scheduler

    with pytest.raises(MeshtumbleError, match="expected an address such as tcp://HOST:PORT"):
        check_scheduler(address)
    assert check_scheduler("tcp://[::1]:8786") == "tcp://[::1]:8786"


def test_a_listener_that_never_answers_is_given_up_on():
    """A socket on loopback that accepts and says nothing held Dask's handshake past any timeout."""
    pytest.importorskip("distributed")
    from meshtumble.batch.cluster import dask_client

    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(4)
    accepted, stop = [], threading.Event()

    def accept() -> None:
        server.settimeout(0.2)
        while not stop.is_set():
            try:
                accepted.append(server.accept()[0])
            except OSError:
                pass

    thread = threading.Thread(target=accept, daemon=True)
    thread.start()
    try:
        with pytest.raises(MeshtumbleError, match="no Dask scheduler answered within"):
            with dask_client(scheduler=f"tcp://127.0.0.1:{server.getsockname()[1]}"):
                pass
    finally:
        stop.set()
        thread.join()
        for conn in accepted:
            conn.close()
        server.close()


def test_workers_are_capped():
    from meshtumble.batch.cluster import WORKERS_PER_CPU, check_workers, default_workers

    with pytest.raises(MeshtumbleError, match=r"--workers 1000: at most"):
        check_workers(1000)
    assert check_workers(default_workers()) == default_workers()
    with pytest.raises(MeshtumbleError):
        check_workers(WORKERS_PER_CPU * default_workers() + 1)


@pytest.mark.parametrize(
    "content", ["", "file,status\n", "a,b,c\n1,2,3\n", "file,status,sha256,options,batch\nx,ok,,,\n"]
)
def test_a_file_that_is_not_a_batch_table_is_never_overwritten(capsys, tmp_path, content):
    out = tmp_path / "plan.csv"
    out.write_text(content)
    code, stdout, err = run(capsys, "batch", CUBE, "--material", "steel", "--out", out, "--workers", "1")
    assert code == 2 and stdout == "" and "is not a meshtumble batch table" in err and err.count("\n") == 1
    assert "see meshtumble batch --help" in err and out.read_text() == content


def test_the_row_hashes_what_was_analyzed(tmp_path, monkeypatch):
    import hashlib

    from meshtumble.batch import run as batch_run
    from meshtumble.batch.run import BatchOptions, analyze_file

    part = tmp_path / "a.stl"
    shutil.copy(CUBE, part)
    row = analyze_file(str(part), BatchOptions(material="steel"))
    assert row["status"] == "ok" and row["sha256"] == hashlib.sha256(part.read_bytes()).hexdigest()
    digests = iter(["0" * 64, "1" * 64])  # the file changed while it was read
    monkeypatch.setattr(batch_run, "sha256", lambda path: next(digests))
    row = analyze_file(str(part), BatchOptions(material="steel"))
    assert row["status"] == "refused" and "changed while it was analyzed" in row["error"]


@pytest.fixture(scope="module")
def config_toml(tmp_path_factory):
    folder = tmp_path_factory.mktemp("runs")
    assert (
        main(["simulate", "--duration", "0.5", "--out", str(folder), "--no-record", "--no-gltf", "--weld-tol", "1e-6"])
        == 0
    )
    (run_folder,) = folder.glob("t-handle_*")
    return run_folder / "config.toml"


@pytest.mark.parametrize(
    "key, value, message",
    [
        ("mass_kg", "nan", "mass_kg = nan: recorded by the run, not settable"),
        ("samples", "1000000000000", "samples = 1e+12: recorded from duration and dt (501), not settable"),
        ("omega0_part_rad_s", "[1e300, 0, 0]", "omega0_part_rad_s = [1e+300, 0, 0]: expected three rates"),
        ("centroid_m", "[0, 0]", "centroid_m = [0, 0]: recorded by the run, not settable"),
    ],
)
def test_an_edited_result_in_a_config_is_refused(capsys, tmp_path, config_toml, key, value, message):
    lines = [
        f"{key} = {value}" if line.startswith(f"{key} = ") else line for line in config_toml.read_text().splitlines()
    ]
    edited = tmp_path / "config.toml"
    edited.write_text("\n".join(lines) + "\n")
    code, _, err = run(capsys, "simulate", "--config", edited, "--out", tmp_path, "--no-record", "--no-gltf")
    assert code == 2 and message in err and err.count("\n") == 1


def test_weld_tol_is_recorded_and_read_back(config_toml):
    from meshtumble.config import read_run_config, run_request

    assert "weld_tol = 1e-06" in config_toml.read_text()
    assert run_request(read_run_config(config_toml)).part.weld_tol == 1e-6


def test_the_initial_spin_is_written_as_given(config_toml):
    first = (config_toml.parent / "omega.csv").read_text().splitlines()[1].split(",")
    assert first[:2] == ["0", "4"] and float(first[2]) == 0.1 and float(first[3]) == 0.1
    assert "omega0_part_rad_s = [4.0, 0.1, 0.1]" in config_toml.read_text()


def test_a_config_with_a_byte_order_mark_is_read(tmp_path, config_toml):
    from meshtumble.config import read_run_config

    marked = tmp_path / "config.toml"
    marked.write_bytes(b"\xef\xbb\xbf" + config_toml.read_bytes())
    assert read_run_config(marked).part == "t-handle"


def test_a_long_part_name_still_makes_a_run_folder(capsys, tmp_path):
    from meshtumble.outputs.naming import NAME_BYTES, fit_name

    name = "é" * 150 + "_20261222_010203"
    cut = fit_name(name)
    assert len(cut.encode()) <= NAME_BYTES and cut.endswith("_20261222_010203") and cut.startswith("é")
    part = tmp_path / ("p" * 200 + ".stl")
    shutil.copy(CUBE, part)
    options = ["--material", "steel", "--duration", "0.1", "--no-record", "--no-gltf"]
    code, _, err = run(capsys, "simulate", part, *options, "--out", tmp_path / "r")
    assert code == 0, err
    (folder,) = (tmp_path / "r").iterdir()
    assert len(folder.name.encode()) <= NAME_BYTES


def test_published_folders_get_the_umask(tmp_path):
    from meshtumble.outputs import RunFolder

    previous = os.umask(0o022)
    try:
        with RunFolder(tmp_path, "x") as folder:
            (folder.tmp / "a.txt").write_text("a")
    finally:
        os.umask(previous)
    assert stat.S_IMODE(folder.path.stat().st_mode) == 0o755


def test_the_study_table_says_its_energy_error_is_relative():
    from meshtumble.summaries import study_table

    summary = {"flip_interval_s": None, "stable": True, "flips": 0, "max_rel_energy_error": 1e-15}
    assert "max rel. energy error" in study_table({"min": ("folder", summary)})


def test_a_huge_assembly_line_is_summarised():
    from types import SimpleNamespace

    from meshtumble.cli.simulate import ASSEMBLY_LINE_ITEMS, assembly_line

    parts = [SimpleNamespace(name=f"p{i}", material="Steel") for i in range(9999)]
    line = assembly_line(SimpleNamespace(name="big", parts=parts, point_masses=[]))
    assert line.count("(Steel)") == ASSEMBLY_LINE_ITEMS and "and 9991 more" in line and len(line) < 400


def test_a_material_map_with_a_trailing_comma_is_read():
    from meshtumble.assembly.materials_map import parse_material_map

    ((pattern, material),) = parse_material_map("*=steel,")
    assert pattern == "*" and material.name == "Steel"
    with pytest.raises(MeshtumbleError, match="--material-map ' , ': give pattern=material pairs"):
        parse_material_map(" , ")


def _twins(path: Path) -> Path:
    """A 3MF of two tetrahedra both named 'Object' (10 mm legs, the second 20 mm along x)."""
    import zipfile

    corners = [(0, 0, 0), (10, 0, 0), (0, 10, 0), (0, 0, 10)]
    vertices = "".join(f'<vertex x="{x}" y="{y}" z="{z}"/>' for x, y, z in corners)
    triangles = "".join(
        f'<triangle v1="{a}" v2="{b}" v3="{c}"/>' for a, b, c in ((0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3))
    )
    mesh = f"<mesh><vertices>{vertices}</vertices><triangles>{triangles}</triangles></mesh>"
    objects = "".join(f'<object id="{i}" name="Object" type="model">{mesh}</object>' for i in (1, 2))
    model = (
        '<?xml version="1.0" encoding="UTF-8"?><model unit="millimeter" '
        'xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02">'
        f'<resources>{objects}</resources><build><item objectid="1"/>'
        '<item objectid="2" transform="1 0 0 0 1 0 0 0 1 20 0 0"/></build></model>'
    )
    types = (
        '<?xml version="1.0" encoding="UTF-8"?><Types xmlns="http://schemas.openxmlformats.org/package/2006/'
        'content-types"><Default Extension="model" '
        'ContentType="application/vnd.ms-package.3dmanufacturing-3dmodel+xml"/></Types>'
    )
    with zipfile.ZipFile(path, "w") as archive:
        archive.writestr("[Content_Types].xml", types)
        archive.writestr("3D/3dmodel.model", model)
    return path


@pytest.mark.parametrize("material_map", ["Object=steel,Object_2=al6061", "#1=steel,#2=al6061"])
def test_objects_of_one_name_are_addressable(capsys, tmp_path, material_map):
    """Each tetrahedron is 1000/6 mm³: steel 7850 and Al 6061 2700 kg/m³ give their masses."""
    import json

    code, out, err = run(capsys, "analyze", _twins(tmp_path / "twins.3mf"), "--material-map", material_map, "--json")
    assert code == 0, err
    masses = {p["name"]: p["mass_kg"] for p in json.loads(out)["parts"]}
    volume = 1000 / 6 * 1e-9
    assert masses["Object"] == pytest.approx(7850 * volume, rel=1e-12)
    assert masses["Object_2"] == pytest.approx(2700 * volume, rel=1e-12)


def test_a_material_map_warning_begins_with_the_file(capsys, tmp_path):
    twins = _twins(tmp_path / "twins.3mf")
    code, out, _ = run(capsys, "analyze", twins, "--material-map", "Object=steel,Obj_2=al6061")
    assert code == 0
    (warning,) = [line for line in out.splitlines() if line.startswith("Warning")]
    assert warning.split(None, 1)[1].startswith(f"{twins}: --material-map pattern 'Obj_2' matches no object")
    assert "'Object', 'Object_2'; or by place: #1 to #2" in warning


def test_a_mass_override_out_of_range_says_mass(capsys, tmp_path):
    assembly = tmp_path / "a.toml"
    assembly.write_text('[[part]]\nshape = "t-handle"\nmass = "1e-300 kg"\n')
    code, _, err = run(capsys, "analyze", assembly)
    assert code == 2 and "mass 1e-300 kg is outside" in err and "check the mass and its unit" in err
    assert "density" not in err
