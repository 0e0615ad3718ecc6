"""PLY (ASCII or binary) and OFF, through trimesh."""

from __future__ import annotations

import os
from pathlib import Path

from ._common import MeshData
from ._trimesh import read_scene


def read_ply_off(path: str | os.PathLike) -> MeshData:
    """Read a PLY (ASCII or binary) or OFF file through trimesh (``process=False``: the file's
    vertices and faces as they are; polygons triangulated by trimesh).

    Parameters
    ----------
    path : str or path-like
        A ``.ply`` or ``.off`` file.

    Returns
    -------
    MeshData
        ``triangles`` (n, 3, 3) float64, file unit; ``unit=None``.
    """
    return read_scene(Path(path), None)
