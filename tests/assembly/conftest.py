"""Shared by the assembly tests: a 10 mm cube as a binary STL, an assembly TOML written in the
test, and the one-line refusal of loading one."""

from __future__ import annotations

import pytest
from cubes import cube_soup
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
