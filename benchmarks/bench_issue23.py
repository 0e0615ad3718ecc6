"""The performance table of issue 23, each row against a baseline measured in the same run.

    python benchmarks/bench_issue23.py [--repeat 3] [--rows pole,kuka,3mf,cube,batch,damper,corpus]
                                       [--data DIR]

Every row prints its goal, its numbers, the baseline measured in this run, and ``met`` or
``NOT met``; the load average is printed beside each row (the machine's other users share its
cores: compare ratios, not seconds). Whole-process times are the wall time of a fresh
``python`` process from start to exit, imports included, best of ``--repeat``:

* meshtumble: ``meshtumble analyze FILE --material titanium --json`` (``cli.main`` in a fresh
  process; read, weld, every check, mass properties, the JSON report);
* trimesh: ``trimesh.load_mesh(FILE)``, ``is_watertight``, ``mass_properties``.

Rows:

* ``pole``   — a 2M-triangle binary STL (a UV sphere whose poles are fans of points 1e-15 mm apart,
  ``bench_analyze.py``'s): whole process against trimesh (goal ≥ 15×); in process (``load_part``
  + ``analyze``) against reading the file's records (``numpy.fromfile``; goal ≤ 20×); peak
  memory (ru_maxrss) against the file's size (goal ≤ 2.5×);
* ``kuka``   — the KUKA KR10 visual ``base_link.stl`` (70k triangles, 32 bodies; ros-industrial/
  kuka_experimental, Apache-2.0, not committed: ``--data`` names the folder holding
  ``kuka_base_link.stl``): against trimesh (goal ≥ 1×);
* ``3mf``    — the 3MF Consortium's ``multipletextures.3mf`` (97k triangles; 3mf-samples, BSD-2,
  not committed: ``--data`` folder): against trimesh (goal ≥ 1×);
* ``cube``   — a 12-triangle cube, whole process, against ``python -c "import numpy"`` (goal ≤ 3×),
  with the heavy modules the analysis imported (none expected);
* ``batch``  — 240 small STLs (``bench_batch.py``'s) on a local Dask cluster of 1 and 2 workers:
  parallel efficiency rate(2) / (2 rate(1)) (goal ≥ 80 %);
* ``damper`` — the T-handle's min-axis spin with the damper, 600 s at 1 ms, RK4 through
  ``dynamics.simulate`` (goal ≤ 5 s; DOP853 in the same run beside it);
* ``corpus`` — every file of ``tests/data/corpus`` and ``tests/data/step``, whole process
  against trimesh (STEP: meshtumble alone, trimesh reads no STEP); the worst ratio and its file
  (goal: none below 1×).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).parent
#: the src/ folder of the commit to compare with (``--base``)
BASE: Path | None = None
sys.path.insert(0, str(HERE))

MESHTUMBLE = """
import json, resource, sys
from meshtumble.cli import main
argv = ["analyze", sys.argv[1], "--material", "titanium", "--json"] + sys.argv[2:]
code = main(argv)
heavy = sorted({m.split(".")[0] for m in sys.modules} & {"scipy", "trimesh", "matplotlib", "rerun", "lxml", "OCP"})
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
print(json.dumps({"code": code, "peak_mb": peak, "heavy": heavy}), file=sys.stderr)
"""

TRIMESH = """
import sys, trimesh
mesh = trimesh.load_mesh(sys.argv[1])
mesh.is_watertight
mesh.density = 4510.0
mesh.mass_properties
"""

IN_PROCESS = """
import json, sys, time
t0 = time.perf_counter()
if sys.argv[2] == "floor":
    import numpy as np
    records = np.fromfile(sys.argv[1], dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]), offset=84)
else:
    from meshtumble.geometry import load_part
    from meshtumble.massprops import analyze
    from meshtumble.materials import Material
    t0 = time.perf_counter()
    part = load_part(sys.argv[1], units="mm")
    analyze(part, Material("benchmark", 4510.0, "bench_issue23.py"))
print(json.dumps({"seconds": time.perf_counter() - t0}))
"""


def load() -> str:
    return "load average " + " ".join(f"{x:.2f}" for x in os.getloadavg())


def verdict(ok: bool) -> str:
    return "met" if ok else "NOT met"


def whole(code: str, args: list[str], repeat: int) -> tuple[float, dict]:
    """Best wall time (s) of ``repeat`` fresh ``python -c code args`` processes, and the JSON the
    last one printed on stderr (if any)."""
    best, report = float("inf"), {}
    for _ in range(repeat):
        start = time.perf_counter()
        done = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True)
        elapsed = time.perf_counter() - start
        best = min(best, elapsed)
        lines = [line for line in done.stderr.splitlines() if line.startswith("{")]
        if lines:
            report = json.loads(lines[-1])
    return best, report


def in_process(path: str, what: str, repeat: int) -> float:
    runs = []
    for _ in range(repeat):
        command = [sys.executable, "-c", IN_PROCESS, path, what]
        done = subprocess.run(command, capture_output=True, text=True, check=True)
        runs.append(json.loads(done.stdout.strip().splitlines()[-1])["seconds"])
    return min(runs)


def against_trimesh(name: str, path: str, repeat: int, extra: tuple[str, ...] = ()) -> float:
    """Print meshtumble's and trimesh's whole-process times of ``path``; return trimesh / meshtumble."""
    ours, report = whole(MESHTUMBLE, [path, *extra], repeat)
    theirs, _ = whole(TRIMESH, [path], repeat)
    ratio = theirs / ours
    print(
        f"{name}: meshtumble {ours:.2f} s, trimesh {theirs:.2f} s whole process: {ratio:.2f}× "
        f"(peak {report.get('peak_mb', float('nan')):.0f} MB, exit {report.get('code')}; {load()})"
    )
    return ratio


def row_pole(data: Path, repeat: int) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "pole.stl"
        subprocess.run([sys.executable, str(HERE / "bench_analyze.py"), "--write", "pole", str(path)], check=True)
        size_mb = path.stat().st_size / 2**20
        ratio = against_trimesh("pole (2M triangles, binary STL)", str(path), repeat, ("--units", "mm"))
        print(f"  goal ≥ 15× trimesh whole process: {verdict(ratio >= 15)}")
        ours, floor = in_process(str(path), "meshtumble", repeat), in_process(str(path), "floor", repeat)
        print(
            f"  in process {ours:.3f} s against the raw read {floor:.3f} s: {ours / floor:.1f}× "
            f"(goal ≤ 20×: {verdict(ours / floor <= 20)}; {load()})"
        )
        _, report = whole(MESHTUMBLE, [str(path), "--units", "mm"], 1)
        peak = report["peak_mb"]
        print(
            f"  peak memory {peak:.0f} MB for a {size_mb:.0f} MiB file: {peak / size_mb:.2f}× "
            f"(goal ≤ 2.5×: {verdict(peak / size_mb <= 2.5)})"
        )


def row_file(data: Path, name: str, repeat: int) -> None:
    path = data / name
    if not path.exists():
        print(f"{name}: NOT run: {path} is missing (see the module docstring for where it comes from)")
        return
    ratio = against_trimesh(name, str(path), repeat, ("--units", "m") if name.startswith("kuka") else ())
    print(f"  goal ≥ 1× trimesh: {verdict(ratio >= 1)}")


def row_cube(data: Path, repeat: int) -> None:
    import numpy as np

    from meshtumble.readers import write_binary_stl

    corners = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], float)
    faces = [[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4], [1, 2, 6], [1, 6, 5]]
    faces += [[2, 3, 7], [2, 7, 6], [3, 0, 4], [3, 4, 7]]
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "cube.stl"
        with open(path, "wb") as stream:
            write_binary_stl(stream, 10.0 * corners[np.array(faces)])
        ours, report = whole(MESHTUMBLE, [str(path)], repeat * 3)
        numpy, _ = whole("import numpy", [], repeat * 3)
        python, _ = whole("pass", [], repeat * 3)
    print(
        f"cube (12 triangles): meshtumble analyze {ours:.3f} s whole, python -c 'import numpy' {numpy:.3f} s, "
        f"python -c pass {python:.3f} s: {ours / numpy:.2f}× numpy's (goal ≤ 3×: {verdict(ours / numpy <= 3)}); "
        f"heavy modules imported: {report.get('heavy') or 'none'} ({load()})"
    )


def row_batch(data: Path, repeat: int) -> None:
    from bench_batch import write_meshes

    from meshtumble.batch.cluster import dask_client
    from meshtumble.batch.run import BatchOptions, run_batch

    options = BatchOptions(material="al6061")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        write_meshes(folder, 240)
        seconds = {}
        for workers in (1, 2):
            with dask_client(workers) as client:
                client.run(lambda: __import__("meshtumble.massprops"))
                best = float("inf")
                for attempt in range(repeat):
                    out = str(folder / f"results_{workers}_{attempt}.parquet")
                    start = time.perf_counter()
                    run_batch([str(folder / "*.stl")], options, out, scheduler=client.scheduler.address)
                    best = min(best, time.perf_counter() - start)
                seconds[workers] = best
    efficiency = seconds[1] / (2 * seconds[2])
    print(
        f"batch (240 small STLs): 1 worker {seconds[1]:.2f} s, 2 workers {seconds[2]:.2f} s: parallel efficiency "
        f"{efficiency:.0%} (goal ≥ 80 %: {verdict(efficiency >= 0.8)}; {load()} on {os.cpu_count()} CPUs)"
    )


DAMPER = """
import json, sys, time
import numpy as np
from meshtumble.dynamics import initial_omega, simulate
from meshtumble.geometry import load_part
from meshtumble.massprops import analyze
from meshtumble.materials import find_material
p = analyze(load_part("t-handle"), find_material("titanium")).properties
omega0 = initial_omega(p.principal_moments, p.principal_axes, "min")
t = np.arange(600_001) * 1e-3
start = time.perf_counter()
sim = simulate(p.principal_moments, p.principal_axes, omega0, t, method=sys.argv[1], damper=(2e-6, 2e-6))
print(json.dumps({"seconds": time.perf_counter() - start, "last": sim.omega_part[-1].tolist()}))
"""


def row_damper(data: Path, repeat: int, base: Path | None = None) -> None:
    """RK4 against DOP853 in the same run, and against the base commit's RK4 (``--base``, taking
    turns, so that both see the same load): the issue's 10.2 s at 48ff1ff → ≤ 5 s is a speed-up
    of ≥ 2.04×."""

    def run(method: str, src: Path | None) -> dict:
        env = dict(os.environ, PYTHONPATH=str(src)) if src else None
        command = [sys.executable, "-c", DAMPER, method]
        done = subprocess.run(command, capture_output=True, text=True, env=env, check=True)
        return json.loads(done.stdout.strip().splitlines()[-1])

    ours, theirs = [], []
    for _ in range(repeat):
        ours.append(run("rk4", None))
        if base is not None:
            theirs.append(run("rk4", base))
    dop853 = run("dop853", None)["seconds"]
    best = min(r["seconds"] for r in ours)
    line = (
        f"damper (T-handle, 600 s at 1 ms): rk4 {best:.2f} s (goal ≤ 5 s: {verdict(best <= 5)}), dop853 {dop853:.2f} s "
        f"in the same run: rk4/dop853 {best / dop853:.2f}"
    )
    if theirs:
        before = min(r["seconds"] for r in theirs)
        same = all(a["last"] == b["last"] for a, b in zip(ours, theirs))
        line += (
            f"; the base's rk4 {before:.2f} s: {before / best:.2f}× faster "
            f"(goal ≥ 2.04×: {verdict(before / best >= 2.04)}), the same last state to the bit: {same}"
        )
    print(f"{line} ({load()})")


def row_corpus(data: Path, repeat: int) -> None:
    root = HERE.parent / "tests" / "data"
    units = {}
    rows = [line.split("\t") for line in (root / "corpus" / "SOURCES.tsv").read_text().splitlines()]
    rows = [fields for fields in rows if fields[0].strip() and not fields[0].startswith("#")]
    for fields in rows[1:]:  # after the header
        units[fields[0]] = fields[5]
    worst = (float("inf"), "")
    for name in sorted(units):
        path = str(root / "corpus" / name)
        ratio = against_trimesh(f"  {name}", path, repeat, ("--units", units[name]))
        worst = min(worst, (ratio, name))
    for step in sorted((root / "step").glob("*.step")):
        ours, report = whole(MESHTUMBLE, [str(step)], repeat)
        print(f"    {step.name}: meshtumble {ours:.2f} s whole process (exit {report.get('code')}; no trimesh reader)")
    print(f"corpus: the worst ratio trimesh/meshtumble is {worst[0]:.2f}× ({worst[1]}): {verdict(worst[0] >= 1)}")


ROWS = {
    "pole": row_pole,
    "kuka": lambda data, repeat: row_file(data, "kuka_base_link.stl", repeat),
    "3mf": lambda data, repeat: row_file(data, "multipletextures.3mf", repeat),
    "cube": row_cube,
    "batch": row_batch,
    "damper": lambda data, repeat: row_damper(data, repeat, BASE),
    "corpus": row_corpus,
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--rows", default=",".join(ROWS))
    parser.add_argument("--data", type=Path, default=Path(os.environ.get("MESHTUMBLE_BENCH_DATA", ".")))
    parser.add_argument("--base", type=Path, help="the src/ folder of another commit, to compare with (damper row)")
    args = parser.parse_args()
    global BASE
    BASE = args.base
    print(f"{os.cpu_count()} CPUs, {load()}, best of {args.repeat}")
    for name in args.rows.split(","):
        ROWS[name](args.data, args.repeat)


if __name__ == "__main__":
    main()
