"""glTF 2.0 (``.glb`` and ``.gltf``), read without trimesh (json, struct and numpy): metres, node
transforms applied, node names as bodies, the same triangles, names and transforms as trimesh's
reading gave; compressed meshes are refused, primitives that are not triangles counted and
passed over. The container and accessors are :mod:`._gltf_data`'s, the scene :mod:`._gltf_nodes`'."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from ..errors import MeshtumbleError
from ._common import MeshData, finish_pieces, place, plural, read_bytes
from ._gltf_data import Document, accessor, parse, refused, with_buffers
from ._gltf_nodes import placements

_GLTF_TRIANGLE_MODES = (4, 5)  # TRIANGLES, TRIANGLE_STRIP
#: modes of primitives that make a (non-triangle) geometry of their own in trimesh: POINTS, LINES
_GLTF_GEOMETRY_MODES = (0, 1, 4, 5)
_GLTF_MODE_NAMES = {0: "points", 1: "lines", 2: "line loop", 3: "line strip", 6: "triangle fan"}
#: glTF extensions that compress mesh data, which meshtumble does not decode
_GLTF_COMPRESSION = frozenset({"KHR_draco_mesh_compression", "EXT_meshopt_compression"})
#: POSITION component types: float, or integers (KHR_mesh_quantization), normalized or not
_POSITION_TYPES = {5126: "float", 5120: "byte", 5121: "unsigned byte", 5122: "short", 5123: "unsigned short"}
#: what a normalized integer's largest value stands for (1.0), by componentType (glTF 2.0, 3.11)
_NORMALIZED = {5120: 127.0, 5121: 255.0, 5122: 32767.0, 5123: 65535.0}
_INDEX_TYPES = {5121: "unsigned byte", 5123: "unsigned short", 5125: "unsigned int"}


def read_gltf(path: str | os.PathLike) -> MeshData:
    """Read a glTF 2.0 file (``.glb`` binary or ``.gltf`` with its buffers).

    * ``unit`` is ``"m"``: glTF lengths are metres by the specification;
    * the scene is the file's ``scene`` (else its first); every node's global transform
      (``matrix``, or translation, rotation, scale) is applied; a transform that mirrors reverses
      the winding (as the specification says), so triangles still face out;
    * one body per node that holds a mesh (per primitive when its mesh has several), named by
      the node (made unique, as trimesh names them);
    * TRIANGLES and TRIANGLE_STRIP primitives are read (a strip's every other triangle turned to
      keep its winding); others (points, lines, fans) are ignored, with a warning;
    * quantized positions (KHR_mesh_quantization: integers, normalized or not) are read as the
      specification says (trimesh took normalized ones raw);
    * refused in one line: compressed meshes (Draco, meshopt), sparse accessors, an index out
      of range, a count or offset past the end of its buffer (checked before anything is
      allocated), a node cycle, a buffer ``uri`` that is absolute, a URL, or leaves the file's
      folder.

    Parameters
    ----------
    path : str or path-like
        A ``.glb`` file, or a ``.gltf`` file beside the buffers it names.

    Returns
    -------
    MeshData
        ``triangles`` (n, 3, 3) float64, metres.
    """
    path = Path(path)
    parsed, chunks = parse(path, read_bytes(path))
    skipped = _skipped_primitives(path, parsed)
    document = with_buffers(path, parsed, chunks)
    notes = []
    if skipped:
        kinds = ", ".join(f"{count} {kind}" for kind, count in sorted(skipped.items()))
        notes.append(
            f"ignored {plural(sum(skipped.values()), 'primitive')} that "
            f"{'is' if sum(skipped.values()) == 1 else 'are'} not triangles ({kinds})"
        )
    read: dict[tuple[int, int], tuple[np.ndarray, np.ndarray] | None] = {}
    pieces, names, transforms = [], [], []
    for body in placements(document, lambda mesh, what: _kept(document, mesh, what)):
        key = (body.mesh, body.primitive)
        if key not in read:
            read[key] = _primitive(document, body.mesh, body.primitive)
        mesh = read[key]
        if mesh is None or len(mesh[1]) == 0:  # points or lines; or no triangles
            continue
        transform = body.transform
        pieces.append(place(path, mesh[0], mesh[1], transform[:3, :3].T, transform[:3, 3]))
        names.append(body.name)
        transforms.append(transform)
    return finish_pieces(path, pieces, "m", names, notes, transforms=transforms)


def _primitives(document: Document, mesh: object, what: str) -> list[dict]:
    """The primitives of mesh ``mesh`` (objects, checked)."""
    entry = document.item("meshes", mesh, what)
    primitives = entry.get("primitives", [])
    if not isinstance(primitives, list) or not all(isinstance(p, dict) for p in primitives):
        raise refused(document.path, f"mesh {mesh}'s primitives are not an array of objects")
    return primitives


def _kept(document: Document, mesh: object, what: str) -> list[int]:
    """Indices of mesh ``mesh``'s primitives that make a geometry (triangles, strips, lines, points)."""
    return [i for i, p in enumerate(_primitives(document, mesh, what)) if p.get("mode", 4) in _GLTF_GEOMETRY_MODES]


def _primitive(document: Document, mesh: int, index: int) -> tuple[np.ndarray, np.ndarray] | None:
    """(vertices (V, 3) float64, faces (F, 3) int64) of a triangle or strip primitive; None for
    points and lines. Indices are checked against the vertices later (:func:`place`)."""
    primitive = _primitives(document, mesh, f"mesh {mesh}")[index]
    mode = primitive.get("mode", 4)
    if mode not in _GLTF_TRIANGLE_MODES:
        return None
    what = f"mesh {mesh} primitive {index}"
    attributes = primitive.get("attributes")
    if not isinstance(attributes, dict) or "POSITION" not in attributes:
        raise refused(document.path, f"{what} has no POSITION attribute")
    vertices = _positions(document, attributes["POSITION"], f"{what}'s POSITION")
    if "indices" in primitive:
        flat = accessor(document, primitive["indices"], f"{what}'s indices", _INDEX_TYPES, "SCALAR")
        flat = flat.reshape(-1).astype(np.int64)
    else:  # drawn in order
        flat = np.arange(len(vertices), dtype=np.int64)
    if mode == 5:
        return vertices, strip_triangles(flat)
    if len(flat) % 3:
        raise refused(document.path, f"{what} has {len(flat)} indices, not a multiple of 3 (triangles)")
    return vertices, flat.reshape(-1, 3)


def _positions(document: Document, index: object, what: str) -> np.ndarray:
    """Vertices (V, 3) float64 of a POSITION accessor: floats as they are; integers (quantized)
    as they are too, or, when ``normalized``, mapped to [0, 1] (unsigned) or [-1, 1] (signed)
    as the specification says (c / 255, max(c / 127, -1), ...)."""
    values = accessor(document, index, what, _POSITION_TYPES, "VEC3").astype(np.float64)
    entry = document.item("accessors", index, what)
    kind = entry["componentType"]
    if kind != 5126 and entry.get("normalized") is True:
        values = np.maximum(values / _NORMALIZED[kind], -1.0)
    return values


def strip_triangles(strip: np.ndarray) -> np.ndarray:
    """Triangles (n - 2, 3) of a triangle strip (n,): (v0, v1, v2), then (v3, v2, v1), (v2, v3, v4),
    (v5, v4, v3)...: every other one reversed, so all keep the first one's winding (trimesh's
    ``triangle_strips_to_faces``, corner for corner)."""
    triangles = np.array([strip[:-2], strip[1:-1], strip[2:]], dtype=np.int64).T
    triangles[1::2] = np.fliplr(triangles[1::2])
    return triangles


def _skipped_primitives(path: Path, document: dict) -> dict[str, int]:
    """Primitives of a glTF's meshes that are not triangles, counted by kind (from its JSON).

    Refuses a file whose meshes are compressed (:data:`_GLTF_COMPRESSION`): read without
    decoding, they would give empty or wrong triangles."""
    used = document.get("extensionsUsed", [])
    compressed = sorted(_GLTF_COMPRESSION & {u for u in used if isinstance(u, str)} if isinstance(used, list) else ())
    if compressed:
        raise MeshtumbleError(
            f"{path}: its meshes are compressed ({', '.join(compressed)}), which "
            f"meshtumble cannot decode; export the glTF without mesh compression"
        )
    skipped: dict[str, int] = {}
    meshes = document.get("meshes", [])
    for mesh in meshes if isinstance(meshes, list) else []:
        primitives = mesh.get("primitives", []) if isinstance(mesh, dict) else []
        for primitive in primitives if isinstance(primitives, list) else []:
            mode = primitive.get("mode", 4) if isinstance(primitive, dict) else 4
            if mode not in _GLTF_TRIANGLE_MODES:
                kind = _GLTF_MODE_NAMES.get(mode, f"mode {mode}") if isinstance(mode, int) else f"mode {mode!r}"
                skipped[kind] = skipped.get(kind, 0) + 1
    return skipped
