"""Tests of meshtumble.readers._common: the regular-file check every reader is behind."""

from __future__ import annotations

import pytest

from meshtumble.errors import MeshtumbleError
from meshtumble.readers import check_regular_file, read_mesh


def test_read_mesh_refuses_character_devices():
    with pytest.raises(MeshtumbleError, match="is a character device, not a regular mesh file"):
        read_mesh("/dev/null")


def test_check_regular_file_gives_the_size_of_a_regular_file(tmp_path):
    path = tmp_path / "a.toml"
    path.write_bytes(b"x = 1\n")
    assert check_regular_file(path, "TOML file", 100) == 6
    with pytest.raises(MeshtumbleError, match="larger than"):
        check_regular_file(path, "TOML file", 5)
