"""An assembly of 100 parts against one merged mesh of the same triangles.

    python benchmarks/bench_assembly.py [--repeat 3] [--parts 100] [--no-files]

Each part is a 10 000-triangle UV sphere (r = 10 mm), placed on a 10 × 10 grid 30 mm apart and
turned by its own angles, each of its own density; the baseline is the one 1-million-triangle mesh
of all of them merged (one density), measured in the same run. Both are timed from the placed
vertices and faces (in metres) to the analysis, the best of ``--repeat``:

* assembly — ``geometry.checked_part`` of each part (the checks and surface integrals that
  ``load_part`` runs after reading a file) + ``massprops.analyze_assembly``;
* merged   — ``geometry.checked_part`` of the merged mesh + ``massprops.analyze``.

Then the same from files, as ``meshtumble analyze`` runs (unless ``--no-files``): 100 binary STL
files of the unplaced sphere (one file each) and an assembly TOML placing them (``translate``, ``rotate_deg``)
against one binary STL of the placed, merged triangles, each through
``massprops.analyze_part`` (read, weld, checks, integrals; for the TOML, the loaders and the
placement).

Goal (issue 10): the assembly within 1.2 × the merged mesh, in both.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np
import trimesh

from meshtumble.assembly import Assembly, Component
from meshtumble.core.inertia import rotation_from_deg
from meshtumble.geometry import checked_part, write_stl
from meshtumble.massprops import analyze, analyze_assembly, analyze_part
from meshtumble.materials import Material
from meshtumble.requests import PartSpec

GOAL = 1.2
SPACING = 0.030  # m between the parts' centres


def sphere() -> tuple[np.ndarray, np.ndarray]:
    """The 10 000-triangle UV sphere, r = 10 mm: vertices (m), faces."""
    mesh = trimesh.creation.uv_sphere(radius=0.010, count=[51, 50])
    return np.asarray(mesh.vertices), np.asarray(mesh.faces, dtype=np.int64)


def placements(parts: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """(angles deg, translation m) of each part: a square grid, random turns."""
    rng = np.random.default_rng(10)
    side = int(np.ceil(np.sqrt(parts)))
    return [(rng.uniform(-180.0, 180.0, 3), SPACING * np.array([k % side, k // side, 0.0])) for k in range(parts)]


def placed_spheres(parts: int) -> list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]:
    """(vertices m, faces, rotation, translation) of each part."""
    vertices, faces = sphere()
    out = []
    for angles, translation in placements(parts):
        rotation = rotation_from_deg(angles)
        out.append((vertices @ rotation.T + translation, faces, rotation, translation))
    return out


def merged(placed) -> tuple[np.ndarray, np.ndarray]:
    """All parts' vertices (m) and faces as one mesh."""
    offsets = np.cumsum([0] + [len(v) for v, _, _, _ in placed[:-1]])
    return np.concatenate([v for v, _, _, _ in placed]), np.concatenate(
        [f + o for (_, f, _, _), o in zip(placed, offsets)]
    )


def write_files(folder: Path, parts: int) -> tuple[Path, Path]:
    """The assembly TOML with its part files (one each: the loaders read a file once), and the
    merged STL of the placed spheres (mm)."""
    vertices, faces = sphere()
    one = checked_part(vertices, faces, name="sphere", source="sphere.stl", units="mm")
    lines = ['name = "bench"', "[units]", 'length = "mm"']
    for k, (angles, translation) in enumerate(placements(parts)):
        write_stl(folder / f"p{k}.stl", one)
        lines += ["[[part]]", f'name = "p{k}"', f'file = "p{k}.stl"', 'units = "mm"']
        lines += [f'density = "{2000.0 + 10.0 * k} kg/m^3"', f"translate = {(1000 * translation).tolist()}"]
        lines += [f"rotate_deg = {angles.tolist()}"]
    (folder / "bench.toml").write_text("\n".join(lines) + "\n")
    v, f = merged(placed_spheres(parts))
    write_stl(folder / "merged.stl", checked_part(v, f, name="merged", source="merged.stl", units="mm"))
    return folder / "bench.toml", folder / "merged.stl"


def time_files(toml: Path, stl: Path) -> tuple[float, float, float, float]:
    """Seconds and volume (m³) of ``analyze_part`` on the TOML, then on the merged STL."""
    material = Material("one", 2000.0, "bench_assembly.py")
    t0 = time.perf_counter()
    assembly = analyze_part(PartSpec(str(toml)), material)
    t1 = time.perf_counter()
    whole = analyze_part(PartSpec(str(stl), units="mm"), material)
    t2 = time.perf_counter()
    return t1 - t0, assembly.properties.volume, t2 - t1, whole.properties.volume


def time_assembly(placed) -> tuple[float, float]:
    t0 = time.perf_counter()
    components = []
    for k, (v, f, rotation, translation) in enumerate(placed):
        part = checked_part(v, f, name=f"p{k}", source=f"p{k}.stl", units="mm")
        material = Material(f"m{k}", 2000.0 + 10.0 * k, "bench_assembly.py")
        components.append(Component(f"p{k}", part, material, rotation, translation))
    analysis = analyze_assembly(Assembly("bench", "bench.toml", "mm", tuple(components)))
    return time.perf_counter() - t0, analysis.properties.volume


def time_merged(placed) -> tuple[float, float]:
    v, f = merged(placed)
    t0 = time.perf_counter()
    part = checked_part(v, f, name="merged", source="merged.stl", units="mm")
    analysis = analyze(part, Material("one", 2000.0, "bench_assembly.py"))
    return time.perf_counter() - t0, analysis.properties.volume


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--parts", type=int, default=100)
    parser.add_argument("--no-files", action="store_true", help="only the analysis from placed vertices")
    args = parser.parse_args()
    placed = placed_spheres(args.parts)
    triangles = sum(len(f) for _, f, _, _ in placed)
    whole, parts = [], []
    for _ in range(args.repeat):  # interleaved, so that a busy machine slows both alike
        seconds, merged_volume = time_merged(placed)
        whole.append(seconds)
        seconds, assembly_volume = time_assembly(placed)
        parts.append(seconds)
    assert abs(assembly_volume / merged_volume - 1.0) < 1e-12, (assembly_volume, merged_volume)
    best_merged, best_assembly = min(whole), min(parts)
    print(f"{args.parts} parts, {triangles} triangles in all (best of {args.repeat})")
    report(best_assembly, best_merged)
    if args.no_files:
        return
    with tempfile.TemporaryDirectory() as tmp:
        toml, stl = write_files(Path(tmp), args.parts)
        runs = [time_files(toml, stl) for _ in range(args.repeat)]
    assert abs(runs[0][1] / runs[0][3] - 1.0) < 1e-6, runs[0]  # float32 corners in the merged file
    print(f"from files: the TOML and its part files against the merged STL (best of {args.repeat})")
    report(min(r[0] for r in runs), min(r[2] for r in runs))


def report(assembly: float, whole: float) -> None:
    ratio = assembly / whole
    print(f"  merged mesh (baseline)   {whole:8.3f} s")
    print(f"  assembly                 {assembly:8.3f} s")
    print(f"  ratio assembly / merged  {ratio:8.3f}   (goal ≤ {GOAL}: {'met' if ratio <= GOAL else 'NOT met'})")


if __name__ == "__main__":
    main()
