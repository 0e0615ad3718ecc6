"""``--material-map``: materials by glob patterns on object names (first match wins).

``"insert*=steel,*=al6061"`` gives steel to every object whose name starts with ``insert`` and
Aluminium 6061 to the rest. A material is a name of :data:`meshtumble.materials.MATERIALS` (or
an alias) or a density with its unit (``"bolt*=7.9 g/cm^3"``). Patterns are
:func:`fnmatch.fnmatchcase` globs (``*``, ``?``, ``[seq]``), case-sensitive on every platform.
"""

from __future__ import annotations

from fnmatch import fnmatchcase

from ..errors import MeshtumbleError
from ..materials import Material, find_material, parse_density

#: most entries a material map may have (each pattern is tried against every object's name)
MAX_MAP_ENTRIES = 1000

#: a material map once parsed: (glob pattern, material) in the order given
MaterialMap = tuple[tuple[str, Material], ...]


def parse_material_map(text: str) -> MaterialMap:
    """The (pattern, material) pairs of ``--material-map``, in order.

    Parameters
    ----------
    text : str
        ``"pattern=material,pattern=material,..."``; a material is a library name or alias
        (:func:`meshtumble.materials.find_material`) or a density with a unit
        (:func:`meshtumble.materials.parse_density`, kg/m³ inside).

    Returns
    -------
    tuple of (str, Material)

    Raises
    ------
    MeshtumbleError
        One line naming ``--material-map`` and the entry: an empty map, an entry without ``=``,
        an empty pattern or material, an unknown material, a bad density, too many entries.
    """
    # an empty entry (a trailing comma, '*=steel,') is a slip, not a pattern: dropped
    entries = [entry.strip() for entry in text.split(",") if entry.strip()]
    if not entries:
        raise MeshtumbleError(f"--material-map {text!r}: give pattern=material pairs, e.g. 'insert*=steel,*=al6061'")
    if len(entries) > MAX_MAP_ENTRIES:
        raise MeshtumbleError(f"--material-map: {len(entries)} entries, more than the {MAX_MAP_ENTRIES} allowed")
    pairs = []
    for entry in entries:
        pattern, equals, name = (part.strip() for part in entry.partition("="))
        if not equals:
            raise MeshtumbleError(f"--material-map {entry!r}: expected pattern=material, e.g. 'insert*=steel'")
        if not pattern:
            raise MeshtumbleError(f"--material-map {entry!r}: empty pattern before '=' (use '*' for every object)")
        if not name:
            raise MeshtumbleError(f"--material-map {entry!r}: no material after '='")
        pairs.append((pattern, _material(entry, name)))
    return tuple(pairs)


def _material(entry: str, name: str) -> Material:
    """The library material ``name``, or a custom one of the density ``name`` (it starts with a digit)."""
    try:
        if name[0].isdigit() or name[0] in "+-.":
            return Material("custom", parse_density(name), f"--material-map {entry}")
        return find_material(name)
    except MeshtumbleError as exc:
        message = str(exc).removeprefix(f"--density {name!r}: ")
        raise MeshtumbleError(f"--material-map {entry!r}: {message}") from None


def match_material(material_map: MaterialMap, name: str) -> Material | None:
    """The material of the first pattern of ``material_map`` that matches ``name``, else None."""
    for pattern, material in material_map:
        if fnmatchcase(name, pattern):
            return material
    return None


def as_material_map(value: str | MaterialMap | None) -> MaterialMap | None:
    """``value`` parsed if it is the option's text, as given if already parsed, None for None or ``""``."""
    if value is None or (isinstance(value, str) and not value.strip()):
        return None
    return parse_material_map(value) if isinstance(value, str) else tuple(value)
