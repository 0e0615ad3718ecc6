"""The built-in T-handle of the article (docs/mass-properties.md §5): two solid cylinders, meshed by manifold3d."""

from __future__ import annotations

import math
from importlib.resources import files

import numpy as np

from ..core.solids import T_HANDLE_BAR_LENGTH, T_HANDLE_DIAMETER, T_HANDLE_STEM_LENGTH, t_handle_exact
from ..errors import MeshtumbleError
from ..units import DEFAULT_UNITS
from ._base import BuiltinPart, Parameter, Shape, make_part

NAME = "t-handle"


def build_t_handle(
    diameter: float = T_HANDLE_DIAMETER,
    stem_length: float = T_HANDLE_STEM_LENGTH,
    bar_length: float = T_HANDLE_BAR_LENGTH,
    segments: int | None = None,
    units: str = DEFAULT_UNITS,
) -> BuiltinPart:
    """The T-handle of the article (docs/mass-properties.md §5): the union of two solid cylinders.

    Parameters
    ----------
    diameter : float, m
        Of both cylinders.
    stem_length : float, m
        The stem runs along +x from the origin, x ∈ [0, stem_length].
    bar_length : float, m
        The crossbar runs along z, symmetric about the origin.
    segments : int, optional
        Sides of each cylinder's polygon (inscribed in the circle); default
        :data:`meshtumble.geometry.DEFAULT_SEGMENTS`.
    units : str
        The unit reports and ``write_stl`` use (default mm, the article's); the geometry
        itself is in metres whatever it is.

    Returns
    -------
    BuiltinPart
        ``shape="t-handle"`` and ``parameters`` the three dimensions (m), so that ``analyze``
        compares it with :func:`~meshtumble.core.solids.t_handle_exact` of the same dimensions.
    """
    import manifold3d

    if segments is None:
        from ..geometry import DEFAULT_SEGMENTS

        segments = DEFAULT_SEGMENTS
    from ..limits import check_segments

    if not all(isinstance(x, (int, float)) and math.isfinite(x) and x > 0 for x in (diameter, stem_length, bar_length)):
        raise MeshtumbleError("t-handle: diameter and lengths must be positive finite numbers")
    check_segments(segments, "t-handle: segments")  # a whole number in range, memory bounded
    radius = diameter / 2
    stem = manifold3d.Manifold.cylinder(stem_length, radius, radius, segments).rotate([0, 90, 0])
    bar = manifold3d.Manifold.cylinder(bar_length, radius, radius, segments, center=True)
    result = (stem + bar).to_mesh64()
    vertices = np.asarray(result.vert_properties, dtype=np.float64)[:, :3]
    faces = np.asarray(result.tri_verts, dtype=np.int64)
    parameters = {"diameter": diameter, "stem_length": stem_length, "bar_length": bar_length}
    return make_part(vertices, faces, shape=NAME, parameters=parameters, units=units, segments=segments)


#: the registry entry; its Inventor values (package data) are the article's, for the default dimensions
T_HANDLE = Shape(
    builder=build_t_handle,
    parameters={
        "diameter": Parameter(T_HANDLE_DIAMETER, "m", "of both cylinders"),
        "stem_length": Parameter(T_HANDLE_STEM_LENGTH, "m", "stem along +x from the origin"),
        "bar_length": Parameter(T_HANDLE_BAR_LENGTH, "m", "crossbar along z, centred on the origin"),
    },
    exact=t_handle_exact,
    material="titanium",
    reference=files(__package__) / "t_handle.iproperties.toml",
    description="the article's T-handle: two 10 mm cylinders, a 50 mm stem and a 100 mm crossbar",
    brep="meshtumble.cad.t_handle:t_handle_brep",
)
