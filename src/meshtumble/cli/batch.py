"""``meshtumble batch``: mass properties of many files into one table, on a Dask cluster."""

from __future__ import annotations

import argparse
import json
import sys

from .common import add_part_options

HELP = "mass properties of many files (folders, globs) into one .parquet/.csv table, on a Dask cluster"


def add_args(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "paths",
        nargs="+",
        metavar="PATH",
        help="mesh, CAD, assembly or robot description files (one row per link), folders (searched recursively) "
        "or globs ('parts/**/*.stl')",
    )
    add_part_options(parser, built_in=False)
    parser.add_argument(
        "--out",
        required=True,
        metavar="TABLE",
        help="the results table FILE, .parquet or .csv (not a folder); an existing table of meshtumble's is "
        "resumed (files already there are skipped), any other file is never overwritten",
    )
    parser.add_argument("--workers", type=int, default=None, help="processes of the local Dask cluster (default: CPUs)")
    parser.add_argument(
        "--scheduler", default=None, metavar="tcp://HOST:PORT", help="run on this existing Dask cluster instead"
    )
    from .robots import add_robot_args

    add_robot_args(parser)
    parser.add_argument("--json", action="store_true", help="print the batch's summary as a JSON object")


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
    from .common import checked_material_map, surface_method

    workers = None if args.scheduler else check_workers(args.workers)
    options = BatchOptions(
        args.material,
        args.density,
        args.units,
        args.weld_tol,
        geometry=args.geometry,
        package_path=tuple(args.package_path) if args.package_path else None,
        union=bool(args.union),
        material_map=checked_material_map(args.material_map),
        surface=surface_method(args),
        deflection=args.deflection,
        strict=bool(args.strict),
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
    if args.json:
        print(json.dumps(summary.to_dict(), indent=2))
    else:
        print(summary.line())
    return 0
