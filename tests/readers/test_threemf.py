"""Tests of meshtumble.readers.threemf: 3MF packages (built in the test)."""

from __future__ import annotations

import struct
import time
import tracemalloc
import zipfile
from pathlib import Path

import numpy as np
import pytest
from meshfiles import CUBE, CUBE_FACES, CUBE_VERTICES, volume, write

from meshtumble.errors import MeshtumbleError
from meshtumble.readers import read_mesh

# ------------------------------------------------------------------------------------------
# 3MF

NS = "http://schemas.microsoft.com/3dmanufacturing/core/2015/02"
RELS = (
    '<?xml version="1.0" encoding="UTF-8"?><Relationships xmlns="http://schemas.openxmlformats.org/'
    'package/2006/relationships"><Relationship Target="/3D/3dmodel.model" Id="rel0" '
    'Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/></Relationships>'
)


def mesh_xml(vertices, faces) -> str:
    v = "".join(f'<vertex x="{float(x)!r}" y="{float(y)!r}" z="{float(z)!r}"/>' for x, y, z in vertices)
    t = "".join(f'<triangle v1="{a}" v2="{b}" v3="{c}"/>' for a, b, c in faces)
    return f"<mesh><vertices>{v}</vertices><triangles>{t}</triangles></mesh>"


def three_mf(tmp_path, model: str, name="part.3mf") -> Path:
    path = tmp_path / name
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as archive:
        archive.writestr("[Content_Types].xml", '<?xml version="1.0"?><Types/>')
        archive.writestr("_rels/.rels", RELS)
        archive.writestr("3D/3dmodel.model", model)
    return path


def test_3mf_unit_transforms_and_names(tmp_path):
    cube = mesh_xml(CUBE_VERTICES, CUBE_FACES)
    # item 1: the cube (object 1) through a component (object 2) translated by (10, 0, 0),
    # the item scaled by 2; item 2: the cube, rotated 90° about z then moved up by 5
    model = (
        f'<?xml version="1.0" encoding="UTF-8"?><model unit="inch" xml:lang="en-US" xmlns="{NS}">'
        f'<resources><object id="1" name="cube" type="model">{cube}</object>'
        '<object id="2" name="assembly" type="model"><components>'
        '<component objectid="1" transform="1 0 0 0 1 0 0 0 1 10 0 0"/></components></object>'
        '<object id="3" type="support">' + mesh_xml(CUBE_VERTICES, CUBE_FACES) + "</object>"
        "</resources><build>"
        '<item objectid="2" transform="2 0 0 0 2 0 0 0 2 0 0 0"/>'
        '<item objectid="1" transform="0 1 0 -1 0 0 0 0 1 0 0 5"/>'
        '<item objectid="3"/>'
        "</build></model>"
    )
    mesh = read_mesh(three_mf(tmp_path, model))
    assert mesh.unit == "in"
    assert mesh.body_names == ("assembly", "cube")
    first = mesh.triangles[mesh.body_of_triangle == 0]
    second = mesh.triangles[mesh.body_of_triangle == 1]
    np.testing.assert_allclose(first, (CUBE + [10, 0, 0]) * 2)
    assert volume(first) == pytest.approx(8.0)
    rotated = CUBE @ np.array([[0, 1, 0], [-1, 0, 0], [0, 0, 1]]) + [0, 0, 5]  # row vectors
    np.testing.assert_allclose(second, rotated)
    np.testing.assert_allclose(second[0, 0], [0, 0, 5])
    np.testing.assert_allclose(second[0, 1], [-1, 1, 5])  # (1, 1, 0) -> (-1, 1, 0) + 5 z
    # each item's transform as a column-vector matrix: the 3MF row-vector matrix transposed
    scaled, turned = mesh.body_transforms
    np.testing.assert_array_equal(scaled, np.diag([2.0, 2.0, 2.0, 1.0]))
    np.testing.assert_array_equal(turned, [[0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 1, 5], [0, 0, 0, 1]])
    corner = turned @ [1, 1, 0, 1]
    np.testing.assert_array_equal(corner[:3], [-1, 1, 5])
    assert volume(second) == pytest.approx(1.0)
    assert mesh.warnings == ("ignored 1 build item of type 'support' (not part of the solid)",)


def test_3mf_body_names(tmp_path):
    """A build item is named by its partnumber, else its object's name, else the one object it
    wraps, else ``object <id>``."""
    cube = mesh_xml(CUBE_VERTICES, CUBE_FACES)
    model = (
        f'<?xml version="1.0" encoding="UTF-8"?><model unit="millimeter" xmlns="{NS}"><resources>'
        f'<object id="1" name="cube" type="model">{cube}</object>'
        '<object id="2" type="model"><components><component objectid="1"/></components></object>'
        '<object id="3" type="model"><components><component objectid="1"/>'
        '<component objectid="1" transform="1 0 0 0 1 0 0 0 1 3 0 0"/></components></object>'
        "</resources><build>"
        '<item objectid="1" partnumber="cube A"/>'
        '<item objectid="1" transform="1 0 0 0 1 0 0 0 1 5 0 0"/>'
        '<item objectid="2" transform="1 0 0 0 1 0 0 0 1 10 0 0"/>'
        '<item objectid="3" transform="1 0 0 0 1 0 0 0 1 20 0 0"/>'
        "</build></model>"
    )
    mesh = read_mesh(three_mf(tmp_path, model))
    assert mesh.body_names == ("cube A", "cube", "cube", "object 3")
    assert [t[0, 3] for t in mesh.body_transforms] == [0, 5, 10, 20]


@pytest.mark.parametrize(
    "unit, key",
    [(None, "mm"), ("micron", "um"), ("centimeter", "cm"), ("foot", "ft"), ("meter", "m"), ("millimeter", "mm")],
)
def test_3mf_units(tmp_path, unit, key):
    attribute = f' unit="{unit}"' if unit else ""
    model = (
        f'<model{attribute} xmlns="{NS}"><resources><object id="1" type="model">'
        f"{mesh_xml(CUBE_VERTICES, CUBE_FACES)}</object></resources>"
        '<build><item objectid="1"/></build></model>'
    )
    mesh = read_mesh(three_mf(tmp_path, model))
    assert mesh.unit == key and volume(mesh.triangles) == pytest.approx(1.0)
    assert mesh.body_names == ()


def test_3mf_mirror_keeps_the_solid_outward(tmp_path):
    model = (
        f'<model xmlns="{NS}"><resources><object id="1" type="model">'
        f"{mesh_xml(CUBE_VERTICES, CUBE_FACES)}</object></resources>"
        '<build><item objectid="1" transform="-1 0 0 0 1 0 0 0 1 0 0 0"/></build></model>'
    )
    assert volume(read_mesh(three_mf(tmp_path, model)).triangles) == pytest.approx(1.0)


@pytest.mark.parametrize(
    "model, expected",
    [
        (f'<model unit="furlong" xmlns="{NS}"><resources/><build/></model>', "unknown 3MF unit 'furlong'"),
        (f'<model xmlns="{NS}"><resources/><build><item objectid="9"/></build></model>', "refers to object '9'"),
        (
            f'<model xmlns="{NS}"><resources><object id="1">'
            + mesh_xml(CUBE_VERTICES, [[0, 1, 99]])
            + '</object></resources><build><item objectid="1"/></build></model>',
            "index out of range",
        ),
        (
            f'<model xmlns="{NS}"><resources><object id="1">'
            + mesh_xml(CUBE_VERTICES, CUBE_FACES)
            + '</object></resources><build><item objectid="1" transform="1 0 0"/></build></model>',
            "malformed 3MF transform",
        ),
        (
            f'<model xmlns="{NS}"><resources><object id="1"><components><component objectid="1"/>'
            '</components></object></resources><build><item objectid="1"/></build></model>',
            "nest deeper than 32",
        ),
        ('<model xmlns="x"><resources>', "cannot read as 3MF"),
    ],
)
def test_3mf_malformed(tmp_path, model, expected):
    path = three_mf(tmp_path, model)
    with pytest.raises(MeshtumbleError) as info:
        read_mesh(path)
    assert str(info.value).startswith(f"{path}: ") and "\n" not in str(info.value)
    assert expected in str(info.value)


def test_3mf_not_a_zip(tmp_path):
    path = write(tmp_path, "x.3mf", b"not a zip at all")
    with pytest.raises(MeshtumbleError, match="not a 3MF \\(zip\\) package"):
        read_mesh(path)


def _refused(path) -> None:
    with pytest.raises(MeshtumbleError):
        read_mesh(path)


def _peak_memory_of(call) -> int:
    tracemalloc.start()
    try:
        call()
    finally:
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
    return peak


def test_3mf_zip_bomb_by_ratio_is_refused_quickly_with_bounded_memory(tmp_path):
    path = tmp_path / "bomb.3mf"
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED, compresslevel=9) as archive:
        archive.writestr("_rels/.rels", RELS)
        with archive.open("3D/3dmodel.model", "w", force_zip64=True) as member:
            block = b" " * (1 << 20)
            member.write(f'<model xmlns="{NS}"><resources>'.encode())
            for _ in range(64):  # 64 MiB of spaces: deflate shrinks it ~1000 times
                member.write(block)
            member.write(b"</resources><build/></model>")
    assert path.stat().st_size < 200_000
    started = time.perf_counter()
    with pytest.raises(MeshtumbleError) as info:
        _peak = _peak_memory_of(lambda: read_mesh(path))
    assert time.perf_counter() - started < 1.0
    assert "refused: zip member '3D/3dmodel.model' would expand" in str(info.value)
    assert "zip bomb" in str(info.value)
    assert _peak_memory_of(lambda: _refused(path)) < 5_000_000


def test_3mf_zip_bomb_by_declared_size_is_refused(tmp_path):
    # a package whose central directory declares 3 GiB for a member: refused from the directory
    path = three_mf(tmp_path, f'<model xmlns="{NS}"><resources/><build/></model>')
    data = bytearray(path.read_bytes())
    entry = data.rfind(b"PK\x01\x02")
    name_length = struct.unpack_from("<H", data, entry + 28)[0]
    assert data[entry + 46 : entry + 46 + name_length] == b"3D/3dmodel.model"
    struct.pack_into("<I", data, entry + 24, 3 << 30)  # uncompressed size
    struct.pack_into("<I", data, entry + 20, 3 << 20)  # compressed size: ratio 1024 -> total wins?
    struct.pack_into("<I", data, entry + 20, 4 << 20)  # ratio 768: below the ratio bound
    path.write_bytes(bytes(data))
    started = time.perf_counter()
    with pytest.raises(MeshtumbleError) as info:
        read_mesh(path)
    assert time.perf_counter() - started < 1.0
    assert "refused: the zip members would expand to 3.0 GiB (more than 2 GiB; a zip bomb?)" in str(info.value)


def test_3mf_members_are_read_no_further_than_declared(tmp_path):
    # a member that lies about its size (declares less than it holds) is not expanded past it
    path = three_mf(tmp_path, f'<model xmlns="{NS}"><resources/><build/></model>' + " " * 100_000)
    data = bytearray(path.read_bytes())
    entry = data.rfind(b"PK\x01\x02")
    struct.pack_into("<I", data, entry + 24, 1000)
    path.write_bytes(bytes(data))
    with pytest.raises(MeshtumbleError) as info:
        read_mesh(path)
    assert "cannot read as 3MF: Bad CRC-32" in str(info.value)


def test_3mf_component_in_another_model_part(tmp_path):
    # production extension: a component whose object lives in another model part (p:path)
    production = "http://schemas.microsoft.com/3dmanufacturing/production/2015/06"
    other = (
        f'<model unit="centimeter" xmlns="{NS}"><resources><object id="1" name="leaf" type="model">'
        f"{mesh_xml(CUBE_VERTICES, CUBE_FACES)}</object></resources><build/></model>"
    )
    root = (
        f'<model unit="millimeter" xmlns="{NS}" xmlns:p="{production}"><resources>'
        '<object id="7" name="holder" type="model"><components>'
        '<component objectid="1" p:path="/3D/Objects/other.model" transform="3 0 0 0 3 0 0 0 3 0 0 0"/>'
        '</components></object></resources><build><item objectid="7"/></build></model>'
    )
    path = three_mf(tmp_path, root)
    with zipfile.ZipFile(path, "a") as archive:
        archive.writestr("3D/Objects/other.model", other)
    mesh = read_mesh(path)
    assert mesh.unit == "mm"  # the root part's unit
    assert volume(mesh.triangles) == pytest.approx(27.0)


def test_a_3mf_that_would_inflate_beyond_the_memory_there_is_is_refused_before_inflating(tmp_path, monkeypatch):
    from meshtumble import limits
    from meshtumble.readers import threemf

    path = tmp_path / "big.3mf"
    with zipfile.ZipFile(path, "w", zipfile.ZIP_STORED) as archive:  # ratio 1: not a bomb by ratio
        archive.writestr("3D/3dmodel.model", b" " * 2_000_000)
    monkeypatch.setattr(limits, "available_memory", lambda: 4_000_000)
    inflated = []
    monkeypatch.setattr(threemf, "_read_3mf_package", lambda *a: inflated.append(a))
    with pytest.raises(
        MeshtumbleError,
        match=r"big\.3mf: zip members expanding to 0\.002 GB: needs about "
        r"0\.006 GB, more than 50% of the 0\.004 GB available",
    ):
        read_mesh(path)
    assert not inflated
