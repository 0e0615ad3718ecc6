"""Built-in shapes: the registry :data:`SHAPES`, name → :class:`Shape`.

Each entry has a builder, its parameters (defaults and units), the exact solid of the same
dimensions (so a built-in part's tessellation error is measured against its own closed form) and
an Inventor reference TOML for the default dimensions, or None. ``load_part(name)`` builds a
registered shape; :meth:`SHAPES.register <meshtumble.registry.Registry.register>` adds one::

    from meshtumble.shapes import SHAPES, Parameter, Shape, make_part

    def build_plate(side=0.1, thickness=0.01, segments=None, units="mm"):
        ...  # vertices (m) and counter-clockwise faces of the plate
        return make_part(vertices, faces, shape="plate", units=units,
                         parameters={"side": side, "thickness": thickness})

    SHAPES.register("plate", Shape(build_plate, {"side": Parameter(0.1, "m"),
                                                 "thickness": Parameter(0.01, "m")}))

The built-in entries: ``t-handle`` (the article's T-handle, titanium) and ``explorer-1`` (the
Explorer 1 satellite, its own density). Names are case-insensitive.

The Inventor values of the T-handle ship as package data (``t_handle.iproperties.toml``, read
through :mod:`importlib.resources`), so they are found wherever meshtumble is installed.
"""

from __future__ import annotations

import math
import os
from importlib.resources.abc import Traversable
from pathlib import Path

from ..core.solids import ExactSolid
from ..errors import MeshtumbleError
from ..registry import Registry
from ..units import DEFAULT_UNITS, length_unit
from ._base import BuiltinPart, Parameter, Shape, as_builtin, make_part
from .explorer_1 import EXPLORER_1
from .t_handle import NAME as T_HANDLE_NAME
from .t_handle import T_HANDLE, build_t_handle

__all__ = [
    "SHAPES",
    "BuiltinPart",
    "Parameter",
    "Shape",
    "as_builtin",
    "build_shape",
    "build_t_handle",
    "exact_solid",
    "find_shape",
    "make_part",
    "reference_for",
]


def _key(name: str) -> str:
    return name.strip().lower()


def _check_shape(name: str, shape: Shape) -> None:
    if not callable(shape.builder):
        raise ValueError(f"shape {name!r}: its builder is not callable")


#: built-in shape name (lower case) → :class:`Shape`
SHAPES: Registry[Shape] = Registry("shape", Shape, key=_key, check=_check_shape)


def find_shape(name: str) -> Shape:
    """The registered shape ``name`` (case-insensitive); a one-line :class:`MeshtumbleError`
    listing the built-in ones otherwise."""
    shape = SHAPES.get(_key(name)) if isinstance(name, str) else None
    if shape is None:
        raise MeshtumbleError(f"unknown shape {name!r} (built-in: {', '.join(SHAPES)})")
    return shape


def build_shape(name: str, *, segments: int | None = None, units: str | None = None) -> BuiltinPart:
    """The registered shape ``name`` (case-insensitive) built with its default dimensions.

    Parameters
    ----------
    name : str
        A key of :data:`SHAPES`.
    segments : int, optional
        Tessellation (default :data:`meshtumble.geometry.DEFAULT_SEGMENTS`).
    units : str, optional
        The unit its reports and STL use (default :data:`meshtumble.units.DEFAULT_UNITS`); the
        part itself is in metres whatever it is.

    Raises
    ------
    MeshtumbleError
        An unknown name (listing the built-in ones), an unknown unit, or segments out of range.
    """
    from ..geometry import DEFAULT_SEGMENTS

    shape = find_shape(name)
    return shape.builder(
        segments=DEFAULT_SEGMENTS if segments is None else segments,
        units=DEFAULT_UNITS if units is None else length_unit(units),
    )


def _built_from(part) -> tuple[Shape, dict[str, float]] | None:
    """The registered shape a part was built from and its full parameters, or None."""
    if not isinstance(part, BuiltinPart) or part.source != "built-in":
        return None
    shape = SHAPES.get(_key(part.shape))
    if shape is None:
        return None
    return shape, {**shape.defaults(), **part.parameters}


def exact_solid(part) -> ExactSolid | None:
    """The exact solid of the dimensions ``part`` was built with, or None.

    None for a mesh file, a shape without a closed form, or dimensions its formula does not
    cover (e.g. a T-handle whose radius exceeds its stem).
    """
    built = _built_from(part)
    if built is None:
        return None
    shape, parameters = built
    if shape.exact is None:
        return None
    try:
        return shape.exact(**parameters)
    except ValueError:
        return None


def reference_for(part) -> Traversable | Path | None:
    """The Inventor reference TOML of ``part``'s shape if it was built with the default dimensions."""
    built = _built_from(part)
    if built is None or built[0].reference is None:
        return None
    shape, parameters = built
    defaults = shape.defaults()
    if not all(math.isclose(parameters[k], v, rel_tol=1e-12) for k, v in defaults.items()):
        return None  # the Inventor values are those of the default dimensions only
    reference = shape.reference
    return Path(reference) if isinstance(reference, (str, os.PathLike)) else reference


SHAPES.register(T_HANDLE_NAME, T_HANDLE)
SHAPES.register("explorer-1", EXPLORER_1)
