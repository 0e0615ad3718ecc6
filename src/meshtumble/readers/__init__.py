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
``.step``  :func:`read_cad_file` (:mod:`.cad`): through OpenCASCADE (the ``[cad]`` extra,
``.stp``   :mod:`meshtumble.cad`): the parts of the product structure tessellated, their exact
``.iges``  B-rep integrals in :attr:`MeshData.brep`; the file's declared unit (BREP: none);
``.igs``   options ``deflection``, ``union`` (its solids fused), ``strict``, ``instances``
``.brep``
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

A reader that takes options (the CAD readers take ``deflection``) is registered with their names;
:func:`read_mesh` passes an option only to a reader that takes it and refuses it for any other.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable
from pathlib import Path

from ..cad import CAD_FORMATS
from ..errors import MeshtumbleError
from ._common import MeshData, check_regular_file
from .cad import read_cad_file
from .gltf import read_gltf
from .obj import read_obj
from .ply import read_ply_off
from .stl import STL_RECORD, read_stl, write_binary_stl
from .threemf import THREEMF_UNITS, ZIP_MAX_BYTES, ZIP_MAX_RATIO, ZIP_MEMORY_FACTOR, read_3mf

__all__ = [
    "READERS",
    "READER_OPTIONS",
    "STL_RECORD",
    "THREEMF_UNITS",
    "ZIP_MAX_BYTES",
    "ZIP_MAX_RATIO",
    "ZIP_MEMORY_FACTOR",
    "MeshData",
    "check_regular_file",
    "read_3mf",
    "read_cad_file",
    "read_gltf",
    "read_mesh",
    "read_obj",
    "read_ply_off",
    "read_stl",
    "register",
    "write_binary_stl",
]

#: suffix (lower case, with its dot) -> reader
READERS: dict[str, Callable[..., MeshData]] = {}
#: suffix -> the keyword options its reader takes
READER_OPTIONS: dict[str, frozenset[str]] = {}


def register(suffixes: str | Iterable[str], reader: Callable[..., MeshData], *, options: Iterable[str] = ()) -> None:
    """Make ``reader`` the reader of ``suffixes`` (``".stl"`` or ``["glb", ".GLTF"]``).

    Parameters
    ----------
    suffixes : str or iterable of str
        File suffixes, with or without the dot, any case; a later registration replaces an
        earlier one.
    reader : callable
        ``reader(path: Path, **options) -> MeshData``; refuses what it cannot read with a
        :class:`~meshtumble.errors.MeshtumbleError` ``"<path>: <cause>"``.
    options : iterable of str
        The keyword options ``reader`` takes (none: it is called with the path alone).
    """
    if isinstance(suffixes, str):
        suffixes = [suffixes]
    for suffix in suffixes:
        suffix = suffix.strip().lower()
        if not suffix.lstrip("."):
            raise ValueError("an empty suffix cannot be registered")
        key = suffix if suffix.startswith(".") else "." + suffix
        READERS[key] = reader
        READER_OPTIONS[key] = frozenset(options)


def read_mesh(path: str | os.PathLike, **options) -> MeshData:
    """Read a mesh file with the reader registered for its suffix (case-insensitive).

    Parameters
    ----------
    path : str or path-like
        A mesh file of a registered suffix.
    **options
        Options for its reader (``deflection`` for CAD files); None means not given.

    Returns
    -------
    MeshData
        Triangles (n, 3, 3) in the file's unit, the unit it declares, its bodies, warnings.

    Raises
    ------
    MeshtumbleError
        ``"<path>: <cause>"``: no such file, a directory, an unknown suffix (the known ones are
        listed), an option its reader does not take, or whatever the reader refuses.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    reader = READERS.get(suffix)
    check_regular_file(path, "mesh file")  # before anything opens it: a FIFO would block
    if reader is None:
        known = ", ".join(sorted(READERS))
        raise MeshtumbleError(f"{path}: unknown mesh format {suffix or '(no extension)'!r} (known: {known})")
    given = {name: value for name, value in options.items() if value is not None}
    taken = READER_OPTIONS.get(suffix, frozenset())
    for name in given:
        if name not in taken:
            takers = ", ".join(s for s, names in sorted(READER_OPTIONS.items()) if name in names) or "no format"
            raise MeshtumbleError(
                f"{path}: --{name.replace('_', '-')} does not apply to {suffix} files (only to {takers})"
            )
    return reader(path, **given)


register(".stl", read_stl)
register(".obj", read_obj)
register(".3mf", read_3mf)
register([".glb", ".gltf"], read_gltf)
register([".ply", ".off"], read_ply_off)
register(list(CAD_FORMATS), read_cad_file, options=["deflection", "union", "strict", "instances"])
