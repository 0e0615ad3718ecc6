"""End-to-end analysis of mesh files: meshtumble against trimesh, each in a fresh process.

    python benchmarks/bench_analyze.py [--repeat 3] [--cases pole,bodies,ascii]

Three files, written into a temporary directory by a child process:

* ``pole``   — a 2-million-triangle UV sphere (r = 50 mm, binary STL) whose two poles are fans of
  points 1e-15 mm apart (the noise of a CAD exporter): meshtumble must weld them within its
  tolerance (goal: ≥ 8× faster than trimesh);
* ``bodies`` — 1000 bodies: 500 hollow balls, each an outer sphere and a cavity wound inwards
  (nesting by winding number; goal: no slower than trimesh, ratio ≥ 1);
* ``ascii``  — a 200k-triangle ASCII STL (float64 digits; the ratio is printed).

and ``floor`` (``numpy.fromfile`` of the raw records of the binary file). Each is timed in a fresh
subprocess (so peak memory is the process's own ru_maxrss), the best of ``--repeat``:

* meshtumble — ``load_part`` (read, weld, all checks) + ``massprops.analyze``, the path of
  ``meshtumble analyze``;
* trimesh    — ``trimesh.load_mesh`` + ``is_watertight`` + ``mass_properties``.

"in process" excludes interpreter start-up and imports; "whole process" is the wall time of the
subprocess from start to exit, imports included.
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path

DENSITY = 4510.0  # kg/m³, titanium

WORKERS = {
    "floor": """
import numpy as np
t0 = time.perf_counter()
records = np.fromfile(PATH, dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]), offset=84)
elapsed = time.perf_counter() - t0
volume = float("nan")
""",
    "meshtumble": """
from meshtumble.geometry import load_part
from meshtumble.massprops import analyze
from meshtumble.materials import Material
material = Material("benchmark", DENSITY, "bench_analyze.py")
t0 = time.perf_counter()
part = load_part(PATH, units="mm")
props = analyze(part, material).properties
elapsed = time.perf_counter() - t0
assert part.closed
volume = props.volume
""",
    "trimesh": """
import trimesh
t0 = time.perf_counter()
mesh = trimesh.load_mesh(PATH)
assert mesh.is_watertight
mesh.density = DENSITY
props = mesh.mass_properties
elapsed = time.perf_counter() - t0
volume = float(props["volume"]) * 1e-9  # the file is in mm
""",
}

PRELUDE = """
import json, resource, sys, time
PATH, DENSITY = sys.argv[1], float(sys.argv[2])
baseline = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
"""

EPILOGUE = """
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps({"seconds": elapsed, "peak_mb": peak / 1024, "baseline_mb": baseline / 1024,
                  "volume": volume}))
"""


def uv_sphere(n_lon: int, n_lat: int, radius: float, noise: float = 0.0, centre=(0.0, 0.0, 0.0)):
    """Triangles (n, 3, 3) of a UV sphere; each pole triangle has its own pole point, ``noise``
    apart from the next (a fan of nearly coincident points, as CAD exporters write them).
    2·n_lon·(n_lat − 1) triangles, counter-clockwise seen from outside."""
    import numpy as np

    theta = np.linspace(0.0, np.pi, n_lat + 1)[1:-1]
    phi = np.linspace(0.0, 2 * np.pi, n_lon, endpoint=False)
    ring = radius * np.stack(
        [
            np.sin(theta)[:, None] * np.cos(phi),
            np.sin(theta)[:, None] * np.sin(phi),
            np.broadcast_to(np.cos(theta)[:, None], (len(theta), n_lon)),
        ],
        axis=-1,
    )
    ring += np.asarray(centre)
    after = np.roll(np.arange(n_lon), -1)
    upper, lower = ring[:-1], ring[1:]
    quads = [
        np.stack([upper, lower, lower[:, after]], axis=2),
        np.stack([upper, lower[:, after], upper[:, after]], axis=2),
    ]
    fan = noise * np.stack([np.cos(phi), np.sin(phi), np.zeros(n_lon)], axis=1)
    north = fan + np.asarray(centre) + [0.0, 0.0, radius]
    south = fan + np.asarray(centre) - [0.0, 0.0, radius]
    caps = [np.stack([north, ring[0], ring[0, after]], axis=1), np.stack([south, ring[-1, after], ring[-1]], axis=1)]
    return np.concatenate([caps[0], *(q.reshape(-1, 3, 3) for q in quads), caps[1]])


def write_binary_stl(path: Path, triangles, header: bytes = b"meshtumble benchmark") -> int:
    """Write ``triangles`` (n, 3, 3) as a binary STL (float32, zero normals) with meshtumble's own
    writer (:func:`meshtumble.readers.stl.write_binary_stl`); return n."""
    from meshtumble.readers.stl import write_binary_stl as write

    with open(path, "wb") as stream:
        write(stream, triangles, header=header)
    return len(triangles)


def write_case(case: str, path: Path) -> int:
    """Write the file of ``case``; return its triangle count."""
    import numpy as np

    if case == "pole":
        return write_binary_stl(path, uv_sphere(2000, 500, 50.0, noise=1e-15))
    if case == "bodies":
        balls = []
        for k in range(500):
            centre = 30.0 * np.array([k % 10, (k // 10) % 10, k // 100], dtype=float)
            balls.append(uv_sphere(12, 6, 10.0, centre=centre))
            balls.append(uv_sphere(12, 6, 6.0, centre=centre)[:, ::-1])  # the cavity, wound inwards
        return write_binary_stl(path, np.concatenate(balls))
    if case == "ascii":
        triangles = uv_sphere(400, 251, 50.0)
        normals = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
        normals /= np.linalg.norm(normals, axis=1, keepdims=True)
        with open(path, "w") as stream:
            stream.write("solid benchmark\n")
            for n, t in zip(normals, triangles):
                stream.write(f"facet normal {n[0]:.9e} {n[1]:.9e} {n[2]:.9e}\n outer loop\n")
                for v in t:
                    stream.write(f"  vertex {v[0]:.15e} {v[1]:.15e} {v[2]:.15e}\n")
                stream.write(" endloop\nendfacet\n")
            stream.write("endsolid benchmark\n")
        return len(triangles)
    raise ValueError(case)


GOALS = {"pole": 8.0, "bodies": 1.0, "ascii": None}


def run(worker: str, path: Path, repeat: int) -> dict:
    """Best time and largest peak over ``repeat`` fresh subprocesses (in process and whole)."""
    code = PRELUDE + WORKERS[worker] + EPILOGUE
    runs = []
    for _ in range(repeat):
        start = time.perf_counter()
        out = subprocess.run(
            [sys.executable, "-c", code, str(path), str(DENSITY)],
            check=True,
            capture_output=True,
            text=True,
        )
        whole = time.perf_counter() - start
        runs.append(json.loads(out.stdout.strip().splitlines()[-1]) | {"whole": whole})
    best = min(runs, key=lambda r: r["seconds"])
    best["whole"] = min(r["whole"] for r in runs)
    best["peak_mb"] = max(r["peak_mb"] for r in runs)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--cases", default="pole,bodies,ascii")
    parser.add_argument("--write", nargs=2, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.write:
        print(write_case(args.write[0], Path(args.write[1])))
        return
    for case in args.cases.split(","):
        with tempfile.TemporaryDirectory() as directory:
            path = Path(directory) / f"{case}.stl"
            # in a child process: ru_maxrss survives fork + exec, so the parent must stay small
            triangles = int(
                subprocess.run(
                    [sys.executable, __file__, "--write", case, str(path)],
                    check=True,
                    capture_output=True,
                    text=True,
                ).stdout
            )
            print(
                f"{case}: {path.name}, {triangles:,} triangles, {path.stat().st_size / 1e6:.1f} MB, "
                f"best of {args.repeat}, each in a fresh process"
            )
            workers = ["floor", "meshtumble", "trimesh"] if case == "pole" else ["meshtumble", "trimesh"]
            results = {name: run(name, path, args.repeat) for name in workers}
        for name, r in results.items():
            volume = "" if math.isnan(r["volume"]) else f"   volume {r['volume']:.9g} m³"
            print(
                f"  {name:10s} {r['seconds']:7.3f} s in process, {r['whole']:7.3f} s whole   "
                f"peak RSS {r['peak_mb']:6.0f} MB{volume}"
            )
        ours, theirs = results["meshtumble"], results["trimesh"]
        ratio, whole = theirs["seconds"] / ours["seconds"], theirs["whole"] / ours["whole"]
        goal = GOALS[case]
        verdict = "" if goal is None else f" (goal ≥ {goal:g}×: {'met' if min(ratio, whole) >= goal else 'NOT met'})"
        memory = ours["peak_mb"] / theirs["peak_mb"]
        line = (
            f"  meshtumble is {ratio:.1f}× faster than trimesh in process, {whole:.1f}× as whole "
            f"processes{verdict}; {memory:.2f}× its peak memory"
        )
        if "floor" in results:
            line += f"; {ours['seconds'] / results['floor']['seconds']:.1f}× the raw read"
        print(line)


if __name__ == "__main__":
    main()
