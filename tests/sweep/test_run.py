"""meshtumble sweep on a real Dask cluster (a scheduler and two worker processes on 127.0.0.1, started
here): the T-handle's stability map (directions near the intermediate axis flip, near the min and
max axes they do not: docs/stability.md §3), the run folder's files, chunks on Dask equal to one process."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from meshtumble.cli import main
from meshtumble.sweep.run import SweepSpec, run_sweep

distributed = pytest.importorskip("distributed", reason="meshtumble sweep runs on Dask (the [batch] extra)")
pq = pytest.importorskip("pyarrow.parquet", reason="sweep.parquet is Parquet (the [batch] extra)")


@pytest.fixture(scope="module")
def scheduler():
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    )
    try:
        yield cluster.scheduler_address
    finally:
        cluster.close()


def _run_folder(out: Path) -> Path:
    (folder,) = out.iterdir()
    return folder


def test_t_handle_stability_map(scheduler, tmp_path, capsys):
    n = 3000
    argv = ["sweep", "t-handle", "--material", "titanium", "--directions", str(n), "--spin", "4", "--duration", "20"]
    assert main([*argv, "--scheduler", scheduler, "--out", str(tmp_path)]) == 0
    assert capsys.readouterr().out.startswith(f"sweep: {n} cases ({n} directions × 1 samples)")
    folder = _run_folder(tmp_path)
    assert {p.name for p in folder.iterdir()} == {"sweep.parquet", "sweep.png", "polhodes.rrd", "summary.json"}
    table = pq.read_table(folder / "sweep.parquet").to_pylist()
    assert len(table) == n and [r["case"] for r in table] == list(range(n))
    d = np.array([[r["direction_x"], r["direction_y"], r["direction_z"]] for r in table])
    flips = np.array([not r["stable"] for r in table])
    # the T-handle's principal axes are its part axes: min z, intermediate x, max y (docs/mass-properties.md §5)
    near = np.cos(np.radians(15.0))
    assert flips[np.abs(d[:, 0]) > near].all()
    assert not flips[np.abs(d[:, 1]) > near].any() and not flips[np.abs(d[:, 2]) > near].any()
    intervals = np.array([r["flip_interval_s"] for r in table if not r["stable"]])
    assert np.all(intervals > 0) and all(r["flip_interval_s"] is None for r in table if r["stable"])
    assert {r["nearest_axis"] for r in table} == {"min", "intermediate", "max"}
    summary = json.loads((folder / "summary.json").read_text())
    assert summary["flipping_fraction"] == pytest.approx(flips.mean(), abs=0) and summary["cases"] == n
    assert (folder / "sweep.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_polhodes_recording_reads_back(scheduler, tmp_path):
    from rerun.chunk import RrdReader

    from meshtumble.sweep.outputs import POLHODES

    assert (
        main(
            [
                "sweep",
                "t-handle",
                "--material",
                "titanium",
                "--directions",
                "200",
                "--scheduler",
                scheduler,
                "--out",
                str(tmp_path),
            ]
        )
        == 0
    )
    store = RrdReader(str(_run_folder(tmp_path) / "polhodes.rrd")).store()
    names = {str(c.entity_path) for c in store.stream().filter(is_static=True).to_chunks()}
    assert {f"/polhodes/{i}" for i in range(POLHODES)} <= names and "/polhodes/principal_axes" in names


def test_chunks_on_dask_equal_one_process_and_spreads_make_samples(scheduler, tmp_path):
    spec = SweepSpec(directions=1001, spin=3.0, duration=15.0)
    moments = np.array([[1.0, 2.0, 2.5], [1.1, 1.9, 2.6]])
    axes = np.stack([np.eye(3), np.eye(3)[[1, 2, 0]]])
    local = run_sweep(moments, axes, spec, chunk=300)
    with distributed.Client(scheduler) as client:
        remote = run_sweep(moments, axes, spec, client=client, chunk=300)
    for field in ("nearest", "stable", "flips"):
        assert np.array_equal(getattr(local.verdicts, field), getattr(remote.verdicts, field))
    assert np.array_equal(local.verdicts.flip_interval, remote.verdicts.flip_interval, equal_nan=True)
    argv = ["sweep", "t-handle", "--material", "titanium", "--directions", "100", "--moments-spread", "2%"]
    assert main([*argv, "--samples", "4", "--scheduler", scheduler, "--out", str(tmp_path)]) == 0
    folder = _run_folder(tmp_path)
    table = pq.read_table(folder / "sweep.parquet")
    assert table.num_rows == 400 and sorted(set(table.column("sample").to_pylist())) == [0, 1, 2, 3]
    per_sample = json.loads((folder / "summary.json").read_text())["per_sample"]
    assert len(per_sample) == 4 and per_sample[0]["principal_moments_kg_m2"] != per_sample[1]["principal_moments_kg_m2"]


def test_a_map_of_more_directions_than_dots_is_drawn_in_equal_area_cells(tmp_path, monkeypatch):
    import meshtumble.sweep.outputs as outputs

    monkeypatch.setattr(outputs, "MAP_POINTS", 100)
    cells = []
    drawn = outputs._binned
    monkeypatch.setattr(outputs, "_binned", lambda *a: cells.append(a[1]) or drawn(*a))
    moments = np.array([[1.0, 2.0, 2.5]])
    result = run_sweep(moments, np.eye(3)[None], SweepSpec(directions=3000, spin=2.0, duration=30.0))
    outputs.write_map(result, tmp_path / "sweep.png", "cells")
    assert cells == [3000] and (tmp_path / "sweep.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
