"""glTF 2.0 (``.glb`` and ``.gltf``), through trimesh: metres, node transforms applied, node names
as bodies; what trimesh would silently misread (compressed meshes) is refused, what it skips
(primitives that are not triangles) is counted from the file's JSON."""

from __future__ import annotations

import json
import os
import struct
from pathlib import Path

from ..errors import MeshtumbleError
from ._common import MeshData, plural
from ._trimesh import read_scene

_GLTF_TRIANGLE_MODES = (4, 5)  # TRIANGLES, TRIANGLE_STRIP (trimesh reads both)
_GLTF_MODE_NAMES = {0: "points", 1: "lines", 2: "line loop", 3: "line strip", 6: "triangle fan"}
#: glTF extensions that compress mesh data, which trimesh (and so meshtumble) does not decode
_GLTF_COMPRESSION = frozenset({"KHR_draco_mesh_compression", "EXT_meshopt_compression"})


def read_gltf(path: str | os.PathLike) -> MeshData:
    """Read a glTF 2.0 file (``.glb`` binary or ``.gltf`` with its buffers) through trimesh.

    * ``unit`` is ``"m"``: glTF lengths are metres by the specification;
    * every node's global transform (translation, rotation, scale, matrix) is applied; a
      transform that mirrors reverses the winding (as the specification says), so triangles
      still face out;
    * one body per node that holds a mesh, named by the node (trimesh makes names unique);
    * primitives that are not triangles (points, lines, fans) are ignored, with a warning.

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
    skipped = _skipped_primitives(path)
    notes = []
    if skipped:
        kinds = ", ".join(f"{count} {kind}" for kind, count in sorted(skipped.items()))
        notes.append(
            f"ignored {plural(sum(skipped.values()), 'primitive')} that "
            f"{'is' if sum(skipped.values()) == 1 else 'are'} not triangles ({kinds})"
        )
    return read_scene(path, "m", tuple(notes), count_other_nodes=False)  # counted by primitive above


def _skipped_primitives(path: Path) -> dict[str, int]:
    """Primitives of a glTF's meshes that are not triangles, counted by kind (from its JSON).

    Refuses a file whose meshes are compressed (:data:`_GLTF_COMPRESSION`): read without
    decoding, they would give empty or wrong triangles."""
    try:
        with open(path, "rb") as stream:
            head = stream.read(20)
            if head[:4] == b"glTF" and len(head) == 20:
                length, kind = struct.unpack("<I4s", head[12:20])
                if kind != b"JSON":
                    return {}
                document = json.loads(stream.read(length))
            elif head[:4] == b"glTF":
                return {}
            else:
                document = json.loads(head + stream.read())
    except (OSError, ValueError, RecursionError):
        return {}  # trimesh will say what is wrong
    used = document.get("extensionsUsed", []) if isinstance(document, dict) else []
    compressed = sorted(_GLTF_COMPRESSION & set(used if isinstance(used, list) else []))
    if compressed:
        raise MeshtumbleError(
            f"{path}: its meshes are compressed ({', '.join(compressed)}), which "
            f"meshtumble cannot decode; export the glTF without mesh compression"
        )
    skipped: dict[str, int] = {}
    meshes = document.get("meshes", []) if isinstance(document, dict) else []
    for mesh in meshes if isinstance(meshes, list) else []:
        for primitive in mesh.get("primitives", []) if isinstance(mesh, dict) else []:
            mode = primitive.get("mode", 4) if isinstance(primitive, dict) else 4
            if mode not in _GLTF_TRIANGLE_MODES:
                kind = _GLTF_MODE_NAMES.get(mode, f"mode {mode}")
                skipped[kind] = skipped.get(kind, 0) + 1
    return skipped
