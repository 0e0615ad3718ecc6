"""Tests of meshtumble.readers.gltf (native) and the one-line failures of glTF, PLY and OFF."""

from __future__ import annotations

import json
import logging
import struct
import warnings

import numpy as np
import pytest
from meshfiles import CUBE, CUBE_FACES, CUBE_VERTICES, volume, write

from meshtumble.errors import MeshtumbleError
from meshtumble.readers import read_mesh

# ------------------------------------------------------------------------------------------
# glTF / GLB, PLY, OFF


def test_glb_scaled_node_volume_scales_by_s_cubed(tmp_path):
    import trimesh

    box = trimesh.creation.box([1.0, 2.0, 3.0])
    scene = trimesh.Scene()
    s = 2.5
    transform = trimesh.transformations.translation_matrix([3, 0, 0]) @ np.diag([s, s, s, 1.0])
    scene.add_geometry(box, node_name="scaled", geom_name="box", transform=transform)
    scene.add_geometry(box, node_name="plain", geom_name="box2")
    path = tmp_path / "scene.glb"
    scene.export(path)
    mesh = read_mesh(path)
    assert mesh.unit == "m"
    assert set(mesh.body_names) == {"scaled", "plain"}
    scaled = mesh.triangles[mesh.body_of_triangle == mesh.body_names.index("scaled")]
    plain = mesh.triangles[mesh.body_of_triangle == mesh.body_names.index("plain")]
    assert volume(plain) == pytest.approx(6.0)
    assert volume(scaled) == pytest.approx(6.0 * s**3)
    np.testing.assert_allclose(scaled.reshape(-1, 3).mean(axis=0), [3, 0, 0], atol=1e-9)
    # each node's global transform, as applied (column vectors, metres)
    np.testing.assert_allclose(mesh.body_transforms[mesh.body_names.index("scaled")], transform, atol=1e-12)
    np.testing.assert_allclose(mesh.body_transforms[mesh.body_names.index("plain")], np.eye(4), atol=1e-12)


def test_glb_node_transforms_of_a_rotated_node(tmp_path):
    """A node turned a quarter about z and moved: its body's transform is that node's, and its
    corners are the transform applied to the mesh's."""
    import trimesh

    box = trimesh.creation.box([1.0, 2.0, 3.0])
    turn = trimesh.transformations.rotation_matrix(np.pi / 2, [0, 0, 1])
    turn[:3, 3] = [1.0, -2.0, 0.5]
    scene = trimesh.Scene()
    scene.add_geometry(box, node_name="turned", geom_name="a", transform=turn)
    scene.add_geometry(box, node_name="still", geom_name="b")
    path = tmp_path / "turned.glb"
    scene.export(path)
    mesh = read_mesh(path)
    index = mesh.body_names.index("turned")
    np.testing.assert_allclose(mesh.body_transforms[index], turn, atol=1e-12)
    corners = mesh.triangles[mesh.body_of_triangle == index].reshape(-1, 3)
    expected = np.asarray(box.vertices) @ turn[:3, :3].T + turn[:3, 3]
    assert {tuple(p) for p in np.round(corners, 9)} == {tuple(p) for p in np.round(expected, 9)}


def test_glb_mirrored_node_still_faces_out(tmp_path):
    import trimesh

    scene = trimesh.Scene()
    scene.add_geometry(trimesh.creation.box([1, 1, 1]), node_name="m", transform=np.diag([-1.0, 1, 1, 1]))
    path = tmp_path / "mirror.glb"
    scene.export(path)
    assert volume(read_mesh(path).triangles) == pytest.approx(1.0)


def _glb(document: dict, binary: bytes) -> bytes:
    text = json.dumps(document).encode()
    text += b" " * (-len(text) % 4)
    binary += b"\0" * (-len(binary) % 4)
    body = struct.pack("<I4s", len(text), b"JSON") + text + struct.pack("<I4s", len(binary), b"BIN\0") + binary
    return struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body


def test_glb_non_triangle_primitives_are_ignored_with_a_warning(tmp_path, capsys, caplog):
    positions = CUBE_VERTICES.astype("<f4").tobytes()
    indices = CUBE_FACES.astype("<u2").tobytes()
    lines = np.array([0, 1, 1, 2], "<u2").tobytes()
    binary = positions + indices + lines
    document = {
        "asset": {"version": "2.0"},
        "buffers": [{"byteLength": len(binary)}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": len(positions)},
            {"buffer": 0, "byteOffset": len(positions), "byteLength": len(indices)},
            {"buffer": 0, "byteOffset": len(positions) + len(indices), "byteLength": len(lines)},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 8, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 1]},
            {"bufferView": 1, "componentType": 5123, "count": 36, "type": "SCALAR"},
            {"bufferView": 2, "componentType": 5123, "count": 4, "type": "SCALAR"},
        ],
        "meshes": [
            {"name": "cube", "primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]},
            {
                "name": "wire",
                "primitives": [
                    {"attributes": {"POSITION": 0}, "indices": 2, "mode": 1},
                    {"attributes": {"POSITION": 0}, "mode": 0},
                ],
            },
        ],
        "nodes": [{"name": "solid", "mesh": 0}, {"name": "edges", "mesh": 1, "scale": [2, 2, 2]}],
        "scenes": [{"nodes": [0, 1]}],
        "scene": 0,
    }
    path = write(tmp_path, "mixed.glb", _glb(document, binary))
    with caplog.at_level(logging.DEBUG):
        mesh = read_mesh(path)
    np.testing.assert_allclose(mesh.triangles, CUBE)
    assert mesh.unit == "m" and mesh.body_names == ()
    assert mesh.warnings == ("ignored 2 primitives that are not triangles (1 lines, 1 points)",)
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err == ""
    assert not [r for r in caplog.records if r.name.startswith("trimesh")]


@pytest.mark.parametrize(
    "name, data, expected",
    [
        ("bad.glb", b"glTF\x02\0\0\0garbage", "cannot read as GLB: "),
        ("bad.ply", b"ply\nformat ascii 1.0\nelement vertex 3\nend_header\n1 2\n", "cannot read as PLY"),
        ("bad.off", b"OFF\n3 1 0\n0 0 0\n1 0\n", "cannot read as OFF"),
        (
            "bad.gltf",
            b'{"asset": {"version": "2.0"}, "buffers": [{"uri": "gone.bin", "byteLength": 8}]}',
            "the file 'gone.bin' it refers to is missing",
        ),
    ],
)
def test_trimesh_failures_are_one_line_and_quiet(tmp_path, capsys, caplog, name, data, expected):
    path = write(tmp_path, name, data)
    with caplog.at_level(logging.DEBUG), warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(MeshtumbleError) as info:
            read_mesh(path)
    assert str(info.value).startswith(f"{path}: ") and "\n" not in str(info.value)
    assert expected in str(info.value)
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err == ""
    assert not [r for r in caplog.records if r.name.startswith("trimesh")]
