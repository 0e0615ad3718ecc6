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

import numpy as np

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
