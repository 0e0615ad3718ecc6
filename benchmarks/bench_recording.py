"""Benchmark :func:`meshtumble.recording.write_recording` at 20k and 200k samples.

Run: ``.venv/bin/python benchmarks/bench_recording.py [--samples 20000 200000] [--repeat 3]``.

The baseline, measured in the same run, is saving the same arrays as CSV with numpy, to put
the recording's cost on a familiar scale; ``benchmarks/bench_cli.py`` measures the real
``simulate`` with and without the recording (``--no-record``). Goals: 200k samples in < 1 s
and < 15 MB.

The synthetic run has the entropy of a real one: omega from the torque-free Euler solution
(Jacobi elliptic functions) near the intermediate axis, a smoothly varying attitude, and
energy / |L| drifting by a random walk of relative size ~1e-10 (a good integrator).
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np

from meshtumble.recording import write_recording


def box_mesh(size_m=(0.1, 0.05, 0.02), subdivisions: int = 40):
    """A box with ``12 * subdivisions**2`` triangles (about 19k for 40), centred at the origin."""
    grid = np.linspace(-0.5, 0.5, subdivisions + 1)
    u, v = np.meshgrid(grid, grid, indexing="ij")
    vertices, faces = [], []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            points = np.zeros((subdivisions + 1, subdivisions + 1, 3))
            others = [a for a in range(3) if a != axis]
            points[..., axis] = 0.5 * sign
            points[..., others[0]] = u
            points[..., others[1]] = v * sign  # keeps the winding outward on both sides
            base = sum(len(x) for x in vertices)
            index = base + np.arange((subdivisions + 1) ** 2).reshape(subdivisions + 1, -1)
            a, b = index[:-1, :-1].ravel(), index[1:, :-1].ravel()
            c, d = index[1:, 1:].ravel(), index[:-1, 1:].ravel()
            faces.append(np.column_stack([a, b, c]))
            faces.append(np.column_stack([a, c, d]))
            vertices.append(points.reshape(-1, 3))
    return np.vstack(vertices) * np.asarray(size_m), np.vstack(faces)


def synthetic_run(n: int, dt_s: float = 1e-3, seed: int = 0) -> dict:
    """Keyword arguments for ``write_recording`` describing ``n`` samples of a tumbling box."""
    from scipy.special import ellipj

    rng = np.random.default_rng(seed)
    t = np.arange(n) * dt_s
    moments = np.array([1.0e-4, 2.5e-4, 3.2e-4])
    # Euler's solution for a spin started close to the intermediate axis (Landau & Lifshitz).
    sn, cn, dn, _ = ellipj(6.0 * t, 0.98)
    omega = np.column_stack([0.4 * cn, 8.0 * sn, 0.5 * dn])
    energy0 = 0.5 * float(moments @ omega[0] ** 2)
    momentum0 = float(np.linalg.norm(moments * omega[0]))
    drift = 1e-10 * np.cumsum(rng.standard_normal((n, 2)), axis=0)
    axis = np.column_stack([np.cos(0.7 * t), np.sin(0.7 * t), 0.3 + 0.2 * np.sin(0.1 * t)])
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    angle = 8.0 * t
    q_part = np.column_stack([np.cos(angle / 2), axis * np.sin(angle / 2)[:, None]])
    vertices, faces = box_mesh()
    return dict(
        vertices=vertices,
        faces=faces,
        t=t,
        q_part=q_part,
        omega_part=omega,
        energy=energy0 * (1 + drift[:, 0]),
        angular_momentum_norm=momentum0 * (1 + drift[:, 1]),
        rel_energy_error=drift[:, 0],
        rel_momentum_error=drift[:, 1],
        angular_momentum_inertial=np.array([0.0, 0.0, momentum0]) * (1 + drift[:, 1:2]),
        principal_axes=np.eye(3),
        principal_moments=moments,
    )


def save_csv(path: Path, run: dict) -> None:
    """The baseline: every per-sample array of ``run`` in one CSV file."""
    columns = [
        run["t"][:, None],
        run["q_part"],
        run["omega_part"],
        run["energy"][:, None],
        run["angular_momentum_norm"][:, None],
        run["rel_energy_error"][:, None],
        run["rel_momentum_error"][:, None],
        run["angular_momentum_inertial"],
    ]
    np.savetxt(path, np.hstack(columns), delimiter=",", fmt="%.17g")


def best_of(repeat: int, action) -> float:
    """Smallest wall time of ``repeat`` calls of ``action(i)`` (s); the machine is noisy."""
    times = []
    for i in range(repeat):
        start = time.perf_counter()
        action(i)
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, nargs="+", default=[20_000, 200_000])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()

    print(f"{'samples':>8} {'rrd (s)':>8} {'csv (s)':>8} {'rrd/csv':>8} {'rrd MB':>8} {'csv MB':>8}")
    with tempfile.TemporaryDirectory() as folder:
        for n in args.samples:
            run = synthetic_run(n)
            rrd = lambda i, n=n, run=run: write_recording(  # noqa: E731
                Path(folder) / f"r{n}_{i}.rrd", recording_id=f"bench-{n}-{i}", **run
            )
            csv = lambda i, n=n, run=run: save_csv(Path(folder) / f"r{n}_{i}.csv", run)  # noqa: E731
            t_rrd = best_of(args.repeat, rrd)
            t_csv = best_of(args.repeat, csv)
            mb_rrd = (Path(folder) / f"r{n}_0.rrd").stat().st_size / 1e6
            mb_csv = (Path(folder) / f"r{n}_0.csv").stat().st_size / 1e6
            print(f"{n:>8} {t_rrd:>8.3f} {t_csv:>8.3f} {t_rrd / t_csv:>8.2f} {mb_rrd:>8.2f} {mb_csv:>8.2f}")
    print(f"mesh: {len(run['faces'])} triangles; times are the best of {args.repeat} runs")


if __name__ == "__main__":
    main()
