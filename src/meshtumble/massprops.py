"""The mass-properties stage: a part and a material in, an :class:`Analysis` out."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from .assembly import Assembly
from .core.inertia import (
    classify_symmetry,
    inventor_principal,
    physical_violation,
    principal_frame,
    rotation_to_principal_deg,
)
from .core.solids import ExactSolid
from .core.triangles import MassProperties, properties_from_integrals
from .errors import MeshtumbleError
from .geometry import Part
from .materials import Material
from .options import SYMMETRY_RTOL, check_symmetry_tol
from .requests import PartSpec
from .shapes import exact_solid
from .units import PRODUCTS


@dataclass(frozen=True)
class Analysis:
    """A part's mass properties for one material.

    Attributes
    ----------
    part : Part
    material : Material
    properties : MassProperties
        SI, part coordinates, products in the tensor convention.
    exact : ExactSolid or None
        The untessellated solid of a built-in shape, of the dimensions the part was built with
        (:func:`meshtumble.shapes.exact_solid`), to report the tessellation error; else None.
    symmetry : {"asymmetric", "axisymmetric", "spherical"}
        Whether two or three principal moments are equal within ``symmetry_tolerance``
        (:func:`~meshtumble.core.inertia.classify_symmetry`). The principal axes in the plane of
        equal moments are then arbitrary (chosen nearest the part axes), and the part precesses
        freely instead of flipping (physics.md §10).
    symmetry_tolerance : float
        Relative tolerance of that judgement (``--symmetry-tol``).
    assembly : Assembly or None
        For an assembly: its placed components and point masses (``part`` is then their meshes
        merged, in assembly coordinates, and ``properties`` the totals); None for one part.
    """

    part: Part
    material: Material
    properties: MassProperties
    exact: ExactSolid | None = None
    symmetry: str = "asymmetric"
    symmetry_tolerance: float = SYMMETRY_RTOL
    assembly: Assembly | None = None

    def tessellation_error(self) -> dict[str, float] | None:
        """Relative error of the mesh against the exact solid: volume, area, Ixx, Iyy, Izz."""
        if self.exact is None:
            return None
        p, e = self.properties, self.exact
        mesh_moments = p.inertia_centroid.diagonal()
        exact_moments = e.inertia_centroid(p.density).diagonal()
        errors = {"volume": p.volume / e.volume - 1.0, "area": p.area / e.area - 1.0}
        errors.update({f"I{a}{a}": float(m / x - 1.0) for a, m, x in zip("xyz", mesh_moments, exact_moments)})
        return errors

    def to_dict(self) -> dict:
        """The ``--json`` object: SI throughout, products in the tensor convention."""
        p, part = self.properties, self.part
        return {
            "file": part.source,
            "part": part.name,
            "units": part.units,
            "units_source": getattr(part, "units_source", None),
            "material": {
                "name": self.material.name,
                "density_kg_m3": self.material.density,
                "source": self.material.source,
            },
            "mesh": {
                "triangles": int(len(part.faces)),
                "vertices": int(len(part.vertices)),
                "bodies": part.bodies,
                "closed": part.closed,
                "inverted_fixed": part.inverted_fixed,
                "degenerate": part.degenerate,
                "warnings": list(part.warnings),
            },
            "products_convention": "tensor (Ixy = -∫ x y dm)",
            "volume_m3": p.volume,
            "area_m2": p.area,
            "mass_kg": p.mass,
            "centroid_m": p.centroid.tolist(),
            "inertia_centroid_kg_m2": p.inertia_centroid.tolist(),
            "inertia_origin_kg_m2": p.inertia_origin.tolist(),
            "principal_moments_kg_m2": p.principal_moments.tolist(),
            "principal_axes": p.principal_axes.tolist(),
            "radii_of_gyration_m": p.radii_of_gyration.tolist(),
            "inventor_principal_moments_kg_m2": p.inventor_moments.tolist(),
            "rotation_to_principal_deg": p.rotation_to_principal_deg.tolist(),
            "rotation_convention": "R = Rz·Ry·Rx about fixed part axes; columns are the axes of I1, I2, I3",
            "symmetry": self.symmetry,
            "symmetry_tolerance": self.symmetry_tolerance,
            "tessellation_error": self.tessellation_error(),
        }


def analyze(part: Part, material: Material, symmetry_tol: float | None = None) -> Analysis:
    """Mass properties of ``part`` made of ``material``; exact reference for built-in shapes.

    From ``part.integrals``, which :func:`~meshtumble.geometry.load_part` has already summed
    during its checks (no second pass over the faces).

    Parameters
    ----------
    part : Part
    material : Material
    symmetry_tol : float, optional
        Principal moments equal within this relative tolerance make the part axisymmetric or
        spherical (default :data:`~meshtumble.options.SYMMETRY_RTOL`, 1e-6). The moments are
        reported as integrated; only the axes in a plane of equal moments are re-chosen, nearest
        the part axes (the tessellation noise would otherwise pick them).

    Raises
    ------
    MeshtumbleError
        When the principal moments are not those of a real body (a moment not positive, or
        ``I1 + I2 < I3`` beyond round-off, see :func:`~meshtumble.core.inertia.physical_violation`):
        a closed surface that intersects itself encloses regions of negative signed volume.
    """
    with np.errstate(all="ignore"):  # under- and overflow are refused just below
        properties = properties_from_integrals(part.integrals, material.density)
    check_finite_properties(part, material, properties)
    violation = physical_violation(properties.principal_moments)
    if violation is not None:
        where = part.source if part.source != "built-in" else part.name
        listed = ", ".join(f"{m:.6g}" for m in properties.principal_moments)
        raise MeshtumbleError(
            f"{where}: not a physically valid solid: principal moments I1, I2, I3 = "
            f"{listed} kg·m² ({violation}); the surface probably intersects itself"
        )
    tolerance = check_symmetry_tol(symmetry_tol)
    symmetry, _ = classify_symmetry(properties.principal_moments, tolerance)
    if symmetry != "asymmetric":
        moments, axes = principal_frame(properties.inertia_centroid, equal_rtol=tolerance)
        inventor_moments, inventor_axes = inventor_principal(moments, axes)
        properties = dataclasses.replace(
            properties,
            principal_moments=moments,
            principal_axes=axes,
            inventor_moments=inventor_moments,
            rotation_to_principal_deg=rotation_to_principal_deg(inventor_axes),
        )
    # a built-in shape's own dimensions (BuiltinPart.parameters) give its exact solid
    exact = exact_solid(part)
    return Analysis(
        part=part,
        material=material,
        properties=properties,
        exact=exact,
        symmetry=symmetry,
        symmetry_tolerance=tolerance,
    )


#: a part's volume above this (m³; the Earth's is 1e21) means its coordinates are not lengths
MAX_VOLUME = 1e30
#: mass properties must lie within these magnitudes (kg, kg·m²): far beyond any part, far from
#: where products and squares of them under- or overflow
FINITE_RANGE = (1e-150, 1e150)


def check_finite_properties(part: Part, material: Material, properties: MassProperties) -> None:
    """Refuse a density that makes the mass or the moments of inertia underflow or overflow."""
    from .options import fmt

    low, high = FINITE_RANGE
    arrays = (
        properties.principal_moments,
        properties.inertia_centroid,
        properties.inertia_origin,
        properties.centroid,
        properties.radii_of_gyration,
    )
    finite = all(np.all(np.isfinite(x)) for x in arrays)
    moments = np.abs(properties.principal_moments)
    if finite and low <= properties.mass <= high and np.all(moments <= high) and np.all(moments >= low**2):
        return
    where = part.source if part.source != "built-in" else part.name
    volume = float(properties.volume)
    if not (np.isfinite(volume) and volume <= MAX_VOLUME) or (
        not np.isfinite(properties.inertia_centroid).all() and np.isfinite(properties.mass)
    ):
        raise MeshtumbleError(
            f"{where}: volume {fmt(volume)} m³, its moments of inertia out of the floating-point "
            f"range: coordinates too large to use; check --units"
        )
    raise MeshtumbleError(
        f"{where}: density {fmt(float(material.density))} kg/m³ gives a mass of {fmt(float(properties.mass))} kg "
        f"(volume {fmt(float(properties.volume))} m³), outside [{fmt(low)}, {fmt(high)}] kg: "
        f"check the density and its unit"
    )


def products_sign(convention: str) -> float:
    """Factor turning tensor-convention products into ``convention`` (a key of
    :data:`meshtumble.units.PRODUCTS`)."""
    return PRODUCTS[convention][0]


def displayed_tensor(inertia: np.ndarray, convention: str) -> np.ndarray:
    """``inertia`` (tensor convention) with its off-diagonal terms in ``convention``."""
    shown = inertia * products_sign(convention)
    np.fill_diagonal(shown, inertia.diagonal())
    return shown


def analyze_part(spec: PartSpec, material: Material, symmetry_tol: float | None = None) -> Analysis:
    """Load the part ``spec`` names and compute its mass properties: the analysis stage's one
    entry point (``analyze``, ``simulate`` and ``tumble`` all start here).

    The symmetry tolerance is checked before any work is done.
    """
    from .geometry import load_part

    check_symmetry_tol(symmetry_tol)
    # units None lets load_part take a unit the file declares (else its default, mm) and say so
    part = load_part(spec.source, units=spec.units, segments=spec.segments, weld_tol=spec.weld_tol, union=spec.union)
    return analyze(part, material, symmetry_tol=symmetry_tol)
