"""The built-in Explorer 1: the first US satellite (launched 1 February 1958 UTC) as a bare solid cylinder.

Figures: 203 cm long, 15.2 cm in diameter, 13.97 kg in orbit (the satellite with the spent
fourth-stage motor it stayed attached to), from NASA's NSSDCA Master Catalog entry 1958-001A
(https://nssdc.gsfc.nasa.gov/nmc/spacecraft/display.action?id=1958-001A). As a uniform cylinder of
those dimensions it needs the density :data:`EXPLORER_1_DENSITY` (``--density '379.2 kg/m^3'``),
and its moments are I_axial = m r²/2 = 0.0403 kg·m², I_transverse = m (3r² + L²)/12 = 4.82 kg·m²:
spun about its long axis it spins about its MINIMUM axis (``--axis min``), the axis a body with
energy dissipation cannot keep. Explorer 1's four whip antennas dissipated energy, and within
about an orbit it was tumbling end over end, in a flat spin about a transverse (maximum) axis:
the first observation of the major-axis rule (Bracewell & Garriott, Nature 182 (1958)).

``meshtumble simulate explorer-1 --density '379.2 kg/m^3' --axis min --spin 78.5 --damper 0.01,0.015
--duration 300 --dt 0.01`` shows it with a spherical nutation damper standing in for the antennas
(J = 0.01 kg·m², C = 0.015 N·m·s; 750 rpm = 78.5 rad/s was its spin): the spin is flat within
about 150 s (the real satellite's antennas took an orbit).
"""

from __future__ import annotations

import math

import numpy as np

from ..core.solids import cylinder_exact
from ..errors import MeshtumbleError
from ..units import DEFAULT_UNITS
from ._base import BuiltinPart, Parameter, Shape, make_part

NAME = "explorer-1"
#: Explorer 1's length and diameter, m, and mass in orbit, kg (NSSDCA 1958-001A)
EXPLORER_1_LENGTH, EXPLORER_1_DIAMETER, EXPLORER_1_MASS = 2.03, 0.152, 13.97
#: the uniform density that gives the exact cylinder Explorer 1's mass, kg/m³ (379.2)
EXPLORER_1_DENSITY = EXPLORER_1_MASS / (math.pi * (EXPLORER_1_DIAMETER / 2) ** 2 * EXPLORER_1_LENGTH)


def build_explorer_1(
    length: float = EXPLORER_1_LENGTH,
    diameter: float = EXPLORER_1_DIAMETER,
    segments: int | None = None,
    units: str = DEFAULT_UNITS,
) -> BuiltinPart:
    """Explorer 1 as a solid cylinder along z, centred on the origin (module docstring).

    Parameters
    ----------
    length, diameter : float, m
    segments : int, optional
        Sides of the cylinder's polygon (inscribed in the circle); default
        :data:`meshtumble.geometry.DEFAULT_SEGMENTS`.
    units : str
        The unit reports and ``write_stl`` use (default mm); the geometry is in metres.

    Returns
    -------
    BuiltinPart
        ``shape="explorer-1"``, compared with :func:`~meshtumble.core.solids.cylinder_exact`.
    """
    import manifold3d

    if segments is None:
        from ..geometry import DEFAULT_SEGMENTS

        segments = DEFAULT_SEGMENTS
    from ..limits import check_segments

    if not all(isinstance(x, (int, float)) and math.isfinite(x) and x > 0 for x in (length, diameter)):
        raise MeshtumbleError("explorer-1: length and diameter must be positive finite numbers")
    check_segments(segments, "explorer-1: segments")
    radius = diameter / 2
    result = manifold3d.Manifold.cylinder(length, radius, radius, segments, center=True).to_mesh64()
    vertices = np.asarray(result.vert_properties, dtype=np.float64)[:, :3]
    faces = np.asarray(result.tri_verts, dtype=np.int64)
    parameters = {"length": length, "diameter": diameter}
    return make_part(vertices, faces, shape=NAME, parameters=parameters, units=units, segments=segments)


#: the registry entry (no Inventor reference: the exact cylinder is the reference)
EXPLORER_1 = Shape(
    builder=build_explorer_1,
    parameters={
        "length": Parameter(EXPLORER_1_LENGTH, "m", "along z, centred on the origin"),
        "diameter": Parameter(EXPLORER_1_DIAMETER, "m", "of the cylinder"),
    },
    exact=cylinder_exact,
    material=f"{EXPLORER_1_DENSITY!r} kg/m^3",  # full precision: 13.97 kg for the exact cylinder
    description="Explorer 1 (1958) as a bare cylinder, 2.03 m long and 0.152 m across (NSSDCA 1958-001A); "
    f"13.97 kg at --density '{EXPLORER_1_DENSITY:.1f} kg/m^3'",
)
