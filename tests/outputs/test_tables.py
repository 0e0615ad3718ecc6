"""meshtumble.outputs.tables: CSV files with their header and every float to the last bit (read back by
numpy.loadtxt and by Python's csv module), text as UTF-8; a failed write is refused naming the file."""

from __future__ import annotations

import csv

import numpy as np
import pytest

from meshtumble.errors import MeshtumbleError
from meshtumble.outputs import write_csv, write_text

HEADER = ["t_s", "wx_rad_s", "wy_rad_s", "wz_rad_s"]


@pytest.fixture
def columns():
    rng = np.random.default_rng(7)
    values = rng.normal(size=(50, 4)) * 10.0 ** rng.integers(-300, 300, size=(50, 4))
    values[0] = [np.pi, 1 / 3, -0.0, 5e-324]  # a repeating fraction, a negative zero, the smallest subnormal
    values[1] = [np.finfo(float).max, -np.finfo(float).tiny, 0.1, 1e22]
    return values


def test_the_header_line_is_the_names_joined_by_commas(tmp_path, columns):
    path = write_csv(tmp_path / "omega.csv", HEADER, columns)
    assert path == tmp_path / "omega.csv"
    lines = path.read_text(encoding="utf-8").splitlines()
    assert lines[0] == "t_s,wx_rad_s,wy_rad_s,wz_rad_s" and len(lines) == 1 + 50


def test_every_float_round_trips_to_the_last_bit(tmp_path, columns):
    path = write_csv(tmp_path / "omega.csv", HEADER, columns)
    read = np.loadtxt(path, delimiter=",", skiprows=1)
    np.testing.assert_array_equal(read.view(np.uint64), columns.view(np.uint64))  # bit for bit, -0.0 included
    with open(path, newline="") as stream:
        rows = list(csv.reader(stream))
    assert rows[0] == HEADER
    assert np.array([[float(x) for x in row] for row in rows[1:]]).tobytes() == columns.tobytes()


def test_write_text_is_utf8(tmp_path):
    path = write_text(tmp_path / "note.txt", "ω = 3 rad/s, 零件\n")
    assert path.read_bytes() == "ω = 3 rad/s, 零件\n".encode()


@pytest.mark.parametrize("write", [lambda p: write_csv(p, HEADER, np.zeros((3, 4))), lambda p: write_text(p, "x")])
def test_a_failed_write_is_refused_naming_the_file(tmp_path, write):
    missing = tmp_path / "nope" / "omega.csv"
    with pytest.raises(MeshtumbleError, match=rf"^{missing}: No such file or directory; nothing was kept$"):
        write(missing)
    with pytest.raises(MeshtumbleError, match=r"^/dev/full: No space left on device; nothing was kept$"):
        write("/dev/full")  # a real full device: the write fails when the file is flushed
