"""Formats read through trimesh: loading it quietly, and the triangles of what it loads (each mesh
node placed by its global transform, named by its node)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import MeshtumbleError
from ._common import MeshData, finish_pieces, first_line, place, plural, quiet


def read_scene(
    path: Path, unit: str | None, warnings_: tuple[str, ...] = (), *, count_other_nodes: bool = True
) -> MeshData:
    """What trimesh loads of ``path`` (its suffix says the format), one body per mesh node;
    ``unit`` is the one the format declares; ``warnings_`` follow trimesh's. With
    ``count_other_nodes``, nodes that hold no triangles are counted in a warning (a format that
    counts what it skips itself passes False)."""
    pieces, names, transforms, notes = _scene_triangles(path, path.suffix.lower().lstrip("."), count_other_nodes)
    return finish_pieces(path, pieces, unit, names, [*notes, *warnings_], transforms=transforms)


def _import_trimesh():
    """trimesh, imported quietly (it logs at import time)."""
    with quiet():
        import trimesh
    return trimesh


def _load_trimesh(path: Path, file_type: str):
    trimesh = _import_trimesh()
    with quiet():
        try:
            return trimesh.load(str(path), file_type=file_type, process=False)
        except FileNotFoundError as exc:  # a .gltf's buffer or image file
            missing = exc.filename or (exc.args[0] if exc.args else "?")
            raise MeshtumbleError(
                f"{path}: cannot read as {file_type.upper()}: the file {missing!r} it refers to is missing"
            ) from None
        except Exception as exc:  # a third-party parser: any failure means "cannot read this file"
            raise MeshtumbleError(f"{path}: cannot read as {file_type.upper()}: {first_line(exc)}") from None


def _scene_triangles(path: Path, file_type: str, count_other_nodes: bool):
    """Triangle corners (n_i, 3, 3) float64 per mesh node of what trimesh loads, each placed by
    its node's global transform; the node names; those transforms (4, 4); warnings (geometry
    that is not triangles)."""
    trimesh = _import_trimesh()

    loaded = _load_trimesh(path, file_type)
    warnings_: list[str] = []
    if isinstance(loaded, trimesh.Trimesh):
        return [_corners(path, loaded, np.eye(4))], [path.stem], [np.eye(4)], warnings_
    if not isinstance(loaded, trimesh.Scene):
        return [], [], [], [f"no triangles: trimesh read a {type(loaded).__name__}"]
    pieces, names, transforms = [], [], []
    other = 0
    for node in loaded.graph.nodes_geometry:
        transform, geometry = loaded.graph[node]
        mesh = loaded.geometry.get(geometry)
        if not isinstance(mesh, trimesh.Trimesh):
            other += 1
            continue
        if len(mesh.faces) == 0:
            continue
        transform = np.asarray(transform, dtype=np.float64)
        pieces.append(_corners(path, mesh, transform))
        names.append(str(node))
        transforms.append(transform)
    if other and count_other_nodes:
        warnings_.append(f"ignored {plural(other, 'node')} that hold no triangles")
    return pieces, names, transforms, warnings_


def _corners(path: Path, mesh, transform: np.ndarray) -> np.ndarray:
    """(F, 3, 3) float64 corners of a trimesh mesh placed by a (4, 4) column-vector transform;
    winding reversed if the transform mirrors."""
    vertices = np.asarray(mesh.vertices, dtype=np.float64)
    return place(path, vertices, np.asarray(mesh.faces, dtype=np.int64), transform[:3, :3].T, transform[:3, 3])
