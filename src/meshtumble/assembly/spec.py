"""The assembly TOML, read and checked before any part is loaded (:func:`read_assembly_toml`).

::

    name = "bracket-with-insert"        # optional; default the TOML's stem
    [units]
    length = "mm"                        # translate, at and shape dimensions; default mm

    [[part]]
    name = "body"                        # optional; default the file's stem (or the shape's name)
    file = "body.stl"                    # relative to the TOML; or shape = "t-handle" + its dimensions
    units = "mm"                         # the file's length unit where the file declares none
    material = "al6061"                  # or density = "2.7 g/cm^3", or mass = "125 g"
    translate = [0, 0, 0]
    rotate_deg = [0, 0, 30]              # Rx, Ry, Rz about the fixed axes, R = Rz·Ry·Rx; p -> R p + t
    strict = true                        # refuse the part if its surfaces cross or its solids overlap

    [[point_mass]]
    name = "battery"
    mass = "45 g"
    at = [10, 0, 5]

A ``shape`` entry takes its shape's dimensions as keys (``diameter = 20``), lengths in the
assembly's ``[units] length`` like every other position in the file (a dimension whose
:class:`~meshtumble.shapes.Parameter` unit is not ``"m"`` is taken as it is), and ``segments``.
At most one of ``material``, ``density``, ``mass`` (a mass override: the density follows from
the part's volume); with none the caller's default applies. Names are unique across parts and
point masses. Every refusal is one line naming the TOML, the entry and the key.

``strict`` (true or false) at the top of the file is every part's default, a ``[[part]]``'s own
overrides it; ``--strict`` on the command line makes every part strict. A strict part is refused
as ``analyze --strict`` refuses a file: any crossing of its surfaces or overlap of its bodies or
solids (mesh or B-rep). Parts overlapping *each other* are not judged: components of an assembly
may interpenetrate, their volumes add (see :func:`meshtumble.massprops.analyze_assembly`).
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..config import refuse_unknown_keys
from ..core.inertia import rotation_from_deg
from ..errors import MeshtumbleError
from ..geometry import MAX_COORDINATE
from ..materials import Material, find_material, parse_density
from ..readers import check_regular_file
from ..requests import SurfaceMethod, is_assembly_file
from ..surfacekeys import SURFACE_KEYS, surface_from_table
from ..tomlfile import read_toml
from ..units import DEFAULT_UNITS, LENGTH_M, MASS_KG, length_scale

#: most parts and point masses an assembly TOML may list; refused before any part is loaded
MAX_ENTRIES = 10_000

#: the keys of the file, of ``[units]``, of every ``[[part]]`` and of every ``[[point_mass]]``
TOP_KEYS = ("name", "units", "part", "point_mass")
UNITS_KEYS = ("length",)
PART_KEYS = ("name", "file", "shape", "units", "material", "density", "mass", "translate", "rotate_deg")
SHAPE_KEYS = ("segments",)
POINT_MASS_KEYS = ("name", "mass", "at")

#: the keys saying how strictly a part is checked: at the top of the file (every part's default) and in a [[part]]
STRICT_KEYS = ("strict",)

_MASS = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|[-+]?(?:nan|inf))\s*(\S*)\s*$", re.I)


@dataclass(frozen=True, eq=False)
class PartEntry:
    """One ``[[part]]``, checked (not yet loaded).

    Attributes
    ----------
    where : str
        ``"<toml>: part <i> '<name>'"``, how refusals name it.
    name : str
    file : Path or None
        The mesh file, resolved against the TOML's folder (None for a shape).
    shape : str or None
        A key of :data:`meshtumble.shapes.SHAPES`.
    dimensions : dict of str to float
        The shape's dimensions given, in the units of its parameters (m for lengths).
    segments : int or None
    units : str or None
        The file's length unit (a shape's report unit); None: the caller's, else the file's.
    material : Material or None
        From ``material`` or ``density``; None for a mass override or when neither is given.
    mass : float or None
        The mass override, kg.
    mass_text : str or None
        The override as written (for the material's source).
    rotation : ndarray, shape (3, 3)
    translation : ndarray, shape (3,)
        m.
    surface : SurfaceMethod or None
        The keys ``hull``, ``shell``, ``fill_holes`` (:mod:`meshtumble.surfacekeys`): how a file's
        surface that is not a clean solid gets mass properties, as ``--hull``... do.
    strict : bool
        Refuse the part if its surfaces cross or its bodies or solids overlap (``strict``, its
        own or the file's).
    """

    where: str
    name: str
    file: Path | None
    shape: str | None
    dimensions: dict[str, float] = field(default_factory=dict)
    segments: int | None = None
    units: str | None = None
    material: Material | None = None
    mass: float | None = None
    mass_text: str | None = None
    rotation: np.ndarray = field(default_factory=lambda: np.eye(3))
    translation: np.ndarray = field(default_factory=lambda: np.zeros(3))
    surface: SurfaceMethod | None = None
    strict: bool = False


@dataclass(frozen=True, eq=False)
class AssemblySpec:
    """An assembly TOML, checked: its name, length unit, parts to load and point masses (SI)."""

    path: Path
    name: str
    units: str
    parts: tuple[PartEntry, ...]
    point_masses: tuple[tuple[str, float, np.ndarray], ...]


def parse_mass(text) -> float:
    """A mass such as ``"125 g"``, ``"0.2 kg"`` or ``"1.5 lb"``, in kg (positive, finite).

    Raises
    ------
    MeshtumbleError
        ``"mass '<text>': <problem>"``: not a number and a unit, a bare number (give a unit), an
        unknown unit, a mass that is not positive and finite.
    """
    if isinstance(text, bool) or not isinstance(text, (str, int, float)):
        raise MeshtumbleError(f"mass {text!r}: expected a number and a unit, e.g. '125 g'")
    match = _MASS.match(str(text))
    if not match:
        raise MeshtumbleError(f"mass {text!r}: expected a number and a unit, e.g. '125 g'")
    value, unit = float(match.group(1)), match.group(2)
    if not unit:
        raise MeshtumbleError(f"mass {text!r}: give a unit ({', '.join(MASS_KG)}), e.g. '{value:g} g'")
    if unit.lower() not in MASS_KG:
        raise MeshtumbleError(f"mass {text!r}: unknown unit {unit!r} (use {', '.join(MASS_KG)})")
    mass = value * MASS_KG[unit.lower()]
    if not (mass > 0 and math.isfinite(mass)):
        raise MeshtumbleError(f"mass {text!r}: must be positive and finite")
    return mass


def read_assembly_toml(path: str | os.PathLike, *, segments: int | None = None) -> AssemblySpec:
    """Read and check an assembly TOML (see the module docstring); load nothing.

    Parameters
    ----------
    path : str or path-like
        The TOML; ``file`` entries are relative to its folder.
    segments : int, optional
        A shape's tessellation where its entry gives none.

    Returns
    -------
    AssemblySpec

    Raises
    ------
    MeshtumbleError
        One line ``<toml>: <entry>: <key>: <problem>`` (the size limit and TOML syntax through
        :func:`meshtumble.tomlfile.read_toml`).
    """
    path = Path(path)
    data = read_toml(path)
    refuse_unknown_keys(data, TOP_KEYS + STRICT_KEYS, str(path))
    strict = _flag(str(path), data, "strict", False)
    name = data.get("name", path.stem)
    name = _check_name(str(path), name)
    units_table = data.get("units", {})
    if not isinstance(units_table, dict):
        raise MeshtumbleError(f'{path}: units: expected a table [units] with length = "mm"')
    refuse_unknown_keys(units_table, UNITS_KEYS, f"{path}: [units]")
    units = _unit(f"{path}: [units]", units_table.get("length", DEFAULT_UNITS), "length")
    parts, masses = (_tables(path, data, key) for key in ("part", "point_mass"))
    if len(parts) + len(masses) > MAX_ENTRIES:
        raise MeshtumbleError(
            f"{path}: {len(parts)} parts and {len(masses)} point masses, "
            f"more than the {MAX_ENTRIES} an assembly may have"
        )
    if not parts and not masses:
        raise MeshtumbleError(f"{path}: no [[part]] and no [[point_mass]]: an assembly needs at least one")
    scale = length_scale(units)
    entries = tuple(_part(path, i, table, scale, segments, strict) for i, table in enumerate(parts, 1))
    point_masses = tuple(_point_mass(path, i, table, scale) for i, table in enumerate(masses, 1))
    seen: dict[str, str] = {}
    for where, entry_name in [(e.where, e.name) for e in entries] + [(w, n) for n, _, _, w in point_masses]:
        if entry_name in seen:
            raise MeshtumbleError(f"{where}: name {entry_name!r}: already the name of {seen[entry_name]}")
        seen[entry_name] = where.removeprefix(f"{path}: ")
    return AssemblySpec(path, name, units, entries, tuple((n, m, at) for n, m, at, _ in point_masses))


def _tables(path: Path, data: dict, key: str) -> list[dict]:
    value = data.get(key, [])
    if not isinstance(value, list) or not all(isinstance(t, dict) for t in value):
        raise MeshtumbleError(f"{path}: {key}: expected [[{key}]] tables (an array of tables)")
    return value


#: longest name accepted: it becomes part of run folder names and entity paths
MAX_NAME = 200


def _check_name(where: str, name) -> str:
    """A name: a non-empty string of printable characters (no terminal escapes), at most MAX_NAME long."""
    if not isinstance(name, str) or not name.strip():
        raise MeshtumbleError(f"{where}: name: expected a non-empty string, got {name!r}")
    if not name.isprintable():
        raise MeshtumbleError(f"{where}: name {name!r}: control characters are not allowed")
    if len(name) > MAX_NAME:
        raise MeshtumbleError(f"{where}: name: {len(name)} characters, more than the {MAX_NAME} allowed")
    return name


def _where(path: Path, kind: str, index: int, table: dict) -> str:
    name = table.get("name")
    return f"{path}: {kind} {index}" + (f" {name!r}" if isinstance(name, str) else "")


def _part(path: Path, index: int, table: dict, scale: float, segments: int | None, strict: bool) -> PartEntry:  # noqa: C901, PLR0912
    from ..shapes import SHAPES

    where = _where(path, "part", index, table)
    shape = table.get("shape")
    found, shape_key = None, None
    if shape is not None:
        if not isinstance(shape, str) or shape.strip().lower() not in SHAPES:
            raise MeshtumbleError(f"{where}: shape {shape!r}: not a built-in shape (known: {', '.join(SHAPES)})")
        shape_key = shape.strip().lower()
        found = SHAPES[shape_key]
    refuse_unknown_keys(
        table, PART_KEYS + SURFACE_KEYS + STRICT_KEYS + ((*found.parameters, *SHAPE_KEYS) if found else ()), where
    )
    surface = surface_from_table(table, f"{where}:")
    if surface is not None and found is not None:
        raise MeshtumbleError(f"{where}: {surface.option.lstrip('-').replace('-', '_')} applies to a file, not a shape")
    if ("file" in table) == (found is not None):
        raise MeshtumbleError(f"{where}: give exactly one of file and shape")
    given = [key for key in ("material", "density", "mass") if key in table]
    if len(given) > 1:
        raise MeshtumbleError(f"{where}: {' and '.join(given)} both given; give one of material, density, mass")
    file = None
    if found is None:
        text = table["file"]
        if not isinstance(text, str) or not text.strip():
            raise MeshtumbleError(f"{where}: file: expected a path relative to the TOML, got {text!r}")
        file = path.parent / text
        if is_assembly_file(file):
            raise MeshtumbleError(f"{where}: file {text!r}: an assembly TOML cannot be a part of another")
        try:
            check_regular_file(file, "mesh file")
        except MeshtumbleError as exc:
            raise MeshtumbleError(f"{where}: file {text!r}: {str(exc).removeprefix(f'{file}: ')} ({file})") from None
    name = table.get("name", file.stem if file is not None else shape_key)
    name = _check_name(where, name)
    dimensions, part_segments = {}, segments
    if found is not None:
        for key, parameter in found.parameters.items():
            if key in table:
                value = _number(where, key, table[key])
                dimensions[key] = value * scale if parameter.unit == "m" else value
        if "segments" in table:
            part_segments = table["segments"]
            if isinstance(part_segments, bool) or not isinstance(part_segments, int) or part_segments < 3:
                raise MeshtumbleError(
                    f"{where}: segments: expected a whole number of at least 3, got {part_segments!r}"
                )
    units = _unit(where, table["units"], "units") if "units" in table else None
    material, mass, mass_text = None, None, None
    if "material" in table:
        material = _checked(where, "material", lambda: find_material(_text(where, "material", table["material"])))
    elif "density" in table:
        density = _checked(where, "density", lambda: parse_density(str(table["density"])))
        material = Material("custom", density, f"density = {table['density']!r} in {path}")
    elif "mass" in table:
        mass_text = str(table["mass"])
        mass = _checked(where, "mass", lambda: parse_mass(table["mass"]))
    rotation = rotation_from_deg(_vector(where, table, "rotate_deg", 1.0, math.inf))
    translation = _vector(where, table, "translate", scale, MAX_COORDINATE)
    return PartEntry(
        where, name, file, shape_key, dimensions, part_segments, units,
        material, mass, mass_text, rotation, translation, surface, _flag(where, table, "strict", strict),
    )  # fmt: skip


def _point_mass(path: Path, index: int, table: dict, scale: float) -> tuple[str, float, np.ndarray, str]:
    where = _where(path, "point_mass", index, table)
    refuse_unknown_keys(table, POINT_MASS_KEYS, where)
    name = table.get("name", f"point mass {index}")
    name = _check_name(where, name)
    for key in ("mass", "at"):
        if key not in table:
            raise MeshtumbleError(f"{where}: {key}: missing (a point mass needs mass and at)")
    mass = _checked(where, "mass", lambda: parse_mass(table["mass"]))
    return name, mass, _vector(where, table, "at", scale, MAX_COORDINATE), where


def _checked(where: str, key: str, read):
    """``read()``, its refusal prefixed with the entry (and the key where the message lacks it)."""
    try:
        return read()
    except MeshtumbleError as exc:
        message = str(exc)
        for prefix in ("--density ", "mass "):  # parse_density's and parse_mass's own prefix
            if message.startswith(prefix):
                message = key + " " + message.removeprefix(prefix)
                break
        else:
            message = f"{key}: {message}"
        raise MeshtumbleError(f"{where}: {message}") from None


def _text(where: str, key: str, value) -> str:
    if not isinstance(value, str):
        raise MeshtumbleError(f"{where}: {key}: expected a string, got {value!r}")
    return value


def _unit(where: str, value, key: str) -> str:
    if not isinstance(value, str) or value not in LENGTH_M:
        raise MeshtumbleError(f"{where}: {key} {value!r}: unknown length unit (choose from {', '.join(LENGTH_M)})")
    return value


def _flag(where: str, table: dict, key: str, default: bool) -> bool:
    """``table[key]``, true or false (``default`` if absent)."""
    value = table.get(key, default)
    if not isinstance(value, bool):
        raise MeshtumbleError(f"{where}: {key}: expected true or false, got {value!r}")
    return value


def _number(where: str, key: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise MeshtumbleError(f"{where}: {key}: expected a finite number, got {value!r}")
    return float(value)


def _vector(where: str, table: dict, key: str, scale: float, largest: float) -> np.ndarray:
    """``table[key]``, three finite numbers of at most ``largest`` in size once scaled (zeros if absent)."""
    value = table.get(key, [0, 0, 0])
    if not isinstance(value, list) or len(value) != 3:
        got = f"{len(value)} values" if isinstance(value, list) else repr(value)
        raise MeshtumbleError(f"{where}: {key}: expected 3 numbers [x, y, z], got {got}")
    vector = np.array([_number(where, key, v) for v in value]) * scale
    if not np.all(np.abs(vector) <= largest):
        raise MeshtumbleError(f"{where}: {key}: {value} is out of range (at most {largest:g} in size)")
    return vector
