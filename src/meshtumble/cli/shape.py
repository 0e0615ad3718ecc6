"""``meshtumble shape``: write a built-in shape as a binary STL."""

from __future__ import annotations

import argparse

from ..units import LENGTH_M

HELP = "write a built-in shape (t-handle) as a binary STL file"


def add_args(parser: argparse.ArgumentParser) -> None:
    # no choices=: the registry (meshtumble.shapes) imports numpy and trimesh, too heavy for --help
    parser.add_argument("name", help="built-in shape (meshtumble.shapes.SHAPES): t-handle")
    parser.add_argument("--out", required=True, help="STL file to write (never overwritten)")
    parser.add_argument("--segments", type=int, default=None, help="segments around each cylinder")
    parser.add_argument(
        "--units", choices=list(LENGTH_M), default="mm", help="length unit of the written coordinates (default: mm)"
    )


def run(args: argparse.Namespace) -> int:
    from ..errors import MeshtumbleError
    from ..geometry import load_part, write_stl
    from ..shapes import SHAPES

    if not args.out.strip():
        raise MeshtumbleError(f"--out {args.out!r}: empty file name (e.g. --out {args.name.strip() or 'part'}.stl)")
    if args.name.strip().lower() not in SHAPES:
        raise MeshtumbleError(f"unknown shape {args.name!r} (built-in: {', '.join(SHAPES)})")
    part = load_part(args.name, units=args.units, segments=args.segments)
    path = write_stl(args.out, part)
    print(f"wrote {path}: {len(part.faces)} triangles, lengths in {args.units}")
    return 0
