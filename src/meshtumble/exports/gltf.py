"""The animated glTF of a run, ``tumble.glb``: the part tumbling as Blender, three.js and any glTF
2.0 viewer play it.

One node (the body) holds the mesh — vertices in metres about the centre of mass, part axes, so the
node's origin is the centroid — with one primitive and one material per part of an assembly. Its
rotation is animated with the run's attitude (part frame to inertial frame; glTF's node rotation
maps the node's axes into its parent's, the root node, which is the inertial frame turned so that
its z, up in meshtumble's plots and video, is glTF's up, y): keys are the run's own
samples, in glTF's order ``(x, y, z, w)`` and sign-continuous (consecutive keys with a non-negative
dot product, so that every viewer turns the same, short way), interpolated ``LINEAR`` (slerp for
rotations). Samples are thinned (:mod:`meshtumble.exports.thinning`): at every sample time of the
run, what a viewer interpolates between the keys — by slerp, as glTF specifies, or componentwise, as
Blender's f-curves — is within :data:`SLERP_TOLERANCE` rad of the run's attitude (key times as the
viewer reads them, float32). The first and last samples are keys. ``extras.meshtumble`` in the file
states the bound, the largest error reached, the sample and key counts.

Written with ``struct`` and ``json`` per the glTF 2.0 specification (GLB container: a JSON chunk
and one binary chunk, 4-byte aligned).
"""

from __future__ import annotations

import json
import struct

import numpy as np

from .. import __version__
from ..core import quaternion as quat
from .thinning import continuous, key_indices

#: the root node's rotation (x, y, z, w): −90° about x, taking the inertial frame's z (up in
#: meshtumble's plots and video) to glTF's y (up); Blender's import turns glTF's y back into z
Z_UP = (-0.7071067811865476, 0.0, 0.0, 0.7071067811865476)

#: the largest angle, rad, between a run's sample and what a viewer interpolates between the kept keys
SLERP_TOLERANCE = 1e-4

GLB_MAGIC = 0x46546C67  # "glTF"
JSON_CHUNK = 0x4E4F534A  # "JSON"
BIN_CHUNK = 0x004E4942  # "BIN\0"
FLOAT, UNSIGNED_INT = 5126, 5125
ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER = 34962, 34963


def _pad(data: bytes, fill: bytes) -> bytes:
    return data + fill * (-len(data) % 4)


class _Buffer:
    """The binary chunk: accessors and buffer views appended one after the other, 4-byte aligned."""

    def __init__(self) -> None:
        self.data = bytearray()
        self.views: list[dict] = []
        self.accessors: list[dict] = []

    def add(self, array: np.ndarray, kind: str, component: int, target: int | None = None, bounds=False) -> int:
        raw = np.ascontiguousarray(array).tobytes()
        view = {"buffer": 0, "byteOffset": len(self.data), "byteLength": len(raw)}
        if target is not None:
            view["target"] = target
        self.data += _pad(raw, b"\0")
        self.views.append(view)
        accessor = {"bufferView": len(self.views) - 1, "componentType": component, "count": len(array), "type": kind}
        if bounds:
            flat = array.reshape(len(array), -1)
            accessor["min"] = flat.min(axis=0).astype(float).tolist()
            accessor["max"] = flat.max(axis=0).astype(float).tolist()
        self.accessors.append(accessor)
        return len(self.accessors) - 1


def glb_bytes(
    pieces: list[tuple[str, np.ndarray, np.ndarray, tuple[float, ...]]],
    t: np.ndarray,
    q_part: np.ndarray,
    name: str = "part",
    tolerance: float = SLERP_TOLERANCE,
) -> bytes:
    """The GLB of a tumbling body.

    Parameters
    ----------
    pieces : list of (name, vertices (V, 3) m, faces (F, 3), rgb)
        The body's meshes in the part frame about the centre of mass (one primitive each).
    t : (N,) float, s
    q_part : (N, 4) float
        Attitude, part frame to inertial frame, scalar first.
    name : str
        The body node's name.
    tolerance : float, rad
        :data:`SLERP_TOLERANCE` by default.
    """
    times = np.asarray(t, dtype=np.float32)
    q = continuous(quat.normalize(q_part))
    keys, worst = key_indices(times.astype(float), q, tolerance)
    buffer = _Buffer()
    primitives, materials = [], []
    for index, (label, vertices, faces, color) in enumerate(pieces):
        position = buffer.add(np.asarray(vertices, np.float32), "VEC3", FLOAT, ARRAY_BUFFER, bounds=True)
        indices = buffer.add(np.asarray(faces, np.uint32).reshape(-1), "SCALAR", UNSIGNED_INT, ELEMENT_ARRAY_BUFFER)
        primitives.append({"attributes": {"POSITION": position}, "indices": indices, "material": index, "mode": 4})
        materials.append(
            {
                "name": label,
                "pbrMetallicRoughness": {
                    "baseColorFactor": [*(float(c) for c in color[:3]), 1.0],
                    "metallicFactor": 0.3,
                    "roughnessFactor": 0.6,
                },
            }
        )
    xyzw = q[keys][:, [1, 2, 3, 0]].astype(np.float32)
    key_times = buffer.add(times[keys], "SCALAR", FLOAT, bounds=True)
    rotations = buffer.add(xyzw, "VEC4", FLOAT)
    document = {
        "asset": {"version": "2.0", "generator": f"meshtumble {__version__}"},
        "scene": 0,
        "scenes": [{"name": name, "nodes": [0]}],
        "nodes": [
            {"name": "inertial frame (z up)", "rotation": list(Z_UP), "children": [1]},
            {"name": name, "mesh": 0, "rotation": xyzw[0].astype(float).tolist()},
        ],
        "meshes": [{"name": name, "primitives": primitives}],
        "materials": materials,
        "animations": [
            {
                "name": "tumble",
                "samplers": [{"input": key_times, "output": rotations, "interpolation": "LINEAR"}],
                "channels": [{"sampler": 0, "target": {"node": 1, "path": "rotation"}}],
            }
        ],
        "accessors": buffer.accessors,
        "bufferViews": buffer.views,
        "buffers": [{"byteLength": len(buffer.data)}],
        "extras": {
            "meshtumble": {
                "frame": "mesh in the part frame about the centre of mass (m); body rotation: part to inertial; "
                "root rotation: inertial (z up) to glTF (y up)",
                "samples": len(times),
                "keys": len(keys),
                "slerp_tolerance_rad": tolerance,
                "max_slerp_error_rad": worst,
            }
        },
    }
    text = _pad(json.dumps(document, separators=(",", ":"), allow_nan=False).encode("utf-8"), b" ")
    binary = bytes(buffer.data)
    length = 12 + 8 + len(text) + 8 + len(binary)
    return b"".join(
        [
            struct.pack("<III", GLB_MAGIC, 2, length),
            struct.pack("<II", len(text), JSON_CHUNK),
            text,
            struct.pack("<II", len(binary), BIN_CHUNK),
            binary,
        ]
    )


def record_pieces(record) -> list[tuple[str, np.ndarray, np.ndarray, tuple[float, ...]]]:
    """The meshes of a run record (a :class:`meshtumble.record.MotionRecord`): its parts' (each
    with its color), else the one mesh in :data:`meshtumble.outputs.PART_COLOR`."""
    from ..outputs import PART_COLOR

    if not record.parts:
        return [(record.name, record.vertices, record.faces, tuple(PART_COLOR))]
    pieces = []
    for part in record.parts:
        vertices, faces = record.part_faces(part)
        pieces.append((part.name, vertices, faces, tuple(float(c) / 255.0 for c in part.color)))
    return pieces


def write_glb(path, record, tolerance: float = SLERP_TOLERANCE) -> None:
    """``tumble.glb`` of ``record`` at ``path`` (a failed write names the file)."""
    from ..outputs import writing

    data = glb_bytes(record_pieces(record), record.t, record.q_part, record.name, tolerance)
    with writing(path), open(path, "wb") as stream:
        stream.write(data)
