"""Mesh readers, registered by file suffix: a file to its triangle corners, in the file's unit.

:func:`read_mesh` picks the reader of a path's suffix (case-insensitive) from :data:`READERS`
(a :class:`meshtumble.registry.Registry` of :class:`Reader` entries); ``READERS.register`` adds
one. Every reader returns a :class:`MeshData` (triangles, the unit the file declares, body names
and which triangle is in which body, warnings) and refuses a file it cannot read with a one-line
:class:`~meshtumble.errors.MeshtumbleError` ``"<path>: <cause>"``; no third-party warning, log line
or traceback reaches the terminal.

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
``.glb``   :func:`read_gltf` (:mod:`.gltf`): native (json, struct, numpy); metres; node transforms
``.gltf``  applied; node names as bodies; non-triangle primitives ignored with a warning
``.ply``   :func:`read_ply_off` (:mod:`.ply`): native (ASCII, binary); no unit
``.off``
``.step``  :func:`read_cad_file` (:mod:`.cad`): through OpenCASCADE (the ``[cad]`` extra,
``.stp``   :mod:`meshtumble.cad`): the parts of the product structure tessellated, their exact
``.iges``  B-rep integrals in :attr:`MeshData.brep`; the file's declared unit (BREP: none);
``.igs``   options ``deflection``, ``union`` (its solids fused), ``strict``, ``instances``
``.brep``
========== ===================================================================================

Shared pieces: :mod:`._common` (:class:`MeshData`, :func:`check_regular_file`, the invariants
of a result), :mod:`._text` (tokens and numbers of text formats, vectorised), :mod:`._polygons`
(PLY's and OFF's polygons), :mod:`._gltf_data` and :mod:`._gltf_nodes` (glTF's buffers and scene).

A new format is one call, nothing else to change::

    import numpy as np
    from meshtumble.readers import READERS, MeshData, Reader

    def read_tri(path):  # one triangle "x y z" per line, three lines a triangle, in metres
        corners = np.loadtxt(path, dtype=np.float64).reshape(-1, 3, 3)
        return MeshData(corners, unit="m")

    READERS.register(".tri", Reader(read_tri))  # meshtumble.geometry.load_part("part.tri") reads it

A reader that takes options (the CAD readers take ``deflection``) names them in
``Reader(read, options=(...))``; :func:`read_mesh` passes an option only to a reader that takes it
and refuses it for any other. A suffix is registered with or without its dot, in any case.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from ..cad import CAD_FORMATS
from ..errors import MeshtumbleError
from ..registry import Registry
from ._common import MeshData, check_regular_file
from .cad import read_cad_file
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
    "Reader",
    "check_regular_file",
    "read_3mf",
    "read_cad_file",
    "read_gltf",
    "read_mesh",
    "read_obj",
    "read_ply_off",
    "read_stl",
    "takes_option",
    "write_binary_stl",
]


@dataclass(frozen=True)
class Reader:
    """An entry of :data:`READERS`.

    Attributes
    ----------
    read : callable
        ``read(path: Path, **options) -> MeshData``; refuses what it cannot read with a
        :class:`~meshtumble.errors.MeshtumbleError` ``"<path>: <cause>"``.
    options : frozenset of str
        The keyword options ``read`` takes (none: it is called with the path alone).
    """

    read: Callable[..., MeshData]
    options: frozenset[str] = field(default=frozenset())

    def __post_init__(self) -> None:
        if not callable(self.read):
            raise ValueError(f"Reader: {self.read!r} is not callable")
        object.__setattr__(self, "options", frozenset(self.options))


def _suffix(name: str) -> str:
    name = name.strip().lower()
    return name if name.startswith(".") or not name else "." + name


#: suffix (lower case, with its dot) -> :class:`Reader`
READERS: Registry[Reader] = Registry("reader", Reader, key=_suffix)


def takes_option(path: str | os.PathLike, name: str) -> bool:
    """Whether the reader of ``path``'s suffix takes the option ``name``."""
    suffix = Path(path).suffix.lower()
    return suffix in READERS and name in READERS[suffix].options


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
    for name in given:
        if name not in reader.options:
            takers = ", ".join(s for s, entry in sorted(READERS.items()) if name in entry.options) or "no format"
            raise MeshtumbleError(
                f"{path}: --{name.replace('_', '-')} does not apply to {suffix} files (only to {takers})"
            )
    return reader.read(path, **given)


READERS.register(".stl", Reader(read_stl))
READERS.register(".obj", Reader(read_obj))
READERS.register(".3mf", Reader(read_3mf))
for _name in (".glb", ".gltf"):
    READERS.register(_name, Reader(read_gltf))
for _name in (".ply", ".off"):
    READERS.register(_name, Reader(read_ply_off))
for _name in CAD_FORMATS:
    READERS.register(_name, Reader(read_cad_file, frozenset({"deflection", "union", "strict", "instances"})))
