"""meshtumble batch on a real Dask cluster: every file a row, values equal to analyze --json, resume,
workers that die.

The cluster (a scheduler and two worker processes on 127.0.0.1) is started here and closed at the
end; the batch runs on it through ``--scheduler`` and on a local cluster of its own (``--workers 2``).
The reference values are ``meshtumble analyze --json`` run in this process on each file.
"""

from __future__ import annotations

import importlib.util
import json
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest
from cubes import cube_soup
from partfiles import write, write_obj

from meshtumble.batch.run import BatchOptions, run_batch
from meshtumble.batch.table import flatten, read_table
from meshtumble.cli import main

distributed = pytest.importorskip("distributed", reason="meshtumble batch runs on Dask (the [batch] extra)")
pytest.importorskip("pyarrow", reason="the results table is Parquet (the [batch] extra)")

#: the tasks the workers run for these tests, imported here as ``batchtasks`` and uploaded to the workers
TASKS = Path(__file__).with_name("batchtasks.py")
_spec = importlib.util.spec_from_file_location("batchtasks", TASKS)
assert _spec is not None and _spec.loader is not None
batchtasks = sys.modules.setdefault("batchtasks", importlib.util.module_from_spec(_spec))
_spec.loader.exec_module(batchtasks)


@pytest.fixture(scope="module")
def scheduler():
    import dask

    # A worker holds no task but the one it runs (saturation 1 with one thread: the scheduler
    # queues the rest), so that a worker killed by a doomed file takes no other task with it;
    # with the default 1.1 a queued good file died beside it when the machine was slow (issue 19)
    settings = {
        "distributed.scheduler.allowed-failures": 2,
        "distributed.scheduler.worker-saturation": 1.0,
        "distributed.scheduler.work-stealing": False,
    }
    with dask.config.set(settings):
        cluster = distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
        )
    try:
        with distributed.Client(cluster) as client:
            client.upload_file(str(TASKS))
        yield cluster.scheduler_address
    finally:
        cluster.close()


def _box_soup(a, b, c):
    return cube_soup() * np.array([a, b, c])


@pytest.fixture
def files(tmp_path):
    """Good (STL, OBJ, the T-handle), refused (an open box), corrupt (garbage, truncated) and duplicate files."""
    folder = tmp_path / "parts"
    (folder / "sub").mkdir(parents=True)
    write(folder / "box.stl", _box_soup(10, 20, 30))
    write_obj(folder / "sub" / "box.obj", _box_soup(5, 6, 7))
    assert main(["shape", "t-handle", "--out", str(folder / "t_handle.stl")]) == 0
    write(folder / "open.stl", _box_soup(10, 20, 30)[:-1])  # a triangle missing: a hole
    (folder / "garbage.stl").write_bytes(b"\x00\x13 not a mesh at all" * 7)
    (folder / "truncated.stl").write_bytes((folder / "box.stl").read_bytes()[:200])
    shutil.copy(folder / "box.stl", folder / "sub" / "copy_of_box.stl")
    expected = {
        "box.stl": "ok",
        "sub/box.obj": "ok",
        "t_handle.stl": "ok",
        "open.stl": "refused",
        "garbage.stl": "refused",
        "truncated.stl": "refused",
        "sub/copy_of_box.stl": "ok",
    }
    return folder, {str(folder / k): v for k, v in expected.items()}


def _analyze_json(path: str, capsys) -> dict:
    capsys.readouterr()
    code = main(["analyze", path, "--material", "titanium", "--json"])
    out = json.loads(capsys.readouterr().out)
    return {"code": code, **out}


def _check_rows(rows, expected, capsys):
    assert sorted(r["file"] for r in rows) == sorted(expected)  # every file a row, once
    for row in rows:
        assert row["status"] == expected[row["file"]], row
        reference = _analyze_json(row["file"], capsys)
        if row["status"] == "ok":
            assert reference["code"] == 0
            flat = flatten({k: v for k, v in reference.items() if k != "code"})
            for key, value in flat.items():
                assert row[key] == value, (row["file"], key)
            assert row["error"] is None
        else:  # the same one-line refusal as analyze's
            assert reference["code"] == 2 and row["error"] == reference["error"]
        assert row["sha256"] and row["seconds"] >= 0


def test_mixed_files_through_scheduler_and_local_cluster(files, scheduler, tmp_path, capsys):
    folder, expected = files
    out_remote, out_local = tmp_path / "remote.parquet", tmp_path / "local.csv"
    assert (
        main(["batch", str(folder), "--material", "titanium", "--out", str(out_remote), "--scheduler", scheduler]) == 0
    )
    line = capsys.readouterr().out.strip()
    assert line.startswith("batch: 4 ok, 3 refused, 0 failed; 6 analyzed") and "1 copy of another file" in line
    rows = read_table(out_remote)
    _check_rows(rows, expected, capsys)
    copy = next(r for r in rows if r["file"].endswith("copy_of_box.stl"))
    assert copy["duplicate_of"] == str(folder / "box.stl") and copy["part"] == "copy_of_box"

    assert main(["batch", str(folder), "--material", "titanium", "--out", str(out_local), "--workers", "2"]) == 0
    local = {r["file"]: r for r in read_table(out_local)}
    assert set(local) == set(expected)
    for row in rows:  # the same job on a cluster of its own: the same values (CSV: as text)
        same = local[row["file"]]
        for key in ("status", "sha256", "mass_kg", "inertia_centroid_kg_m2.0.1", "principal_moments_kg_m2.2"):
            if row.get(key) is not None:
                assert same[key] == (str(row[key]) if not isinstance(row[key], str) else row[key])


class _Stop(KeyboardInterrupt):
    pass


def test_resume_after_an_interrupted_batch_analyses_no_file_twice(scheduler, tmp_path):
    folder = tmp_path / "many"
    folder.mkdir()
    for k in range(12):
        write(folder / f"box_{k:02d}.stl", _box_soup(1 + k, 2, 3))
    out = tmp_path / "results.parquet"
    options = BatchOptions(material="al6061")
    calls = []

    def stop_after_four(done, total, elapsed):
        calls.append(done)
        if done == 4:
            raise _Stop

    with pytest.raises(_Stop):
        run_batch(
            [str(folder)], options, str(out), scheduler=scheduler, progress=stop_after_four, analyze=batchtasks.counting
        )
    first = read_table(out)  # what was done before the interrupt is in the table
    assert len(first) == 4 and all(r["status"] == "ok" for r in first)
    summary = run_batch([str(folder)], options, str(out), scheduler=scheduler, analyze=batchtasks.counting)
    rows = read_table(out)
    assert sorted(r["file"] for r in rows) == sorted(str(p) for p in folder.glob("*.stl"))
    assert summary.kept == 4 and summary.ok == 12
    # the rows kept are the first batch's, unchanged
    assert [r for r in rows if r["batch"] == first[0]["batch"]] == first
    # the first run may have started tasks it had not collected: those are analyzed again (their rows
    # were not written), but no file whose row was written is
    log = (folder / "analyzed.log").read_text().split()
    done_first = {Path(r["file"]).name for r in first}
    second_run = log[-summary.analyzed :]
    assert summary.analyzed == 8 and not done_first & set(second_run) and len(set(second_run)) == 8
    # a third run has nothing left to do
    again = run_batch([str(folder)], options, str(out), scheduler=scheduler, analyze=batchtasks.counting)
    assert again.analyzed == 0 and again.kept == 12 and read_table(out) == rows


def test_a_resumed_table_of_other_options_is_refused(scheduler, tmp_path, capsys):
    write(tmp_path / "box.stl", _box_soup(1, 2, 3))
    out = tmp_path / "r.csv"
    assert (
        main(["batch", str(tmp_path / "box.stl"), "--material", "al6061", "--out", str(out), "--scheduler", scheduler])
        == 0
    )
    before = out.read_bytes()
    capsys.readouterr()
    assert (
        main(["batch", str(tmp_path / "box.stl"), "--material", "steel", "--out", str(out), "--scheduler", scheduler])
        == 2
    )
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "holds rows made with other options" in err
    assert out.read_bytes() == before


def test_strict_refuses_the_files_that_cross_as_analyze_strict_does(scheduler, tmp_path, capsys):
    """``batch --strict`` (before, accepted and not passed on): a part of two cubes sharing 500 mm³ (by
    hand) and an assembly TOML placing it are ``refused`` rows with analyze --strict's own line; a
    clean box is ``ok``; the table records the option, so a resume without it is refused."""
    folder = tmp_path / "parts"
    folder.mkdir()
    write(folder / "two.stl", np.concatenate([cube_soup(size=10.0), cube_soup(offset=(5, 0, 0), size=10.0)]))
    write(folder / "box.stl", _box_soup(10, 20, 30))
    (folder / "a.toml").write_text('[[part]]\nfile = "two.stl"\nmaterial = "al6061"\n')
    out = tmp_path / "s.csv"
    argv = ["batch", str(folder), "--material", "al6061", "--out", str(out), "--scheduler", scheduler]
    assert main([*argv, "--strict"]) == 0
    rows = {Path(r["file"]).name: r for r in read_table(out)}
    statuses = {name: r["status"] for name, r in rows.items()}
    assert statuses == {"two.stl": "refused", "a.toml": "refused", "box.stl": "ok"}
    for name in ("two.stl", "a.toml"):
        capsys.readouterr()
        assert main(["analyze", str(folder / name), "--material", "al6061", "--strict"]) == 2
        assert rows[name]["error"] == capsys.readouterr().err.strip().removeprefix("meshtumble: error: ")
        assert "500 mm³" in rows[name]["error"] and "refused (--strict)" in rows[name]["error"]
    assert all(json.loads(r["options"])["strict"] is True for r in rows.values())
    capsys.readouterr()
    assert main(argv) == 2
    assert "holds rows made with other options" in capsys.readouterr().err


def test_a_worker_that_dies_is_retried_and_a_file_that_kills_every_worker_is_a_row(scheduler, tmp_path):
    for name in ("fine_1.stl", "fine_2.stl"):
        write(tmp_path / name, _box_soup(1, 2, 3 + len(name)))
    out = tmp_path / "r.parquet"
    summary = run_batch(
        [str(tmp_path)], BatchOptions(material="al6061"), str(out), scheduler=scheduler, analyze=batchtasks.dies_once
    )
    rows = {Path(r["file"]).name: r for r in read_table(out)}
    # each killed its worker once; the task ran again on a worker started in its place
    assert [rows[f]["status"] for f in ("fine_1.stl", "fine_2.stl")] == ["ok", "ok"], rows
    assert summary.ok == 2 and summary.failed == 0
    doomed = write(tmp_path / "doomed.stl", _box_soup(1, 2, 3))
    summary = run_batch(
        [str(doomed)], BatchOptions(material="al6061"), str(out), scheduler=scheduler, analyze=batchtasks.dies_once
    )
    row = next(r for r in read_table(out) if r["file"] == str(doomed))
    assert row["status"] == "failed" and "KilledWorker" in row["error"] and summary.failed == 1
    # a failed row is tried again on resume (the crash may not recur), the others are kept
    summary = run_batch(
        [str(tmp_path)], BatchOptions(material="al6061"), str(out), scheduler=scheduler, analyze=batchtasks.counting
    )
    assert summary.analyzed == 1
    assert (tmp_path / "analyzed.log").read_text().split() == ["doomed.stl"]
    assert summary.ok == 3 and summary.failed == 0 and summary.kept == 2


def test_small_files_share_tasks_and_a_group_whose_worker_died_is_split(scheduler, tmp_path):
    from meshtumble.batch.run import file_groups

    for k in range(40):
        write(tmp_path / f"part_{k:02d}{'_doomed' if k == 7 else ''}.stl", _box_soup(1, 2, 3 + k))
    paths = sorted(str(p) for p in tmp_path.glob("*.stl"))
    groups = file_groups(paths, 2)
    assert [len(g) for g in groups] == [2] * 20 and [p for g in groups for p in g] == paths
    assert file_groups(paths, 8) == [[p] for p in paths]  # every worker gets several tasks
    out = tmp_path / "r.parquet"
    summary = run_batch(
        [str(tmp_path)],
        BatchOptions(material="al6061"),
        str(out),
        scheduler=scheduler,
        analyze=batchtasks.kills_for_doomed,
    )
    rows = {Path(r["file"]).name: r for r in read_table(out)}
    assert len(rows) == 40 and summary.ok == 39 and summary.failed == 1
    doomed = rows["part_07_doomed.stl"]
    assert doomed["status"] == "failed" and "KilledWorker" in doomed["error"]
    assert groups[3] == [str(tmp_path / "part_06.stl"), str(tmp_path / "part_07_doomed.stl")]
    assert rows["part_06.stl"]["status"] == "ok"  # it shared the doomed file's task: tried again alone
