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
    flips = np.array([r["flip_interval_s"] is not None for r in table])
    # the T-handle's principal axes are its part axes: min z, intermediate x, max y (docs/mass-properties.md §5)
    near = np.cos(np.radians(15.0))
    assert flips[np.abs(d[:, 0]) > near].all()
    assert not flips[np.abs(d[:, 1]) > near].any() and not flips[np.abs(d[:, 2]) > near].any()
    intervals = np.array([r["flip_interval_s"] for r in table if r["flip_interval_s"] is not None])
    assert np.all(intervals > 0) and all(r["flip_interval_s"] is None for r in table if r["stable"])
    assert all(r["nearest_axis"] == "intermediate" for r in table if r["flip_interval_s"] is not None)
    assert {r["nearest_axis"] for r in table} == {"min", "intermediate", "max"}
    # issue 19: the regions are those of L²/2E against I_mid (the separatrices), not of the nearest axis
    moments = np.array([0.2994311, 0.4084842, 0.1155443])  # part x, y, z (docs/mass-properties.md §5), any unit
    w = d * 4.0
    margin = (np.sum((moments * w) ** 2, axis=1) / np.sum(moments * w * w, axis=1)) / moments[0] - 1
    # the meshed part's moments and axes differ from those by ~1e-6
    np.testing.assert_allclose([r["separatrix_margin"] for r in table], margin, atol=1e-5)
    expected = np.where(margin > 0, "max", "min")
    clear = np.abs(margin) > 1e-4
    assert list(np.array([r["encircled_axis"] for r in table])[clear]) == list(expected[clear])
    nearest = np.array([r["nearest_axis"] for r in table])
    # starts nearest the intermediate axis fall on both sides of the separatrices
    assert set(expected[nearest == "intermediate"]) == {"min", "max"}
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
    # one layer of cells per circled axis (min and max)
    assert cells == [3000, 3000] and (tmp_path / "sweep.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_separatrices_are_the_directions_of_zero_margin():
    """The drawn great circles are where L²/2E = I_mid (margin 0, by the same function as the verdicts)."""
    from meshtumble.dynamics.analysis import separatrix_margin
    from meshtumble.sweep.outputs import separatrix_circles

    moments = np.array([1.0, 1.7, 2.2])
    axes = np.eye(3)[[2, 0, 1]]  # principal axes as rows in part coordinates (right-handed)
    circles = separatrix_circles(moments, axes)
    assert len(circles) == 2
    for circle in circles:
        np.testing.assert_allclose(np.linalg.norm(circle, axis=1), 1.0, atol=1e-15)
        np.testing.assert_allclose(separatrix_margin(moments, circle @ axes.T), 0.0, atol=1e-15)
    assert separatrix_circles(np.array([1.0, 1.0, 2.0]), np.eye(3)) == []


@pytest.mark.parametrize(
    "extra,message",
    [
        (["--seed", "-1"], "--seed -1: must be an integer from 0 to 18446744073709551615"),
        (["--seed", str(2**64)], "--seed 18446744073709551616: must be an integer from 0"),
        (["--spin", "1e9", "--duration", "1e10"], "flips per start, more than the 4.612e+18 a count holds"),
    ],
)
def test_hostile_sweeps_are_refused_in_one_line_before_any_work(tmp_path, capsys, extra, message):
    """Issue 19 item 4: a negative seed was a numpy traceback; flips beyond int64 wrapped to −2³¹."""
    argv = ["sweep", "t-handle", "--material", "titanium", "--directions", "10", "--out", str(tmp_path), *extra]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert not any(tmp_path.iterdir())


def test_the_largest_countable_sweep_runs(tmp_path, capsys):
    """--spin 1e9 for --duration 1e9 s (~1e18 flips per start, int64) is counted, not wrapped."""
    argv = ["sweep", "t-handle", "--material", "titanium", "--directions", "20", "--spin", "1e9"]
    assert main([*argv, "--duration", "1e9", "--workers", "1", "--no-record", "--out", str(tmp_path)]) == 0
    table = pq.read_table(_run_folder(tmp_path) / "sweep.parquet")
    flips = np.array(table.column("flips").to_pylist())
    assert table.schema.field("flips").type == "int64" and flips.min() >= 0 and flips.max() > 1e17
