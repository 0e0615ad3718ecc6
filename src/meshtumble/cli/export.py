"""``meshtumble export``: a part or an assembly as one rigid body for MuJoCo (MJCF), URDF or SDF."""

from __future__ import annotations

import argparse

from .common import add_part_args, load_analysis, print_notes, surface_method
from .robots import add_robot_args, check_robot_only, is_robot, run_export

HELP = (
    "write a part, an assembly or a run folder's part as a rigid body for MuJoCo (MJCF), URDF tools or Gazebo (SDF); "
    "a run folder's model starts as the run did (its timestep, its initial ω as MJCF keyframe 'run')"
)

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
        help="the parent folder in which the export folder <name>_<format>/ is made "
        "(never overwritten; default outputs/)",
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
    motion: dict = {}
    if run_folder_config(args.part) is not None:
        analysis, motion = run_analysis(args)
    else:
        analysis = load_analysis(args)
    print_notes("warning", analysis.part.warnings)
    done = export(analysis, args.format, args.out, **motion)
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


def run_folder_config(part: str | None):
    """The ``config.toml`` of ``part`` when it names a run folder (a folder holding one), else None."""
    import os

    if part is None or not os.path.isdir(part):
        return None
    config = os.path.join(part, "config.toml")
    return config if os.path.isfile(config) else None


def run_analysis(args: argparse.Namespace):
    """The analysis of a run folder's part (its ``config.toml``, the part options given on top, as
    ``simulate --config`` reads it) and the run's start: ``timestep`` (its dt, s) and ``omega0``
    (its recorded initial ω, rad/s, part axes)."""
    from ..config import read_run_config, run_request
    from ..massprops import analyze_part
    from ..unchanged import check_part_file

    config = read_run_config(run_folder_config(args.part))
    print_notes("note", config.notes)
    request = run_request(
        config,
        units=args.units,
        segments=args.segments,
        weld_tol=args.weld_tol,
        union=bool(args.union),
        surface=surface_method(args),
        material_map=args.material_map,
        deflection=args.deflection,
        material=args.material,
        density=args.density,
    )
    print_notes("warning", check_part_file(request, allow_changed=False))
    analysis = analyze_part(request.part, request.material, request.symmetry_tol)
    omega0 = read_omega0(run_folder_config(args.part))
    return analysis, {"timestep": request.options.dt, "omega0": omega0}


def read_omega0(config_path: str) -> tuple[float, float, float]:
    """The run's initial ω (rad/s, part axes) as its config recorded it (``omega0_part_rad_s``,
    checked by :func:`meshtumble.config.read_run_config`)."""
    from ..errors import MeshtumbleError
    from ..tomlfile import read_toml

    omega = read_toml(config_path).get("simulation", {}).get("omega0_part_rad_s")
    if omega is None:
        raise MeshtumbleError(f"{config_path}: [simulation] omega0_part_rad_s is missing (not a run's config)")
    return (float(omega[0]), float(omega[1]), float(omega[2]))


def main(argv: list[str] | None = None) -> int:
    """``meshtumble export ARGS``: the command line's :func:`meshtumble.cli.main` on ``export`` ``argv``."""
    import sys

    from . import main as meshtumble_main

    return meshtumble_main(["export", *(sys.argv[1:] if argv is None else argv)])
