"""Human-readable reports, shaped like Inventor's iProperties Physical tab. Units always printed."""

from __future__ import annotations

import numpy as np

from .compare import Comparison
from .geometry.instances import copies, part_points
from .massprops import Analysis, displayed_tensor
from .plausibility import extents
from .requests import SURFACE_OPTIONS
from .units import (
    DEFAULT_PRODUCTS,
    DEFAULT_REPORT_UNITS,
    INERTIA_KG_M2,
    LENGTH_M,
    MASS_KG,
    PRODUCTS,
    REPORT_UNITS,
    inertia_label,
)

#: how the report names each products convention (from :data:`meshtumble.units.PRODUCTS`)
PRODUCTS_LABEL = {name: label for name, (_, label) in PRODUCTS.items()}

#: how the Part line says where the part's length unit came from (``Part.units_source``)
UNITS_SOURCE_LABEL = {"file": "(from the file)", "option": "(--units)", "default": "(default)"}

#: values smaller than this fraction of their quantity's scale are round-off and print as 0
ROUND_OFF = 1e-12


#: what the Part line adds when the solid is not the surface as it is (Part.method)
SOLID_METHOD_LABEL = {
    "united": "; solid: united by the winding rules (--union)",
    "hull": "; solid: its convex hull (--hull)",
    "shell": "; solid: a thin wall on the surface (--shell)",
    "filled": "; solid: its holes filled (--fill-holes)",
    "winding": "; solid: where its winding number is at least ½ (--solid winding)",
}


def _bound_label(bound: float | None, method: str) -> str:
    """What the Part line adds of a method's error bound (``Part.error_bound_rel``): a surface
    method's (``--hull``...) is always said, "not known" where it is None (its warning says why)."""
    if bound is None:
        return ", error bound not known (see the warning)" if method in SURFACE_OPTIONS else ""
    return f", error bound {bound:.2g} (relative)"


def _num(value: float, digits: int = 6, scale: float = 0.0) -> str:
    """``value`` to ``digits`` significant figures; round-off below ``ROUND_OFF·scale`` prints 0."""
    if abs(value) <= ROUND_OFF * abs(scale) or abs(value) < 1e-300:
        return "0"
    return f"{value:.{digits}g}"


def analysis_report(
    analysis: Analysis, report_units: str = DEFAULT_REPORT_UNITS, products: str = DEFAULT_PRODUCTS
) -> str:
    """The report of ``meshtumble analyze`` as text.

    Parameters
    ----------
    analysis : Analysis
    report_units : str
        A key of :data:`meshtumble.units.REPORT_UNITS`: the mass, length and inertia units of
        the report (kg-cm2 keeps lengths in the part's own unit); the report names them.
    products : str
        A key of :data:`meshtumble.units.PRODUCTS`: the sign convention of the printed products
        of inertia.
    """
    part, mat, p = analysis.part, analysis.material, analysis.properties
    units = REPORT_UNITS[report_units]
    length = units.length_for(part.units)
    to_len = LENGTH_M[length]
    mass_unit, to_mass = units.mass, MASS_KG[units.mass]
    inertia_scale = INERTIA_KG_M2[units.inertia]
    iu = inertia_label(units.inertia)
    size = float(np.ptp(part_points(part), axis=0).max())  # the part's largest extent, m
    source_label = UNITS_SOURCE_LABEL.get(getattr(part, "units_source", None) or "")
    units_from = f" {source_label}" if source_label else ""
    lines = [
        f"Part               {part.name}  ({part.source}; lengths in {part.units}{units_from})"
        + SOLID_METHOD_LABEL.get(getattr(part, "method", "exact"), "")
        + _bound_label(getattr(part, "error_bound_rel", None), getattr(part, "method", "exact")),
        *brep_lines(part),
        f"{'Tessellation' if part.brep else 'Mesh':<19}{len(part.faces) * copies(part)} triangles, "
        f"{part.bodies} bod{'y' if part.bodies == 1 else 'ies'}, "
        f"{'closed' if part.closed else 'open'}"
        + (f", {part.degenerate} degenerate ignored" if part.degenerate else "")
        + (brep_deflection(part) if part.brep else ""),
    ]
    lines += [f"Warning            {w}" for w in part.warnings]
    lines += [f"Note               {n}" for n in part.notes]
    lines += extents_lines(analysis, length, to_len)
    lines += [
        f"Material           {mat.name}  ({_num(mat.density / 1000.0)} g/cm³; {mat.source})",
        units.line(part.units),
    ]
    lines += parts_lines(analysis, mass_unit, to_mass, length, to_len, size)
    lines += [
        "",
        "General Properties",
        f"  Mass             {_num(p.mass / to_mass)} {mass_unit}",
        f"  Area             {_num(p.area / to_len**2)} {length}²",
        f"  Volume           {_num(p.volume / to_len**3)} {length}³",
        "  Center of Gravity  "
        + "   ".join(f"{a} {_num(c / to_len, scale=size / to_len)} {length}" for a, c in zip("XYZ", p.centroid)),
        "",
        f"Principal moments about the center of gravity ({iu})",
        "  " + "   ".join(f"I{k} {_num(m / inertia_scale)}" for k, m in enumerate(p.inventor_moments, 1)),
        "  Rotation to Principal  "
        + "   ".join(
            f"{a} {_num(d, 4, scale=1e3)} deg" for a, d in zip(("Rx", "Ry", "Rz"), p.rotation_to_principal_deg)
        ),
        "  (I1, I2, I3: principal axes nearest part x, y, z; R = Rz·Ry·Rx about the fixed part axes)",
        "  Ascending        "
        + "   ".join(_num(m / inertia_scale) for m in p.principal_moments)
        + f" {iu};  radii of gyration "
        + "   ".join(_num(k / to_len, 5) for k in p.radii_of_gyration)
        + f" {length}",
    ]
    lines += symmetry_lines(analysis)
    ref = analysis.reference
    tensors = [("Center of Gravity", p.inertia_centroid), ("Global (part origin)", p.inertia_origin)]
    if ref is not None and ref.about_point is not None and ref.inertia_about_point is not None:
        at = ", ".join(_num(c / to_len, scale=size / to_len) for c in ref.about_point)
        tensors.append((f"about the point ({at}) {length} (--about)", ref.inertia_about_point))
    frame = ""
    if ref is not None and ref.frame_rotation_deg is not None:
        angles = "   ".join(f"{a} {_num(d, 6)} deg" for a, d in zip(("Rx", "Ry", "Rz"), ref.frame_rotation_deg))
        lines += ["", f"Frame (--frame)    {angles}: every tensor below in the rotated axes (Rᵀ I R, R = Rz·Ry·Rx)"]
        frame = ", --frame axes"
    for title, tensor in tensors:
        shown = displayed_tensor(analysis.shown(tensor), products) / inertia_scale
        scale = np.abs(shown).max()
        lines += [
            "",
            f"Inertial properties, {title} ({iu}; {PRODUCTS_LABEL[products]}{frame})",
            f"  Ixx {_num(shown[0, 0], scale=scale)}",
            f"  Iyx {_num(shown[1, 0], scale=scale)}   Iyy {_num(shown[1, 1], scale=scale)}",
            f"  Izx {_num(shown[2, 0], scale=scale)}   Izy {_num(shown[2, 1], scale=scale)}   "
            f"Izz {_num(shown[2, 2], scale=scale)}",
        ]
    if (
        ref is not None
        and ref.axis_point is not None
        and ref.axis_direction is not None
        and ref.axis_moment is not None
    ):
        point = ", ".join(_num(c / to_len, scale=size / to_len) for c in ref.axis_point)
        direction = ", ".join(_num(d, scale=1.0) for d in ref.axis_direction)
        lines += [
            "",
            f"Moment of inertia about the line through ({point}) {length} along ({direction}) (--axis-line)",
            f"  I {_num(ref.axis_moment / inertia_scale)} {iu}",
        ]
    errors = analysis.tessellation_error()
    if errors:
        against = "the B-rep" if analysis.exact is None and part.brep is not None else "the exact solid"
        lines += [
            "",
            f"Tessellation error against {against} (relative): "
            + ", ".join(f"{k} {v:+.2e}" for k, v in errors.items()),
        ]
    return "\n".join(lines)


def extents_lines(analysis: Analysis, length: str, to_len: float) -> list[str]:
    """The part's bounding box in its own axes and along its principal axes, in ``length``."""
    box = extents(part_points(analysis.part), analysis.properties.centroid, analysis.properties.principal_axes)
    own = " x ".join(_num(e / to_len) for e in box["extents_m"])
    principal = " x ".join(_num(e / to_len) for e in box["principal_extents_m"])
    return [f"Extents            {own} {length} (part axes X, Y, Z); {principal} {length} along the principal axes"]


def brep_lines(part) -> list[str]:
    """The report's line on a part read from a B-rep: how its mass properties were integrated."""
    brep = part.brep
    if brep is None:
        return []
    return [
        f"B-rep              {_count(brep.solids, 'solid')}, {_count(brep.faces, 'face')}: mass properties "
        f"integrated exactly (OpenCASCADE BRepGProp, tolerance {brep.tolerance:.0e}, "
        f"volume error estimate {brep.error:.1e})"
    ]


def brep_deflection(part) -> str:
    """``", deflection 0.0112 mm, 5.73 deg"``: the tessellation's linear and angular deflection."""
    brep = part.brep
    to_len = LENGTH_M[part.units]
    angle = np.degrees(brep.angular_deflection)
    return f", deflection {_num(brep.linear_deflection / to_len, 3)} {part.units}, {angle:.3g} deg"


def parts_lines(
    analysis: Analysis, mass_unit: str, to_mass: float, length: str, to_len: float, size: float
) -> list[str]:
    """An assembly's parts table: each part's material, mass, share of the total and centre of
    gravity (assembly axes), in the report's units; nothing for one part."""
    rows = analysis.parts()
    if not rows:
        return []
    total = analysis.properties.mass
    width = max(len(r["name"]) for r in rows)
    lines = [
        "",
        f"Parts              {_count(len(analysis.components), 'part')}, "
        f"{_count(len(rows) - len(analysis.components), 'point mass')} "
        f"(mass, share of the total mass, centre of gravity in assembly axes)",
    ]
    for r in rows:
        material = r["material"]["name"] if r["material"] else "point mass"
        cog = "   ".join(f"{a} {_num(c / to_len, scale=size / to_len)}" for a, c in zip("XYZ", r["centroid_m"]))
        lines.append(
            f"  {r['name']:<{width}}  {material:<16}  {_num(r['mass_kg'] / to_mass):>10} {mass_unit}  "
            f"{100.0 * r['mass_kg'] / total:5.1f} %   CoG {cog} {length}"
        )
    return lines


def _count(n: int, noun: str) -> str:
    """``1 part``, ``2 parts``, ``0 point masses``."""
    return f"{n} {noun}" + ("" if n == 1 else "es" if noun.endswith("s") else "s")


def symmetry_lines(analysis: Analysis) -> list[str]:
    """What the report says of the part's symmetry (docs/stability.md §4)."""
    tol = f"{analysis.symmetry_tolerance:g}"
    if analysis.symmetry == "asymmetric":
        return [f"  Symmetry         asymmetric (no two principal moments equal within {tol}, relative)"]
    if analysis.symmetry == "spherical":
        return [
            f"  Symmetry         spherical: the three principal moments are equal within {tol} (relative);",
            "                   every axis is principal (shown: the part axes), so the axes are arbitrary;",
            "                   torque-free, ω stays constant in the body frame: never unstable, no flips",
        ]
    return [
        f"  Symmetry         axisymmetric: two principal moments are equal within {tol} (relative);",
        "                   the axes in the plane of the equal moments are arbitrary (shown: nearest the part axes);",
        "                   spun off the symmetry axis, ω precesses about it (free precession, neutrally stable,",
        "                   never unstable, no flips) at Ω = (I_s − I_p)/I_p · ω_s in the body frame",
        "                   (I_s about the symmetry axis, I_p the equal pair, ω_s the spin along the symmetry axis)",
    ]


def comparison_report(comparisons: list[Comparison]) -> str:
    """The ``--compare`` table: Inventor's value, ours, the difference and whether they agree."""
    width = max(len(c.quantity) for c in comparisons)
    scales: dict[str, float] = {}
    for c in comparisons:  # round-off is judged against the largest value of the same unit
        scales[c.unit] = max(scales.get(c.unit, 0.0), abs(c.ours))
    lines = [
        "",
        "Comparison with Inventor iProperties (agree: within half a unit of the last printed digit)",
        f"  {'quantity':<{width}}  {'Inventor':>12}  {'meshtumble':>14}  {'rel. diff':>10}  unit",
    ]
    for c in comparisons:
        rel = f"{c.relative:+.2e}" if c.relative is not None else "—"
        mark = "agrees" if c.agrees else "DISAGREES"
        lines.append(
            f"  {c.quantity:<{width}}  {c.printed:>12}  {_num(c.ours, 7, scale=scales[c.unit]):>14}  {rel:>10}  "
            f"{c.unit:<8} {mark} (±{_num(c.tolerance, 2)})"
        )
    agreed = sum(c.agrees for c in comparisons)
    lines.append(f"  {agreed} of {len(comparisons)} agree")
    return "\n".join(lines)
