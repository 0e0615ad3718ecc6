"""The length units a STEP file's geometric contexts declare, checked before anything is translated.

OpenCASCADE scales each shape by its context's length unit and says nothing of a unit that makes
no sense: ``LENGTH_MEASURE(-25.4)`` read as an inch, a factor of 0 or 1e-300 gave solids that
"enclose no volume", 1e300 one that "holds no solid", and a mass unit in place of the length unit
was read as millimetres (found by a hostile try-out). Each is refused here with its cause.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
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


@dataclass(frozen=True)
class AppliedUnits:
    """The length units of a STEP file whose contexts declare more than one, as OpenCASCADE applies
    them: each shape representation's geometry is scaled by the length unit of its own context.

    Attributes
    ----------
    solids : tuple of float
        The distinct length units (mm) of the representations that hold solids or shell models:
        the units OpenCASCADE applied to the shapes measured.
    others : tuple of float
        The distinct length units (mm) of the other representations (placements, presentation:
        Inventor 2013 put its styles in a context of its own), absent from ``solids``: declared,
        and applied to nothing measured.
    """

    solids: tuple[float, ...]
    others: tuple[float, ...]


def _length_of_context(context) -> float | None:
    """The length unit (mm) of a representation's context, None without one."""
    from OCP.StepGeom import StepGeom_GeomRepContextAndGlobUnitAssCtxAndGlobUncertaintyAssCtx as Complex
    from OCP.StepRepr import StepRepr_GlobalUnitAssignedContext

    if isinstance(context, Complex):
        context = context.GlobalUnitAssignedContext()
    if not isinstance(context, StepRepr_GlobalUnitAssignedContext):
        return None
    units = context.Units()
    lengths = [_named_unit_mm(units.Value(i)) for i in range(1, units.Length() + 1)]
    return next((mm for mm in lengths if mm is not None), None)


def _holds_solid(representation) -> bool:
    from OCP.StepShape import StepShape_ShellBasedSurfaceModel, StepShape_SolidModel

    items = representation.Items()
    kinds = (StepShape_SolidModel, StepShape_ShellBasedSurfaceModel)
    return any(isinstance(items.Value(i), kinds) for i in range(1, items.Length() + 1))


def applied_units(path: Path, model) -> AppliedUnits | None:
    """The length units OpenCASCADE applies to ``model``'s shapes when its global unit contexts
    declare more than one (:class:`AppliedUnits`); None when they declare one (or the file has at
    most one context: nothing is walked then)."""
    from OCP.StepRepr import StepRepr_Representation

    if path.read_bytes().count(b"GLOBAL_UNIT_ASSIGNED_CONTEXT") < 2:
        return None
    solids: dict[float, None] = {}
    others: dict[float, None] = {}
    for i in range(1, model.NbEntities() + 1):
        entity = model.Value(i)
        if not isinstance(entity, StepRepr_Representation):
            continue
        mm = _length_of_context(entity.ContextOfItems())
        if mm is not None:
            (solids if _holds_solid(entity) else others)[mm] = None
    if len({*solids, *others}) < 2:
        return None
    return AppliedUnits(tuple(solids), tuple(mm for mm in others if mm not in solids))
