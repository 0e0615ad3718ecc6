"""``meshtumble tumble``: the article's whole study in one command.

Mass properties (compared with Inventor's values for the built-in T-handle), then three runs —
4 rad/s about the min, max and intermediate principal axes with 0.1 rad/s about the other two —
each in its own run folder with its recording, plus one recording holding all three.
"""

from __future__ import annotations

import argparse
import json
import shlex
import sys

from ..options import DEFAULTS
from .common import add_part_args, add_report_args
from .simulate import RUN_OPTION_ARGS, add_run_args, given_run_options

HELP = "the article's study: mass properties, then min / max / intermediate-axis runs, recorded"

STUDY_AXES = ("min", "max", "intermediate")
#: the article's material, which the shipped Inventor values of a built-in shape are for
STUDY_MATERIAL = "titanium"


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
    from ..compare import compare
    from ..options import RunOptions
    from ..outputs import check_writable_dir
    from ..report import analysis_report, comparison_report
    from .common import load_analysis

    if args.material is None and args.density is None:
        args.material = STUDY_MATERIAL
    given = given_run_options(args, [name for name in RUN_OPTION_ARGS if name != "axis"])
    options = {axis: RunOptions(axis=axis, **given).check() for axis in STUDY_AXES}
    out = check_writable_dir(args.out)
    analysis = load_analysis(args)
    reference, notes = args.compare, []
    if reference is None:  # a built-in shape's own Inventor values (package data), if it has them
        from ..shapes import reference_for

        reference = reference_for(analysis.part)
        if reference is not None and not reference.is_file():
            # a broken installation: say so rather than skip the comparison silently
            notes.append(f"{reference} not found; no comparison with Inventor")
            reference = None
        elif reference is not None and not _is_study_material(analysis.material):
            # the shipped values are the titanium part's: another material cannot agree with them
            notes.append(
                f"no comparison with Inventor (its values are for {STUDY_MATERIAL}, "
                f"not {analysis.material.name}); --compare FILE gives yours"
            )
            reference = None
    comparisons = compare(analysis, reference) if reference is not None else None

    runs, combined = _write_study(out, analysis, options, args)
    for note in notes:  # after the study: a refusal is its one line alone
        print(f"meshtumble: note: {note}", file=sys.stderr)
    if args.json:
        print(
            json.dumps(
                {
                    "analysis": analysis.to_dict(),
                    "comparison_agrees": None if comparisons is None else all(c.agrees for c in comparisons),
                    "runs": {axis: {"folder": str(path), **summary} for axis, (_, path, summary) in runs.items()},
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
        if not args.no_record:
            print("\nReplay a run in the Rerun viewer (add --web without a display):")
            for axis, (_, path, _) in runs.items():
                print(f"  meshtumble replay {shlex.quote(str(path))}    # {axis} axis")
            print(f"  meshtumble replay {shlex.quote(str(combined))}    # all three side by side")
    return 0 if comparisons is None or all(c.agrees for c in comparisons) else 1


def _is_study_material(material) -> bool:
    from ..materials import find_material

    return material.density == find_material(STUDY_MATERIAL).density


def _write_study(out, analysis, options: dict, args) -> tuple[dict, object]:
    """The three run folders and the study's combined recording, all or nothing: if one step
    fails (a full disk, SIGTERM), the folders this study already published are removed too."""
    import shutil

    from ..outputs import RunFolder, run_folder_name, uninterrupted
    from ..runs import simulate_part, timed, write_run

    runs, published = {}, []
    try:
        for axis, opts in options.items():
            sim, wall = timed(simulate_part, analysis, opts)
            path, summary = write_run(
                out,
                analysis,
                opts,
                sim,
                wall=wall,
                record=not args.no_record,
                video=args.video,
                plot_format=args.plot_format,
            )
            published.append(path)
            runs[axis] = (sim, path, summary)

        combined = None
        if not args.no_record:
            from ..recording import write_combined_recording
            from ..runs import recording_arrays

            with RunFolder(out, run_folder_name(analysis.part.name, "study")) as folder:
                write_combined_recording(
                    folder.tmp / "tumble.rrd",
                    [{**recording_arrays(analysis, sim), "name": f"{axis} axis"} for axis, (sim, _, _) in runs.items()],
                    recording_id=folder.name,
                )
            published.append(folder.path)
            combined = folder.path / "tumble.rrd"
    except BaseException:
        with uninterrupted():
            for path in published:
                shutil.rmtree(path, ignore_errors=True)
        raise
    return runs, combined


def study_table(runs: dict) -> str:
    """The three runs side by side; a symmetric part shows its free-precession rate Ω instead
    of a flip interval (and says that its axes in the equal-moment plane are arbitrary)."""
    lines = [
        "",
        f"  {'axis':<13} {'stable':<7} {'flips':>5} {'flip interval':>15} {'max energy error':>17}  run folder",
    ]
    symmetries = set()
    for axis, (_, path, s) in runs.items():
        symmetry = s.get("symmetry", "asymmetric")
        symmetries.add(symmetry)
        if s["flip_interval_s"]:
            interval = f"{s['flip_interval_s']:.6f} s"
        elif symmetry == "axisymmetric":
            interval = f"Ω {s['precession_rate_rad_s']:.4g} rad/s"
        else:
            interval = "—"
        lines.append(
            f"  {axis:<13} {'yes' if s['stable'] else 'no':<7} {s['flips']:>5} {interval:>15} "
            f"{s['max_rel_energy_error']:>17.2e}  {path}"
        )
    if "axisymmetric" in symmetries:
        lines.append(
            "  axisymmetric part: free precession of ω about the symmetry axis at Ω (body frame) "
            "instead of flips; the two axes of the equal-moment plane are arbitrary"
        )
    elif "spherical" in symmetries:
        lines.append("  spherical part: every axis is principal, ω stays constant in the body frame, no flips")
    return "\n".join(lines)
