"""``meshtumble batch``: refusals in one line before any work (no cluster is started), the progress line."""

from __future__ import annotations

import pytest
from cubes import cube_soup
from partfiles import write

from meshtumble.cli import main
from meshtumble.cli.batch import progress_line


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (
            ["nothing_here.stl", "--material", "titanium", "--out", "r.parquet"],
            "nothing_here.stl: no such file or folder",
        ),
        (["box.stl", "--material", "titanium", "--out", "r.xlsx"], "--out r.xlsx: unknown table format '.xlsx'"),
        (["box.stl", "--material", "unobtainium", "--out", "r.csv"], "unobtainium"),
        (["box.stl", "--out", "r.csv"], "no material: give --material NAME or --density VALUE"),
        (["box.stl", "--material", "titanium", "--out", "r.csv", "--workers", "0"], "--workers 0: must be at least 1"),
        (
            ["box.stl", "--material", "titanium", "--out", "r.csv", "--scheduler", "localhost"],
            "--scheduler 'localhost'",
        ),
    ],
)
def test_refusals_are_one_line_exit_2_and_write_nothing(tmp_path, monkeypatch, capsys, args, message):
    monkeypatch.chdir(tmp_path)
    write(tmp_path / "box.stl", cube_soup(size=10.0))
    assert main(["batch", *args]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith("meshtumble: error: ") and message in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["box.stl"]


def test_units_are_a_choice_as_in_every_command(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["batch", "box.stl", "--material", "titanium", "--out", "r.csv", "--units", "furlong"]) == 2
    err = capsys.readouterr().err
    assert "argument --units: invalid choice: 'furlong'" in err and "(see meshtumble batch --help)" in err
    assert list(tmp_path.iterdir()) == []


def test_progress_line_has_rate_and_eta():
    assert progress_line(25, 100, 10.0, width=10) == "[##--------] 25/100 files  2.5 files/s  ETA 0:30"
    assert progress_line(0, 100, 0.0, width=4).endswith("0.0 files/s  ETA ?")
    assert progress_line(1, 7201 + 3600 + 65, 1.0).endswith("ETA 3:01:05")  # 10865 s left at 1 file/s


def test_without_dask_batch_is_refused_in_one_line_naming_the_extra(tmp_path):
    import subprocess
    import sys

    write(tmp_path / "box.stl", cube_soup(size=10.0))
    code = (
        "import sys; sys.modules['distributed'] = None; from meshtumble.cli import main; "
        "sys.exit(main(['batch', 'box.stl', '--material', 'titanium', '--out', 'r.csv']))"
    )
    result = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert result.returncode == 2
    assert result.stderr.strip().splitlines() == [
        "meshtumble: error: batch and sweep run on Dask, which is not installed (distributed): "
        "pip install 'meshtumble[batch]'"
    ]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["box.stl"]
