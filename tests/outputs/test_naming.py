"""meshtumble.outputs.naming: run folder names ``<part>_<label>_<YYYYmmdd_HHMMSS>``, safe as file names;
two runs of the same name in the same second are published in distinct folders, neither overwritten."""

from __future__ import annotations

from datetime import datetime

import pytest

from meshtumble.outputs import RunFolder, run_folder_name

WHEN = datetime(2026, 12, 16, 17, 0, 5, 999_999)


def test_the_name_is_part_label_and_the_second():
    assert run_folder_name("t-handle", "intermediate", WHEN) == "t-handle_intermediate_20261216_170005"
    assert run_folder_name("t-handle", "study", datetime(2027, 1, 2, 3, 4, 5)) == "t-handle_study_20270102_030405"


@pytest.mark.parametrize(
    "part, label, name",
    [
        ("my part", "min", "my-part_min"),  # a space
        ("bracket/v2", "max", "bracket-v2_max"),  # a folder separator
        ("../x", "min", "x_min"),  # no way out of the output folder: '..-x_min' trimmed of '.' and '-'
        (".hidden", "max", "hidden_max"),  # not a hidden folder
        ("a:b*c?", "min", "a-b-c-_min"),  # characters Windows refuses
        ("零件", "min", "零件_min"),  # letters of any script are kept
        ("v1.2_final-x", "max", "v1.2_final-x_max"),  # '.', '_' and '-' are kept
    ],
)
def test_characters_unsafe_in_file_names_are_replaced(part, label, name):
    assert run_folder_name(part, label, WHEN) == f"{name}_20261216_170005"


def test_without_a_time_the_name_carries_the_current_second():
    before = datetime.now().replace(microsecond=0)
    name = run_folder_name("t-handle", "min")
    after = datetime.now()
    prefix, stamp = name[: len("t-handle_min_")], name[len("t-handle_min_") :]
    assert prefix == "t-handle_min_"
    assert before <= datetime.strptime(stamp, "%Y%m%d_%H%M%S") <= after


def test_two_runs_in_the_same_second_get_distinct_folders(tmp_path):
    name = run_folder_name("t-handle", "min", WHEN)
    published = []
    for n in range(3):
        with RunFolder(tmp_path, name) as run:
            (run.tmp / "omega.csv").write_text(f"run {n}\n")
        published.append(run.path)
    assert [p.name for p in published] == [name, f"{name}_2", f"{name}_3"]
    assert [(p / "omega.csv").read_text() for p in published] == ["run 0\n", "run 1\n", "run 2\n"]
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(p.name for p in published)  # no temporary left
