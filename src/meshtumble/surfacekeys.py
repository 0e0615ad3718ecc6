"""The TOML keys of the surface methods (``--hull``, ``--shell``, ``--fill-holes``, ``--solid``),
the same in an assembly's ``[[part]]`` and a run's ``config.toml`` ``[part]``: ``hull = true``,
``shell = "1.5 mm"``, ``fill_holes = true``, ``fill_holes = "2 mm"`` or ``solid = "winding"``.

:func:`surface_from_table` reads them into a :class:`~meshtumble.requests.SurfaceMethod`,
:func:`surface_record` writes one back (lengths in metres, exactly). Import-light (no numpy).
"""

from __future__ import annotations

from .errors import MeshtumbleError
from .limits import short_repr
from .requests import SurfaceMethod

#: the keys, by the method each asks for
SURFACE_KEYS = ("hull", "shell", "fill_holes", "solid")
_METHOD_OF_KEY = {"hull": "hull", "shell": "shell", "fill_holes": "filled"}
#: what ``solid = ...`` takes (``--solid``'s choices), by the method each asks for
SOLID_CHOICES = {"winding": "winding"}


def surface_from_table(table: dict, where: str) -> SurfaceMethod | None:
    """The surface method a TOML table's keys ask for (None: none); refusals name ``where``.

    ``hull`` takes true or false; ``shell`` a length with its unit (a string); ``fill_holes``
    true (the default size), false, or a length with its unit; ``solid`` one of
    :data:`SOLID_CHOICES`. Two methods at once are refused.
    """
    from .units import parse_length

    chosen: list[SurfaceMethod] = []
    for key in SURFACE_KEYS:
        value = table.get(key)
        if value is None or value is False:
            continue
        if key == "solid":
            if value not in SOLID_CHOICES:
                choices = " or ".join(f'"{name}"' for name in SOLID_CHOICES)
                raise MeshtumbleError(f"{where} solid = {short_repr(value)}: expected {choices}")
            chosen.append(SurfaceMethod(SOLID_CHOICES[value]))
            continue
        if value is True and key != "shell":
            chosen.append(SurfaceMethod(_METHOD_OF_KEY[key]))
            continue
        if not isinstance(value, str) or key == "hull":
            expected = "true or false" if key == "hull" else 'a length with its unit, e.g. "1.5 mm"'
            raise MeshtumbleError(f"{where} {key} = {short_repr(value)}: expected {expected}")
        try:
            length = parse_length(value, key)
        except ValueError as exc:
            raise MeshtumbleError(f"{where} {key} = {short_repr(value)}: {exc}") from None
        chosen.append(
            SurfaceMethod("shell", thickness=length) if key == "shell" else SurfaceMethod("filled", max_hole=length)
        )
    if len(chosen) > 1:
        keys = " and ".join(key for key in SURFACE_KEYS if table.get(key) not in (None, False))
        raise MeshtumbleError(f"{where} {keys}: different ways to make the solid: choose one")
    return chosen[0] if chosen else None


def surface_record(surface: SurfaceMethod) -> dict:
    """The TOML keys that ask for ``surface`` again, lengths in metres (``repr``: read back exactly)."""
    if surface.method == "hull":
        return {"hull": True}
    if surface.method == "shell":
        return {"shell": f"{surface.thickness!r} m"}
    if surface.method in SOLID_CHOICES.values():
        return {"solid": next(name for name, method in SOLID_CHOICES.items() if method == surface.method)}
    return {"fill_holes": True if surface.max_hole is None else f"{surface.max_hole!r} m"}
