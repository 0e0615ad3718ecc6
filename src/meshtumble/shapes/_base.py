"""What a built-in shape is: its entry in the registry and the part it builds.

A :class:`Shape` bundles a builder, its parameters (defaults and units), the exact solid of the
same dimensions and, where one exists, values read off Inventor for the default dimensions. A
:class:`BuiltinPart` is the :class:`~meshtumble.geometry.Part` a builder returns: it also carries
the shape's name and the parameters it was built with, so that
:func:`meshtumble.massprops.analyze` judges the tessellation against the exact solid of *those*
dimensions.

``meshtumble.geometry`` imports this package only inside ``load_part`` (and its lazy
``build_t_handle`` re-export), so importing :class:`~meshtumble.geometry.Part` here makes no cycle;
:func:`make_part` imports geometry's checked-part constructor when it is called.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from importlib.resources.abc import Traversable
from typing import Any

import numpy as np

from ..core.solids import ExactSolid
from ..geometry import Part
from ..units import DEFAULT_UNITS, length_unit


@dataclass(frozen=True)
class Parameter:
    """One dimension of a built-in shape.

    Attributes
    ----------
    default : float
        In ``unit``.
    unit : str
        ``"m"`` for lengths (everything inside meshtumble is SI).
    description : str
    """

    default: float
    unit: str
    description: str = ""


@dataclass(frozen=True)
class Shape:
    """A built-in shape: an entry of :data:`meshtumble.shapes.SHAPES`.

    Attributes
    ----------
    builder : callable
        ``builder(segments=None, units="mm", **parameters) -> BuiltinPart``: the tessellated
        solid in metres (``segments`` None: the builder's default), its report unit ``units``;
        :func:`make_part` makes the part from vertices and faces.
    parameters : mapping of str to Parameter
        The builder's dimensions, their defaults and units.
    exact : callable or None
        ``exact(**parameters) -> ExactSolid``, the untessellated solid of the same dimensions
        (closed form), or None. It may raise ``ValueError`` for dimensions its formula does not
        cover; the part then has no exact reference.
    reference : Traversable, path or None
        A TOML file of values read off Inventor's iProperties for the DEFAULT parameters
        (``meshtumble analyze --compare``), e.g. package data via :func:`importlib.resources.files`.
    description : str
        One line for help texts.
    brep : str or callable or None
        ``brep(**parameters) -> TopoDS_Shape``, the shape as an OpenCASCADE B-rep in millimetres
        (``meshtumble shape NAME --out part.step``), or its ``"module:function"`` (imported when
        asked for, so that OpenCASCADE is not); None: no B-rep.
    material : str or None
        The material every command uses when neither ``--material`` nor ``--density`` is given:
        a material name of :mod:`meshtumble.materials` or a density with its unit
        (``"379.2 kg/m^3"``); None: the shape has none (a material must be given).
    """

    builder: Callable[..., BuiltinPart]
    parameters: Mapping[str, Parameter] = field(default_factory=dict)
    exact: Callable[..., ExactSolid] | None = None
    reference: Traversable | os.PathLike | str | None = None
    description: str = ""
    brep: str | Callable[..., Any] | None = None
    material: str | None = None

    def defaults(self) -> dict[str, float]:
        """The default parameters, in their units."""
        return {name: p.default for name, p in self.parameters.items()}


@dataclass(frozen=True, eq=False)
class BuiltinPart(Part):
    """A :class:`~meshtumble.geometry.Part` built from a registered shape.

    Attributes
    ----------
    shape : str
        Its key in :data:`meshtumble.shapes.SHAPES`.
    parameters : dict of str to float
        The dimensions it was built with, in the units of the shape's :class:`Parameter` (m).
    """

    shape: str = ""
    parameters: Mapping[str, float] = field(default_factory=dict)


def as_builtin(part: Part, shape: str, parameters: Mapping[str, float]) -> BuiltinPart:
    """``part`` as a :class:`BuiltinPart` of ``shape`` built with ``parameters``.

    Every field of ``part`` is kept (whatever fields geometry's Part has, the surface integrals
    its checks already summed among them).
    """
    values = {f.name: getattr(part, f.name) for f in dataclasses.fields(Part)}
    return BuiltinPart(**values, shape=shape, parameters={k: float(v) for k, v in parameters.items()})


def make_part(
    vertices: np.ndarray,
    faces: np.ndarray,
    *,
    shape: str,
    parameters: Mapping[str, float],
    units: str = DEFAULT_UNITS,
    segments: int | None = None,
) -> BuiltinPart:
    """A checked :class:`BuiltinPart` from a builder's surface, for the builders of registered
    shapes (:data:`meshtumble.shapes.SHAPES`).

    Parameters
    ----------
    vertices : (V, 3) float array, m
    faces : (F, 3) int array
        Counter-clockwise seen from outside (an inverted body is fixed, with a warning).
    shape : str
        The shape's registry name (the part's name).
    parameters : mapping of str to float
        The dimensions used, in the shape's parameter units.
    units : str
        Reporting unit of the part (default mm).
    segments : int, optional
        The tessellation used, so that a run can be repeated.

    Raises
    ------
    MeshtumbleError
        If the surface is not a closed solid (the same checks as a mesh file gets).
    """
    from ..geometry import checked_part  # lazily: geometry imports this package lazily too

    part = checked_part(
        np.asarray(vertices, dtype=np.float64),
        np.asarray(faces, dtype=np.int64),
        name=shape,
        source="built-in",
        units=length_unit(units),
        segments=None if segments is None else int(segments),
    )
    return as_builtin(part, shape, parameters)
