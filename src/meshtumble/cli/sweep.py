"""``meshtumble sweep``: which spins flip, and how fast: N initial directions (× samples), on Dask."""

from __future__ import annotations

import argparse
import json
import sys

from .common import add_part_args, add_symmetry_arg

HELP = "stability over N spin directions (Fibonacci sphere), optionally over density/moment spreads, on Dask"

#: most cases (directions × samples) of one sweep: its table is ~40 bytes a case
MAX_CASES = 50_000_000
#: largest --seed (numpy's generators take any non-negative integer; 2⁶⁴ − 1 keeps it one word)
MAX_SEED = 2**64 - 1


def check_countable(moments, spin: float, duration: float) -> None:
    """Refuse a sweep whose flips could overflow their int64 count, before any work: a start flips
    at most ``λ·duration/π + 1`` times, with ``λ ≤ |ω| I_max/√(I_min I_mid)`` (moments (S, 3), ascending)."""
    import numpy as np

    from ..errors import MeshtumbleError
    from ..options import fmt
    from ..sweep.cases import MAX_FLIPS

    moments = np.asarray(moments, dtype=float)
    rate = float(np.max(moments[:, 2] / np.sqrt(moments[:, 0] * moments[:, 1])))
    bound = spin * rate * duration / np.pi + 1
    if not bound <= MAX_FLIPS:
        raise MeshtumbleError(
            f"--spin {fmt(spin)} × --duration {fmt(duration)}: up to {fmt(bound)} flips per start, more than the "
            f"{fmt(float(MAX_FLIPS))} a count holds; give a shorter --duration or a lower --spin"
        )


def add_args(parser: argparse.ArgumentParser) -> None:
    add_part_args(parser)
    add_symmetry_arg(parser)
    parser.add_argument("--directions", type=int, default=10_000, help="initial directions of ω (default 10000)")
    parser.add_argument("--spin", type=float, default=4.0, help="|ω(0)|, rad/s (default 4)")
    parser.add_argument(
        "--duration", type=float, default=20.0, help="time over which flips are counted, s (default 20)"
    )
    parser.add_argument(
        "--density-spread",
        default=None,
        metavar="SPREAD",
        help="relative standard deviation of each part's density, e.g. 2%% (only an assembly's moment ratios change)",
    )
    parser.add_argument(
        "--moments-spread",
        default=None,
        metavar="SPREAD",
        help="relative standard deviation of each principal moment, e.g. 1%%",
    )
    parser.add_argument(
        "--samples",
        type=int,
        default=None,
        help="samples of the part, the first the part itself (default 32 with a spread, else 1)",
    )
    parser.add_argument("--seed", type=int, default=0, help="seed of the samples (default 0)")
    parser.add_argument("--workers", type=int, default=None, help="processes of the local Dask cluster (default: CPUs)")
    parser.add_argument(
        "--scheduler", default=None, metavar="tcp://HOST:PORT", help="run on this existing Dask cluster instead"
    )
    parser.add_argument(
        "--out",
        default="outputs",
        metavar="DIR",
        help="the parent folder in which the sweep's run folder <part>_sweep_<time>/ is made (default outputs/)",
    )
    parser.add_argument("--no-record", action="store_true", help="do not write the Rerun recording polhodes.rrd")
    parser.add_argument(
        "--json", action="store_true", help="print the sweep's summary (summary.json and its run folder) as JSON"
    )


def _check(args: argparse.Namespace) -> tuple[float, float, int]:
    """The spreads and the sample count, checked before any work."""
    from ..errors import MeshtumbleError
    from ..options import MAX_DURATION, MAX_RATE, check_range
    from ..sweep.samples import parse_spread

    if args.directions < 1:
        raise MeshtumbleError(f"--directions {args.directions}: must be at least 1")
    check_range("--spin", args.spin, 0.0, MAX_RATE, " rad/s", open_low=True)
    check_range("--duration", args.duration, 0.0, MAX_DURATION, " s")
    density = parse_spread(args.density_spread, "--density-spread")
    moments = parse_spread(args.moments_spread, "--moments-spread")
    samples = args.samples if args.samples is not None else (32 if density or moments else 1)
    if samples < 1:
        raise MeshtumbleError(f"--samples {samples}: must be at least 1")
    if samples > 1 and not (density or moments):
        raise MeshtumbleError(f"--samples {samples}: give --density-spread or --moments-spread to draw samples")
    if not 0 <= args.seed <= MAX_SEED:
        raise MeshtumbleError(f"--seed {args.seed}: must be an integer from 0 to {MAX_SEED}")
    if samples * args.directions > MAX_CASES:
        raise MeshtumbleError(
            f"--directions {args.directions} × --samples {samples}: more than {MAX_CASES:g} cases in one sweep"
        )
    return density, moments, samples


def run(args: argparse.Namespace) -> int:
    from ..batch.cluster import check_scheduler, check_workers, dask_client
    from ..limits import check_symmetry_tol
    from ..outputs import RunFolder, run_folder_name
    from ..sweep.outputs import write_map, write_polhodes, write_summary, write_table
    from ..sweep.run import SweepSpec, run_sweep
    from ..sweep.samples import samples_of
    from .common import load_analysis

    density, moments, count = _check(args)
    symmetry_tol = check_symmetry_tol(args.symmetry_tol)
    workers = None if args.scheduler else check_workers(args.workers)
    scheduler = check_scheduler(args.scheduler)
    analysis = load_analysis(args)
    samples = samples_of(analysis, count, density, moments, args.seed)
    check_countable(samples.moments, float(args.spin), float(args.duration))
    spec = SweepSpec(args.directions, float(args.spin), float(args.duration), symmetry_tol)
    tty = sys.stderr.isatty()

    def progress(done: int, total: int, elapsed: float) -> None:
        rate = done / elapsed if elapsed > 0 else 0.0
        eta = (total - done) / rate if rate > 0 else float("nan")
        print(f"\rsweep: {done}/{total} chunks  ETA {eta:.0f} s ", end="", file=sys.stderr, flush=True)

    try:
        with dask_client(workers, scheduler) as client:
            result = run_sweep(samples.moments, samples.axes, spec, client=client, progress=progress if tty else None)
    finally:
        if tty:
            print("\r\033[K", end="", file=sys.stderr, flush=True)
    name = analysis.part.name
    extra = {
        "part": name,
        "file": analysis.part.source,
        "material": analysis.material.name,
        "density_kg_m3": analysis.material.density,
        "density_spread": density,
        "moments_spread": moments,
        "seed": args.seed,
        "symmetry_tolerance": symmetry_tol,
    }
    with RunFolder(args.out, run_folder_name(name, "sweep")) as folder:
        write_table(result, folder.tmp / "sweep.parquet")
        title = (
            f"{name} ({analysis.material.name}): {args.directions} directions at {spec.spin:g} rad/s, "
            f"flips over {spec.duration:g} s"
        )
        write_map(result, folder.tmp / "sweep.png", title)
        write_summary(result, extra, folder.tmp / "summary.json")
        if not args.no_record:
            write_polhodes(result, folder.tmp / "polhodes.rrd", folder.name)
    flipping = float((result.verdicts.flip_interval == result.verdicts.flip_interval).mean())  # not NaN
    if args.json:
        summary = json.loads((folder.path / "summary.json").read_text(encoding="utf-8"))
        print(json.dumps({**summary, "run_folder": str(folder.path.resolve())}, indent=2))
        return 0
    print(
        f"sweep: {result.verdicts.stable.size} cases ({args.directions} directions × {count} samples) in "
        f"{result.seconds:.1f} s ({result.verdicts.stable.size / max(result.seconds, 1e-9):.3g} cases/s); "
        f"{flipping:.1%} flip -> {folder.path}"
    )
    return 0
