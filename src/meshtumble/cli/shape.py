"""``meshtumble shape``: write a built-in shape as a binary STL."""

from __future__ import annotations

import argparse

from ..units import DEFAULT_UNITS, LENGTH_M

HELP = "write a built-in shape (meshtumble.shapes.SHAPES) as a binary STL file"


def add_args(parser: argparse.ArgumentParser) -> None:
    # no choices=: the registry (meshtumble.shapes) imports numpy and trimesh, too heavy for --help;
    # shapes.build_shape refuses a name it does not hold, listing those it does
    parser.add_argument("name", help="a built-in shape's name (a key of meshtumble.shapes.SHAPES)")
    parser.add_argument("--out", required=True, help="STL file to write (never overwritten)")
    parser.add_argument("--segments", type=int, default=None, help="segments around each cylinder")
    parser.add_argument(
        "--units",
        choices=list(LENGTH_M),
        default=DEFAULT_UNITS,
        help=f"length unit of the written coordinates (default: {DEFAULT_UNITS})",
    )


def run(args: argparse.Namespace) -> int:
    from ..errors import MeshtumbleError
    from ..geometry import write_stl
    from ..shapes import build_shape

    if not args.out.strip():
        raise MeshtumbleError(f"--out {args.out!r}: empty file name (e.g. --out {args.name.strip() or 'part'}.stl)")
    part = build_shape(args.name, units=args.units, segments=args.segments)
    path = write_stl(args.out, part)
    print(f"wrote {path}: {len(part.faces)} triangles, lengths in {args.units}")
    return 0
