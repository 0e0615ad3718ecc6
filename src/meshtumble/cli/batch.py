"""``meshtumble batch``: mass properties of many files into one table, on a Dask cluster."""

from __future__ import annotations

import argparse
import sys

HELP = "mass properties of many files (folders, globs) into one .parquet/.csv table, on a Dask cluster"


def add_args(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "paths",
        nargs="+",
        metavar="PATH",
        help="mesh, CAD, assembly or robot description files (one row per link), folders (searched recursively) "
        "or globs ('parts/**/*.stl')",
    )
    parser.add_argument("--material", default=None, help="material name (`meshtumble materials` lists them)")
    parser.add_argument(
        "--density", default=None, help="density with units, e.g. '4.51 g/cm^3', '4510 kg/m^3', '0.163 lb/in^3'"
    )
    parser.add_argument("--units", default=None, help="length unit of files that declare none (default mm)")
    parser.add_argument("--weld-tol", type=float, default=None, metavar="FRACTION", help="as analyze --weld-tol")
    parser.add_argument(
        "--out",
        required=True,
        help="results table, .parquet or .csv; an existing one is resumed (files already there are skipped)",
    )
    parser.add_argument("--workers", type=int, default=None, help="processes of the local Dask cluster (default: CPUs)")
    parser.add_argument(
        "--scheduler", default=None, metavar="tcp://HOST:PORT", help="run on this existing Dask cluster instead"
    )
    from .robots import add_robot_args

    add_robot_args(parser)


def _format_eta(seconds: float) -> str:
    seconds = max(0, round(seconds))
    hours, rest = divmod(seconds, 3600)
    minutes, secs = divmod(rest, 60)
    return f"{hours}:{minutes:02d}:{secs:02d}" if hours else f"{minutes}:{secs:02d}"


def progress_line(done: int, total: int, elapsed: float, width: int = 24) -> str:
    """``[#####-----]  12/100 files  3.4 files/s  ETA 0:26`` (rate and ETA from the files done)."""
    filled = width * done // total if total else width
    rate = done / elapsed if elapsed > 0 else 0.0
    eta = _format_eta((total - done) / rate) if rate > 0 else "?"
    return f"[{'#' * filled}{'-' * (width - filled)}] {done}/{total} files  {rate:.1f} files/s  ETA {eta}"


def run(args: argparse.Namespace) -> int:
    from ..batch.cluster import check_scheduler, check_workers
    from ..batch.run import BatchOptions, run_batch
    from ..units import LENGTH_M

    if args.units is not None and args.units not in LENGTH_M:
        from ..errors import MeshtumbleError

        raise MeshtumbleError(f"--units {args.units!r}: unknown unit (choose from {', '.join(LENGTH_M)})")
    if args.weld_tol is not None and not 0.0 <= args.weld_tol < 1.0:
        from ..errors import MeshtumbleError

        raise MeshtumbleError(f"--weld-tol {args.weld_tol:g}: must be a fraction in [0, 1)")
    workers = None if args.scheduler else check_workers(args.workers)
    options = BatchOptions(
        args.material,
        args.density,
        args.units,
        args.weld_tol,
        args.geometry,
        tuple(args.package_path) if args.package_path else None,
    )
    tty = sys.stderr.isatty()

    def progress(done: int, total: int, elapsed: float) -> None:
        print("\r" + progress_line(done, total, elapsed), end="", file=sys.stderr, flush=True)

    try:
        summary = run_batch(
            args.paths,
            options,
            args.out,
            workers=workers,
            scheduler=check_scheduler(args.scheduler),
            progress=progress if tty else None,
        )
    finally:
        if tty:
            print("\r\033[K", end="", file=sys.stderr, flush=True)
    print(summary.line())
    return 0
