"""``meshtumble simulate``: torque-free tumbling of a part, written to a new run folder."""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

from ..names import AXES, METHODS
from ..options import DEFAULTS
from .common import SYMMETRY_TOL_HELP, add_part_args

HELP = "simulate a part's torque-free tumbling and write a run folder (CSV, plots, recording)"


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
        choices=METHODS,
        help=f"{', '.join(METHODS)} (default {DEFAULTS['method']}: Jacobi elliptic; euler is the article's)",
    )
    parser.add_argument("--rtol", type=float, help=f"relative tolerance of dop853 (default {DEFAULTS['rtol']:g})")
    parser.add_argument("--out", default="outputs", help="folder in which the run folder is made (default outputs/)")
    parser.add_argument("--plot-format", choices=["png", "jpg"], default="png", help="format of the plots")
    parser.add_argument("--no-record", action="store_true", help="do not write the Rerun recording tumble.rrd")
    parser.add_argument("--video", action="store_true", help="also render tumble.mp4 (24 fps)")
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
    parser.add_argument("--symmetry-tol", type=float, default=None, metavar="RTOL", help=SYMMETRY_TOL_HELP)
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


#: simulate's options that are RunOptions fields (same names); their argparse default is None
RUN_OPTION_ARGS = ("axis", "spin", "perturb", "duration", "dt", "method", "rtol")


def given_run_options(args: argparse.Namespace, names) -> dict:
    """The RunOptions fields among ``names`` that the command line gave (not left at None)."""
    return {name: getattr(args, name) for name in names if getattr(args, name, None) is not None}


def options_from_args(args: argparse.Namespace):
    """RunOptions from the command line, on top of ``--config`` if given.

    A config sets the part, the material and every simulation option; anything given on the
    command line as well overrides it (``--config c.toml --method rk4`` re-runs with RK4).
    """
    from ..options import RunOptions, parse_omega, read_run_config

    settings = {}
    if args.config:
        config = read_run_config(args.config)
        for note in config.notes:
            print(f"meshtumble: note: {note}", file=sys.stderr)
        if args.part is None:
            args.part, args.units = config.part, args.units or config.units
            args.segments = config.segments if args.segments is None else args.segments
            args._recorded_sha256 = config.sha256
        if args.material is None and args.density is None:
            args.material, args.density = _material_of_config(config)
        settings = dict(config.options)
        args._recorded_moments = config.principal_moments
        if args.symmetry_tol is None:
            args.symmetry_tol = config.symmetry_tol
    given = given_run_options(args, RUN_OPTION_ARGS)
    if args.omega:
        given["omega"] = parse_omega(args.omega)
    elif "axis" in given:
        settings.pop("omega", None)  # an axis on the command line replaces the config's ω vector
    return RunOptions(**{**settings, **given}).check()


def _material_of_config(config) -> tuple[str | None, str | None]:
    """(--material, --density) that reproduce a config's material: the library name if its
    density is the library's, else the recorded density."""
    from ..errors import MeshtumbleError
    from ..materials import find_material

    try:
        if config.material and find_material(config.material).density == config.density:
            return config.material, None
    except MeshtumbleError:
        pass
    return None, f"{config.density!r} kg/m^3"


def refuse_if_part_file_changed(args: argparse.Namespace) -> None:
    """On ``--config``, refuse a part file whose content hash differs from the recorded one
    (unless ``--allow-changed-part``), before anything is loaded or written."""
    from ..errors import MeshtumbleError
    from ..readers import check_regular_file
    from ..runs import file_sha256

    recorded = getattr(args, "_recorded_sha256", None)
    if recorded is None:
        return
    check_regular_file(args.part, "mesh file")
    try:
        ours = file_sha256(args.part)
    except OSError as exc:
        raise MeshtumbleError(f"{args.part}: cannot read: {exc.strerror or exc}") from None
    if ours != recorded:
        message = (
            f"{args.config}: the part {args.part} changed since the run (sha256 {ours[:12]}…, "
            f"recorded {recorded[:12]}…)"
        )
        if not args.allow_changed_part:
            raise MeshtumbleError(message + "; --allow-changed-part runs it anyway")
        print(f"meshtumble: warning: {message}; running it as --allow-changed-part asks", file=sys.stderr)


def warn_if_part_changed(args: argparse.Namespace, analysis) -> None:
    """On ``--config``, say so if the part's principal moments differ from the recorded ones."""
    import numpy as np

    recorded = getattr(args, "_recorded_moments", None)
    if recorded is None:
        return
    ours = analysis.properties.principal_moments
    change = float(np.max(np.abs(np.asarray(recorded, dtype=float) / ours - 1)))
    if change > 1e-9:
        print(
            f"meshtumble: warning: {args.config}: principal moments differ from the recorded ones "
            f"by {change:.1e} (relative): the part, its units, segments or material changed",
            file=sys.stderr,
        )


def spin_verdict(summary: dict) -> str:
    """The run's verdict in words: stability and flips, or free precession for a symmetric part."""
    symmetry = summary.get("symmetry", "asymmetric")
    if symmetry == "spherical":
        return "spherical part (three equal moments): ω stays constant in the body frame, no precession, no flips"
    if symmetry == "axisymmetric":
        rate = summary["precession_rate_rad_s"]
        period = f", period {2 * math.pi / abs(rate):.6g} s" if rate else ""
        return (
            f"axisymmetric part, L(0) nearest the {summary['nearest_axis']}: free precession, "
            f"neutrally stable, no flips; ω precesses about the symmetry axis at "
            f"Ω = (I_s − I_p)/I_p·ω_s = {rate:.6g} rad/s (body frame{period}); "
            f"axes in the equal-moment plane are arbitrary"
        )
    flips, interval = summary["flips"], summary["flip_interval_s"]
    return f"nearest the {summary['nearest_axis']} axis: {'stable' if summary['stable'] else 'unstable'}" + (
        f", flips every {interval:.6f} s (predicted 2K/λ), {flips} seen" if interval else f", {flips} flips"
    )


def human_summary(path, summary: dict) -> str:
    return "\n".join(
        [
            f"run folder      {path}",
            f"method          {summary['method']}, {summary['samples']} samples, {summary['duration_s']} s at "
            f"{summary['dt_s']} s, {summary['wall_s']:.3f} s wall",
            f"spin            {spin_verdict(summary)}",
            f"energy          {summary['energy_J']:.9g} J, max relative error {summary['max_rel_energy_error']:.2e}",
            f"|L|             {summary['angular_momentum_kg_m2_s']:.9g} kg·m²/s, max relative error "
            f"{summary['max_rel_momentum_error']:.2e}, "
            f"max drift of its direction {summary['max_momentum_angle_rad']:.2e} rad",
        ]
    )


def run(args: argparse.Namespace) -> int:
    from ..outputs import check_writable_dir
    from ..runs import simulate_part, timed, write_run
    from .common import load_analysis

    options = options_from_args(args)
    refuse_if_part_file_changed(args)
    check_writable_dir(args.out)
    analysis = load_analysis(args)
    warn_if_part_changed(args, analysis)
    sim, wall = timed(simulate_part, analysis, options, progress=progress_bar())
    path, summary = write_run(
        args.out,
        analysis,
        options,
        sim,
        wall=wall,
        record=not args.no_record,
        video=args.video,
        plot_format=args.plot_format,
    )
    if args.json:
        print(json.dumps({**summary, "run_folder": str(Path(path).resolve())}, indent=2, allow_nan=False))
    else:
        print(human_summary(path, summary))
    return 0
