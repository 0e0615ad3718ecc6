"""``meshtumble export``: a part or an assembly as one rigid body for MuJoCo (MJCF), URDF or SDF."""

from __future__ import annotations

import argparse

from .common import add_part_args, load_analysis, print_notes
from .robots import add_robot_args, check_robot_only, is_robot, run_export

HELP = "write a part or an assembly as a rigid body for MuJoCo (MJCF), URDF tools or Gazebo (SDF)"

#: the built-in formats, named in --help without importing the registry (meshtumble.exports.FORMATS)
BUILT_IN_FORMATS = "mjcf (MuJoCo), urdf, sdf (SDFormat 1.9, a Gazebo model folder)"


def add_args(parser: argparse.ArgumentParser) -> None:
    add_part_args(parser)
    parser.add_argument(
        "--format",
        required=True,
        metavar="FORMAT",
        help=f"model format: {BUILT_IN_FORMATS}; the registry meshtumble.exports.FORMATS may hold more",
    )
    parser.add_argument(
        "--out",
        default="outputs",
        metavar="DIR",
        help="folder in which the export folder <name>_<format>/ is made (never overwritten; default outputs)",
    )
    parser.add_argument("--json", action="store_true", help="print what was written as a JSON object")
    add_robot_args(parser)
    parser.add_argument(
        "--copy-meshes", action="store_true", help="a robot description's meshes copied into the export folder"
    )


def run(args: argparse.Namespace) -> int:
    import json

    from ..exports import export, find_format
    from ..outputs import check_writable_dir

    if is_robot(args):
        return run_export(args)
    check_robot_only(args)
    if args.copy_meshes:
        from ..errors import MeshtumbleError

        raise MeshtumbleError("--copy-meshes applies to a robot description (.urdf, MJCF .xml) only")
    find_format(args.format)  # refused in one line before the part is read
    check_writable_dir(args.out)
    analysis = load_analysis(args)
    print_notes("warning", analysis.part.warnings)
    done = export(analysis, args.format, args.out)
    print_notes("warning", done.warnings)
    if args.json:
        out = {
            "folder": str(done.folder.resolve()),
            "model": str(done.model.resolve()),
            "meshes": [str(p.resolve()) for p in done.meshes],
            "format": args.format,
            "mass_kg": done.body.mass,
            "centroid_m": done.body.centroid.tolist(),
            "inertia_centroid_kg_m2": done.body.inertia.tolist(),
            "products_convention": "tensor (Ixy = -∫ x y dm)",
        }
        print(json.dumps(out, indent=2))
        return 0
    body = done.body
    print(f"export folder   {done.folder}")
    print(f"model           {done.model.name} ({args.format}), meshes {', '.join(p.name for p in done.meshes)} (m)")
    print(f"body            {body.label}: mass {body.mass:.9g} kg, centre of mass {body.centroid.tolist()} m")
    print("inertia         about the centre of mass, part axes, tensor convention (Ixy = -∫ x y dm), kg·m²:")
    for row in body.inertia:
        print("                " + "  ".join(f"{v: .9e}" for v in row))
    return 0


def main(argv: list[str] | None = None) -> int:
    """``meshtumble export ARGS``: the command line's :func:`meshtumble.cli.main` on ``export`` ``argv``."""
    import sys

    from . import main as meshtumble_main

    return meshtumble_main(["export", *(sys.argv[1:] if argv is None else argv)])
