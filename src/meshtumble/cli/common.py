"""Options shared by the subcommands that take a part and a material."""

from __future__ import annotations

import argparse

from ..options import SYMMETRY_RTOL
from ..units import LENGTH_M, REPORT_UNITS


#: what PART and --units mean when not given
DEFAULT_PART, DEFAULT_UNITS = "t-handle", "mm"


def add_part_args(parser: argparse.ArgumentParser, part_required: bool = True) -> None:
    """PART, ``--units``, ``--segments``, ``--material``, ``--density``.

    Their defaults are ``None`` so that a value given on the command line can be told from
    one left out (``simulate --config`` lets the former override the config);
    :func:`load_analysis` fills in :data:`DEFAULT_PART` and :data:`DEFAULT_UNITS`.
    """
    parser.add_argument(
        "part", nargs=None if part_required else "?", default=None,
        help="a mesh file (STL, OBJ, PLY, OFF, GLB, 3MF) or a built-in shape name"
             + ("" if part_required else f" (default: {DEFAULT_PART})"),
    )
    parser.add_argument("--units", choices=list(LENGTH_M), default=None,
                        help=f"length unit of the mesh file (default: {DEFAULT_UNITS})")
    parser.add_argument("--segments", type=int, default=None,
                        help="segments around each cylinder of a built-in shape")
    parser.add_argument("--material", default=None, help="material name (`meshtumble materials` lists them)")
    parser.add_argument("--density", default=None,
                        help="density with units, e.g. '4.51 g/cm^3', '4510 kg/m^3', '0.163 lb/in^3'")


def add_report_args(parser: argparse.ArgumentParser) -> None:
    """``--report-units``, ``--products`` and ``--symmetry-tol``."""
    parser.add_argument("--report-units", choices=list(REPORT_UNITS), default="kg-cm2",
                        help="units of the report, named by their inertia unit: kg-cm2 (default, as the "
                             "article and Inventor: kg, lengths in the part's unit), kg-mm2 (kg, mm), "
                             "g-mm2 (g, mm), kg-m2 (kg, m), lb-in2 (lb, in)")
    parser.add_argument("--products", choices=["tensor", "positive"], default="tensor",
                        help="sign convention of products of inertia in the report: tensor (Ixy = -∫xy dm, "
                             "default) or positive (+∫xy dm, as SolidWorks shows them)")
    parser.add_argument("--symmetry-tol", type=float, default=None, metavar="RTOL",
                        help=SYMMETRY_TOL_HELP)


#: help of ``--symmetry-tol`` (analyze and tumble through add_report_args; simulate adds it itself)
SYMMETRY_TOL_HELP = (f"principal moments equal within this relative tolerance make the part axisymmetric "
                     f"or spherical: free precession, no flips (default {SYMMETRY_RTOL:g})")


def load_analysis(args: argparse.Namespace):
    """Load the part named by ``args`` and compute its mass properties."""
    from ..geometry import load_part
    from ..massprops import analyze
    from ..materials import resolve_material
    from ..options import check_symmetry_tol

    symmetry_tol = check_symmetry_tol(getattr(args, "symmetry_tol", None))  # before any work
    material = resolve_material(args.material, args.density)
    # units None lets load_part take a unit the file declares (else its default, mm) and say so
    part = load_part(args.part or DEFAULT_PART, units=args.units, segments=args.segments,
                     weld_tol=getattr(args, "weld_tol", None), union=getattr(args, "union", False))
    return analyze(part, material, symmetry_tol=symmetry_tol)
