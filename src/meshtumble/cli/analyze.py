"""``meshtumble analyze``: mass properties of a part, reported like Inventor's iProperties."""

from __future__ import annotations

import argparse
import json

from .common import add_part_args, add_report_args, load_analysis

HELP = "mass properties of a part (volume, mass, centre of gravity, inertia, principal frame)"


def add_args(parser: argparse.ArgumentParser) -> None:
    add_part_args(parser)
    add_report_args(parser)
    parser.add_argument("--json", action="store_true", help="print a JSON object (SI units) instead of the report")
    parser.add_argument(
        "--compare",
        metavar="FILE",
        default=None,
        help="TOML file of values read off Inventor's iProperties; exit 1 if any disagrees",
    )


def run(args: argparse.Namespace) -> int:
    analysis = load_analysis(args)
    comparisons = None
    if args.compare:
        from ..compare import compare

        comparisons = compare(analysis, args.compare)
    agree = comparisons is None or all(c.agrees for c in comparisons)
    if args.json:
        out = analysis.to_dict()
        if comparisons is not None:
            from ..compare import comparison_rows

            out["comparison"] = {"file": args.compare, "agree": agree, "values": comparison_rows(comparisons)}
        print(json.dumps(out, indent=2))
    else:
        from ..report import analysis_report, comparison_report

        print(analysis_report(analysis, args.report_units, args.products))
        if comparisons is not None:
            print(comparison_report(comparisons))
    return 0 if agree else 1
