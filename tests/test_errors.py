"""meshtumble.errors: the one exception a user sees, and how the CLI shows it (one line, exit 2)."""

import json

import pytest

from meshtumble.cli import main
from meshtumble.errors import MeshtumbleError
from meshtumble.materials import part_material


def test_it_is_an_ordinary_exception():
    assert issubclass(MeshtumbleError, Exception)
    assert str(MeshtumbleError("part.stl: no such file")) == "part.stl: no such file"


def stage_message() -> str:
    with pytest.raises(MeshtumbleError) as info:
        part_material("part.stl", None, None)  # a file has no material of its own
    return str(info.value)


def test_the_cli_prints_a_stage_refusal_as_one_line_and_exits_2(capsys):
    message = stage_message()
    code = main(["analyze", "part.stl"])
    out, err = capsys.readouterr()
    assert code == 2 and out == ""
    assert err == f"meshtumble: error: {message}\n"


def test_under_json_the_refusal_is_also_a_json_object(capsys):
    message = stage_message()
    code = main(["analyze", "part.stl", "--json"])
    out, err = capsys.readouterr()
    assert code == 2 and json.loads(out) == {"error": message}
    assert err.strip() == f"meshtumble: error: {message}"
