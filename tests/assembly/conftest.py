"""Shared by the assembly tests: a 10 mm cube as a binary STL, an assembly TOML written in the
test, and the one-line refusal of loading one."""

from __future__ import annotations

import zipfile

import numpy as np
import pytest
from cubes import CUBE_FACES, CUBE_VERTICES, cube_soup
from partfiles import write

from meshtumble.assembly import load_toml
from meshtumble.errors import MeshtumbleError

#: the cube's edge in the STL files (mm, the unit an STL is read in by default)
EDGE_MM = 10.0


@pytest.fixture
def folder(tmp_path):
    """A folder holding ``cube.stl`` (the 10 mm cube [0, 10]³ mm) and ``small.stl`` (a 2 mm cube)."""
    write(tmp_path / "cube.stl", cube_soup(size=EDGE_MM))
    write(tmp_path / "small.stl", cube_soup(size=2.0))
    return tmp_path


@pytest.fixture
def toml(folder):
    """``toml(text, name="a.toml")``: the TOML written beside the cubes; its path."""

    def write_toml(text: str, name: str = "a.toml"):
        path = folder / name
        path.write_text(text)
        return path

    return write_toml


@pytest.fixture
def refusal(toml):
    """``refusal(text, default_material=None)``: the one-line refusal of loading the TOML ``text``,
    checked to name the file."""

    def refused(text: str, default_material=None, **kwargs) -> str:
        path = toml(text)
        with pytest.raises(MeshtumbleError) as info:
            load_toml(path, default_material, **kwargs)
        message = str(info.value)
        assert "\n" not in message, message
        assert message.startswith(f"{path}: "), message
        return message.removeprefix(f"{path}: ")

    return refused


#: the package relationship every 3MF needs, and the core namespace
_RELATIONSHIPS = (
    '<Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">'
    '<Relationship Id="r" Target="/3D/3dmodel.model" '
    'Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/></Relationships>'
)
CORE_3MF = "http://schemas.microsoft.com/3dmanufacturing/core/2015/02"


def _cube_object(object_id: int, name: str | None, size: float = 1.0, drop_faces: int = 0) -> str:
    """A 3MF ``<object>`` of the cube [0, size]³ (its last ``drop_faces`` triangles left out)."""
    points = "".join(f'<vertex x="{x!r}" y="{y!r}" z="{z!r}"/>' for x, y, z in (CUBE_VERTICES * size).tolist())
    faces = CUBE_FACES[: len(CUBE_FACES) - drop_faces]
    triangles = "".join(f'<triangle v1="{a}" v2="{b}" v3="{c}"/>' for a, b, c in np.asarray(faces).tolist())
    label = f' name="{name}"' if name is not None else ""
    return (
        f'<object id="{object_id}"{label} type="model"><mesh><vertices>{points}</vertices>'
        f"<triangles>{triangles}</triangles></mesh></object>"
    )


def _write_3mf(path, objects: str, items: str, unit: str = "millimeter"):
    """A 3MF package at ``path`` of the ``<object>`` elements ``objects`` and build ``items``."""
    model = f'<model unit="{unit}" xmlns="{CORE_3MF}"><resources>{objects}</resources><build>{items}</build></model>'
    with zipfile.ZipFile(path, "w") as archive:
        archive.writestr("[Content_Types].xml", "<Types/>")
        archive.writestr("_rels/.rels", _RELATIONSHIPS)
        archive.writestr("3D/3dmodel.model", model)
    return path


@pytest.fixture
def cube_object():
    """``cube_object(id, name, size=1.0, drop_faces=0)``: a 3MF ``<object>`` of a cube."""
    return _cube_object


@pytest.fixture
def write_3mf():
    """``write_3mf(path, objects, items, unit="millimeter")``: a 3MF package; its path."""
    return _write_3mf
