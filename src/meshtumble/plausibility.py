"""Whether a part's size and mass can be what the user meant: the warnings that keep a wrong unit
(or density) from passing silently, and a part's extents.

meshtumble is for hand-held, machine and vehicle parts. A length unit taken wrongly scales the
part by 1000 (mm read as m, m read as mm) and its mass by 1e9; a wrong declared unit (a glTF in
"metres" whose numbers are millimetres) does the same. The rules, each with what it catches:

* **size** (:func:`size_warnings`, with the default unit or one the file declares): a largest
  extent outside :data:`PLAUSIBLE_EXTENT` (0.5 mm to 20 m);
* **mass** (:func:`mass_warnings`, whatever the unit's source): a mass outside
  :data:`PLAUSIBLE_MASS` (10 mg to 100 t) in the chosen material. A real part of 0.1 g to 10 t
  stays inside; read with lengths 1000 times too small or too large it leaves the range by
  at least a factor 10 (robot links in metres read as mm: 1e9 too light). The warning names the
  material and says which unit would make the mass plausible, or that the density is suspect.

Only one of the two is said of a part (the size warning when both apply).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from .errors import MeshtumbleError
from .units import LENGTH_M

#: a largest extent (m) outside this range, in the default unit or one the file declares, is
#: probably another unit
PLAUSIBLE_EXTENT = (0.5e-3, 20.0)

#: a part's mass (kg) outside this range is implausible for a hand-held, machine or vehicle part:
#: 10 mg (an M1 screw) to 100 t
PLAUSIBLE_MASS = (1e-5, 1e5)

#: what a length unit mistaken by a factor 1000 does to a mass
_UNIT_SLIP = 1e9

#: how a warning names a unit
_UNIT_NAMES = {
    "um": "micrometres",
    "mm": "millimetres",
    "cm": "centimetres",
    "m": "metres",
    "in": "inches",
    "ft": "feet",
}


def size_warnings(extent: float, units: str, units_source: str) -> list[str]:
    """A warning when a part's largest extent ``extent`` (m) is implausible in its unit.

    Parameters
    ----------
    extent : float, m
        The largest side of the part's bounding box.
    units : str
        The unit its lengths were read in (a key of :data:`~meshtumble.units.LENGTH_M`).
    units_source : {"default", "file", "option"}
        Where that unit came from; an explicit ``--units`` is the user's word and is not doubted.
    """
    if units_source == "option" or not np.isfinite(extent):
        return []
    shown = f"{extent / LENGTH_M[units]:.3g} {units}"
    declared = f"the file declares {_UNIT_NAMES.get(units, units)} and " if units_source == "file" else ""
    small = extent < PLAUSIBLE_EXTENT[0]
    if not small and extent <= PLAUSIBLE_EXTENT[1]:
        return []
    said = f"{declared}the part is {'only ' if small else ''}{shown} across"
    other = _thousandfold(units, larger=small)
    if other is None:
        return [f"{said}: check its length unit (--units)"]
    return [f"{said}: is it in {_UNIT_NAMES[other]}? pass --units {other}"]


def mass_warnings(
    mass: float, extent: float, units: str, units_source: str, material: str, density: float
) -> list[str]:
    """A warning when ``mass`` (kg) is implausible for a part (:data:`PLAUSIBLE_MASS`), unless
    :func:`size_warnings` already speaks of its unit.

    Parameters
    ----------
    mass : float, kg
    extent : float, m
        Its largest extent.
    units, units_source
        As :func:`size_warnings`.
    material : str
        The material's name, said in the warning.
    density : float, kg/m³
    """
    low, high = PLAUSIBLE_MASS
    if not np.isfinite(mass) or low <= mass <= high or size_warnings(extent, units, units_source):
        return []
    which = "light" if mass < low else "heavy"
    bound = f"under {low * 1e6:.0f} mg" if mass < low else f"over {high / 1e3:.0f} t"
    said = (
        f"a mass of {mass:.3g} kg in {material} ({density:g} kg/m³) is implausibly {which} for a hand-held, "
        f"machine or vehicle part ({bound})"
    )
    slipped = mass * _UNIT_SLIP if mass < low else mass / _UNIT_SLIP
    if low <= slipped <= high:
        other = _thousandfold(units, larger=mass < low)
        read = {"default": "read in the default", "file": "declared by the file in", "option": "read in"}[units_source]
        if other is not None:
            return [f"{said}: its lengths are {read} {units}; if they are {_UNIT_NAMES[other]}, pass --units {other}"]
    return [f"{said}: check the density and the length unit ({units})"]


def _thousandfold(units: str, *, larger: bool) -> str | None:
    """The unit 1000 times larger (or smaller) than ``units``, if there is one."""
    order = ["um", "mm", "m"]
    if units not in order:
        return None
    at = order.index(units) + (1 if larger else -1)
    return order[at] if 0 <= at < len(order) else None


def extents(vertices: np.ndarray, centroid: np.ndarray, axes: np.ndarray) -> dict[str, list]:
    """A part's bounding boxes: in its own frame and in its principal frame.

    Parameters
    ----------
    vertices : (V, 3) float64 array, m
    centroid : (3,) float64 array, m
    axes : (3, 3) float64 array
        The principal axes as rows (ascending moments), part coordinates.

    Returns
    -------
    dict
        ``extents_m`` (3,) the sides of the axis-aligned box (what trimesh calls ``extents``),
        ``bounds_m`` (2, 3) its lowest and highest corner; ``principal_extents_m`` (3,) the
        sides of the box along the principal axes (in their order), ``principal_bounds_m``
        (2, 3) its corners in principal coordinates about the centroid.
    """
    if len(vertices) == 0:
        vertices = np.zeros((1, 3))
    low, high = vertices.min(axis=0), vertices.max(axis=0)
    along = (vertices - centroid) @ np.asarray(axes, dtype=np.float64).T
    p_low, p_high = along.min(axis=0), along.max(axis=0)
    return {
        "extents_m": (high - low).tolist(),
        "bounds_m": [low.tolist(), high.tolist()],
        "principal_extents_m": (p_high - p_low).tolist(),
        "principal_bounds_m": [p_low.tolist(), p_high.tolist()],
    }


#: float64's relative precision
EPS = float(np.finfo(np.float64).eps)

#: the smallest principal moment of a combination is warned about when it keeps less than this
#: relative precision (the report prints 6 digits) ...
MOMENT_PRECISION = 1e-7
#: ... and refused when it keeps less than this (not one digit right)
MOMENT_REFUSED = 0.1

#: a part's volume is warned about when the rounding of its coordinates could change it by more
#: than this (relative)
VOLUME_PRECISION = 1e-9


def spread_overflow(where: str, names: list[str], masses: np.ndarray, positions: np.ndarray) -> str | None:
    """Why the combined tensor of ``masses`` (n,) kg at ``positions`` (n, 3) m would leave float64's
    range (a point mass of 1e300 kg at 1e62 m), naming the entry of the largest m·d²; None when it
    stays inside it (every m·d² below 1e300)."""
    masses = np.asarray(masses, dtype=np.float64)
    positions = np.asarray(positions, dtype=np.float64)
    with np.errstate(all="ignore"):
        total = masses.sum()
        centre = (masses @ positions) / total if np.isfinite(total) and total > 0 else np.zeros(3)
        reach = np.linalg.norm(positions - centre, axis=1)
        if not np.isfinite(centre).all():  # m·x itself overflows
            reach = np.linalg.norm(positions, axis=1)
        moment = masses * reach**2
    if np.isfinite(total) and np.all(np.isfinite(moment)) and np.all(moment < 1e300):
        return None
    worst = int(np.nanargmax(np.where(np.isfinite(moment), moment, np.inf)))
    with np.errstate(divide="ignore"):
        exponent = np.log10(masses[worst]) + 2.0 * np.log10(reach[worst])
    return (
        f"{where}: {names[worst]}, {masses[worst]:.3g} kg at {reach[worst]:.3g} m from the centre of gravity, "
        f"gives a moment of inertia m·d² of about 1e{exponent:.0f} kg·m², beyond float64's range (1e308): "
        f"check its mass and position"
    )


def moment_precision(where: str, moments: np.ndarray, farthest: str, distance: float) -> tuple[str | None, list[str]]:
    """How much of the smallest principal moment ``moments`` (3,) ascending kg·m² survives float64 in a
    combination whose largest moment comes from masses far apart (``farthest`` at ``distance`` m from the
    centre of gravity): its round-off is about eps × I3, so it keeps eps × I3 / I1 (relative).

    Returns
    -------
    (refusal or None, warnings)
        A refusal when not one digit is left (more than :data:`MOMENT_REFUSED`), a warning saying the
        digits lost when more than :data:`MOMENT_PRECISION`.
    """
    smallest, largest = float(moments[0]), float(moments[-1])
    lost = EPS * largest / smallest if smallest > 0 else np.inf
    if not lost > MOMENT_PRECISION:
        return None, []
    spread = f"{farthest} lies {distance:.3g} m from the centre of gravity: "
    if lost > MOMENT_REFUSED:
        return (
            f"{where}: {spread}float64's round-off of the largest principal moment ({largest:.3g} kg·m²) is "
            f"{EPS * largest:.2g} kg·m², more than a tenth of the smallest (computed {smallest:.3g} kg·m²), which "
            f"keeps not one digit: move the far masses nearer, or leave them out",
            [],
        )
    cause = (
        f"{spread}the principal moments span {smallest:.3g} to {largest:.3g} kg·m², so float64 keeps the "
        f"smallest only to about {lost:.0e} (relative)"
    )
    digits = max(0, int(np.floor(-np.log10(lost))))
    return None, [f"{cause}, about {digits} significant digits"]


def scaling_loss(soup: np.ndarray, scale: float, area: float, volume: float) -> list[str]:
    """A warning when turning a part's coordinates into metres lost more than
    :data:`VOLUME_PRECISION` of its volume: a part far from the origin for its size (a 10 mm cube
    1e12 mm away) whose exact coordinates ``soup`` (n, 3, 3) in the file's unit, multiplied by
    ``scale`` (m per unit), are rounded to float64's spacing there.

    Measured, not guessed: only when the bound ``area × eps·max|x|/2 / volume`` (every point moved by
    at most half a unit in the last place) exceeds the threshold is the volume summed again in the
    file's unit and compared with ``volume`` (m³; ``area`` m²), so a part near the origin costs one
    maximum.
    """
    if len(soup) == 0 or not volume > 0 or scale == 1.0:
        return []
    far = float(np.abs(soup).max()) * scale
    if not area * 0.5 * EPS * far / volume > VOLUME_PRECISION:
        return []
    corners = np.asarray(soup, dtype=np.float64).reshape(-1, 3, 3)
    low, high = corners.reshape(-1, 3).min(axis=0), corners.reshape(-1, 3).max(axis=0)
    a, b, c = (corners[:, k] - 0.5 * (low + high) for k in range(3))  # exact where the corners are
    exact = float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum()) / 6.0 * scale**3
    lost = abs(volume / exact - 1.0) if exact else 0.0
    if not lost > VOLUME_PRECISION:
        return []
    size = float((high - low).max()) * scale
    return [
        f"the part lies {far:.3g} m from the origin, {far / size:.2g} times its size: in metres float64 "
        f"holds its coordinates only to {0.5 * EPS * far:.2g} m, which changed its volume by {lost:.1e} "
        f"(relative); move it nearer the origin in the file"
    ]


@dataclass(frozen=True)
class Spread:
    """Where the masses of an assembly lie: its parts' centroids and its point masses.

    Attributes
    ----------
    where : str
        The assembly's source, starting every refusal.
    names : tuple of str
        ``"part 'name'"``, ``"point mass 'name'"``, in that order.
    masses : (n,) float64 array, kg
    positions : (n, 3) float64 array, m
    """

    where: str
    names: tuple[str, ...]
    masses: np.ndarray
    positions: np.ndarray

    @classmethod
    def of(cls, assembly, parts) -> Spread:
        """The spread of ``assembly`` (:class:`~meshtumble.assembly.Assembly`) whose components have
        the mass properties ``parts`` (in its order)."""
        points = assembly.point_masses
        names = [f"part {c.name!r}" for c in assembly.components] + [f"point mass {m.name!r}" for m in points]
        masses = np.array([p.mass for p in parts] + [float(m.mass) for m in points], dtype=np.float64)
        positions = np.array([p.centroid for p in parts] + [np.asarray(m.at, float) for m in points])
        return cls(assembly.source, tuple(names), masses, positions.reshape(-1, 3))

    def check_range(self) -> None:
        """Refuse (:class:`~meshtumble.errors.MeshtumbleError`) an m·d² beyond float64's range
        (:func:`spread_overflow`)."""
        overflow = spread_overflow(self.where, list(self.names), self.masses, self.positions)
        if overflow is not None:
            raise MeshtumbleError(overflow)

    def precision(self, properties) -> list[str]:
        """:func:`moment_precision` of the totals ``properties``
        (:class:`~meshtumble.core.triangles.MassProperties`), the farthest entry the one of the largest
        m·d² about the centre of gravity: its warnings, or its refusal raised."""
        reach = np.linalg.norm(self.positions - properties.centroid, axis=1)
        worst = int(np.argmax(self.masses * reach**2))
        refusal, lost = moment_precision(
            self.where, properties.principal_moments, self.names[worst], float(reach[worst])
        )
        if refusal is not None:
            raise MeshtumbleError(refusal)
        return lost


def with_mass_warnings(part, material, mass: float):
    """``part`` (:class:`~meshtumble.geometry.Part`) with a warning added when ``mass`` (kg) is
    implausible for it in ``material`` (:class:`~meshtumble.materials.Material`;
    :func:`mass_warnings`)."""
    from .core.mesh import copies_extremes  # an instanced part's copies (meshtumble.geometry.instances)

    instances = getattr(part, "instances", None)
    points = part.vertices if instances is None else copies_extremes(part.vertices, instances)
    extent = float(np.ptp(points, axis=0).max()) if len(part.vertices) else 0.0
    said = mass_warnings(mass, extent, part.units, part.units_source, material.name, material.density)
    return dataclasses.replace(part, warnings=(*part.warnings, *said)) if said else part
