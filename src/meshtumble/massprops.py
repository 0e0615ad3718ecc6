"""The mass-properties stage: a part and a material (or an assembly) in, an :class:`Analysis` out.

:func:`analyze_part` is the one entry point: a plain part goes to :func:`analyze`, an assembly
(:func:`meshtumble.assembly.load`) to :func:`analyze_assembly`, whose totals come from
:mod:`meshtumble.core.assembly`. A :class:`~meshtumble.requests.ReferenceSpec` adds the inertia
about a point, in a rotated frame or about a line (:class:`Reference`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .core.assembly import Reference, combine, reference
from .core.brep import combined
from .core.inertia import (
    classify_symmetry,
    inventor_principal,
    physical_violation,
    principal_frame,
    rotation_to_principal_deg,
)
from .core.solids import ExactSolid
from .core.tolerances import SYMMETRY_RTOL
from .core.triangles import MassProperties, properties_from_integrals, properties_from_totals, summed_integrals
from .errors import MeshtumbleError
from .geometry import Part
from .geometry.instances import copies, part_points
from .limits import check_symmetry_tol
from .materials import Material, part_material
from .plausibility import Spread, extents, with_mass_warnings
from .requests import SURFACE_OPTIONS, PartSpec, ReferenceSpec, is_assembly_file
from .shapes import exact_solid
from .units import LENGTH_M, PRODUCTS

if TYPE_CHECKING:  # the loaders are imported only when an assembly is asked for
    from .assembly import Assembly


def reference_for(properties: MassProperties, units: str, spec: ReferenceSpec) -> Reference:
    """The :class:`~meshtumble.core.assembly.Reference` that ``spec`` asks for (its lengths in
    ``units``, a key of :data:`meshtumble.units.LENGTH_M`), from the totals ``properties``."""
    to_m = LENGTH_M[units]
    line = spec.axis_line
    return reference(
        properties.inertia_centroid,
        properties.mass,
        properties.centroid,
        about=None if spec.about is None else np.asarray(spec.about, dtype=float) * to_m,
        frame_deg=spec.frame_deg,
        axis_point=None if line is None else np.asarray(line[:3], dtype=float) * to_m,
        axis_direction=None if line is None else line[3:],
    )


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
        freely instead of flipping (docs/stability.md §4).
    symmetry_tolerance : float
        Relative tolerance of that judgement (``--symmetry-tol``).
    assembly : Assembly or None
        For an assembly: its placed components and point masses (``part`` is then their meshes
        merged, in assembly coordinates, and ``properties`` the totals); None for one part.
    components : tuple of MassProperties
        For an assembly: each component's own properties (assembly axes), in its order.
    reference : Reference or None
        The inertia about a point, in a frame, about a line, if asked for (``analyze --about``...).
    spec : PartSpec or None
        How the part was asked for and read (:func:`analyze_part`'s request: ``--weld-tol``,
        ``--union``...), so that a run's ``config.toml`` records every option that changed a
        number; None when the part was analyzed directly (:func:`analyze`).
    robot : dict or None
        For a link of a robot description: the ``[robot]`` table its run's ``config.toml``
        records (:func:`meshtumble.robots.replay.robot_record`); None otherwise.
    """

    part: Part
    material: Material
    properties: MassProperties
    exact: ExactSolid | None = None
    symmetry: str = "asymmetric"
    symmetry_tolerance: float = SYMMETRY_RTOL
    assembly: Assembly | None = None
    components: tuple[MassProperties, ...] = ()
    reference: Reference | None = None
    spec: PartSpec | None = None
    robot: dict | None = None

    def tessellation_error(self) -> dict[str, float] | None:
        """Relative error of the mesh against the exact solid: volume, area, Ixx, Iyy, Izz.

        For a built-in shape, its mesh's properties against its closed form; for a part read from
        a B-rep, its tessellation's (the mesh recordings and exports use) against the B-rep's
        (the properties reported). None when there is no exact solid."""
        p = self.properties
        if self.exact is not None:
            e = self.exact
            mesh = (p.volume, p.area, p.inertia_centroid.diagonal())
            exact = (e.volume, e.area, e.inertia_centroid(p.density).diagonal())
        elif self.part.brep is not None:  # geometry against geometry (unit density: an assembly's
            with np.errstate(all="ignore"):  # materials and point masses do not enter)
                m = properties_from_integrals(self.part.integrals)
                x = properties_from_integrals(self.part.brep.integrals)
            mesh = (m.volume, m.area, m.inertia_centroid.diagonal())
            exact = (x.volume, x.area, x.inertia_centroid.diagonal())
        else:
            return None
        errors = {"volume": float(mesh[0] / exact[0] - 1.0), "area": float(mesh[1] / exact[1] - 1.0)}
        errors.update({f"I{a}{a}": float(m / x - 1.0) for a, m, x in zip("xyz", mesh[2], exact[2])})
        return errors

    def brep_block(self) -> dict | None:
        """The JSON's ``brep``: how the exact B-rep integration and the tessellation were made, SI;
        None for a mesh."""
        brep = self.part.brep
        if brep is None:
            return None
        return {
            "method": brep.method,
            "solids": brep.solids,
            "faces": brep.faces,
            "tolerance": brep.tolerance,
            "error_estimate": brep.error,
            "linear_deflection_m": brep.linear_deflection,
            "angular_deflection_rad": brep.angular_deflection,
        }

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
                "triangles": int(len(part.faces)) * copies(part),
                "vertices": int(len(part.vertices)) * copies(part),
                "bodies": part.bodies,
                "closed": part.closed,
                "inverted_fixed": part.inverted_fixed,
                "degenerate": part.degenerate,
                "warnings": list(part.warnings),
                "notes": list(part.notes),
            },
            **extents(part_points(part), p.centroid, p.principal_axes),
            "method": part.method,
            # a surface method's bound is always said: null where it is not known (its warning says why)
            **(
                {"error_bound_rel": part.error_bound_rel}
                if part.error_bound_rel is not None or part.method in SURFACE_OPTIONS
                else {}
            ),
            "overlap_m3": float(part.brep.overlap) if part.brep is not None else _finite_or_none(part.overlap),
            "products_convention": "tensor (Ixy = -∫ x y dm)",
            "volume_m3": p.volume,
            "area_m2": p.area,
            "mass_kg": p.mass,
            "centroid_m": p.centroid.tolist(),
            "inertia_centroid_kg_m2": self.shown(p.inertia_centroid).tolist(),
            "inertia_origin_kg_m2": self.shown(p.inertia_origin).tolist(),
            "principal_moments_kg_m2": p.principal_moments.tolist(),
            "principal_axes": p.principal_axes.tolist(),
            "radii_of_gyration_m": p.radii_of_gyration.tolist(),
            "inventor_principal_moments_kg_m2": p.inventor_moments.tolist(),
            "rotation_to_principal_deg": p.rotation_to_principal_deg.tolist(),
            "rotation_convention": "R = Rz·Ry·Rx about fixed part axes; columns are the axes of I1, I2, I3",
            "symmetry": self.symmetry,
            "symmetry_tolerance": self.symmetry_tolerance,
            "tessellation_error": self.tessellation_error(),
            **({"brep": self.brep_block()} if self.part.brep is not None else {}),
            **({"parts": self.parts()} if self.assembly is not None else {}),
            **({} if self.reference is None else self.reference.to_dict()),
        }

    def shown(self, tensor: np.ndarray) -> np.ndarray:
        """``tensor`` (part axes, kg·m²) in the frame of ``--frame`` if one was asked for."""
        return tensor if self.reference is None else self.reference.shown(tensor)

    def parts(self) -> list[dict]:
        """The JSON's ``parts``: each component, then each point mass (volume 0, material None),
        SI, assembly axes (tensors in the ``--frame``); empty for one part."""
        if self.assembly is None:
            return []
        rows: list[tuple] = [
            (c.name, {"name": c.material.name, "density_kg_m3": c.material.density}, p.volume, p.mass)
            + (p.centroid, p.inertia_centroid)
            for c, p in zip(self.assembly.components, self.components)
        ]
        rows += [
            (m.name, None, 0.0, float(m.mass), np.asarray(m.at, float), np.zeros((3, 3)))
            for m in self.assembly.point_masses
        ]
        keys = ("name", "material", "volume_m3", "mass_kg", "centroid_m", "inertia_centroid_kg_m2")
        found = [dict(zip(keys, (*row[:4], row[4].tolist(), self.shown(row[5]).tolist()))) for row in rows]
        for entry, component in zip(found, self.assembly.components):
            if component.part.color is not None:  # the file's own color (STEP, IGES products)
                entry["color_rgb"] = list(component.part.color)
        return found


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
        spherical (default :data:`~meshtumble.core.tolerances.SYMMETRY_RTOL`, 1e-6). The moments are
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
        properties = properties_from_integrals(part.mass_integrals, material.density)
    check_physical(part, material, properties)
    part = with_mass_warnings(part, material, properties.mass)
    properties, symmetry, tolerance = with_symmetry(properties, symmetry_tol)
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


def check_physical(part: Part, material: Material, properties: MassProperties) -> None:
    """Refuse properties out of the floating-point range or not those of a real body.

    Raises
    ------
    MeshtumbleError
        When the principal moments are not those of a real body (a moment not positive, or
        ``I1 + I2 < I3`` beyond round-off, see :func:`~meshtumble.core.inertia.physical_violation`),
        or out of range (:func:`check_finite_properties`).
    """
    check_finite_properties(part, material, properties)
    violation = physical_violation(properties.principal_moments)
    if violation is not None:
        where = part.source if part.source != "built-in" else part.name
        listed = ", ".join(f"{m:.6g}" for m in properties.principal_moments)
        raise MeshtumbleError(
            f"{where}: not a physically valid solid: principal moments I1, I2, I3 = "
            f"{listed} kg·m² ({violation}); the surface probably intersects itself"
        )


def with_symmetry(properties: MassProperties, symmetry_tol: float | None) -> tuple[MassProperties, str, float]:
    """The symmetry of ``properties`` and, for equal moments, the principal axes re-chosen nearest
    the part axes: (properties, symmetry, tolerance)."""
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
    return properties, symmetry, tolerance


def analyze_assembly(assembly: Assembly, symmetry_tol: float | None = None) -> Analysis:
    """Mass properties of an assembly: each component's from its part and material, point masses
    added, the totals as one rigid body (:func:`meshtumble.core.assembly.combine`).

    Each component is checked as one part is (range, physical validity); the totals get the same
    checks and symmetry handling. The merged part is not checked again as one solid: components
    may touch or interpenetrate, as in CAD assemblies (their volumes simply add).

    Parameters
    ----------
    assembly : Assembly
        At least one component; SI, assembly coordinates.
    symmetry_tol : float, optional
        As :func:`analyze`.

    Returns
    -------
    Analysis
        ``part``: the components' meshes merged (volume and area their sums); ``material``: the one
        material of all components, else ``mixed (n materials)`` of the mean density;
        ``properties``: the totals; ``components``: each component's properties.
    """
    check_symmetry_tol(symmetry_tol)
    if not assembly.components:
        raise MeshtumbleError(
            f"{assembly.source}: an assembly needs at least one part (point masses alone have no volume)"
        )
    parts = []
    for component in assembly.components:
        with np.errstate(all="ignore"):
            properties = properties_from_integrals(component.part.mass_integrals, component.material.density)
        check_physical(
            dataclasses.replace(component.part, source=f"{assembly.source}: part {component.name!r}"),
            component.material,
            properties,
        )
        parts.append(properties)
    assembly = dataclasses.replace(
        assembly,
        components=tuple(
            dataclasses.replace(c, part=with_mass_warnings(c.part, c.material, p.mass))
            for c, p in zip(assembly.components, parts)
        ),
    )
    points = assembly.point_masses
    spread = Spread.of(assembly, parts)
    spread.check_range()  # before the eigen-solver meets infinities
    with np.errstate(all="ignore"):
        totals = combine(
            [p.mass for p in parts],
            [p.centroid for p in parts],
            [p.inertia_centroid for p in parts],
            [m.mass for m in points],
            [m.at for m in points],
        )
        volume = float(sum(p.volume for p in parts))
        properties = properties_from_totals(
            totals.mass, volume, float(sum(p.area for p in parts)), totals.centroid, totals.inertia_centroid
        )
    lost = spread.precision(properties)  # refused here with the true cause, before the moments are judged
    part = merged_part(assembly)
    part = dataclasses.replace(part, warnings=(*lost, *part.warnings))
    material = assembly_material(assembly, properties.density)
    check_physical(part, material, properties)
    properties, symmetry, tolerance = with_symmetry(properties, symmetry_tol)
    analysis = Analysis(part, material, properties, symmetry=symmetry, symmetry_tolerance=tolerance)
    return dataclasses.replace(analysis, assembly=assembly, components=tuple(parts))


#: relative precision of the centroid tensor below which a far-away assembly is warned about (the
#: report prints 6 digits): its centroids carry float64's 2.2e-16 of their distance from the
#: origin, so the tensor keeps about eps × distance / size (measured: 9e-7 at 5e9 times the size)
FAR_PRECISION = 1e-7


def far_from_origin(vertices: np.ndarray) -> tuple[str, ...]:
    """A warning when the parts lie so far from the assembly origin, for their size, that the
    tensor keeps less than :data:`FAR_PRECISION` (found by a hostile try-out: 1e12 m away it was
    0.16 % off, silently)."""
    if len(vertices) == 0:
        return ()
    low, high = vertices.min(axis=0), vertices.max(axis=0)
    size = float(np.linalg.norm(high - low))
    distance = float(np.max(np.abs(vertices)))
    lost = np.finfo(float).eps * distance / size if size > 0 else 0.0
    if lost <= FAR_PRECISION:
        return ()
    return (
        f"the parts lie {distance:.3g} m from the assembly origin, {distance / size:.2g} times their size: "
        f"the inertia about their centre of gravity keeps only about {lost:.0e} relative precision; "
        f"translate the assembly nearer its origin",
    )


def merged_part(assembly: Assembly) -> Part:
    """The components' meshes as one :class:`~meshtumble.geometry.Part` (named after the assembly;
    its integrals the components' summed, not re-integrated or re-checked as one solid)."""
    vertices, faces, _ = assembly.merged_vertices_faces()
    parts = [c.part for c in assembly.components]
    breps = [p.brep for p in parts if p.brep is not None]
    return Part(
        name=assembly.name,
        source=assembly.source,
        units=assembly.units,
        vertices=vertices,
        faces=faces,
        # an assembly TOML states its unit; a scene file's objects share the file's own unit source
        units_source="file" if is_assembly_file(assembly.source) or not parts else parts[0].units_source,
        bodies=sum(p.bodies for p in parts),
        inverted_fixed=sum(p.inverted_fixed for p in parts),
        degenerate=sum(p.degenerate for p in parts),
        closed=all(p.closed for p in parts),
        # a component's warning is prefixed with its name, one about the whole file (it names it) is not
        warnings=(
            *far_from_origin(vertices),
            *assembly.warnings,
            *(
                w if w.startswith(f"{assembly.source}: ") else f"{c.name}: {w}"
                for c in assembly.components
                for w in c.part.warnings
            ),
        ),
        notes=tuple(f"{c.name}: {n}" for c in assembly.components for n in c.part.notes),
        integrals=summed_integrals([p.integrals for p in parts]),
        # the tessellation is compared with the B-rep only when every part has one
        brep=combined(breps) if breps and len(breps) == len(parts) else None,
    )


def assembly_material(assembly: Assembly, mean_density: float) -> Material:
    """What an assembly is made of: its one material when every component shares it and there is
    no point mass; else a material named for the mix, of ``mean_density`` (kg/m³, total mass over
    total volume)."""
    materials = list({(c.material.name, c.material.density): c.material for c in assembly.components}.values())
    points = len(assembly.point_masses)
    if len(materials) == 1 and not points:
        return materials[0]
    name = materials[0].name if len(materials) == 1 else f"mixed ({len(materials)} materials)"
    if points:
        name += f" + {points} point mass{'es' if points > 1 else ''}"
    return Material(
        name,
        mean_density,
        f"assembly {assembly.source}: mean density, total mass / total volume of {len(assembly.components)} parts",
    )


#: a part's volume above this (m³; the Earth's is 1e21) means its coordinates are not lengths
MAX_VOLUME = 1e30
#: mass properties must lie within these magnitudes (kg, kg·m²): far beyond any part, far from
#: where products and squares of them under- or overflow
FINITE_RANGE = (1e-150, 1e150)


def check_finite_properties(part: Part, material: Material, properties: MassProperties) -> None:
    """Refuse a density that makes the mass or the moments of inertia underflow or overflow."""
    from .limits import fmt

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
    if material.name == "mass override":  # the mass was given: the density is only its consequence
        raise MeshtumbleError(
            f"{where}: mass {fmt(float(properties.mass))} kg is outside [{fmt(low)}, {fmt(high)}] kg: "
            f"check the mass and its unit"
        )
    raise MeshtumbleError(
        f"{where}: density {fmt(float(material.density))} kg/m³ gives a mass of {fmt(float(properties.mass))} kg "
        f"(volume {fmt(float(properties.volume))} m³), outside [{fmt(low)}, {fmt(high)}] kg: "
        f"check the density and its unit"
    )


def _finite_or_none(value: float) -> float | None:
    """``value`` as a float, None (JSON null) where it is not finite (not measured)."""
    return float(value) if np.isfinite(value) else None


def products_sign(convention: str) -> float:
    """Factor turning tensor-convention products into ``convention`` (a key of
    :data:`meshtumble.units.PRODUCTS`)."""
    return PRODUCTS[convention][0]


def displayed_tensor(inertia: np.ndarray, convention: str) -> np.ndarray:
    """``inertia`` (tensor convention) with its off-diagonal terms in ``convention``."""
    shown = inertia * products_sign(convention)
    np.fill_diagonal(shown, inertia.diagonal())
    return shown


def analyze_part(
    spec: PartSpec,
    material: Material | None,
    symmetry_tol: float | None = None,
    reference: ReferenceSpec | None = None,
) -> Analysis:
    """Load the part or assembly ``spec`` names and compute its mass properties: the analysis
    stage's one entry point (``analyze``, ``simulate`` and ``tumble`` all start here).

    The symmetry tolerance is checked before any work is done. ``material`` is the part's; for an
    assembly, the default of components that name none (None: they must all name one). A plain
    part without one gets its built-in shape's own material, or is refused before it is read
    (:func:`meshtumble.materials.part_material`). ``reference`` adds :attr:`Analysis.reference`.
    """
    from .geometry import load_part

    check_symmetry_tol(symmetry_tol)
    assembly = load_assembly(spec, material)
    if assembly is not None:
        analysis = analyze_assembly(assembly, symmetry_tol=symmetry_tol)
    else:
        if material is None:  # a built-in shape's own material, else refused before the file is read
            material = part_material(spec.source, None, None)
        # units None lets load_part take a unit the file declares (else its default, mm) and say so
        part = load_part(
            spec.source,
            units=spec.units,
            segments=spec.segments,
            weld_tol=spec.weld_tol,
            union=spec.union,
            strict=spec.strict,
            deflection=spec.deflection,
            surface=spec.surface,
        )
        analysis = analyze(part, material, symmetry_tol=symmetry_tol)
    analysis = dataclasses.replace(analysis, spec=spec)
    if reference is None:
        return analysis
    return dataclasses.replace(analysis, reference=reference_for(analysis.properties, analysis.part.units, reference))


def load_assembly(spec: PartSpec, material: Material | None) -> Assembly | None:
    """The assembly ``spec`` names (:func:`meshtumble.assembly.load`), or None for a plain part.

    Looked up on the package when called, so that a test may stand in for the loaders.
    """
    if not is_assembly_file(spec.source) and not getattr(spec, "material_map", None):
        return None  # a plain part: the loaders (and their imports) are not needed
    from . import assembly as assemblies

    return assemblies.load(spec, material)
