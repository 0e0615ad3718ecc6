"""Side-by-side comparison with values read off Inventor's iProperties (Physical tab).

The values come from a small TOML file. Numbers may be written as strings to keep the digits
Inventor printed (``Ixx = "0.2990"``); a plain number counts to its shortest decimal form. A
value agrees when meshtumble's differs from it by at most half a unit in its last printed digit
(the article's 0.299 means ±0.0005)::

    [units]            # the document's units as Inventor showed them
    length = "mm"      # mm | cm | m | in | ft   (area, volume, centre of gravity)
    mass = "kg"        # kg | g | lb
    inertia = "kg-cm2" # optional; default mass·length²
    products = "tensor"  # or "positive" (SolidWorks, some Inventor set-ups)

    [general]          # Inventor's "General Properties"
    mass = "0.052"
    area = "4748.0"
    volume = "11447.6"
    center_of_gravity = ["8.512", "0.000", "0.000"]

    [center_of_gravity_inertia]   # about the CoG, part axes: Ixx Iyy Izz Ixy Iyz Ixz
    Ixx = "0.299"
    [global_inertia]              # about the part origin, same keys
    [principal]                   # I1 I2 I3 (Inventor's labelling) and Rx Ry Rz in degrees
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from decimal import Decimal, InvalidOperation
from importlib.resources.abc import Traversable
from pathlib import Path

from .errors import MeshtumbleError
from .massprops import Analysis, displayed_tensor
from .tomlfile import read_toml
from .units import DEFAULT_PRODUCTS, DEFAULT_UNITS, INERTIA_KG_M2, LENGTH_M, MASS_KG, PRODUCTS

#: the tables of a comparison file and their keys
_SECTIONS = {
    "units": ("length", "mass", "inertia", "products"),
    "general": ("mass", "area", "volume", "center_of_gravity"),
    "center_of_gravity_inertia": ("Ixx", "Iyy", "Izz", "Ixy", "Iyz", "Ixz"),
    "global_inertia": ("Ixx", "Iyy", "Izz", "Ixy", "Iyz", "Ixz"),
    "principal": ("I1", "I2", "I3", "Rx", "Ry", "Rz"),
}

_TENSOR_KEYS = {"Ixx": (0, 0), "Iyy": (1, 1), "Izz": (2, 2), "Ixy": (0, 1), "Iyz": (1, 2), "Ixz": (0, 2)}


@dataclass(frozen=True)
class Comparison:
    """One compared quantity, both values in the file's units.

    ``tolerance`` is half a unit in the last digit of ``printed``.
    """

    quantity: str
    unit: str
    printed: str
    reference: float
    ours: float
    tolerance: float

    @property
    def difference(self) -> float:
        return self.ours - self.reference

    @property
    def relative(self) -> float | None:
        return self.difference / self.reference if self.reference else None

    @property
    def agrees(self) -> bool:
        # a hair of slack for the binary representation of the printed decimal
        return abs(self.difference) <= self.tolerance * (1 + 1e-9) + 1e-15 * abs(self.reference)


def _printed(value, where: str, path: Path | Traversable) -> tuple[str, float, float]:
    """(text, value, half unit in the last digit) of one value from the TOML file."""
    if isinstance(value, bool) or not isinstance(value, (str, int, float)):
        raise MeshtumbleError(f"{path}: {where} must be a number or a string holding one")
    text = value.strip() if isinstance(value, str) else repr(value)
    try:
        number = Decimal(text)
    except InvalidOperation:
        raise MeshtumbleError(f"{path}: {where} = {value!r} is not a number") from None
    if not number.is_finite():
        raise MeshtumbleError(f"{path}: {where} = {value!r} is not finite")
    half_unit = float(Decimal(5).scaleb(int(number.as_tuple().exponent) - 1))  # finite: an int exponent
    return text, float(number), half_unit


def _unit(table: dict, key: str, choices: dict, default: str, path: Path | Traversable) -> str:
    unit = table.get(key, default)
    if unit not in choices:
        raise MeshtumbleError(f"{path}: [units] {key} = {unit!r} (choose from {', '.join(choices)})")
    return unit


def compare(analysis: Analysis, path: str | os.PathLike | Traversable) -> list[Comparison]:  # noqa: C901, PLR0912
    """Compare ``analysis`` with the iProperties values in the TOML file at ``path``.

    ``path`` may be package data, e.g. ``meshtumble.shapes.SHAPES["t-handle"].reference``.
    """
    data = read_toml(path)
    path = Path(path) if isinstance(path, (str, os.PathLike)) else path
    from .config import refuse_unknown_keys

    refuse_unknown_keys(data, _SECTIONS, f"{path}")
    for key in _SECTIONS:
        if not isinstance(data.get(key, {}), dict):
            raise MeshtumbleError(f"{path}: {key} must be a table ([{key}])")
        refuse_unknown_keys(data.get(key, {}), _SECTIONS[key], f"{path}: [{key}]")
    units = data.get("units", {})
    length = _unit(units, "length", LENGTH_M, DEFAULT_UNITS, path)
    mass_unit = _unit(units, "mass", MASS_KG, "kg", path)
    default_inertia = f"{mass_unit}-{length}2"
    inertia_units = {**INERTIA_KG_M2, default_inertia: MASS_KG[mass_unit] * LENGTH_M[length] ** 2}
    inertia_unit = _unit(units, "inertia", inertia_units, default_inertia, path)
    products = _unit(units, "products", PRODUCTS, DEFAULT_PRODUCTS, path)
    to_length, to_mass, to_inertia = LENGTH_M[length], MASS_KG[mass_unit], inertia_units[inertia_unit]
    p = analysis.properties

    general = data.get("general", {})
    wanted: list[tuple[str, str, object, float]] = []  # (quantity, unit, printed value, ours)
    for key, ours, unit, scale in (
        ("mass", p.mass, mass_unit, to_mass),
        ("area", p.area, f"{length}^2", to_length**2),
        ("volume", p.volume, f"{length}^3", to_length**3),
    ):
        if key in general:
            wanted.append((key, unit, general[key], ours / scale))
    if "center_of_gravity" in general:
        cog = general["center_of_gravity"]
        if not isinstance(cog, list) or len(cog) != 3:
            raise MeshtumbleError(f"{path}: center_of_gravity must be a list of three values (x, y, z)")
        for axis, value, ours in zip("xyz", cog, p.centroid):
            wanted.append((f"center of gravity {axis}", length, value, ours / to_length))
    for section, tensor, label in (
        ("center_of_gravity_inertia", p.inertia_centroid, "at CoG"),
        ("global_inertia", p.inertia_origin, "at origin"),
    ):
        shown = displayed_tensor(tensor, products)
        for key, value in data.get(section, {}).items():
            if key not in _TENSOR_KEYS:
                raise MeshtumbleError(f"{path}: [{section}] {key}: expected one of {', '.join(_TENSOR_KEYS)}")
            i, j = _TENSOR_KEYS[key]
            wanted.append((f"{key} {label}", inertia_unit, value, shown[i, j] / to_inertia))
    principal = {"I1": p.inventor_moments[0], "I2": p.inventor_moments[1], "I3": p.inventor_moments[2]}
    angles = dict(zip(("Rx", "Ry", "Rz"), p.rotation_to_principal_deg))
    for key, value in data.get("principal", {}).items():
        if key in principal:
            wanted.append((f"principal {key}", inertia_unit, value, principal[key] / to_inertia))
        elif key in angles:
            wanted.append((f"rotation to principal {key}", "deg", value, angles[key]))
        else:
            raise MeshtumbleError(f"{path}: [principal] {key}: expected I1, I2, I3, Rx, Ry or Rz")
    if not wanted:
        raise MeshtumbleError(f"{path}: no values to compare (see `meshtumble analyze --help`)")
    out = []
    for quantity, unit, value, ours in wanted:
        text, reference, tolerance = _printed(value, quantity, path)
        out.append(Comparison(quantity, unit, text, reference, float(ours), tolerance))
    return out


def comparison_rows(comparisons: list[Comparison]) -> list[dict]:
    """JSON-ready rows of :func:`compare`'s result."""
    return [
        {
            "quantity": c.quantity,
            "unit": c.unit,
            "inventor": c.printed,
            "meshtumble": c.ours,
            "difference": c.difference,
            "relative": c.relative,
            "tolerance": c.tolerance,
            "agrees": c.agrees,
        }
        for c in comparisons
    ]


__all__ = ["Comparison", "compare", "comparison_rows"]


def study_reference(
    analysis: Analysis, path: str | os.PathLike | None = None
) -> tuple[str | os.PathLike | Traversable | None, list[str]]:
    """The Inventor values ``meshtumble tumble`` compares ``analysis`` with, and notes on why none.

    ``path`` (``--compare``) if given; else a built-in shape's own values (package data) when it
    was built with the default dimensions and the material is the study's
    (:data:`meshtumble.requests.STUDY_MATERIAL`, which the shipped values are for).

    Returns
    -------
    reference : path, Traversable or None
        The TOML file to compare with, or None.
    notes : list of str
        Why a shipped reference is not used (missing from the installation, another material).
    """
    if path is not None:
        return path, []
    from .materials import find_material
    from .requests import STUDY_MATERIAL
    from .shapes import reference_for

    reference = reference_for(analysis.part)
    if reference is None:
        return None, []
    if not reference.is_file():  # a broken installation: say so rather than skip the comparison silently
        return None, [f"{reference} not found; no comparison with Inventor"]
    if analysis.material.density != find_material(STUDY_MATERIAL).density:
        # the shipped values are the study material's part: another material cannot agree with them
        return None, [
            f"no comparison with Inventor (its values are for {STUDY_MATERIAL}, "
            f"not {analysis.material.name}); --compare FILE gives yours"
        ]
    return reference, []
