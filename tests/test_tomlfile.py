"""meshtumble.tomlfile: the TOML writer round-trips through the reader (and through tomllib);
every refusal of the reader is one line naming the file."""

import math
import os
import tomllib

import numpy as np
import pytest

from meshtumble.errors import MeshtumbleError
from meshtumble.tomlfile import MAX_TOML_BYTES, read_toml, to_toml

#: floats whose shortest repr round-trips only when every digit is written
AWKWARD_FLOATS = [0.1, 1 / 3, 2 / 3, 1e-300, 5e-324, 1.7976931348623157e308, -0.0, 123456789.01234567, 4510.0]


def refusal(path) -> str:
    """The one-line message of read_toml's refusal of ``path``."""
    with pytest.raises(MeshtumbleError) as info:
        read_toml(path)
    message = str(info.value)
    assert str(path) in message and "\n" not in message, message
    return message


def test_round_trip_of_scalars_arrays_and_tables(tmp_path):
    data = {
        "name": 'T-handle "wide" ∅20 mm',
        "segments": 512,
        "closed": True,
        "open": False,
        "omega_rad_s": [0.1, 4.0, 0.1],
        "part": {"source": "/tmp/part.stl", "units": "mm", "sha256": "ab" * 32, "scale": 1e-3},
        "run": {"duration_s": 20.0, "dt_s": 0.001, "method": "exact", "flips": 5},
    }
    path = tmp_path / "config.toml"
    path.write_text(to_toml(data, header="a header\nof two lines"))
    assert read_toml(path) == data
    assert path.read_text().startswith("# a header\n# of two lines\n")


def test_floats_are_written_exactly(tmp_path):
    path = tmp_path / "floats.toml"
    path.write_text(to_toml({"values": AWKWARD_FLOATS, "table": {f"v{i}": v for i, v in enumerate(AWKWARD_FLOATS)}}))
    back = read_toml(path)
    for written, read in zip(AWKWARD_FLOATS, back["values"]):
        assert read == written and math.copysign(1.0, read) == math.copysign(1.0, written)  # bit for bit
    assert list(back["table"].values()) == AWKWARD_FLOATS


def test_numpy_values_and_special_floats(tmp_path):
    text = to_toml(
        {
            "array": np.array([1.5, -2.25]),
            "count": np.int64(7),
            "value": np.float64(0.1),
            "nan": float("nan"),
            "inf": float("inf"),
            "minus_inf": -float("inf"),
            "skipped": None,
        }
    )
    data = tomllib.loads(text)  # the standard library's parser, not ours
    assert data["array"] == [1.5, -2.25] and data["count"] == 7 and data["value"] == 0.1
    assert math.isnan(data["nan"]) and data["inf"] == math.inf and data["minus_inf"] == -math.inf
    assert "skipped" not in data


def test_unwritable_values_are_refused():
    with pytest.raises(TypeError, match="set"):
        to_toml({"x": {1, 2}})


def test_a_missing_file_is_refused(tmp_path):
    assert "no such file" in refusal(tmp_path / "missing.toml")


def test_a_directory_is_refused(tmp_path):
    assert "directory" in refusal(tmp_path)


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs on this platform")
def test_a_fifo_is_refused_without_blocking(tmp_path):
    fifo = tmp_path / "config.toml"
    os.mkfifo(fifo)
    assert "FIFO" in refusal(fifo)


def test_a_file_over_the_limit_is_refused_before_it_is_read(tmp_path):
    path = tmp_path / "big.toml"
    line = "# padding\n"
    path.write_text("x = 1\n" + line * (MAX_TOML_BYTES // len(line) + 1))
    assert path.stat().st_size > MAX_TOML_BYTES
    assert "MB" in refusal(path)
    exactly = tmp_path / "exactly.toml"  # at the limit it is read
    exactly.write_text("x = 1\n" + "#" * (MAX_TOML_BYTES - 7) + "\n")
    assert exactly.stat().st_size == MAX_TOML_BYTES and read_toml(exactly) == {"x": 1}


@pytest.mark.parametrize(
    "content",
    [b"this is = not toml [", b"x = 1\nx = 2\n", b"[a]\n[a]\n", b'x = "unterminated\n', b"x = 1e\n"],
)
def test_invalid_toml_is_refused(tmp_path, content):
    path = tmp_path / "bad.toml"
    path.write_bytes(content)
    assert "not valid TOML" in refusal(path)


@pytest.mark.parametrize("content", [b'name = "caf\xe9"\n', b"\xff\xfex = 1\n", 'x = "é"\n'.encode("utf-16")])
def test_non_utf8_is_refused(tmp_path, content):
    path = tmp_path / "latin1.toml"
    path.write_bytes(content)
    assert "not valid TOML" in refusal(path)


def test_package_data_is_read():
    from meshtumble.shapes import SHAPES

    data = read_toml(SHAPES["t-handle"].reference)
    # the article's printed Inventor values (Tumbling Through Space; docs/mass-properties.md §5)
    assert data["center_of_gravity_inertia"]["Ixx"] == "0.299"
    assert data["units"]["inertia"] == "kg-cm2"


@pytest.mark.parametrize("text", ["part\x7f.stl", "tab\there", "nul\x00", "esc\x1b[0m", 'quote"back\\slash', "ω ✓"])
def test_a_string_with_control_characters_round_trips(tmp_path, text):
    """TOML forbids control characters other than tab in basic strings (DEL included): they are
    escaped, so a part named with one gives a config that reads back (found by a test review)."""
    path = tmp_path / "c.toml"
    path.write_text(to_toml({"source": text}), encoding="utf-8")
    assert read_toml(path) == {"source": text}
