"""Reading STL files: meshtumble.readers against trimesh, ASCII and binary.

    python benchmarks/bench_readers.py [--ascii-segments 632] [--binary-segments 2000] [--repeat 3]

Writes into a temporary directory a finely tessellated sphere (manifold3d, radius 50 mm) as

* ASCII STL, ~200k triangles, coordinates written ``%.9e`` (as many CAD exporters do);
* binary STL, ~2M triangles;
* OBJ (``v`` and ``f a//a b//b c//c`` lines), ~200k triangles;

then times, each in a fresh subprocess (times exclude interpreter start-up and imports; the best
of ``--repeat`` runs is reported):

* meshtumble — ``meshtumble.readers.read_mesh`` (ASCII: float64, every digit kept);
* today      — the binary reader ``geometry.py`` had before the registry (mmap, corners copied
  out; inlined here since it left geometry.py): the speed to keep;
* trimesh    — ``trimesh.load_mesh(path, process=False)`` (the same triangles, no merging).

Goals: ASCII much faster than trimesh; binary as fast as today's reader.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

WORKERS = {
    "meshtumble": """
from meshtumble.readers import read_mesh
t0 = time.perf_counter()
mesh = read_mesh(PATH)
elapsed = time.perf_counter() - t0
triangles = mesh.triangles
""",
    # the binary reader geometry.py had before the registry (commit 7b17726), inlined: it has
    # left geometry.py; it is the speed to keep
    "today": """
import mmap
RECORD = np.dtype([("normal", "<f4", (3,)), ("corners", "<f4", (3, 3)), ("attribute", "<u2")])
t0 = time.perf_counter()
with open(PATH, "rb") as stream:
    count = int(np.frombuffer(stream.read(84), dtype="<u4", count=1, offset=80)[0])
    mapping = mmap.mmap(stream.fileno(), 0, access=mmap.ACCESS_READ)
    records = np.frombuffer(mapping, dtype=RECORD, count=count, offset=84)
    triangles = np.add(records["corners"], np.float32(0.0))
    del records
    mapping.close()
elapsed = time.perf_counter() - t0
""",
    "trimesh": """
import trimesh
t0 = time.perf_counter()
mesh = trimesh.load_mesh(PATH, process=False)
elapsed = time.perf_counter() - t0
triangles = mesh.triangles
""",
}

PRELUDE = """
import json, sys, time
import numpy as np
PATH = sys.argv[1]
"""

EPILOGUE = """
t = np.asarray(triangles, dtype=np.float64)
volume = float(np.einsum("ij,ij->i", t[:, 0], np.cross(t[:, 1], t[:, 2])).sum() / 6.0)
print(json.dumps({"seconds": elapsed, "triangles": len(t), "volume": volume,
                  "dtype": str(np.asarray(triangles).dtype)}))
"""


def write_sphere(path: Path, segments: int, kind: str) -> int:
    """A closed sphere of radius 50 mm, ~segments²/2 triangles, as ASCII STL, binary STL or OBJ."""
    import manifold3d
    import numpy as np

    result = manifold3d.Manifold.sphere(50.0, segments).to_mesh()
    vertices = np.asarray(result.vert_properties, dtype=np.float64)[:, :3]
    faces = np.asarray(result.tri_verts, dtype=np.int64)
    corners = vertices[faces]
    if kind == "obj":
        with open(path, "w") as stream:
            stream.write("o sphere\n")
            stream.writelines(f"v {x:.9g} {y:.9g} {z:.9g}\n" for x, y, z in vertices.tolist())
            stream.writelines(f"f {a}//{a} {b}//{b} {c}//{c}\n" for a, b, c in (faces + 1).tolist())
    elif kind == "ascii":
        normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
        normals /= np.linalg.norm(normals, axis=1, keepdims=True)
        block = (
            "  facet normal {:.6e} {:.6e} {:.6e}\n    outer loop\n"
            + "      vertex {:.9e} {:.9e} {:.9e}\n" * 3
            + "    endloop\n  endfacet\n"
        )
        rows = np.concatenate([normals, corners.reshape(-1, 9)], axis=1).tolist()
        with open(path, "w") as stream:
            stream.write("solid sphere\n")
            stream.writelines(block.format(*row) for row in rows)
            stream.write("endsolid sphere\n")
    else:
        from bench_analyze import write_binary_stl  # benchmarks/ is on sys.path when run as a script

        write_binary_stl(path, corners, header=b"solid meshtumble benchmark sphere")  # binary, yet 'solid'
    return len(faces)


def run(worker: str, path: Path, repeat: int) -> dict | None:
    """Best of ``repeat`` fresh subprocesses, or ``None`` if the worker cannot run here."""
    code = PRELUDE + WORKERS[worker] + EPILOGUE
    runs = []
    for _ in range(repeat):
        out = subprocess.run([sys.executable, "-c", code, str(path)], capture_output=True, text=True)
        if out.returncode != 0:
            reason = (out.stderr.strip().splitlines() or ["failed"])[-1]
            print(f"  {worker}: could not run ({reason})")
            return None
        runs.append(json.loads(out.stdout.strip().splitlines()[-1]))
    return min(runs, key=lambda r: r["seconds"])


def report(label: str, path: Path, triangles: int, results: dict, goal: str) -> None:
    print(f"{label}: {triangles:,} triangles, {path.stat().st_size / 1e6:.1f} MB")
    for name, r in results.items():
        if r is not None:
            print(f"  {name:10s} {r['seconds']:7.3f} s   {r['dtype']:8s} volume {r['volume'] * 1e-9:.9g} m³")
    mine, theirs = results["meshtumble"], results["trimesh"]
    line = f"  meshtumble is {theirs['seconds'] / mine['seconds']:.1f}× faster than trimesh"
    if results.get("today") is not None:
        line += f", {results['today']['seconds'] / mine['seconds']:.2f}× today's reader"
    print(line + f" ({goal})")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ascii-segments", type=int, default=632, help="632 → ~200k triangles")
    parser.add_argument("--binary-segments", type=int, default=2000, help="2000 → ~2M triangles")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--write", nargs=3, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.write:
        target, segments, kind = args.write
        print(write_sphere(Path(target), int(segments), kind))
        return
    print(f"best of {args.repeat}, each in a fresh process")
    with tempfile.TemporaryDirectory() as directory:
        for kind, segments, workers, goal in (
            ("ascii", args.ascii_segments, ("meshtumble", "trimesh"), "goal: much faster"),
            ("binary", args.binary_segments, ("meshtumble", "today", "trimesh"), "goal: as fast as today's"),
            (
                "obj",
                args.ascii_segments,
                ("meshtumble", "trimesh"),
                "positive indices: trimesh gets relative ones wrong",
            ),
        ):
            path = Path(directory) / f"sphere_{kind}.{'obj' if kind == 'obj' else 'stl'}"
            triangles = int(
                subprocess.run(
                    [sys.executable, __file__, "--write", str(path), str(segments), kind],
                    check=True,
                    capture_output=True,
                    text=True,
                ).stdout
            )
            results = {name: run(name, path, args.repeat) for name in workers}
            report("OBJ" if kind == "obj" else f"{kind} STL", path, triangles, results, goal)
            path.unlink()


if __name__ == "__main__":
    main()
