"""Options shared by the subcommands that take a part and a material, and their conversion into
typed requests (:class:`~meshtumble.requests.PartSpec`, a material, a symmetry tolerance)."""

from __future__ import annotations

import argparse
import sys

from ..core.tolerances import SYMMETRY_RTOL, WELD_TOLERANCE
from ..requests import DEFAULT_PART, PartSpec
from ..units import DEFAULT_PRODUCTS, DEFAULT_REPORT_UNITS, DEFAULT_UNITS, LENGTH_M, PRODUCTS, REPORT_UNITS


def add_part_args(parser: argparse.ArgumentParser, part_required: bool = True) -> None:
    """PART and the part options (:func:`add_part_options`).

    Their defaults are ``None`` so that a value given on the command line can be told from
    one left out (``simulate --config`` lets the former override the config);
    :func:`part_spec` fills in :data:`~meshtumble.requests.DEFAULT_PART`.
    """
    parser.add_argument(
        "part",
        nargs=None if part_required else "?",
        default=None,
        help="a mesh file (STL, OBJ, PLY, OFF, GLB, 3MF), a CAD file (STEP, IGES, BREP) or a built-in shape name"
        + ("" if part_required else f" (default: {DEFAULT_PART})"),
    )
    add_part_options(parser)


def add_part_options(parser: argparse.ArgumentParser, built_in: bool = True) -> None:
    """The options of how a part is read and what it is made of, the same in every command:
    ``--units``, ``--segments`` (with ``built_in``: a command that takes built-in shapes),
    ``--weld-tol``, ``--union``, ``--hull``, ``--shell``, ``--fill-holes`` (:func:`add_surface_options`),
    ``--deflection``, ``--material``, ``--density``, ``--material-map``."""
    parser.add_argument(
        "--units",
        choices=list(LENGTH_M),
        default=None,
        help=f"length unit of the mesh file (default: the unit the file declares, "
        f"3MF's or glTF's metres, else {DEFAULT_UNITS})",
    )
    if built_in:
        parser.add_argument(
            "--segments", type=int, default=None, help="segments around each cylinder of a built-in shape"
        )
    parser.add_argument(
        "--weld-tol",
        type=_fraction,
        default=None,
        metavar="FRACTION",
        help=f"merge the ends of unpaired edges closer than this fraction of the part's "
        f"bounding-box diagonal (default {WELD_TOLERANCE:g}; 0 welds only "
        f"identical points)",
    )
    parser.add_argument(
        "--union",
        action="store_true",
        default=None,
        help="take the solid where surfaces cross or bodies overlap, by the winding rules (manifold3d's boolean "
        "union), instead of counting their common volume twice",
    )
    parser.add_argument(
        "--strict",
        action="store_true",
        default=None,
        help="refuse a part whose surfaces cross or whose bodies overlap (by default: measured and warned)",
    )
    add_surface_options(parser)
    parser.add_argument(
        "--deflection",
        type=_deflection,
        default=None,
        metavar="LINEAR[,ANGULAR]",
        help="tessellation of a STEP/IGES/BREP file, with units, e.g. '0.01 mm' or '0.01 mm,3 deg' "
        "(default: 1e-4 of its bounding-box diagonal, 0.1 rad); its mass properties are exact whatever it is",
    )
    parser.add_argument(
        "--material",
        default=None,
        help="material name (`meshtumble materials` lists them); a built-in shape has its own by default, "
        "a file needs --material or --density",
    )
    parser.add_argument(
        "--density", default=None, help="density with units, e.g. '4.51 g/cm^3', '4510 kg/m^3', '0.163 lb/in^3'"
    )
    parser.add_argument(
        "--material-map",
        default=None,
        metavar="GLOB=MATERIAL,...",
        help="materials of a scene file's named objects, e.g. 'insert*=steel,*=al6061' (first match wins); "
        "for an assembly, --material/--density are the default of parts that name none",
    )


def add_surface_options(parser: argparse.ArgumentParser) -> None:
    """``--hull``, ``--shell THICKNESS``, ``--fill-holes [MAX_SIZE]`` and ``--solid winding``: how a
    surface that is not a clean solid gets mass properties (one at most; :func:`surface_method`
    reads them)."""
    parser.add_argument(
        "--hull",
        action="store_true",
        default=None,
        help="the mass properties of the mesh's convex hull (MuJoCo's inertia=\"convex\"), whatever the surface",
    )
    parser.add_argument(
        "--shell",
        type=_length("--shell"),
        default=None,
        metavar="THICKNESS",
        help="take the surface as a thin wall of this thickness, with its unit, e.g. '1.5 mm': mass ρ·t·A "
        "(sheet metal, a scanned skin, a visual mesh)",
    )
    parser.add_argument(
        "--fill-holes",
        type=_length("--fill-holes"),
        nargs="?",
        const=FILL_HOLES_DEFAULT,
        default=None,
        metavar="MAX_SIZE",
        help="close the holes whose rim fits in MAX_SIZE, with its unit (default: 1%% of the part's diagonal); "
        "the volume added is the error bound",
    )
    parser.add_argument(
        "--solid",
        choices=("winding",),
        default=None,
        help="winding: the solid where the surface's generalized winding number is at least 1/2 in magnitude "
        "(libigl's fast winding number): holes, self-crossings and inverted pieces; the error bound is "
        "the volume not resolved near the holes",
    )


#: what ``--fill-holes`` given without MAX_SIZE holds: the default size (a fraction of the part's diagonal)
FILL_HOLES_DEFAULT = -1.0


def _length(option: str):
    """An argparse type: a positive length with its unit, in metres (:func:`meshtumble.units.parse_length`)."""
    from ..units import parse_length

    def parse(text: str) -> float:
        try:
            return parse_length(text, option)
        except ValueError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    return parse


def surface_method(args: argparse.Namespace):
    """The :class:`~meshtumble.requests.SurfaceMethod` ``--hull``, ``--shell``, ``--fill-holes`` or
    ``--solid`` ask for (None: none); two of them refused in one line."""
    from ..errors import MeshtumbleError
    from ..requests import SurfaceMethod

    given = {
        "hull": bool(getattr(args, "hull", None)),
        "shell": getattr(args, "shell", None) is not None,
        "filled": getattr(args, "fill_holes", None) is not None,
        "winding": getattr(args, "solid", None) == "winding",
    }
    chosen = [name for name, on in given.items() if on]
    if len(chosen) > 1:
        options = " and ".join(SurfaceMethod(name).option for name in chosen)
        raise MeshtumbleError(f"{options} are different ways to make the solid: choose one")
    if not chosen:
        return None
    hole = getattr(args, "fill_holes", None)
    return SurfaceMethod(
        chosen[0],
        thickness=getattr(args, "shell", None),
        max_hole=None if hole is None or hole == FILL_HOLES_DEFAULT else hole,
    )


def _deflection(text: str):
    """A :class:`~meshtumble.requests.Deflection` for ``--deflection``."""
    from ..requests import Deflection
    from ..units import parse_deflection

    try:
        linear, angular = parse_deflection(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return Deflection(linear, angular)


def _fraction(text: str) -> float:
    """A float in [0, 1) for ``--weld-tol``."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not 0.0 <= value < 1.0:
        raise argparse.ArgumentTypeError(f"must be a fraction in [0, 1), got {text}")
    return value


#: help of ``--symmetry-tol`` (analyze and tumble through add_report_args; simulate adds it itself)
SYMMETRY_TOL_HELP = (
    f"principal moments equal within this relative tolerance make the part axisymmetric "
    f"or spherical: free precession, no flips (default {SYMMETRY_RTOL:g})"
)


def add_symmetry_arg(parser: argparse.ArgumentParser) -> None:
    """``--symmetry-tol``."""
    parser.add_argument("--symmetry-tol", type=float, default=None, metavar="RTOL", help=SYMMETRY_TOL_HELP)


def add_report_args(parser: argparse.ArgumentParser) -> None:
    """``--report-units``, ``--products`` and ``--symmetry-tol``."""
    parser.add_argument(
        "--report-units",
        choices=list(REPORT_UNITS),
        default=DEFAULT_REPORT_UNITS,
        help="units of the report, named by their inertia unit: kg-cm2 (default, as the "
        "article and Inventor: kg, lengths in the part's unit), kg-mm2 (kg, mm), "
        "g-mm2 (g, mm), kg-m2 (kg, m), lb-in2 (lb, in)",
    )
    parser.add_argument(
        "--products",
        choices=list(PRODUCTS),
        default=DEFAULT_PRODUCTS,
        help="sign convention of products of inertia in the report: tensor (Ixy = -∫xy dm, "
        "default) or positive (+∫xy dm, as SolidWorks shows them)",
    )
    add_symmetry_arg(parser)


def checked_material_map(material_map: str | None) -> str | None:
    """``--material-map`` as given, refused in one line when it names nothing."""
    if material_map is not None and not material_map.strip(" ,"):
        from ..errors import MeshtumbleError

        raise MeshtumbleError(f"--material-map {material_map!r}: empty (give GLOB=MATERIAL,...)")
    return material_map


def part_spec(args: argparse.Namespace) -> PartSpec:
    """The :class:`~meshtumble.requests.PartSpec` the part arguments ask for."""
    material_map = checked_material_map(getattr(args, "material_map", None))
    return PartSpec(
        source=args.part or DEFAULT_PART,
        units=args.units,
        segments=args.segments,
        weld_tol=getattr(args, "weld_tol", None),
        union=bool(getattr(args, "union", False)),
        strict=bool(getattr(args, "strict", False)),
        material_map=material_map,
        deflection=getattr(args, "deflection", None),
        surface=surface_method(args),
    )


def load_analysis(args: argparse.Namespace, reference=None):
    """The part named by ``args`` and its mass properties (``massprops.analyze_part``).

    The arguments are converted once (part spec, symmetry tolerance, then material, each refused
    in one line before any work) and the analysis stage is called once. The material follows the
    one rule of every command (:func:`material_of`). ``reference`` (a
    :class:`~meshtumble.requests.ReferenceSpec`) asks for the inertia about a point, frame or line.
    """
    from ..limits import check_symmetry_tol
    from ..massprops import analyze_part

    symmetry_tol = check_symmetry_tol(getattr(args, "symmetry_tol", None))  # before any work
    spec = part_spec(args)
    return analyze_part(spec, material_of(args, spec), symmetry_tol, reference=reference)


def material_of(args: argparse.Namespace, spec: PartSpec):
    """The material ``--material``/``--density`` give, else a built-in shape's own
    (:func:`meshtumble.materials.part_material`, refused in one line for a file); None for an
    assembly (a TOML, or a scene file with ``--material-map``) given neither: its parts name
    their own."""
    from ..materials import part_material
    from ..requests import is_assembly_file

    if args.material is None and args.density is None and (is_assembly_file(spec.source) or spec.material_map):
        return None
    return part_material(spec.source, args.material, args.density)


def print_notes(kind: str, messages) -> None:
    """Each of ``messages`` as ``meshtumble: <kind>: <message>`` on standard error."""
    for message in messages:
        print(f"meshtumble: {kind}: {message}", file=sys.stderr)
