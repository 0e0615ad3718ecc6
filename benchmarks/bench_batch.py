"""Batch and sweep scaling on Dask: 1 and 2 workers against a plain loop in this process.

    python benchmarks/bench_batch.py [--files 240] [--directions 1000000] [--duration 20]

Batch: writes ``--files`` varied closed meshes (manifold3d spheres, cylinders, refined boxes,
unions of a cylinder and a box; 200 to 80k triangles, binary STL; every 20th has a hole and is
refused) into a temporary folder, then analyses them (``meshtumble.batch.run.run_batch``,
aluminium) on a local cluster of 1 and of 2 worker processes (one thread each, as
``meshtumble.batch.cluster.dask_client`` starts them). The cluster is started and its workers
have imported meshtumble before the clock starts (both are paid once per cluster, and printed apart); the
baseline is the same task, ``analyze_file``, in a plain loop in this process.

Sweep: ``--directions`` directions on the T-handle over ``--duration`` s of motion
(``meshtumble.sweep.run.run_sweep``, chunks of 50k), on the same clusters and in this process.

Printed: files/s and cases/s; parallel efficiency = rate(2 workers) / (2 × rate(1 worker));
Dask's overhead = time(1 worker) / time(plain loop) − 1. The load average is printed before and
after: the machine's other users share the cores.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

import numpy as np


def _soup(manifold) -> np.ndarray:
    mesh = manifold.to_mesh()
    return np.asarray(mesh.vert_properties)[:, :3][np.asarray(mesh.tri_verts)]


def write_meshes(folder: Path, count: int, seed: int = 0) -> list[str]:
    """``count`` varied meshes (binary STL, mm), every 20th an open box (refused)."""
    import manifold3d as mf

    from meshtumble.readers import write_binary_stl

    rng = np.random.default_rng(seed)
    paths = []
    for i in range(count):
        kind = i % 4
        size = rng.uniform(5.0, 50.0, 3)
        n = int(rng.integers(48, 400))
        if kind == 0:
            m = mf.Manifold.sphere(float(size[0]), n)
        elif kind == 1:
            m = mf.Manifold.cylinder(float(size[2]), float(size[0]), float(size[1]), n)
        elif kind == 2:
            m = mf.Manifold.cube(size.tolist()).refine(int(rng.integers(4, 30)))
        else:
            m = mf.Manifold.cylinder(float(size[2]), float(size[0]) / 3, float(size[0]) / 3, n) + mf.Manifold.cube(
                size.tolist(), True
            ).translate([float(size[0]), 0.0, 0.0])
        soup = _soup(m)
        if i % 20 == 19:
            soup = soup[:-3]  # a hole: refused
        path = folder / f"part_{i:04d}.stl"
        with open(path, "wb") as f:
            write_binary_stl(f, soup)
        paths.append(str(path))
    return paths


def _warm(client) -> float:
    """The workers import what the tasks need (once per worker, as a real batch pays on its first task)."""
    t0 = time.perf_counter()
    client.run(lambda: __import__("meshtumble.massprops") and __import__("meshtumble.sweep.cases"))
    return time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--files", type=int, default=240)
    parser.add_argument("--directions", type=int, default=1_000_000)
    parser.add_argument("--duration", type=float, default=20.0)
    args = parser.parse_args()

    from meshtumble.batch.cluster import dask_client
    from meshtumble.batch.run import BatchOptions, analyze_file, run_batch
    from meshtumble.massprops import analyze_part
    from meshtumble.materials import resolve_material
    from meshtumble.requests import PartSpec
    from meshtumble.sweep.run import SweepSpec, run_sweep

    print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())} on {os.cpu_count()} CPUs")
    options = BatchOptions(material="al6061")
    analysis = analyze_part(PartSpec(source="t-handle"), resolve_material("titanium", None))
    p = analysis.properties
    spec = SweepSpec(args.directions, 4.0, args.duration)
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        paths = write_meshes(folder, args.files)
        triangles = [(os.path.getsize(q) - 84) // 50 for q in paths]
        print(
            f"batch: {len(paths)} STL files, {min(triangles)}–{max(triangles)} triangles "
            f"(median {int(np.median(triangles))})"
        )

        t0 = time.perf_counter()
        rows = [analyze_file(q, options) for q in paths]
        plain_batch = time.perf_counter() - t0
        statuses = {s: sum(r["status"] == s for r in rows) for s in ("ok", "refused", "failed")}
        print(f"  plain loop in this process: {plain_batch:.2f} s, {len(paths) / plain_batch:.1f} files/s {statuses}")

        t0 = time.perf_counter()
        plain_sweep = run_sweep(p.principal_moments, p.principal_axes, spec)
        plain_sweep_s = time.perf_counter() - t0
        cases = args.directions
        flipping = float((~plain_sweep.verdicts.stable).mean())
        print(
            f"sweep: {cases} directions × {args.duration:g} s; plain loop in this process: {plain_sweep_s:.2f} s, "
            f"{cases / plain_sweep_s:.3g} cases/s ({flipping:.1%} flip)"
        )

        batch_s, sweep_s = {}, {}
        for workers in (1, 2):
            t0 = time.perf_counter()
            with dask_client(workers) as client:  # the local cluster meshtumble batch and sweep start
                started = time.perf_counter() - t0
                imported = _warm(client)
                out = str(folder / f"results_{workers}.parquet")
                t0 = time.perf_counter()
                summary = run_batch([str(folder)], options, out, scheduler=client.scheduler.address)
                batch_s[workers] = time.perf_counter() - t0
                assert summary.ok == statuses["ok"] and summary.refused == statuses["refused"]
                t0 = time.perf_counter()
                result = run_sweep(p.principal_moments, p.principal_axes, spec, client=client)
                sweep_s[workers] = time.perf_counter() - t0
                assert np.array_equal(result.verdicts.stable, plain_sweep.verdicts.stable)
                assert np.array_equal(result.verdicts.flips, plain_sweep.verdicts.flips)
            print(
                f"{workers} worker{'s' if workers > 1 else ''}: cluster start {started:.2f} s, "
                f"imports {imported:.2f} s; "
                f"batch {batch_s[workers]:.2f} s ({len(paths) / batch_s[workers]:.1f} files/s); "
                f"sweep {sweep_s[workers]:.2f} s ({cases / sweep_s[workers]:.3g} cases/s)"
            )
        print(
            f"parallel efficiency 1 -> 2 workers: batch {batch_s[1] / (2 * batch_s[2]):.0%}, "
            f"sweep {sweep_s[1] / (2 * sweep_s[2]):.0%} (goal >= 80 %)"
        )
        print(
            f"Dask overhead against the plain loop (1 worker): batch {batch_s[1] / plain_batch - 1:+.1%}, "
            f"sweep {sweep_s[1] / plain_sweep_s - 1:+.1%}"
        )
        print(f"sweep of {cases} directions on 2 workers: {sweep_s[2]:.1f} s (goal < 60 s)")
    print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
