"""OpenCASCADE's load check of a STEP or IGES file, read entity by entity.

Real exporters write entities OpenCASCADE's parser finds fault with and that no shape needs:
Inventor's ``SURFACE_STYLE_RENDERING_WITH_PROPERTIES`` (a rendering method that is not an
enumeration), Fusion 360's ``$`` for the name of a transformation or a shape definition, NX's
``POINT_STYLE`` marker. A failing entity is judged by what the translation made of the file:

* a failure in a name or description parameter only (the entity itself is read) is a warning;
* a failing entity from which no translated entity can be reached upwards (through the entities
  that refer to it) is one no shape uses (a style, a color, a layer, a presentation): a warning
  naming its kind and count;
* any other failing entity lies under a shape the translation made (a face, a solid, a product):
  the file is refused, as before (one deleted line of a box's STEP file lost 22 % of its volume).

"Translated" is what the transfer process bound to a shape (``TopoDS_*``) or a geometry
(``Geom*``): the entities the shapes were made of, not a list of entity names.
"""

from __future__ import annotations

import re
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import MeshtumbleError

#: a failure in these parameters of an entity leaves its shape alone (the message names the
#: parameter: "Parameter n0.1 (name) not a quoted String", "(property_definition.name)")
NAME_PARAMETER = re.compile(r"\((?:\w+\.)*(?:name|description)\)")


@dataclass(frozen=True)
class LoadFailure:
    """One entity failing the load check.

    Attributes
    ----------
    number : int
        Its number in the model (1-based).
    kind : str
        Its STEP or IGES entity type, lower case (``surface_style_rendering_with_properties``).
    message : str
        The first failure the check gives.
    entity : Standard_Transient
    """

    number: int
    kind: str
    message: str
    entity: Any

    @property
    def said(self) -> str:
        """The failure and the entity it is in, as a refusal says them."""
        return self.message if self.entity is None else f"{self.message} (in {self.kind} #{self.number})"


def entity_kind(entity) -> str:
    """``StepVisual_SurfaceStyleRenderingWithProperties`` -> ``surface_style_rendering_with_properties``."""
    name = entity.DynamicType().Name().split("_", 1)[-1]
    return re.sub(r"(?<!^)(?=[A-Z])", "_", name).lower()


def load_failures(work_session, model) -> list[LoadFailure]:
    """Every entity of ``model`` whose load check fails (empty for a clean file)."""
    checks = work_session.ModelCheckList(True)
    if checks.IsEmpty(True):
        return []
    found = []
    checks.Start()
    while checks.More():
        check, number = checks.Value(), checks.Number()
        checks.Next()
        if not check.HasFailed():
            continue
        entity = model.Value(number) if 0 < number <= model.NbEntities() else None
        kind = "file" if entity is None else entity_kind(entity)
        found.append(LoadFailure(number, kind, check.CFail(1, True), entity))
    return found


def _translated(model, process) -> set[int]:
    """The numbers (in ``model``) of the entities the transfer process bound to a shape or a
    geometry. (OCP's look-ups of an entity, ``Number``, ``IsBound``, ``Sharings``, find none here:
    the entities are matched by their Python objects, which the binding keeps one per entity.)"""
    entities = [model.Value(i) for i in range(1, model.NbEntities() + 1)]
    number = {id(entity): i + 1 for i, entity in enumerate(entities)}
    found = set()
    for i in range(1, process.NbMapped() + 1):
        binder = process.MapItem(i)
        if binder is None or not binder.HasResult():
            continue
        if binder.ResultTypeName().startswith(("TopoDS", "Geom")):
            found.add(number.get(id(process.Mapped(i)), 0))
    found.discard(0)
    return found


#: a STEP record's tokens: a string, a comment, an entity name (#n), the end of the record
STEP_TOKENS = re.compile(rb"'(?:[^']|'')*'|/\*.*?\*/|#(\d+)|(;)", re.DOTALL)


def step_referrers(path: Path, count: int) -> list[list[int]] | None:
    """For each entity of a STEP file (its number in the model, 1-based, index 0 unused), the
    numbers of the entities whose records name it; None when the file's records are not the
    model's ``count`` entities in order (then nothing is judged unused)."""
    data = path.read_bytes()
    start = data.find(b"DATA;")
    if start < 0:
        return None
    order: dict[int, int] = {}
    references: list[list[int]] = []
    current: list[int] | None = None
    for match in STEP_TOKENS.finditer(data, start + 5):
        name, end = match.group(1), match.group(2)
        if end is not None:
            current = None
        elif name is not None and current is None:
            order[int(name)] = len(references) + 1
            current = []
            references.append(current)
        elif name is not None and current is not None:
            current.append(int(name))
    if len(references) != count:
        return None
    referrers: list[list[int]] = [[] for _ in range(count + 1)]
    for number, names in enumerate(references, start=1):
        for name in names:
            if name in order:
                referrers[order[name]].append(number)
    return referrers


def _used(number: int, referrers: list[list[int]], translated: set[int]) -> bool:
    """Whether a translated entity refers, directly or through others, to entity ``number``."""
    seen, stack = {number}, [number]
    while stack:
        current = stack.pop()
        if current in translated:
            return True
        for above in referrers[current]:
            if above not in seen:
                seen.add(above)
                stack.append(above)
    return False


def judge(path: Path, kind: str, failures: list[LoadFailure], model, process) -> list[str]:
    """The warnings for ``failures`` no translated shape depends on; the file refused otherwise.

    Parameters
    ----------
    path : Path
    kind : str
        ``"STEP"`` or ``"IGES"``.
    failures : list of LoadFailure
        From :func:`load_failures`, before the translation.
    model : Interface_InterfaceModel
        The file's entities.
    process : Transfer_TransientProcess
        The translation's, after it ran.

    Raises
    ------
    MeshtumbleError
        ``"<path>: a broken <kind> file: <the first failure> (in <entity> #<n>, which its shapes
        use) (and N more)"``.
    """
    referrers = step_referrers(path, model.NbEntities()) if kind == "STEP" else None
    translated = _translated(model, process) if referrers is not None else set()
    names: Counter[str] = Counter()
    unused: Counter[str] = Counter()
    broken = []
    for failure in failures:
        if failure.entity is not None and NAME_PARAMETER.search(failure.message):
            names[failure.kind] += 1
        elif failure.entity is not None and referrers is not None and not _used(failure.number, referrers, translated):
            unused[failure.kind] += 1
        else:
            broken.append(failure)
    if broken:
        first = broken[0]
        more = f" (and {len(broken) - 1} more)" if len(broken) > 1 else ""
        raise MeshtumbleError(f"{path}: a broken {kind} file: {first.said}, which its shapes use{more}")
    notes = []
    if unused:
        several = sum(unused.values()) > 1
        notes.append(
            f"ignored {sum(unused.values())} entit{'ies that fail' if several else 'y that fails'} "
            f"OpenCASCADE's load check and that no shape uses ({_counted(unused)})"
        )
    if names:
        notes.append(
            f"ignored {sum(names.values())} unreadable name{'s' if sum(names.values()) > 1 else ''} "
            f"(not quoted strings, as OpenCASCADE's load check says) of {_counted(names)}"
        )
    return notes


def _counted(counts: Counter[str]) -> str:
    return ", ".join(f"{n} {kind}" for kind, n in counts.most_common())
