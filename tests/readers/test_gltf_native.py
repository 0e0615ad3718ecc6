"""The native glTF reader (issue 23): what trimesh's reading gave, to the bit (triangles, body
names, transforms), on every glTF file of the test data and on files built here (strips, mirrored
hierarchies, data: URIs, unsigned byte indices, strided views, unnamed and repeated node names);
and one-line refusals, before any large allocation, of what it cannot read."""

from __future__ import annotations

import base64
import json
import struct
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from cubes import CUBE_FACES, CUBE_VERTICES
from meshfiles import DATA, volume, write

from meshtumble.errors import MeshtumbleError
from meshtumble.readers import read_mesh

CORPUS = DATA.parent / "corpus"
GLTF_FILES = sorted(p for folder in (DATA, CORPUS) for p in folder.iterdir() if p.suffix.lower() in (".glb", ".gltf"))


def trimesh_reading(path: Path):
    """(triangles, names, transforms) as trimesh loads ``path``: each mesh node's triangles placed by
    its global transform, winding reversed under a mirror (as meshtumble's former trimesh path)."""
    import trimesh

    scene = trimesh.load(str(path), process=False)
    pieces, names, transforms = [], [], []
    for node in scene.graph.nodes_geometry:
        transform, geometry = scene.graph[node]
        mesh = scene.geometry.get(geometry)
        if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
            continue
        transform = np.asarray(transform, dtype=np.float64)
        faces = np.asarray(mesh.faces, dtype=np.int64)
        if np.linalg.det(transform[:3, :3]) < 0:
            faces = faces[:, [0, 2, 1]]
        linear, offset = transform[:3, :3].T, transform[:3, 3]
        identity = np.array_equal(linear, np.eye(3)) and not np.any(offset)
        vertices = np.asarray(mesh.vertices, dtype=np.float64)
        with np.errstate(invalid="ignore", over="ignore"):  # BoxWithInfinites
            pieces.append((vertices if identity else vertices @ linear + offset)[faces])
        names.append(str(node))
        transforms.append(transform)
    triangles = np.concatenate(pieces) if pieces else np.empty((0, 3, 3))
    return np.add(triangles, 0.0), names, transforms


def assert_as_trimesh_reads(path: Path) -> None:
    """meshtumble's triangles, body names and transforms are trimesh's, to the bit."""
    mesh = read_mesh(path)
    triangles, names, transforms = trimesh_reading(path)
    np.testing.assert_array_equal(mesh.triangles, triangles)
    if len(names) > 1:
        assert list(mesh.body_names) == names
        for got, expected in zip(mesh.body_transforms, transforms):
            np.testing.assert_array_equal(got, expected)


@pytest.mark.parametrize("path", [p for p in GLTF_FILES if "OutOfRange" not in p.name], ids=lambda p: p.name)
def test_test_data_glTF_files_read_as_trimesh_reads_them(path):
    assert_as_trimesh_reads(path)


def gltf(meshes, nodes, binary: bytes, accessors, views, scenes=None, **extra) -> dict:
    document = {
        "asset": {"version": "2.0"},
        "buffers": [{"byteLength": len(binary)}],
        "bufferViews": views,
        "accessors": accessors,
        "meshes": meshes,
        "nodes": nodes,
        "scenes": scenes if scenes is not None else [{"nodes": [i for i in range(len(nodes)) if not _child(nodes, i)]}],
        "scene": 0,
    }
    document.update(extra)
    return document


def _child(nodes, i) -> bool:
    return any(i in n.get("children", []) for n in nodes)


def glb(document: dict, binary: bytes) -> bytes:
    text = json.dumps(document).encode()
    text += b" " * (-len(text) % 4)
    binary += b"\0" * (-len(binary) % 4)
    body = struct.pack("<I4s", len(text), b"JSON") + text + struct.pack("<I4s", len(binary), b"BIN\0") + binary
    return struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body


def cube_document(index_type: int = 5123, nodes=None, interleaved: bool = False):
    """(document, binary) of the unit cube, indices of ``index_type``; positions interleaved
    with a second VEC3 (byteStride 24) when asked."""
    dtype = {5121: "<u1", 5123: "<u2", 5125: "<u4"}[index_type]
    vertices = CUBE_VERTICES.astype("<f4")
    if interleaved:
        vertices = np.hstack([vertices, np.full_like(vertices, 7.0)])
    positions, indices = vertices.tobytes(), CUBE_FACES.astype(dtype).tobytes()
    view = {"buffer": 0, "byteOffset": 0, "byteLength": len(positions)}
    if interleaved:
        view["byteStride"] = 24
    views = [view, {"buffer": 0, "byteOffset": len(positions), "byteLength": len(indices)}]
    accessors = [
        {"bufferView": 0, "componentType": 5126, "count": 8, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 1]},
        {"bufferView": 1, "componentType": index_type, "count": 36, "type": "SCALAR"},
    ]
    meshes = [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}]
    return gltf(meshes, nodes or [{"mesh": 0}], positions + indices, accessors, views), positions + indices


def test_a_mirrored_hierarchy_is_placed_parent_first_and_faces_out(tmp_path):
    """A parent mirrored in x and moved, a child turned and scaled: the child's body is placed by
    parent @ child, its winding reversed (volume still positive), all as trimesh places it."""
    nodes = [
        {"name": "mirror", "scale": [-1, 1, 1], "translation": [5, 0, 0], "children": [1, 2]},
        {"name": "turned", "mesh": 0, "rotation": [0, 0, 0.3826834, 0.9238795], "scale": [2, 2, 2]},
        {"name": "moved", "mesh": 0, "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 3, 0, 1]},
    ]
    document, binary = cube_document(nodes=nodes)
    path = write(tmp_path, "mirror.glb", glb(document, binary))
    mesh = read_mesh(path)
    assert mesh.body_names == ("moved", "turned")  # depth first, the last child first, as trimesh
    turned = mesh.triangles[mesh.body_of_triangle == 1]
    assert volume(turned) == pytest.approx(8.0) and volume(mesh.triangles) == pytest.approx(9.0)
    transform = mesh.body_transforms[1]
    assert np.linalg.det(transform[:3, :3]) == pytest.approx(-8.0)
    np.testing.assert_allclose(transform[:3, 3], [5, 0, 0])
    assert_as_trimesh_reads(path)


def test_a_triangle_strip_keeps_its_winding_as_trimesh_does(tmp_path):
    """Strip (0 1 2 3 4) -> (0 1 2), (3 2 1), (2 3 4): every other triangle reversed."""
    vertices = np.array([[0, 0, 0], [0, 1, 0], [1, 0, 0], [1, 1, 0], [2, 0, 0]], "<f4")
    strip = np.array([0, 1, 2, 3, 4], "<u2")
    binary = vertices.tobytes() + strip.tobytes()
    views = [{"buffer": 0, "byteLength": 60}, {"buffer": 0, "byteOffset": 60, "byteLength": 10}]
    accessors = [
        {"bufferView": 0, "componentType": 5126, "count": 5, "type": "VEC3"},
        {"bufferView": 1, "componentType": 5123, "count": 5, "type": "SCALAR"},
    ]
    meshes = [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "mode": 5}]}]
    path = write(tmp_path, "strip.glb", glb(gltf(meshes, [{"mesh": 0}], binary, accessors, views), binary))
    mesh = read_mesh(path)
    np.testing.assert_array_equal(mesh.triangles, vertices.astype(float)[[[0, 1, 2], [3, 2, 1], [2, 3, 4]]])
    normals = np.cross(mesh.triangles[:, 1] - mesh.triangles[:, 0], mesh.triangles[:, 2] - mesh.triangles[:, 0])
    assert (normals[:, 2] < 0).all()  # all wound alike
    assert_as_trimesh_reads(path)


@pytest.mark.parametrize("index_type", [5121, 5123, 5125])
def test_data_uri_strided_positions_and_every_index_type(tmp_path, index_type):
    document, binary = cube_document(index_type, interleaved=True)
    document["buffers"] = [
        {"byteLength": len(binary), "uri": "data:application/octet-stream;base64," + base64.b64encode(binary).decode()}
    ]
    path = write(tmp_path, "cube.gltf", json.dumps(document).encode())
    mesh = read_mesh(path)
    np.testing.assert_array_equal(mesh.triangles, CUBE_VERTICES[CUBE_FACES])
    assert_as_trimesh_reads(path)


def test_a_buffer_file_beside_it_and_sequential_triangles(tmp_path):
    """No indices: the vertices taken three at a time; the buffer in a file beside the .gltf."""
    document, _ = cube_document()
    soup = CUBE_VERTICES[CUBE_FACES].astype("<f4").tobytes()
    (tmp_path / "my buffer.bin").write_bytes(soup)
    document["buffers"] = [{"byteLength": len(soup), "uri": "my%20buffer.bin"}]
    document["bufferViews"] = [{"buffer": 0, "byteLength": len(soup)}]
    document["accessors"] = [{"bufferView": 0, "componentType": 5126, "count": 36, "type": "VEC3"}]
    document["meshes"] = [{"primitives": [{"attributes": {"POSITION": 0}}]}]
    mesh = read_mesh(write(tmp_path, "soup.gltf", json.dumps(document).encode()))
    np.testing.assert_array_equal(mesh.triangles, CUBE_VERTICES[CUBE_FACES])


@pytest.mark.parametrize("normalized", [False, True])
def test_quantized_positions_raw_or_normalized(tmp_path, normalized):
    """KHR_mesh_quantization: u16 positions taken as they are (as trimesh), or c / 65535 when
    normalized (trimesh took those raw too)."""
    document, _ = cube_document()
    padded = np.zeros((8, 4), "<u2")  # u16 VEC3 rows padded to 8 bytes
    padded[:, :3] = CUBE_VERTICES * 65535
    indices = CUBE_FACES.astype("<u2").tobytes()
    binary = padded.tobytes() + indices
    document["bufferViews"] = [
        {"buffer": 0, "byteLength": 64, "byteStride": 8},
        {"buffer": 0, "byteOffset": 64, "byteLength": len(indices)},
    ]
    document["buffers"] = [{"byteLength": len(binary)}]
    document["accessors"][0].update(componentType=5123, normalized=normalized)
    document["extensionsUsed"] = ["KHR_mesh_quantization"]
    path = write(tmp_path, "quantized.glb", glb(document, binary))
    expected = CUBE_VERTICES[CUBE_FACES] * (1.0 if normalized else 65535.0)
    np.testing.assert_array_equal(read_mesh(path).triangles, expected)
    if not normalized:
        assert_as_trimesh_reads(path)


def test_unnamed_and_repeated_node_names_are_trimesh_s(tmp_path):
    """Unnamed nodes take their index; repeats take _1, _2...; several primitives a frame each."""
    nodes = [{"mesh": 0}, {"name": "a", "mesh": 0}, {"name": "a", "mesh": 1}, {"name": "a_1", "mesh": 0}]
    nodes += [{"name": "world", "mesh": 0, "translation": [3, 0, 0]}]
    document, binary = cube_document(nodes=nodes)
    primitive = document["meshes"][0]["primitives"][0]
    document["meshes"].append({"primitives": [primitive, primitive]})
    path = write(tmp_path, "names.glb", glb(document, binary))
    mesh = read_mesh(path)
    assert len(mesh.body_names) == 6 == len(set(mesh.body_names))
    assert "0" in mesh.body_names and "a" in mesh.body_names and "world" not in mesh.body_names
    assert_as_trimesh_reads(path)


def _refusal(tmp_path, name: str, data: bytes) -> str:
    path = write(tmp_path, name, data)
    with pytest.raises(MeshtumbleError) as info:
        read_mesh(path)
    message = str(info.value)
    assert message.startswith(f"{path}: ") and "\n" not in message, message
    return message


def _cube_with(change) -> bytes:
    document, binary = cube_document()
    change(document)
    return glb(document, binary)


REFUSALS = {
    "sparse": (lambda d: d["accessors"][0].update(sparse={"count": 1}), "is sparse"),
    "huge count": (lambda d: d["accessors"][0].update(count=4_294_967_295), "needs 51539607540 bytes"),
    "view past its buffer": (lambda d: d["bufferViews"][1].update(byteLength=10_000), "runs past the end of buffer 0"),
    "integer positions": (lambda d: d["accessors"][0].update(componentType=5125), "5125; only 5126 (float), 5120"),
    "not triangles": (lambda d: d["accessors"][1].update(count=35), "35 indices, not a multiple of 3"),
    "cycle": (lambda d: d.update(nodes=[{"mesh": 0, "children": [1]}, {"children": [0]}]), "reached twice"),
    "two parents": (
        lambda d: d.update(nodes=[{"children": [2]}, {"children": [2]}, {"mesh": 0}], scenes=[{"nodes": [0, 1]}]),
        "a cycle or a node with two parents",
    ),
    "absolute uri": (lambda d: d["buffers"].append({"uri": "/etc/passwd"}), "absolute paths, URLs are not followed"),
    "uri leaving the folder": (lambda d: d["buffers"].append({"uri": "../../x.bin"}), "leaves the file's folder"),
    "draco": (lambda d: d.update(extensionsUsed=["KHR_draco_mesh_compression"]), "compressed"),
    "bad rotation": (lambda d: d["nodes"][0].update(rotation=[0, 0, 1]), "rotation is not 4 numbers"),
    "missing mesh": (lambda d: d["nodes"][0].update(mesh=7), "refers to meshes[7], which does not exist"),
}


@pytest.mark.parametrize("case", sorted(REFUSALS))
def test_what_cannot_be_read_is_refused_in_one_line(tmp_path, case):
    change, expected = REFUSALS[case]
    start = time.perf_counter()
    message = _refusal(tmp_path, "bad.glb", _cube_with(change))
    assert expected in message, message
    assert time.perf_counter() - start < 1.0  # refused before allocating anything large


@pytest.mark.parametrize(
    "data, expected",
    [
        (b"glTF\x01\0\0\0\x20\0\0\0" + b"\0" * 20, "GLB version 1"),
        (glb({"asset": {"version": "2.0"}}, b"")[:-4], "truncated"),
        (b"glTF\x02\0\0\0\x1c\0\0\0\x08\0\0\0BIN\0" + b"\0" * 8, "not the JSON chunk"),
        (b'{"asset": {"version": "1.0"}}', "glTF 1.0 is not read"),
        (b"[1, 2]", "its JSON is not an object"),
        (b"{" * 100_000, "its JSON is not valid"),
    ],
)
def test_broken_containers_are_refused_in_one_line(tmp_path, data, expected):
    assert expected in _refusal(tmp_path, "bad.glb", data)


def test_reading_gltf_does_not_import_trimesh():
    code = f"import sys; from meshtumble.readers import read_mesh; read_mesh({str(DATA / 'cube.glb')!r}); "
    code += "print('trimesh' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


def test_a_buffer_file_too_large_for_the_memory_is_refused_before_it_is_read(tmp_path, monkeypatch):
    """The memory check of a .gltf's own size does not see the buffers beside it: each is checked
    before it is read (here with the memory available made 1 MB)."""
    from meshtumble import limits

    document, _ = cube_document()
    soup = CUBE_VERTICES[CUBE_FACES].astype("<f4").tobytes() * 20_000  # 8.6 MB
    (tmp_path / "big.bin").write_bytes(soup)
    document["buffers"] = [{"byteLength": len(soup), "uri": "big.bin"}]
    document["bufferViews"] = [{"buffer": 0, "byteLength": len(soup)}]
    document["accessors"] = [{"bufferView": 0, "componentType": 5126, "count": 36, "type": "VEC3"}]
    document["meshes"] = [{"primitives": [{"attributes": {"POSITION": 0}}]}]
    path = write(tmp_path, "big.gltf", json.dumps(document).encode())
    monkeypatch.setattr(limits, "available_memory", lambda: 1_000_000)
    with pytest.raises(MeshtumbleError, match=r"big\.gltf \(its buffer 'big\.bin'\): needs about 0\.05\d* GB"):
        read_mesh(path)
