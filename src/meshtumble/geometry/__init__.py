"""The geometry stage: a part (built-in or a mesh file) to a checked, closed triangle mesh in metres.

:func:`load_part` reads a built-in name (:data:`meshtumble.shapes.SHAPES`) or a file
(:data:`meshtumble.readers.READERS`), converts to metres once, welds the corners, and checks the
surface before anything is integrated; every refusal is a :class:`~meshtumble.errors.MeshtumbleError`
with one line ``<path>: <problem>``. Its modules:

* :mod:`.part` — :class:`Part`, the checked surface with its surface integrals;
* :mod:`.load` — :func:`load_part`, :func:`load_objects` (a scene file's named objects, each a
  checked part, with its placement), :func:`part_from_soup` (a soup welded and checked), and their
  defaults (:data:`DEFAULT_SEGMENTS`; :data:`DEFAULT_UNITS` is :data:`meshtumble.units.DEFAULT_UNITS`,
  re-exported);
* :mod:`.checks` — :func:`~.checks.checked_part`: closed, windings, bodies, degenerate faces;
* :mod:`.repairs` — welding unpaired edges, repeated triangles, inconsistent winding;
* :mod:`.union` — ``--union``, overlapping solids merged (manifold3d);
* :mod:`.surfaces` — ``--fill-holes``, ``--shell``, ``--hull``: surfaces that are not clean solids;
* here — :func:`write_stl`, a part written as binary STL in its unit
  (:func:`meshtumble.readers.stl.write_binary_stl` encodes the format).
"""

from __future__ import annotations

import os
from pathlib import Path

from ..core import mesh
from ..outputs import atomic_output
from ..plausibility import PLAUSIBLE_EXTENT
from ..readers.stl import write_binary_stl
from ..units import DEFAULT_UNITS, LENGTH_M  # DEFAULT_UNITS: its one home is meshtumble.units
from .checks import checked_part
from .load import DEFAULT_SEGMENTS, LOAD_BYTES_PER_FILE_BYTE, MAX_COORDINATE, load_objects, load_part, part_from_soup
from .part import Part, surface_integrals
from .repairs import SOUP_INTEGRALS_STAND

__all__ = [
    "DEFAULT_SEGMENTS",
    "DEFAULT_UNITS",
    "LOAD_BYTES_PER_FILE_BYTE",
    "MAX_COORDINATE",
    "PLAUSIBLE_EXTENT",
    "SOUP_INTEGRALS_STAND",
    "Part",
    "checked_part",
    "load_objects",
    "load_part",
    "part_from_soup",
    "surface_integrals",
    "write_stl",
]


def write_stl(path: str | os.PathLike, part: Part, *, overwrite: bool = False) -> Path:
    """Write ``part`` as a binary STL with coordinates in ``part.units``; return the path.

    STL carries no unit, so coordinates are written in the part's own unit (mm for the
    built-in T-handle), which is what CAD tools assume and what ``load_part(path,
    units=part.units)`` reads back. The header names the unit. Written to a temporary file in
    the same directory, then moved into place (:func:`meshtumble.outputs.atomic_output`); an
    existing file is refused unless ``overwrite``.

    Parameters
    ----------
    path : str or path-like
    part : Part
    overwrite : bool

    Returns
    -------
    Path
        ``path``.
    """
    path = Path(path)
    with atomic_output(path, overwrite=overwrite) as temporary:  # refuses an existing file first
        header = f"meshtumble {part.name} units={part.units}".encode("ascii", "replace")
        normals = mesh.unit_face_normals(part.vertices, part.faces)
        with open(temporary, "wb") as stream:
            write_binary_stl(stream, part.triangles / LENGTH_M[part.units], normals, header)
    return path
