"""End-to-end analysis of a ~2-million-triangle binary STL: meshtumble against trimesh.

    python benchmarks/bench_analyze.py [--segments 2000] [--repeat 3]

Writes a finely tessellated sphere (manifold3d) as binary STL into a temporary directory, then
times, each in a fresh subprocess (so peak memory is the process's own ru_maxrss):

* floor      — ``numpy.fromfile`` of the raw records;
* meshtumble — ``load_part`` (read, weld, all checks) + ``massprops.analyze`` (mass properties),
  the path of ``meshtumble analyze``;
* trimesh    — ``trimesh.load_mesh`` + ``is_watertight`` + ``mass_properties``.

Times exclude interpreter start-up and imports; the best of ``--repeat`` runs is reported.
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import tempfile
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
assert part.closed and part.bodies == 1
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


def write_sphere(path: Path, segments: int) -> int:
    """A closed sphere of radius 50 mm with ~segments²/2 triangles, binary STL in mm."""
    import manifold3d
    import numpy as np

    result = manifold3d.Manifold.sphere(50.0, segments).to_mesh()
    vertices = np.asarray(result.vert_properties, dtype=np.float32)[:, :3]
    faces = np.asarray(result.tri_verts, dtype=np.int64)
    records = np.zeros(len(faces), dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")])
    records["v"] = vertices[faces]
    with open(path, "wb") as stream:
        stream.write(b"meshtumble benchmark sphere".ljust(80, b" "))
        stream.write(np.uint32(len(faces)).tobytes())
        records.tofile(stream)
    return len(faces)


def run(worker: str, path: Path, repeat: int) -> dict:
    """Best time and largest peak over ``repeat`` fresh subprocesses."""
    code = PRELUDE + WORKERS[worker] + EPILOGUE
    runs = []
    for _ in range(repeat):
        out = subprocess.run(
            [sys.executable, "-c", code, str(path), str(DENSITY)],
            check=True, capture_output=True, text=True,
        )
        runs.append(json.loads(out.stdout.strip().splitlines()[-1]))
    best = min(runs, key=lambda r: r["seconds"])
    best["peak_mb"] = max(r["peak_mb"] for r in runs)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--segments", type=int, default=2000, help="sphere segments (2000 → 2M triangles)")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--write", type=Path, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.write:
        print(write_sphere(args.write, args.segments))
        return
    with tempfile.TemporaryDirectory() as directory:
        path = Path(directory) / "sphere.stl"
        # in a child process: ru_maxrss survives fork + exec, so the parent must stay small
        triangles = int(subprocess.run(
            [sys.executable, __file__, "--write", str(path), "--segments", str(args.segments)],
            check=True, capture_output=True, text=True,
        ).stdout)
        print(f"{path.name}: {triangles:,} triangles, {path.stat().st_size / 1e6:.1f} MB, "
              f"best of {args.repeat}, each in a fresh process")
        results = {name: run(name, path, args.repeat) for name in WORKERS}
    for name, r in results.items():
        volume = "" if math.isnan(r["volume"]) else f"   volume {r['volume']:.9g} m³"
        print(f"  {name:10s} {r['seconds']:7.3f} s   peak RSS {r['peak_mb']:7.0f} MB "
              f"(at start {r['baseline_mb']:.0f} MB){volume}")
    ratio = results["trimesh"]["seconds"] / results["meshtumble"]["seconds"]
    memory = results["meshtumble"]["peak_mb"] / results["trimesh"]["peak_mb"]
    floor = results["meshtumble"]["seconds"] / results["floor"]["seconds"]
    print(f"  meshtumble is {ratio:.1f}× faster than trimesh (goal ≥ 8×), uses {memory:.2f}× its "
          f"peak memory, and takes {floor:.1f}× the raw read")


if __name__ == "__main__":
    main()
