"""``meshtumble simulate``: the tumbling of a part (torque-free, or with external torques and a
nutation damper), written to a new run folder."""

from __future__ import annotations

import argparse
import json
import sys

from ..dynamics.methods import METHODS
from ..errors import MeshtumbleError
from ..names import AXES
from ..options import DEFAULTS, TORQUED_METHOD
from ..requests import PLOT_FORMATS, RENDERERS, OutputSpec
from ..summaries import human_summary
from .common import add_part_args, add_symmetry_arg, print_notes, surface_method
from .robots import add_robot_args, check_robot_only, is_robot

#: the output defaults (OutputSpec's), shown in --help
_OUTPUT = OutputSpec()

HELP = "simulate a part's tumbling (torque-free, or with torques and a damper) and write a run folder"


def add_run_args(parser: argparse.ArgumentParser) -> None:
    """Options shared with ``meshtumble tumble``: output folder, method, recording, video, plots."""

    parser.add_argument("--duration", type=float, help=f"simulated time, s (default {DEFAULTS['duration']:g})")
    parser.add_argument(
        "--dt",
        type=float,
        help=f"output sample spacing, s (the step of fixed-step methods; default {DEFAULTS['dt']:g})",
    )
    parser.add_argument(
        "--method",
        choices=tuple(METHODS),
        help=f"{', '.join(METHODS)} (default {DEFAULTS['method']}: Jacobi elliptic; euler is the article's)",
    )
    parser.add_argument("--rtol", type=float, help=f"relative tolerance of dop853 (default {DEFAULTS['rtol']:g})")
    parser.add_argument(
        "--out",
        default=_OUTPUT.folder,
        metavar="DIR",
        help=f"the parent folder in which each new run folder <part>_<axis>_<time>/ is made "
        f"(default {_OUTPUT.folder}/)",
    )
    parser.add_argument("--plot-format", choices=PLOT_FORMATS, default=_OUTPUT.plot_format, help="format of the plots")
    parser.add_argument("--no-record", action="store_true", help="do not write the Rerun recording tumble.rrd")
    parser.add_argument("--no-gltf", action="store_true", help="do not write the animated glTF tumble.glb")
    parser.add_argument("--video", action="store_true", help="also render tumble.mp4 (24 fps)")
    parser.add_argument(
        "--renderer",
        choices=RENDERERS,
        default=RENDERERS[0],
        help="who renders tumble.mp4 with --video: matplotlib (default) or blender (Workbench, from tumble.glb; "
        "MESHTUMBLE_BLENDER_PYTHON, bpy in this Python, or blender on the PATH)",
    )
    parser.add_argument("--json", action="store_true", help="print summary.json instead of the human summary")


def add_args(parser: argparse.ArgumentParser) -> None:
    add_part_args(parser, part_required=False)
    parser.add_argument(
        "--config", default=None, help="re-run the config.toml of an earlier run (options given as well override it)"
    )
    parser.add_argument(
        "--allow-changed-part",
        action="store_true",
        help="with --config: run even if the part file's content changed since the run "
        "(its sha256 differs from the recorded one)",
    )
    parser.add_argument(
        "--axis",
        choices=AXES,
        help="spin axis: min | intermediate | max principal axis, "
        f"or x | y | z of the part (default {DEFAULTS['axis']})",
    )
    parser.add_argument("--spin", type=float, help=f"spin rate about --axis, rad/s (default {DEFAULTS['spin']:g})")
    parser.add_argument(
        "--perturb", type=float, help=f"rate about each of the other two axes, rad/s (default {DEFAULTS['perturb']:g})"
    )
    parser.add_argument("--omega", default=None, help="explicit initial ω 'wx,wy,wz' in part axes, rad/s")
    add_symmetry_arg(parser)
    add_torque_args(parser)
    add_run_args(parser)
    add_robot_args(parser, link=True)


def add_torque_args(parser: argparse.ArgumentParser) -> None:
    """``--torque``, ``--orbit-altitude`` and ``--damper`` (combinable; recorded in config.toml)."""
    group = parser.add_argument_group(
        "torques and damping (any combination; the exact method is torque-free only, "
        f"so without --method these runs use {TORQUED_METHOD})"
    )
    group.add_argument(
        "--torque",
        action="append",
        metavar="FRAME:TX,TY,TZ",
        help="constant torque in N·m, FRAME body (the part's axes) or inertial; repeated: summed per frame",
    )
    group.add_argument(
        "--orbit-altitude",
        type=float,
        metavar="KM",
        help="gravity-gradient torque of a circular Earth orbit at this altitude, km (μ = 3.986004418e14 m³/s², "
        "R = 6378.137 km); the inertial frame is the orbit frame at t = 0: x radial (zenith), y along the "
        "velocity, z the orbit normal; the part's axes start along them",
    )
    group.add_argument(
        "--damper",
        metavar="J,C",
        help="spherical nutation damper at the centroid: inner inertia J kg·m², viscous damping C N·m·s "
        "(Hughes); it turns with the part at t = 0",
    )


def progress_bar():
    """A callable(fraction) drawing a bar on stderr when it is a terminal, else None."""
    if not sys.stderr.isatty():
        return None
    state = {"shown": -1}

    def show(fraction: float) -> None:
        percent = int(100 * fraction)
        if percent != state["shown"]:
            state["shown"] = percent
            bar = "#" * (percent // 4)
            sys.stderr.write(f"\r  simulating [{bar:<25}] {percent:3d}%")
            if percent >= 100:
                sys.stderr.write("\n")
            sys.stderr.flush()

    return show


#: simulate's options that are RunOptions fields (same names); their argparse default is None
RUN_OPTION_ARGS = ("axis", "spin", "perturb", "duration", "dt", "method", "rtol")


def given_run_options(args: argparse.Namespace, names=RUN_OPTION_ARGS) -> dict:
    """The RunOptions fields among ``names`` that the command line gave (not left at None), with
    ``omega`` as three numbers when ``--omega`` was given."""
    given = {name: getattr(args, name) for name in names if getattr(args, name, None) is not None}
    if getattr(args, "omega", None):
        from ..options import parse_omega

        given["omega"] = parse_omega(args.omega)
    given.update(given_torques(args))
    return given


def given_torques(args: argparse.Namespace) -> dict:
    """The torque fields of RunOptions the command line gave: ``--torque`` summed per frame (N·m),
    ``--orbit-altitude`` in m (given in km), ``--damper`` as (J, C)."""
    from ..options import TORQUE_FRAMES, parse_damper, parse_torque

    given: dict = {}
    for text in getattr(args, "torque", None) or ():
        frame, vector = parse_torque(text)
        name = TORQUE_FRAMES[frame]
        total = given.get(name, (0.0, 0.0, 0.0))
        given[name] = tuple(a + b for a, b in zip(total, vector))
    altitude = getattr(args, "orbit_altitude", None)
    if altitude is not None:
        from ..options import ORBIT_ALTITUDE_RANGE, check_range

        low, high = (x / 1e3 for x in ORBIT_ALTITUDE_RANGE)  # refused in the unit it was given in
        given["orbit_altitude"] = check_range("--orbit-altitude", altitude, low, high, " km", open_low=True) * 1e3
    if getattr(args, "damper", None) is not None:
        given["damper"] = parse_damper(args.damper)
    return given


def request_from_args(args: argparse.Namespace):
    """The typed :class:`~meshtumble.config.RunRequest` of the command line, on top of ``--config``.

    Converted once: the config is read (its notes printed) and merged with what was given by
    :func:`meshtumble.config.run_request`, which checks every value.
    """
    from ..config import read_run_config

    config = None
    if args.config:
        config = read_run_config(args.config)
        print_notes("note", config.notes)
    request = _run_request(args, config)
    if args.method is None and request.options.method == TORQUED_METHOD and request.options.models != ("torque-free",):
        if config is None or config.options.get("method") != TORQUED_METHOD:
            print_notes("note", [f"--method {TORQUED_METHOD}: the exact solution is torque-free only"])
    return request


def _run_request(args: argparse.Namespace, config):
    from ..config import run_request

    return run_request(
        config,
        source=args.part,
        units=args.units,
        segments=args.segments,
        weld_tol=args.weld_tol,
        union=bool(args.union),
        strict=bool(args.strict),
        surface=surface_method(args),
        material_map=getattr(args, "material_map", None),
        deflection=getattr(args, "deflection", None),
        material=args.material,
        density=args.density,
        options=given_run_options(args),
        symmetry_tol=args.symmetry_tol,
    )


def output_spec(args: argparse.Namespace):
    """The :class:`~meshtumble.requests.OutputSpec` of ``--out``, ``--no-record``, ``--no-gltf``, ``--video``,
    ``--plot-format``."""
    renderer = getattr(args, "renderer", RENDERERS[0])
    if args.video and renderer == "blender":  # refused before any work when there is no Blender
        from ..blender import blender_command

        blender_command()
    return OutputSpec(
        folder=args.out,
        record=not args.no_record,
        video=args.video,
        plot_format=args.plot_format,
        gltf=not getattr(args, "no_gltf", False),
        renderer=renderer,
    )


def run(args: argparse.Namespace) -> int:
    link_config = link_run_config(args)
    if is_robot(args) or link_config is not None:
        return run_simulate_link(args, link_config)
    check_robot_only(args)
    from ..massprops import analyze_part
    from ..outputs import check_writable_dir
    from ..runs import run_part
    from ..unchanged import assembly_changed, check_part_file, moments_changed

    request = request_from_args(args)
    print_notes("warning", check_part_file(request, allow_changed=args.allow_changed_part))
    output = output_spec(args)
    check_writable_dir(output.folder)
    analysis = analyze_part(request.part, request.material, request.symmetry_tol)
    print_notes("warning", moments_changed(request, analysis.properties.principal_moments))
    print_notes("warning", assembly_changed(request, analysis.assembly))
    result = run_part(
        analysis,
        request.options,
        output,
        progress=progress_bar(),
        default_material=request.material,
        material_map=request.part.material_map,
    )
    if args.json:
        print(json.dumps({**result.summary, "run_folder": str(result.path.resolve())}, indent=2, allow_nan=False))
    else:
        print(human_summary(result.path, result.summary))
        print(material_line(analysis.material))
        if result.record.is_assembly:
            print(assembly_line(result.record))
    return 0


def material_line(material) -> str:
    """``material  Titanium, 4510 kg/m³ (the shape's default; ...)``: what the run was made of."""
    return f"material        {material.name}, {material.density:.6g} kg/m³ ({material.source})"


#: most parts (and point masses) the assembly line names; the rest are counted (summary.json has all)
ASSEMBLY_LINE_ITEMS = 8


def assembly_line(record) -> str:
    """The line ``simulate`` adds for an assembly: its parts, their materials, its point masses
    (at most :data:`ASSEMBLY_LINE_ITEMS` of each named, the others counted)."""
    parts = _first_items([f"{part.name} ({part.material})" for part in record.parts])
    masses = _first_items([f"{point.name} ({point.mass:.6g} kg)" for point in record.point_masses])
    return f"assembly        {record.name}: {parts}" + (f"; point masses {masses}" if masses else "")


def _first_items(items: list[str]) -> str:
    """``a, b, c`` or, past :data:`ASSEMBLY_LINE_ITEMS`, ``a, b, … and 9991 more (config.toml lists them)``."""
    if len(items) <= ASSEMBLY_LINE_ITEMS:
        return ", ".join(items)
    more = len(items) - ASSEMBLY_LINE_ITEMS
    return ", ".join(items[:ASSEMBLY_LINE_ITEMS]) + f", … and {more} more (config.toml lists them)"


def run_simulate_link(args: argparse.Namespace, config=None) -> int:
    """``meshtumble simulate ROBOT --link NAME``: one link tumbling, its own mass properties; with
    ``config`` (a link's run's, ``simulate --config``) the link again, read as it was
    (:mod:`meshtumble.robots.replay`), what the command line gives on top."""
    from dataclasses import replace

    from ..config import run_request
    from ..outputs import check_writable_dir
    from ..requests import PartSpec
    from ..robots import parse_package_paths
    from ..robots.replay import robot_record
    from ..robots.tumble import link_analysis
    from ..runs import run_part
    from ..summaries import human_summary
    from ..unchanged import check_part_file, moments_changed
    from .robots import robot_audit, robot_material

    source = args.part  # None with a config: its description, whose sha256 is checked
    if config is not None:
        print_notes("note", config.notes)
        args = replayed(args, config)
    if args.link is None:
        raise MeshtumbleError(f"{args.part}: a robot description: give --link NAME, the link to tumble")
    options = given_run_options(args)  # checked before the description is read
    request = run_request(
        config, source=source, units="m", density="1 kg/m^3", options=options, symmetry_tol=args.symmetry_tol
    )
    print_notes("warning", check_part_file(request, allow_changed=args.allow_changed_part))
    output = output_spec(args)
    check_writable_dir(output.folder)
    material = robot_material(args, getattr(args, "recorded_material", None))
    robot, rows, cache = robot_audit(args, keep_triangles=True, material=material)
    link = robot.link(args.link)
    row = next(r for r in rows if r.link is link)
    analysis = link_analysis(row, cache, str(robot.source), request.symmetry_tol)
    packages = parse_package_paths(args.package_path)
    analysis = replace(
        analysis,
        spec=PartSpec(source=str(robot.source), units="m", weld_tol=args.weld_tol, union=bool(args.union)),
        robot=robot_record(link.name, args.geometry, packages, material, getattr(args, "material_map", None)),
    )
    print_notes("warning", moments_changed(request, analysis.properties.principal_moments))
    result = run_part(analysis, request.options, output, progress=progress_bar())
    if args.json:
        print(json.dumps({**result.summary, "run_folder": str(result.path.resolve())}, indent=2, allow_nan=False))
    else:
        print(human_summary(result.path, result.summary))
    return 0


def link_run_config(args: argparse.Namespace):
    """The config of ``--config`` when it is a link's run's (it has ``[robot]``), else None."""
    if not getattr(args, "config", None):
        return None
    from ..config import read_run_config

    config = read_run_config(args.config)
    return config if config.robot is not None else None


def replayed(args: argparse.Namespace, config) -> argparse.Namespace:
    """``args`` with what a link's run's config recorded where the command line gives nothing."""
    from ..robots.replay import recorded_material

    robot = config.robot
    out = argparse.Namespace(**vars(args))
    out.config = None  # read: the description options below come from it
    out.part = args.part or config.part
    out.link = args.link or robot["link"]
    out.geometry = args.geometry or robot.get("geometry")
    out.package_path = args.package_path or robot.get("package_paths") or None
    out.weld_tol = config.weld_tol if args.weld_tol is None else args.weld_tol
    out.union = bool(args.union) or config.union
    weighed = any(getattr(args, k, None) is not None for k in ("material", "density", "material_map"))
    if not weighed:
        out.material_map = robot.get("material_map")
        out.recorded_material = recorded_material(robot)
    return out
