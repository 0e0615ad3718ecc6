"""``meshtumble analyze``: mass properties of a part, reported like Inventor's iProperties."""

from __future__ import annotations

import argparse
import json
import math

from ..requests import ReferenceSpec
from .common import add_part_args, add_report_args, load_analysis
from .robots import add_robot_args, check_robot_only, is_robot, run_analyze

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
    parser.add_argument(
        "--png",
        metavar="FILE",
        default=None,
        help="also write a picture of the part to this new file: shaded, its centre of mass, its principal "
        "axes labelled with their moments, a scale bar (never overwritten)",
    )
    for flag, metavar, numbers, help_text in REFERENCE_OPTIONS:
        parser.add_argument(flag, type=numbers, default=None, metavar=metavar, help=help_text)
    add_robot_args(parser)


#: largest coordinate of --about and --axis-line's point, in the part's unit: m r² stays finite for
#: any mass a part may have (the geometry stage's own bound on coordinates is 1e60 m)
MAX_REFERENCE = 1e60


def _numbers(count: int, nonzero_tail: bool = False, point: bool = True):
    """An argparse type: ``count`` finite comma-separated numbers; with ``nonzero_tail`` the last
    three (a direction) not all zero. argparse names the option in its one-line refusal."""

    def parse(text: str) -> tuple[float, ...]:
        try:
            values = tuple(float(v) for v in text.split(","))
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r}: expected {count} comma-separated numbers") from None
        if len(values) != count:
            raise argparse.ArgumentTypeError(f"{text!r}: expected {count} numbers, got {len(values)}")
        if not all(math.isfinite(v) for v in values):
            raise argparse.ArgumentTypeError(f"{text!r}: every number must be finite")
        if point and any(abs(v) > MAX_REFERENCE for v in values[:3]):
            raise argparse.ArgumentTypeError(
                f"{text!r}: a coordinate beyond ±{MAX_REFERENCE:g} (the tensor would overflow)"
            )
        if nonzero_tail and not any(values[3:]):
            raise argparse.ArgumentTypeError(f"{text!r}: the direction DX,DY,DZ must not be zero")
        return values

    return parse


#: ``--about``, ``--frame``, ``--axis-line``: flag, metavar, parser, help
REFERENCE_OPTIONS = (
    (
        "--about",
        "X,Y,Z",
        _numbers(3),
        "also the inertia tensor about this point (the part's length unit), e.g. --about -1,0,0",
    ),
    (
        "--frame",
        "RX,RY,RZ",
        _numbers(3, point=False),
        "express every tensor in the frame rotated by these angles, degrees (R = Rz·Ry·Rx about the fixed axes)",
    ),
    (
        "--axis-line",
        "PX,PY,PZ,DX,DY,DZ",
        _numbers(6, nonzero_tail=True),
        "also the moment of inertia about the line through P (the part's length unit) along D",
    ),
)


def _check_png(path: str) -> None:
    """``--png FILE``: a new ``.png`` file in an existing folder, refused in one line otherwise."""
    import os

    from ..errors import MeshtumbleError

    if not path.lower().endswith(".png"):
        raise MeshtumbleError(f"--png {path!r}: expected a file name ending in .png")
    if os.path.lexists(path):
        raise MeshtumbleError(f"--png {path}: already exists (refusing to overwrite)")
    folder = os.path.dirname(path) or "."
    if not os.path.isdir(folder):
        raise MeshtumbleError(f"--png {path}: folder {folder} does not exist")


def reference_spec(args: argparse.Namespace) -> ReferenceSpec | None:
    """The :class:`~meshtumble.requests.ReferenceSpec` of ``--about``, ``--frame``, ``--axis-line``."""
    if args.about is None and args.frame is None and args.axis_line is None:
        return None
    return ReferenceSpec(about=args.about, frame_deg=args.frame, axis_line=args.axis_line)


def run(args: argparse.Namespace) -> int:
    if is_robot(args):
        return run_analyze(args)
    check_robot_only(args)
    if args.png is not None:
        _check_png(args.png)  # before any work
    analysis = load_analysis(args, reference=reference_spec(args))
    if args.png is not None:
        from ..outputs.part_image import write_part_image

        write_part_image(args.png, analysis)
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
