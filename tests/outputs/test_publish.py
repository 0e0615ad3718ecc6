"""meshtumble.outputs.publish: files and run folders published whole or not at all; a full disk while
writing any output is one line naming the file, and nothing is left."""

from __future__ import annotations

import errno
import io
import os
import shutil
from pathlib import Path

import pytest
from faults import ARTICLE, FullDisk, assert_refused_naming, full_disk_open, one_line, run

import meshtumble.outputs as outputs
from meshtumble.errors import MeshtumbleError


@pytest.mark.parametrize("file_name", ["config.toml", "omega.csv", "quaternion.csv", "summary.json"])
def test_a_full_disk_while_writing_a_text_output_is_one_line_naming_it(capsys, tmp_path, monkeypatch, file_name):
    monkeypatch.setattr(outputs.tables, "open", full_disk_open(300, (file_name,)), raising=False)
    out = tmp_path / "out"
    code, stdout, err = run(capsys, *ARTICLE, "--duration", "0.1", "--no-record", "--out", str(out))
    assert code == 2 and stdout == ""
    assert_refused_naming(err, out, file_name)
    assert not out.exists()


def test_a_full_disk_while_writing_a_plot_is_one_line_naming_it(capsys, tmp_path, monkeypatch):
    from matplotlib.figure import Figure

    def savefig(self, path, *args, **kwargs):
        Path(path).write_bytes(b"\x89PNG")  # a part of it, then the disk is full
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(Figure, "savefig", savefig)
    out = tmp_path / "out"
    code, _, err = run(capsys, *ARTICLE, "--duration", "0.1", "--no-record", "--out", str(out))
    assert code == 2
    assert_refused_naming(err, out, "omega.png")
    assert not out.exists()


def test_shape_on_a_full_disk_is_one_line_naming_the_file(capsys, tmp_path, monkeypatch):
    import meshtumble.geometry as geometry

    real_open = open

    def open_full(path, mode="r", *args, **kwargs):
        if "w" in mode:
            return io.BufferedWriter(FullDisk(path, mode, 10))
        return real_open(path, mode, *args, **kwargs)

    monkeypatch.setattr(geometry, "open", open_full, raising=False)
    code, _, err = run(capsys, "shape", "t-handle", "--out", str(tmp_path / "t.stl"))
    assert code == 2
    assert f"{tmp_path / 't.stl'}: No space left on device; nothing was kept" in one_line(err)
    assert list(tmp_path.iterdir()) == []


def test_a_short_write_without_errno_on_a_full_disk_is_called_a_full_disk(tmp_path, monkeypatch):
    numpy_words = OSError("4092 requested and 326 written")  # numpy's tofile: no errno
    with pytest.raises(MeshtumbleError, match=r"x\.stl: 4092 requested"):
        with outputs.atomic_output(tmp_path / "x.stl"):
            raise numpy_words
    monkeypatch.setattr(shutil, "disk_usage", lambda path: shutil._ntuple_diskusage(1 << 20, 1 << 20, 0))
    with pytest.raises(MeshtumbleError, match=r"x.stl: No space left on device \(4092 requested and 326 written\)"):
        with outputs.atomic_output(tmp_path / "x.stl"):
            raise numpy_words
    assert list(tmp_path.iterdir()) == []
