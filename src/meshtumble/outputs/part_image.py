"""A picture of the part beside its numbers (``analyze --png FILE``): the part shaded, its centre
of mass, its principal axes labelled with their moments, a scale bar (matplotlib Agg)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..units import LENGTH_M
from .drawing import PART_COLOR, part_radius
from .plots import AXIS_COLORS
from .publish import atomic_output

#: most triangles drawn (a finer mesh is drawn from an even subset: the picture, not the numbers)
MAX_DRAWN = 20_000
#: direction of the light the facets are shaded by (unit, world axes of the view)
LIGHT = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])


def write_part_image(path: str | Path, analysis, *, fmt: str = "png") -> Path:
    """Write the picture of ``analysis`` (a :class:`~meshtumble.massprops.Analysis`) to ``path``
    (``fmt``: png or jpg), atomically and never over an existing file.

    The principal axes I1 ≤ I2 ≤ I3 are drawn from the centre of mass, red/green/blue, each
    labelled with its moment in kg·m²; lengths are shown in the part's own unit.
    """
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # type: ignore[import-untyped]

    from ..geometry.instances import expanded_part

    part, p = expanded_part(analysis.part), analysis.properties
    unit = LENGTH_M[part.units]
    triangles = part.vertices[part.faces[:: max(1, len(part.faces) // MAX_DRAWN)]] / unit
    fig = Figure(figsize=(7, 6), dpi=120, layout="constrained")
    ax = fig.add_subplot(projection="3d")
    ax.add_collection3d(Poly3DCollection(triangles, facecolors=_shades(triangles), edgecolor="none"))
    centre = np.asarray(p.centroid) / unit
    radius = part_radius(part.vertices / unit - centre)
    ax.scatter(*centre, color="black", s=30, depthshade=False)
    ax.text(*centre, "  centre of mass", fontsize=8)
    for index, (axis, moment, name) in enumerate(zip(p.principal_axes, p.principal_moments, "xyz")):
        tip = centre + 0.9 * radius * np.asarray(axis)
        ax.plot(*np.column_stack([centre, tip]), color=AXIS_COLORS[name], linewidth=2)
        ax.text(*tip, f" I{index + 1} = {moment:.4g} kg·m²", color=AXIS_COLORS[name], fontsize=8)
    low, high = centre - radius, centre + radius
    ax.set(xlim=(low[0], high[0]), ylim=(low[1], high[1]), zlim=(low[2], high[2]), box_aspect=(1, 1, 1))
    ax.set(xlabel=f"x ({part.units})", ylabel=f"y ({part.units})", zlabel=f"z ({part.units})")
    _scale_bar(ax, low, radius, part.units)
    ax.set_title(f"{part.name} ({analysis.material.label}): mass {p.mass:.6g} kg", fontsize=10)
    with atomic_output(path) as tmp:
        fig.savefig(tmp, format=fmt)
    return Path(path)


def _shades(triangles: np.ndarray) -> np.ndarray:
    """(F, 4) RGBA of the facets: the part's color lit by :data:`LIGHT` (ambient 0.35)."""
    normals = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    lengths = np.linalg.norm(normals, axis=1, keepdims=True)
    normals = np.divide(normals, lengths, out=np.zeros_like(normals), where=lengths > 0)
    light = 0.35 + 0.65 * np.clip(normals @ LIGHT, 0.0, 1.0)
    rgb = np.clip(np.outer(light, PART_COLOR), 0.0, 1.0)
    return np.column_stack([rgb, np.ones(len(rgb))])


def _scale_bar(ax, low: np.ndarray, radius: float, units: str) -> None:
    """A bar of a round length (1, 2 or 5 × 10ⁿ of the part's unit, about half its radius) along
    x at the bottom corner of the view, labelled."""
    target = 0.5 * radius
    power = 10.0 ** np.floor(np.log10(target))
    length = max(step * power for step in (1.0, 2.0, 5.0) if step * power <= target)
    start = low + 0.05 * radius
    end = start + np.array([length, 0.0, 0.0])
    ax.plot(*np.column_stack([start, end]), color="black", linewidth=3)
    ax.text(*(start + np.array([0.0, 0.0, 0.05 * radius])), f"{length:g} {units}", fontsize=8)
