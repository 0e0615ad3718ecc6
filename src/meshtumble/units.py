"""Unit conversions used at the edges (loading, CLI, reports). Everything inside is SI."""

from __future__ import annotations

from .errors import MeshtumbleError

#: metres per length unit accepted by ``--units``
LENGTH_M = {"um": 1e-6, "mm": 1e-3, "cm": 1e-2, "m": 1.0, "in": 0.0254, "ft": 0.3048}

#: kg·m² per unit of moment of inertia accepted by ``--report-units``
INERTIA_KG_M2 = {
    "kg-mm2": 1e-6,
    "kg-cm2": 1e-4,
    "kg-m2": 1.0,
    "g-mm2": 1e-9,
    "lb-in2": 0.45359237 * 0.0254**2,
}

#: kg per mass unit
MASS_KG = {"kg": 1.0, "g": 1e-3, "lb": 0.45359237}


def length_unit(unit: str) -> str:
    """``unit`` if it is one of :data:`LENGTH_M`; refuses an unknown unit."""
    if unit not in LENGTH_M:
        raise MeshtumbleError(f"unknown length unit {unit!r} (choose from {', '.join(LENGTH_M)})")
    return unit


def length_scale(unit: str) -> float:
    """Metres per ``unit`` (one of :data:`LENGTH_M`); refuses an unknown unit."""
    return LENGTH_M[length_unit(unit)]
