"""Unit conversions and conventions used at the edges (loading, CLI, reports). Everything inside is SI.

The one home of the length, mass and inertia factors, the default length unit of a mesh file
(:data:`DEFAULT_UNITS`), the report unit sets (:data:`REPORT_UNITS`) and the sign conventions of
products of inertia (:data:`PRODUCTS`). Import-light (no numpy): the command line's help uses them.
"""

from __future__ import annotations

from dataclasses import dataclass

from .errors import MeshtumbleError

#: metres per length unit accepted by ``--units``
LENGTH_M = {"um": 1e-6, "mm": 1e-3, "cm": 1e-2, "m": 1.0, "in": 0.0254, "ft": 0.3048}

#: the length unit of a mesh file that declares none, when ``--units`` is not given
DEFAULT_UNITS = "mm"

#: kg per mass unit
MASS_KG = {"kg": 1.0, "g": 1e-3, "lb": 0.45359237}

#: kg·m² per unit of moment of inertia accepted by ``--report-units``
INERTIA_KG_M2 = {
    "kg-mm2": 1e-6,
    "kg-cm2": 1e-4,
    "kg-m2": 1.0,
    "g-mm2": 1e-9,
    "lb-in2": MASS_KG["lb"] * LENGTH_M["in"] ** 2,
}

#: sign conventions of the printed products of inertia (``--products``), the default first: name →
#: (factor turning tensor-convention products, Ixy = -∫ x y dm, into it; how a report names it)
PRODUCTS = {
    "tensor": (1.0, "products in the tensor convention, Ixy = -∫ x y dm"),
    "positive": (-1.0, "products as the positive integral, Ixy = +∫ x y dm (SolidWorks style)"),
}
DEFAULT_PRODUCTS = next(iter(PRODUCTS))


@dataclass(frozen=True)
class ReportUnits:
    """A consistent set of units for a report: mass, length and moment of inertia.

    Attributes
    ----------
    mass : str
        A key of :data:`MASS_KG`.
    length : str or None
        A key of :data:`LENGTH_M`; ``None`` keeps the part's own unit (``Part.units``).
    inertia : str
        A key of :data:`INERTIA_KG_M2`.
    """

    mass: str
    length: str | None
    inertia: str

    def length_for(self, part_units: str) -> str:
        """The length unit to print for a part whose own unit is ``part_units``."""
        return self.length or part_units

    def line(self, part_units: str) -> str:
        """One line saying which units a report uses, e.g. ``Units: mass lb, length in, inertia lb·in²``."""
        return f"Units: mass {self.mass}, length {self.length_for(part_units)}, inertia {inertia_label(self.inertia)}"


#: ``--report-units`` choices, each a consistent set named after its inertia unit. kg-cm2 is
#: Inventor's and the article's: its lengths stay in the part's unit (mm for the T-handle), as
#: Inventor prints them in the document's unit
REPORT_UNITS = {
    "kg-cm2": ReportUnits("kg", None, "kg-cm2"),
    "kg-mm2": ReportUnits("kg", "mm", "kg-mm2"),
    "g-mm2": ReportUnits("g", "mm", "g-mm2"),
    "kg-m2": ReportUnits("kg", "m", "kg-m2"),
    "lb-in2": ReportUnits("lb", "in", "lb-in2"),
}
#: the report units when ``--report-units`` is not given: Inventor's and the article's
DEFAULT_REPORT_UNITS = next(iter(REPORT_UNITS))


def inertia_label(unit: str) -> str:
    """``"kg-cm2"`` as printed: ``"kg·cm²"``."""
    return unit.replace("2", "²").replace("-", "·")


def length_unit(unit: str) -> str:
    """``unit`` if it is one of :data:`LENGTH_M`; refuses an unknown unit."""
    if unit not in LENGTH_M:
        raise MeshtumbleError(f"unknown length unit {unit!r} (choose from {', '.join(LENGTH_M)})")
    return unit


def length_scale(unit: str) -> float:
    """Metres per ``unit`` (one of :data:`LENGTH_M`); refuses an unknown unit."""
    return LENGTH_M[length_unit(unit)]


#: angle units of ``--deflection`` → rad per unit
ANGLE_RAD = {"rad": 1.0, "deg": 0.017453292519943295}


def parse_deflection(text: str) -> tuple[float, float | None]:
    """``"0.01 mm"`` or ``"0.01 mm, 3 deg"`` → (linear deflection m, angular deflection rad or None).

    Each value needs its unit (a length of :data:`LENGTH_M`; ``deg`` or ``rad``): a bare number is
    refused, as for ``--density``. The linear deflection must be positive, the angular one in
    (0, π/2].

    Raises
    ------
    ValueError
        A one-line reason.
    """
    import math

    items = [item.strip() for item in text.split(",")]
    if not 1 <= len(items) <= 2 or not all(items):
        raise ValueError(f"{text!r}: give LINEAR[,ANGULAR] with units, e.g. '0.01 mm' or '0.01 mm,3 deg'")
    values = [
        _quantity(item, table, f"the {what} deflection")
        for item, table, what in zip(items, (LENGTH_M, ANGLE_RAD), ("linear", "angular"))
    ]
    if not (math.isfinite(values[0]) and values[0] > 0):
        raise ValueError(f"{items[0]!r}: the linear deflection must be positive")
    if len(values) == 2 and not 0 < values[1] <= math.pi / 2:
        raise ValueError(f"{items[1]!r}: the angular deflection must be in (0, 90] deg")
    return values[0], (values[1] if len(values) == 2 else None)


def _quantity(item: str, table: dict[str, float], what: str) -> float:
    """``"2.5 mm"`` → the number times its unit's factor in ``table``; a bare number, an unknown
    unit or anything else refused (ValueError, one line naming ``what``)."""
    import re

    match = re.fullmatch(r"([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)\s*([a-zA-Z]*)", item.strip())
    if match is None:
        raise ValueError(f"{item!r}: not a number with a unit")
    number, unit = float(match.group(1)), match.group(2).lower()
    if not unit:
        raise ValueError(f"{item!r}: {what} needs its unit ({', '.join(table)})")
    if unit not in table:
        raise ValueError(f"{item!r}: unknown unit {unit!r} of {what} (one of {', '.join(table)})")
    return number * table[unit]


def parse_length(text: str, what: str = "the length") -> float:
    """``"2 mm"``, ``"0.5in"`` → metres: a positive finite number with its unit (a key of
    :data:`LENGTH_M`); a bare number is refused, as for ``--density``.

    Raises
    ------
    ValueError
        A one-line reason naming ``what``.
    """
    import math

    value = _quantity(str(text), LENGTH_M, what)
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"{str(text)!r}: {what} must be a positive length")
    return value
