"""What the exact crossing check costs ``analyze`` on a large body that does not cross itself.

    python benchmarks/bench_crossings.py [--triangles 1000000] [--repeat 3] [--shape uv|ico|fan|both|all]

A sphere (r = 50 mm) of about ``--triangles`` triangles is written as a binary STL — a UV sphere
(whose poles are fans of long thin triangles: the search's worst case) or an icosphere (near-equal
triangles, as a scan's) — or, with ``fan``, a cylinder (r = 5 mm, 20 mm long) of
min(triangles / 4, 2000) sides turned off the axes, whose caps are fans of nearly coplanar
triangles all of whose boxes overlap at the centre (as CAD exporters write caps) — then, in this
one process, alternately: ``load_part`` +
``massprops.analyze`` as ``meshtumble analyze`` runs them, and the same with the crossing search
replaced by one that finds nothing (the baseline: the analysis without the check). Prints the best
wall and CPU time of each, the check's own time (``find_crossings`` on the loaded part, and the
numpy path alone for comparison with ``--numpy``), the one-time cost of loading the compiled search
in a fresh process (numba's import and its cached machine code), and the ratio against the goal
(≤ 1.5: met / NOT met), with the load average (the machine is shared: ratios, not seconds).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np


def uv_sphere(triangles: int, radius: float = 50.0) -> np.ndarray:
    """A closed UV sphere soup (n, 3, 3) of about ``triangles`` triangles, float32."""
    rings = max(4, round(np.sqrt(triangles / 4)))  # 2 rings × 2 rings quads, two triangles each
    theta = np.linspace(0, np.pi, rings + 1)
    phi = np.linspace(0, 2 * np.pi, 2 * rings + 1)[:-1]
    grid = np.stack(
        [
            np.outer(np.sin(theta), np.cos(phi)),
            np.outer(np.sin(theta), np.sin(phi)),
            np.outer(np.cos(theta), 0 * phi + 1),
        ],
        axis=-1,
    )
    grid[0], grid[-1] = [0, 0, 1], [0, 0, -1]
    i, j = np.meshgrid(np.arange(rings), np.arange(2 * rings), indexing="ij")
    j1 = (j + 1) % (2 * rings)
    a, b, c, d = grid[i, j], grid[i + 1, j], grid[i + 1, j1], grid[i, j1]
    quads = np.stack([np.stack([a, b, c], axis=-2), np.stack([a, c, d], axis=-2)], axis=2).reshape(-1, 3, 3)
    area = np.linalg.norm(np.cross(quads[:, 1] - quads[:, 0], quads[:, 2] - quads[:, 0]), axis=1)
    return (radius * quads[area > 1e-12]).astype(np.float32)


def ico_sphere(triangles: int, radius: float = 50.0) -> np.ndarray:
    """An icosphere soup of at least ``triangles`` triangles (20·4^k), float32 (trimesh builds it)."""
    import trimesh

    level = int(np.ceil(np.log(max(triangles, 20) / 20) / np.log(4)))
    mesh = trimesh.creation.icosphere(subdivisions=level, radius=radius)
    return np.asarray(mesh.vertices)[np.asarray(mesh.faces)].astype(np.float32)


def fan_cylinder(triangles: int) -> np.ndarray:
    """A cylinder soup of min(triangles / 4, 2000) sides turned off the axes, float32 (trimesh)."""
    import trimesh

    mesh = trimesh.creation.cylinder(radius=5.0, height=20.0, sections=max(8, min(triangles // 4, 2000)))
    mesh.apply_transform(trimesh.transformations.rotation_matrix(0.7, [1.0, 2.0, 3.0]))
    return np.asarray(mesh.vertices)[np.asarray(mesh.faces)].astype(np.float32)


def write_stl(path: Path, soup: np.ndarray) -> None:
    records = np.zeros(len(soup), dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]))
    records["v"] = soup
    with open(path, "wb") as handle:
        handle.write(b"bench_crossings".ljust(80) + np.uint32(len(soup)).tobytes())
        records.tofile(handle)


def _first_call_cost() -> float:
    """Seconds a fresh process spends on its first compiled search (numba's import and loading the
    cached machine code), beyond a second call."""
    code = (
        "import time, numpy as np\n"
        "t = time.perf_counter()\n"
        "from meshtumble.core import crossing_kernels as k\n"
        "v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1.0]])\n"
        "f = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])\n"
        "k.search(v, f); first = time.perf_counter() - t\n"
        "t = time.perf_counter(); k.search(v, f); print(first - (time.perf_counter() - t))\n"
    )
    return min(
        float(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout)
        for _ in range(3)
    )


def bench(shape: str, triangles: int, repeat: int, numpy_too: bool) -> None:
    """One sphere: the lines described in the module docstring."""
    from meshtumble.core import crossings
    from meshtumble.geometry import checks, load_part
    from meshtumble.massprops import analyze
    from meshtumble.materials import Material

    material = Material("benchmark", 4510.0, "bench_crossings.py")
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "sphere.stl"
        soup = {"uv": uv_sphere, "ico": ico_sphere, "fan": fan_cylinder}[shape](triangles)
        write_stl(path, soup)
        checked = checks._crossings
        none = np.empty((0, 2), dtype=np.int64)

        def run(with_check: bool) -> tuple[float, float]:
            checks._crossings = checked if with_check else (lambda *a, **k: (none, none))
            try:
                start, cpu = time.perf_counter(), time.process_time()
                analyze(load_part(path), material)
                return time.perf_counter() - start, time.process_time() - cpu
            finally:
                checks._crossings = checked

        run(True)  # the compiled search loaded once, as any process's first large part does
        best = {True: (np.inf, np.inf), False: (np.inf, np.inf)}
        for _ in range(repeat):
            for with_check in (False, True):
                wall, cpu = run(with_check)
                best[with_check] = (min(best[with_check][0], wall), min(best[with_check][1], cpu))
        part = load_part(path)
        start = time.perf_counter()
        found = crossings.find_crossings(part.vertices, part.faces)
        alone = time.perf_counter() - start
        if numpy_too:
            limits = crossings.COMPILED_FROM, crossings.COMPILED_FAN_PAIRS
            crossings.COMPILED_FROM = crossings.COMPILED_FAN_PAIRS = 10**18
            start = time.perf_counter()
            crossings.find_crossings(part.vertices, part.faces)
            print(f"  find_crossings, numpy path   {time.perf_counter() - start:.3f} s")
            crossings.COMPILED_FROM, crossings.COMPILED_FAN_PAIRS = limits
    ratio, cpu_ratio = best[True][0] / best[False][0], best[True][1] / best[False][1]
    print(f"{shape}: {len(soup)} triangles, {found.candidates} candidate pairs, {len(found.crossing)} crossing")
    print(f"  analyze without the check (baseline)  {best[False][0]:.3f} s wall, {best[False][1]:.3f} s CPU")
    print(f"  analyze with the check                {best[True][0]:.3f} s wall, {best[True][1]:.3f} s CPU")
    print(f"  find_crossings alone                  {alone:.3f} s")
    verdict = "met" if ratio <= 1.5 else "NOT met"
    print(
        f"  ratio {ratio:.2f} wall, {cpu_ratio:.2f} CPU (goal ≤ 1.5): {verdict}; load average {os.getloadavg()[0]:.1f}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--triangles", type=int, default=1_000_000)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--shape", choices=["uv", "ico", "fan", "both", "all"], default="both")
    parser.add_argument("--numpy", action="store_true", help="also time the numpy path of the search")
    args = parser.parse_args()
    print(f"first compiled search in a fresh process: +{_first_call_cost():.3f} s (numba import, cached code)")
    shapes = {"both": ("uv", "ico"), "all": ("uv", "ico", "fan")}.get(args.shape, (args.shape,))
    for shape in shapes:
        bench(shape, args.triangles, args.repeat, args.numpy)


if __name__ == "__main__":
    main()
