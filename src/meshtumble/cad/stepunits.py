"""The length units a STEP file's geometric contexts declare, checked before anything is translated.

OpenCASCADE scales each shape by its context's length unit and says nothing of a unit that makes
no sense: ``LENGTH_MEASURE(-25.4)`` read as an inch, a factor of 0 or 1e-300 gave solids that
"enclose no volume", 1e300 one that "holds no solid", and a mass unit in place of the length unit
was read as millimetres (found by a hostile try-out). Each is refused here with its cause.
"""

from __future__ import annotations

import math
from pathlib import Path

from ..errors import MeshtumbleError

#: the SI prefixes of STEP (ISO 10303-41), as powers of ten
SI_PREFIXES = {
    "Exa": 18, "Peta": 15, "Tera": 12, "Giga": 9, "Mega": 6, "Kilo": 3, "Hecto": 2, "Deca": 1,
    "Deci": -1, "Centi": -2, "Milli": -3, "Micro": -6, "Nano": -9, "Pico": -12, "Femto": -15, "Atto": -18,
}  # fmt: skip

#: the smallest and the largest length unit taken, mm: a nanometre and a thousand kilometres
UNIT_RANGE_MM = (1e-6, 1e9)

#: how deep a conversion-based unit may refer to others (an inch in millimetres in metres...)
MAX_DEPTH = 8


def _named_unit_mm(unit, depth: int = 0) -> float | None:
    """The length of ``unit`` in mm (a factor that may be nonsense), None if it is no length unit."""
    from OCP.StepBasic import StepBasic_ConversionBasedUnit, StepBasic_SiUnit

    # the complex types (SI_UNIT and LENGTH_UNIT, ...) derive from one of their parts only
    if unit is None or depth > MAX_DEPTH or "LengthUnit" not in unit.DynamicType().Name():
        return None
    if isinstance(unit, StepBasic_SiUnit):
        power = SI_PREFIXES.get(unit.Prefix().name.removeprefix("StepBasic_sp"), 0) if unit.HasPrefix() else 0
        return 1e3 * 10.0**power
    if isinstance(unit, StepBasic_ConversionBasedUnit):
        factor = unit.ConversionFactor()
        base = _named_unit_mm(factor.UnitComponent().NamedUnit(), depth + 1)
        return None if base is None else factor.ValueComponent() * base
    return None


def _contexts(model) -> list:
    """The global unit contexts of ``model``'s entities."""
    from OCP.StepGeom import StepGeom_GeomRepContextAndGlobUnitAssCtxAndGlobUncertaintyAssCtx as Complex
    from OCP.StepRepr import StepRepr_GlobalUnitAssignedContext

    found = []
    for i in range(1, model.NbEntities() + 1):
        entity = model.Value(i)
        if isinstance(entity, Complex):
            found.append(entity.GlobalUnitAssignedContext())
        elif isinstance(entity, StepRepr_GlobalUnitAssignedContext):
            found.append(entity)
    return found


def _plain(data: bytes) -> bool:
    """Whether the file's contexts can only declare SI length units (no conversion-based unit,
    a length unit for each context): then there is nothing to check, and no entity is walked."""
    contexts = data.count(b"GLOBAL_UNIT_ASSIGNED_CONTEXT")
    return b"CONVERSION_BASED_UNIT" not in data and data.count(b"LENGTH_UNIT") >= contexts


def check_units(path: Path, model) -> None:
    """Refuse a STEP file one of whose contexts declares no length unit, or one that is not a
    positive length between :data:`UNIT_RANGE_MM`.

    Raises
    ------
    MeshtumbleError
        ``"<path>: its length unit is <n> mm ...: not a length"``, or ``"<path>: a geometric
        context declares no length unit (its units: ...)"``.
    """
    if _plain(path.read_bytes()):
        return
    low, high = UNIT_RANGE_MM
    for context in _contexts(model):
        units = context.Units()
        kinds, lengths = [], []
        for i in range(1, units.Length() + 1):
            unit = units.Value(i)
            kinds.append(unit.DynamicType().Name().removeprefix("StepBasic_"))
            mm = _named_unit_mm(unit)
            if mm is not None:
                lengths.append(mm)
        if not lengths:
            raise MeshtumbleError(
                f"{path}: a geometric context declares no length unit (its units: {', '.join(kinds) or 'none'}): "
                f"its lengths cannot be read"
            )
        for mm in lengths:
            if not (math.isfinite(mm) and low <= mm <= high):
                raise MeshtumbleError(
                    f"{path}: it declares a length unit of {mm:.6g} mm, which is not a length "
                    f"(a unit must be positive, from {low:g} to {high:g} mm)"
                )
