"""An assembly of 100 parts against one merged mesh of the same triangles.

    python benchmarks/bench_assembly.py [--repeat 3] [--parts 100]

Each part is a 10 000-triangle UV sphere (r = 10 mm), placed on a 10 × 10 grid 30 mm apart and
turned by its own angles, each of its own density; the baseline is the one 1-million-triangle mesh
of all of them merged (one density), measured in the same run. Both are timed from the placed
vertices and faces (in metres) to the analysis, the best of ``--repeat``:

* assembly — ``geometry.checked_part`` of each part (the checks and surface integrals that
  ``load_part`` runs after reading a file) + ``massprops.analyze_assembly``;
* merged   — ``geometry.checked_part`` of the merged mesh + ``massprops.analyze``.

Goal (issue 10): the assembly within 1.2 × the merged mesh. The assembly is built from
``meshtumble.assembly.model`` directly (the loaders' file reading is not timed: it is the same
bytes either way).
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import trimesh

from meshtumble.assembly import Assembly, Component
from meshtumble.core.inertia import rotation_from_deg
from meshtumble.geometry import checked_part
from meshtumble.massprops import analyze, analyze_assembly
from meshtumble.materials import Material

GOAL = 1.2
SPACING = 0.030  # m between the parts' centres


def placed_spheres(parts: int) -> list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]:
    """(vertices m, faces, rotation, translation) of each part."""
    sphere = trimesh.creation.uv_sphere(radius=0.010, count=[51, 50])
    vertices, faces = np.asarray(sphere.vertices), np.asarray(sphere.faces, dtype=np.int64)
    rng = np.random.default_rng(10)
    out = []
    side = int(np.ceil(np.sqrt(parts)))
    for k in range(parts):
        rotation = rotation_from_deg(rng.uniform(-180.0, 180.0, 3))
        translation = SPACING * np.array([k % side, k // side, 0.0])
        out.append((vertices @ rotation.T + translation, faces, rotation, translation))
    return out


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
    vertices, faces, offset = [], [], 0
    for v, f, _, _ in placed:
        vertices.append(v)
        faces.append(f + offset)
        offset += len(v)
    v, f = np.concatenate(vertices), np.concatenate(faces)
    t0 = time.perf_counter()
    part = checked_part(v, f, name="merged", source="merged.stl", units="mm")
    analysis = analyze(part, Material("one", 2000.0, "bench_assembly.py"))
    return time.perf_counter() - t0, analysis.properties.volume


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--parts", type=int, default=100)
    args = parser.parse_args()
    placed = placed_spheres(args.parts)
    triangles = sum(len(f) for _, f, _, _ in placed)
    merged, assembly = [], []
    for _ in range(args.repeat):  # interleaved, so that a busy machine slows both alike
        seconds, merged_volume = time_merged(placed)
        merged.append(seconds)
        seconds, assembly_volume = time_assembly(placed)
        assembly.append(seconds)
    assert abs(assembly_volume / merged_volume - 1.0) < 1e-12, (assembly_volume, merged_volume)
    best_merged, best_assembly = min(merged), min(assembly)
    ratio = best_assembly / best_merged
    print(f"{args.parts} parts, {triangles} triangles in all (best of {args.repeat})")
    print(f"  merged mesh (baseline)   {best_merged:8.3f} s")
    print(f"  assembly                 {best_assembly:8.3f} s")
    print(f"  ratio assembly / merged  {ratio:8.3f}   (goal ≤ {GOAL}: {'met' if ratio <= GOAL else 'NOT met'})")


if __name__ == "__main__":
    main()
