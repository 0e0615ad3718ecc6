"""A built-in shape written to a file, by the file's suffix (:data:`SHAPE_WRITERS`, a
:class:`meshtumble.registry.Registry`): its mesh as binary STL (``.stl``), or its B-rep as STEP
(``.step``, ``.stp``; the ``[cad]`` extra)."""

from __future__ import annotations

import importlib
import os
from collections.abc import Callable
from pathlib import Path

from ..errors import MeshtumbleError
from ..registry import Registry


def write_shape_stl(path: Path, name: str, units: str, segments: int | None) -> str:
    """The shape's mesh as binary STL in ``units``; returns what was written."""
    from ..geometry import write_stl
    from . import build_shape

    part = build_shape(name, units=units, segments=segments)
    write_stl(path, part)
    return f"{len(part.faces)} triangles, lengths in {units}"


def write_shape_step(path: Path, name: str, units: str, segments: int | None) -> str:
    """The shape's B-rep as STEP, lengths declared in ``units``; returns what was written."""
    from ..cad.write import write_step
    from . import _key, find_shape

    shape = find_shape(name)
    if shape.brep is None:
        raise MeshtumbleError(f"{path}: shape {name!r} has no B-rep to write as STEP (write it as .stl)")
    if segments is not None:
        raise MeshtumbleError(f"{path}: --segments tessellates a mesh; a STEP file holds the exact solid")
    brep = shape.brep
    if isinstance(brep, str):
        module, _, function = brep.partition(":")
        brep = getattr(importlib.import_module(module), function)
    solid = brep(**shape.defaults())
    write_step(path, solid, name=_key(name), unit=units)
    return f"the exact B-rep (OpenCASCADE), lengths in {units}"


#: suffix (lower case) → ``writer(path, name, units, segments) -> description``
SHAPE_WRITERS: Registry[Callable[[Path, str, str, int | None], str]] = Registry("shape writer", key=str.lower)
SHAPE_WRITERS.register(".stl", write_shape_stl)
SHAPE_WRITERS.register(".step", write_shape_step)
SHAPE_WRITERS.register(".stp", write_shape_step)


def write_shape(path: str | os.PathLike, name: str, *, units: str, segments: int | None = None) -> str:
    """Write the built-in shape ``name`` (default dimensions) to ``path`` by its suffix.

    Returns
    -------
    str
        What was written, for the user.

    Raises
    ------
    MeshtumbleError
        A suffix no writer takes (the known ones listed), an unknown shape, an existing file.
    """
    path = Path(path)
    writer = SHAPE_WRITERS.get(path.suffix.lower())
    if writer is None:
        raise MeshtumbleError(
            f"{path}: cannot write a shape as {path.suffix or '(no extension)'!r} (one of {', '.join(SHAPE_WRITERS)})"
        )
    return writer(path, name, units, segments)
