"""Mesh readers, registered by file suffix: a file to its triangle corners, in the file's unit.

:func:`read_mesh` picks the reader of a path's suffix (case-insensitive) from :data:`READERS`;
:func:`register` adds one. Every reader returns a :class:`MeshData` (triangles, the unit the file
declares, body names and which triangle is in which body, warnings) and refuses a file it cannot
read with a one-line :class:`~meshtumble.errors.MeshtumbleError` ``"<path>: <cause>"``; no
third-party warning, log line or traceback reaches the terminal.

========== ===================================================================================
suffix     reader (module)
========== ===================================================================================
``.stl``   :func:`read_stl` (:mod:`.stl`, :mod:`.stl_ascii`): binary (float32, memory-mapped)
           or ASCII (float64, vectorised), told apart by size and content; ASCII ``solid``
           blocks are bodies. :func:`~.stl.write_binary_stl` writes binary STL.
``.obj``   :func:`read_obj` (:mod:`.obj`): native, vectorised; relative (negative) indices,
           ``v/vt/vn`` forms, polygons fan-triangulated, ``o``/``g`` names as bodies
``.3mf``   :func:`read_3mf` (:mod:`.threemf`): native; ``<model unit>``, build-item and
           component transforms, object names as bodies; zip bombs refused before inflating
``.glb``   :func:`read_gltf` (:mod:`.gltf`): through trimesh; metres; node transforms applied;
``.gltf``  node names as bodies; non-triangle primitives ignored with a warning
``.ply``   :func:`read_ply_off` (:mod:`.ply`): through trimesh (``process=False``); no unit
``.off``
========== ===================================================================================

Shared pieces: :mod:`._common` (:class:`MeshData`, :func:`check_regular_file`, the invariants
of a result), :mod:`._text` (tokens and numbers of text formats, vectorised), :mod:`._trimesh`
(formats read through trimesh).

A new format is one call, nothing else to change::

    import numpy as np
    from meshtumble.readers import MeshData, register

    def read_tri(path):  # one triangle "x y z" per line, three lines a triangle, in metres
        corners = np.loadtxt(path, dtype=np.float64).reshape(-1, 3, 3)
        return MeshData(corners, unit="m")

    register(".tri", read_tri)  # meshtumble.geometry.load_part("part.tri") now reads it
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable
from pathlib import Path

from ..errors import MeshtumbleError
from ._common import MeshData, check_regular_file
from .gltf import read_gltf
from .obj import read_obj
from .ply import read_ply_off
from .stl import STL_RECORD, read_stl, write_binary_stl
from .threemf import THREEMF_UNITS, ZIP_MAX_BYTES, ZIP_MAX_RATIO, ZIP_MEMORY_FACTOR, read_3mf

__all__ = [
    "READERS",
    "STL_RECORD",
    "THREEMF_UNITS",
    "ZIP_MAX_BYTES",
    "ZIP_MAX_RATIO",
    "ZIP_MEMORY_FACTOR",
    "MeshData",
    "check_regular_file",
    "read_3mf",
    "read_gltf",
    "read_mesh",
    "read_obj",
    "read_ply_off",
    "read_stl",
    "register",
    "write_binary_stl",
]

#: suffix (lower case, with its dot) -> reader
READERS: dict[str, Callable[[Path], MeshData]] = {}


def register(suffixes: str | Iterable[str], reader: Callable[[Path], MeshData]) -> None:
    """Make ``reader`` the reader of ``suffixes`` (``".stl"`` or ``["glb", ".GLTF"]``).

    Parameters
    ----------
    suffixes : str or iterable of str
        File suffixes, with or without the dot, any case; a later registration replaces an
        earlier one.
    reader : callable
        ``reader(path: Path) -> MeshData``; refuses what it cannot read with a
        :class:`~meshtumble.errors.MeshtumbleError` ``"<path>: <cause>"``.
    """
    if isinstance(suffixes, str):
        suffixes = [suffixes]
    for suffix in suffixes:
        suffix = suffix.strip().lower()
        if not suffix.lstrip("."):
            raise ValueError("an empty suffix cannot be registered")
        READERS[suffix if suffix.startswith(".") else "." + suffix] = reader


def read_mesh(path: str | os.PathLike) -> MeshData:
    """Read a mesh file with the reader registered for its suffix (case-insensitive).

    Parameters
    ----------
    path : str or path-like
        A mesh file of a registered suffix.

    Returns
    -------
    MeshData
        Triangles (n, 3, 3) in the file's unit, the unit it declares, its bodies, warnings.

    Raises
    ------
    MeshtumbleError
        ``"<path>: <cause>"``: no such file, a directory, an unknown suffix (the known ones are
        listed), or whatever the reader refuses.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    reader = READERS.get(suffix)
    check_regular_file(path, "mesh file")  # before anything opens it: a FIFO would block
    if reader is None:
        known = ", ".join(sorted(READERS))
        raise MeshtumbleError(f"{path}: unknown mesh format {suffix or '(no extension)'!r} (known: {known})")
    return reader(path)


register(".stl", read_stl)
register(".obj", read_obj)
register(".3mf", read_3mf)
register([".glb", ".gltf"], read_gltf)
register([".ply", ".off"], read_ply_off)
