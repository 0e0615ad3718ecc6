"""What the exact crossing check costs ``analyze`` on a large body that does not cross itself.

    python benchmarks/bench_crossings.py [--triangles 1000000] [--repeat 3] [--shape uv|ico]

A sphere (r = 50 mm) of about ``--triangles`` triangles is written as a binary STL — a UV sphere
(whose poles are fans of long thin triangles: the search's worst case) or an icosphere (near-equal
triangles, as a scan's) — then, in
this one process, alternately: ``load_part`` + ``massprops.analyze`` as ``meshtumble analyze``
runs them, and the same with the crossing search replaced by one that finds nothing (the
analysis without the check). Prints the best time of each, the check's own time
(``find_crossings`` on the loaded part) and the ratio; the goal is ≤ 1.5.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np


def uv_sphere(triangles: int, radius: float = 50.0) -> np.ndarray:
    """A closed UV sphere soup (n, 3, 3) of about ``triangles`` triangles, float32."""
    rings = max(4, int(np.sqrt(triangles / 2)))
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


def write_stl(path: Path, soup: np.ndarray) -> None:
    records = np.zeros(len(soup), dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]))
    records["v"] = soup
    with open(path, "wb") as handle:
        handle.write(b"bench_crossings".ljust(80) + np.uint32(len(soup)).tobytes())
        records.tofile(handle)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--triangles", type=int, default=1_000_000)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--shape", choices=["uv", "ico"], default="uv")
    args = parser.parse_args()

    from meshtumble.core.crossings import find_crossings
    from meshtumble.geometry import checks, load_part
    from meshtumble.massprops import analyze
    from meshtumble.materials import Material

    material = Material("benchmark", 4510.0, "bench_crossings.py")
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "sphere.stl"
        soup = uv_sphere(args.triangles) if args.shape == "uv" else ico_sphere(args.triangles)
        write_stl(path, soup)
        checked = checks._crossings

        def run(with_check: bool) -> float:
            none = np.empty((0, 2), dtype=np.int64)
            checks._crossings = checked if with_check else (lambda *a: (none, none))
            try:
                start = time.perf_counter()
                analyze(load_part(path), material)
                return time.perf_counter() - start
            finally:
                checks._crossings = checked

        best = {True: np.inf, False: np.inf}
        for _ in range(args.repeat):
            for with_check in (False, True):
                best[with_check] = min(best[with_check], run(with_check))
        part = load_part(path)
        start = time.perf_counter()
        found = find_crossings(part.vertices, part.faces)
        alone = time.perf_counter() - start
    print(f"{len(soup)} triangles, {found.candidates} candidate pairs, {len(found.crossing)} crossing")
    print(f"analyze without the check  {best[False]:.3f} s")
    print(f"analyze with the check     {best[True]:.3f} s")
    print(f"find_crossings alone       {alone:.3f} s")
    print(f"ratio {best[True] / best[False]:.2f} (goal ≤ 1.5)")


if __name__ == "__main__":
    main()
