"""``meshtumble simulate``: torque-free tumbling of a part, written to a new run folder."""

from __future__ import annotations

import argparse
import json
import sys

from ..names import AXES, METHODS
from .common import add_part_args

HELP = "simulate a part's torque-free tumbling and write a run folder (CSV, plots, recording)"


def add_run_args(parser: argparse.ArgumentParser) -> None:
    """Options shared with ``meshtumble tumble``: output folder, method, recording, video, plots."""

    parser.add_argument("--duration", type=float, default=20.0, help="simulated time, s (default 20)")
    parser.add_argument("--dt", type=float, default=0.001,
                        help="output sample spacing, s (the step of fixed-step methods; default 0.001)")
    parser.add_argument("--method", choices=METHODS, default="exact",
                        help="exact (Jacobi elliptic, default), splitting, rk4, dop853 or euler (the article's)")
    parser.add_argument("--rtol", type=float, default=1e-12, help="relative tolerance of dop853")
    parser.add_argument("--out", default="outputs", help="folder in which the run folder is made (default outputs/)")
    parser.add_argument("--plot-format", choices=["png", "jpg"], default="png", help="format of the plots")
    parser.add_argument("--no-record", action="store_true", help="do not write the Rerun recording tumble.rrd")
    parser.add_argument("--video", action="store_true", help="also render tumble.mp4 (24 fps)")
    parser.add_argument("--json", action="store_true", help="print summary.json instead of the human summary")


def add_args(parser: argparse.ArgumentParser) -> None:
    add_part_args(parser, part_required=False)
    parser.add_argument("--config", default=None, help="re-run the config.toml of an earlier run")
    parser.add_argument("--axis", choices=AXES, default="intermediate",
                        help="spin axis: min | intermediate | max principal axis, or x | y | z of the part")
    parser.add_argument("--spin", type=float, default=4.0, help="spin rate about --axis, rad/s (default 4)")
    parser.add_argument("--perturb", type=float, default=0.1,
                        help="rate about each of the other two axes, rad/s (default 0.1)")
    parser.add_argument("--omega", default=None, help="explicit initial ω 'wx,wy,wz' in part axes, rad/s")
    add_run_args(parser)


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


def options_from_args(args: argparse.Namespace):
    """RunOptions from the command line, or from ``--config`` (which also sets the part)."""
    from ..runs import RunOptions, parse_omega

    if args.config:
        from ..compare import load_reference

        config = load_reference(args.config)
        part, material, sim = config.get("part", {}), config.get("material", {}), config.get("simulation", {})
        args.part = part.get("source", args.part)
        args.units = part.get("units", args.units)
        args.segments = part.get("segments", args.segments)
        args.material, args.density = _material_of_config(material, args.config)
        omega = sim.get("omega")  # an explicit --omega; omega0_part_rad_s is the record of the result
        return RunOptions(axis=sim.get("axis", "intermediate"), spin=sim.get("spin", 4.0),
                          perturb=sim.get("perturb", 0.1), omega=tuple(omega) if omega else None,
                          duration=sim.get("duration", 20.0), dt=sim.get("dt", 0.001),
                          method=sim.get("method", "exact"), rtol=sim.get("rtol", 1e-12)).check()
    omega = parse_omega(args.omega) if args.omega else None
    return RunOptions(axis=args.axis, spin=args.spin, perturb=args.perturb, omega=omega,
                      duration=args.duration, dt=args.dt, method=args.method, rtol=args.rtol).check()


def _material_of_config(material: dict, path: str) -> tuple[str | None, str | None]:
    """(--material, --density) that reproduce a config's material: the library name if its
    density is the library's, else the recorded density."""
    from ..errors import MeshtumbleError
    from ..materials import find_material

    if "density_kg_m3" not in material:
        raise MeshtumbleError(f"{path}: [material] has no density_kg_m3")
    density = float(material["density_kg_m3"])
    try:
        if find_material(material.get("name", "")).density == density:
            return material["name"], None
    except MeshtumbleError:
        pass
    return None, f"{density!r} kg/m^3"


def human_summary(path, summary: dict) -> str:
    flips = summary["flips"]
    interval = summary["flip_interval_s"]
    return "\n".join([
        f"run folder      {path}",
        f"method          {summary['method']}, {summary['samples']} samples, {summary['duration_s']} s at "
        f"{summary['dt_s']} s, {summary['wall_s']:.3f} s wall",
        f"spin            nearest the {summary['nearest_axis']} axis: {'stable' if summary['stable'] else 'unstable'}"
        + (f", flips every {interval:.6f} s (predicted 2K/λ), {flips} seen" if interval else f", {flips} flips"),
        f"energy          {summary['energy_J']:.9g} J, max relative error {summary['max_rel_energy_error']:.2e}",
        f"|L|             {summary['angular_momentum_kg_m2_s']:.9g} kg·m²/s, max relative error "
        f"{summary['max_rel_momentum_error']:.2e}, max drift of its direction {summary['max_momentum_angle_rad']:.2e} rad",
    ])


def run(args: argparse.Namespace) -> int:
    from ..outputs import check_writable_dir
    from ..runs import simulate_part, timed, write_run
    from .common import load_analysis

    options = options_from_args(args)
    check_writable_dir(args.out)
    analysis = load_analysis(args)
    sim, wall = timed(simulate_part, analysis, options, progress=progress_bar())
    path, summary = write_run(args.out, analysis, options, sim, wall_s=wall, record=not args.no_record,
                              video=args.video, plot_format=args.plot_format)
    print(json.dumps(summary, indent=2) if args.json else human_summary(path, summary))
    return 0
