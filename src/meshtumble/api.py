"""The Python entry points where users' meshes are: :func:`load_part` and :func:`analyze` take a
path or a built-in shape's name, a ``trimesh.Trimesh``, or ``(vertices, faces)`` arrays, with
``units=``; ``meshtumble.load_part`` and ``meshtumble.analyze`` are these.

An in-memory mesh gets the checks a file gets (welded, its bodies and orientation checked, in
metres: :func:`meshtumble.geometry.load.part_from_soup`); a path or a name is
:func:`meshtumble.geometry.load_part`'s. The material follows the command line's one rule
(:func:`meshtumble.materials.part_material`): given, else a built-in shape's own, else refused.
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from .errors import MeshtumbleError
from .units import DEFAULT_UNITS, length_unit

__all__ = ["analyze", "load_part"]


def load_part(source: Any, units: str | None = None, **options):
    """A checked :class:`~meshtumble.geometry.Part` in metres.

    Parameters
    ----------
    source : str, path-like, trimesh.Trimesh or (vertices, faces)
        A mesh or CAD file, a built-in shape's name, a ``Trimesh`` (its ``vertices`` (V, 3) and
        ``faces`` (F, 3)), or the two arrays themselves.
    units : str, optional
        Length unit of the coordinates (a key of :data:`meshtumble.units.LENGTH_M`). A file's
        declared unit when None; for arrays and a Trimesh, the Trimesh's own ``units`` if it
        names one, else :data:`~meshtumble.units.DEFAULT_UNITS` (said in the part's warnings).
    **options
        ``segments``, ``allow_open``, ``weld_tol``, ``union``, ``deflection`` as
        :func:`meshtumble.geometry.load_part` takes them (``segments`` and ``deflection`` for
        names and files only).

    Raises
    ------
    MeshtumbleError
        One line naming the source: what is not a mesh, an unknown unit, a surface that gives no solid.
    """
    if isinstance(source, (str, os.PathLike)):
        from .geometry import load_part as load_named

        return load_named(source, units, **options)
    vertices, faces, label, own_units = _arrays(source)
    for key in ("segments", "deflection"):
        if options.pop(key, None) is not None:
            raise MeshtumbleError(f"{label}: {key} applies to built-in shapes and files, not to arrays")
    from .geometry.load import part_from_soup

    unit = units or own_units
    found = length_unit(unit) if unit else DEFAULT_UNITS
    notes = () if unit else (f"no unit given: coordinates read in {DEFAULT_UNITS} (give units=)",)
    return part_from_soup(
        vertices[faces],
        name=label,
        source=label,
        units=found,
        units_source="option" if unit else "default",
        notes=notes,
        allow_open=bool(options.pop("allow_open", False)),
        weld_tol=options.pop("weld_tol", None),
        union=bool(options.pop("union", False)),
        **options,
    )


def _arrays(source) -> tuple[np.ndarray, np.ndarray, str, str | None]:
    """(vertices (V, 3) float64, faces (F, 3) int64, a label, the mesh's own unit or None) of a
    Trimesh or a (vertices, faces) pair; one-line refusals for anything else."""
    pair: tuple | list
    if hasattr(source, "vertices") and hasattr(source, "faces"):
        pair, label = (source.vertices, source.faces), "trimesh.Trimesh"
        own = getattr(source, "units", None)
    elif isinstance(source, (tuple, list)) and len(source) == 2:
        pair, label, own = source, "(vertices, faces)", None
    else:
        raise MeshtumbleError(
            f"{type(source).__name__}: expected a path, a built-in shape's name, a trimesh.Trimesh or (vertices, faces)"
        )
    try:
        vertices = np.asarray(pair[0], dtype=np.float64)
        faces = np.asarray(pair[1])
    except (TypeError, ValueError) as exc:
        raise MeshtumbleError(f"{label}: not numeric arrays ({exc})") from None
    if vertices.ndim != 2 or vertices.shape[1] != 3 or faces.ndim != 2 or faces.shape[1] != 3:
        raise MeshtumbleError(
            f"{label}: expected vertices (V, 3) and faces (F, 3), got {vertices.shape}, {faces.shape}"
        )
    if not np.issubdtype(faces.dtype, np.integer):
        raise MeshtumbleError(f"{label}: faces must be whole-number vertex indices")
    if len(faces) and (faces.min() < 0 or faces.max() >= len(vertices)):
        raise MeshtumbleError(f"{label}: a face indexes a vertex that does not exist (0 to {len(vertices) - 1})")
    if own is not None and own not in _known_units():
        own = None  # a Trimesh's unit meshtumble does not know (e.g. 'inches'): give units=
    return vertices, faces.astype(np.int64), label, own


def _known_units() -> tuple[str, ...]:
    from .units import LENGTH_M

    return tuple(LENGTH_M)


def analyze(source: Any, material=None, *, density: str | None = None, units: str | None = None, **options):
    """Mass properties (:class:`~meshtumble.massprops.Analysis`) of ``source``, as :func:`load_part`
    takes it, or of a :class:`~meshtumble.geometry.Part` already loaded.

    Parameters
    ----------
    material : str or Material, optional
        A material name (``meshtumble materials``) or a :class:`~meshtumble.materials.Material`.
        None, and no ``density``: a built-in shape's own material; anything else is refused.
    density : str, optional
        A density with its unit, e.g. ``"2.7 g/cm^3"`` (with ``material``: its density instead).
    units, **options
        As :func:`load_part` (and ``symmetry_tol``, relative).
    """
    from .geometry import Part
    from .massprops import analyze as analyze_loaded
    from .materials import Material, part_material

    symmetry_tol = options.pop("symmetry_tol", None)
    # a built-in shape's own material by its name, or by the shape a loaded part was built from
    name = source if isinstance(source, str) else getattr(source, "shape", "") or "this part"
    if isinstance(material, Material):
        chosen = material
    else:
        chosen = part_material(name, material, density)  # refused before anything is read
    part = source if isinstance(source, Part) else load_part(source, units, **options)
    return analyze_loaded(part, chosen, symmetry_tol=symmetry_tol)
