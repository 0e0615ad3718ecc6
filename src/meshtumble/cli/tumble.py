"""``meshtumble tumble``: the article's whole study in one command.

Mass properties (compared with Inventor's values for the built-in T-handle), then three runs —
``--spin`` about the min, max and intermediate principal axes with ``--perturb`` about the other
two (:data:`meshtumble.requests.STUDY_AXES`, :func:`meshtumble.options.study_options`) — each in
its own run folder with its recording, plus one recording holding all three
(:func:`meshtumble.study.run_study`).
"""

from __future__ import annotations

import argparse
import json
import shlex

from ..options import DEFAULTS
from ..summaries import study_table
from .common import add_part_args, add_report_args, load_analysis, material_of, part_spec, print_notes
from .simulate import RUN_OPTION_ARGS, add_run_args, given_run_options, output_spec

HELP = "the article's study: mass properties, then min / max / intermediate-axis runs, recorded"


def add_args(parser: argparse.ArgumentParser) -> None:
    add_part_args(parser, part_required=False)
    add_report_args(parser)
    parser.add_argument("--spin", type=float, help=f"spin rate about each axis, rad/s (default {DEFAULTS['spin']:g})")
    parser.add_argument(
        "--perturb", type=float, help=f"rate about the other two axes, rad/s (default {DEFAULTS['perturb']:g})"
    )
    parser.add_argument(
        "--compare",
        metavar="FILE",
        default=None,
        help="Inventor iProperties TOML (default for a built-in shape of its default "
        "dimensions: its values shipped with meshtumble, e.g. the article's T-handle)",
    )
    add_run_args(parser)


def run(args: argparse.Namespace) -> int:
    from ..compare import compare, study_reference
    from ..options import study_options
    from ..outputs import check_writable_dir
    from ..report import analysis_report, comparison_report
    from ..study import run_study

    options = study_options(given_run_options(args, [name for name in RUN_OPTION_ARGS if name != "axis"]))
    output = output_spec(args)
    check_writable_dir(output.folder)
    analysis = load_analysis(args)
    reference, notes = study_reference(analysis, args.compare)
    comparisons = compare(analysis, reference) if reference is not None else None

    material_map = getattr(args, "material_map", None)
    study = run_study(
        analysis, options, output, default_material=material_of(args, part_spec(args)), material_map=material_map
    )
    runs = {axis: (result.path, result.summary) for axis, result in study.runs.items()}
    combined = study.combined
    print_notes("note", notes)  # after the study: a refusal is its one line alone
    if args.json:
        print(
            json.dumps(
                {
                    "analysis": analysis.to_dict(),
                    "comparison_agrees": None if comparisons is None else all(c.agrees for c in comparisons),
                    "runs": {axis: {"folder": str(path), **summary} for axis, (path, summary) in runs.items()},
                    "combined_recording": str(combined) if combined else None,
                },
                indent=2,
            )
        )
    else:
        print(analysis_report(analysis, args.report_units, args.products))
        if comparisons is not None:
            print(comparison_report(comparisons))
        print(study_table(runs))
        if output.record:
            print("\nReplay a run in the Rerun viewer (add --web without a display):")
            for axis, (path, _) in runs.items():
                print(f"  meshtumble replay {shlex.quote(str(path))}    # {axis} axis")
            print(f"  meshtumble replay {shlex.quote(str(combined))}    # all three side by side")
    return 0 if comparisons is None or all(c.agrees for c in comparisons) else 1
