"""Test helpers for injected faults: the CLI in-process and in a child, one-line refusals, a full disk.

Faults are injected without privileges (a writer that fails with ENOSPC, a fake ffmpeg, a pipe
whose reader is gone, /dev/full), so the tests that use these helpers run anywhere CI does.
"""

from __future__ import annotations

import errno
import io
import os
import sys
import time
from pathlib import Path

import meshtumble.outputs as outputs
from meshtumble.cli import main

ROOT = Path(__file__).resolve().parents[1]
ARTICLE = ["simulate", "t-handle", "--material", "titanium"]
#: the command line in a child process, as the ``meshtumble`` entry point runs it
MESHTUMBLE = [sys.executable, "-c", "import sys; from meshtumble.cli import main; sys.exit(main())"]


def run(capsys, *argv):
    """(exit code, stdout, stderr) of ``meshtumble *argv`` run in this process."""
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def one_line(err: str) -> str:
    """The one line of ``err``, which must hold exactly one and no traceback."""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


def everything_under(folder: Path) -> list[str]:
    """Every path under ``folder`` (relative, sorted); [] if it does not exist."""
    return sorted(p.relative_to(folder).as_posix() for p in folder.rglob("*")) if folder.exists() else []


def wait_for(folder: Path, pattern: str, limit_s: float = 60.0) -> bool:
    """Whether something matching ``pattern`` appears in ``folder`` within ``limit_s`` seconds."""
    deadline = time.monotonic() + limit_s
    while time.monotonic() < deadline:
        if folder.exists() and any(True for _ in folder.glob(pattern)):
            return True
        time.sleep(0.005)
    return False


class FullDisk(io.RawIOBase):
    """A file that accepts ``room`` bytes, then fails like a full disk (ENOSPC, no file name)."""

    def __init__(self, path, mode, room: int):
        self.room = room
        self.file = io.FileIO(path, mode.replace("t", "").replace("b", "") or "w")

    def writable(self):
        return True

    def write(self, data):
        if len(data) > self.room:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        self.room -= len(data)
        return self.file.write(data)

    def close(self):
        self.file.close()
        super().close()


def full_disk_open(room: int, names: tuple[str, ...]):
    """``open`` whose files named in ``names`` hit a full disk after ``room`` bytes."""
    real = open

    def fake(path, mode="r", *args, encoding=None, newline=None, **kwargs):
        if Path(path).name.endswith(names) and ("w" in mode or "a" in mode):
            raw = FullDisk(path, mode, room)
            if "b" in mode:
                return io.BufferedWriter(raw)
            return io.TextIOWrapper(io.BufferedWriter(raw), encoding=encoding or "utf-8", newline=newline)
        return real(path, mode, *args, encoding=encoding, newline=newline, **kwargs)

    return fake


def assert_refused_naming(err: str, out: Path, file_name: str) -> None:
    """``err`` is one line: no space left, naming ``out/<run>/<file_name>`` (not its temporary name)."""
    line = one_line(err)
    assert "No space left on device" in line and f"/{file_name}:" in line, line
    assert outputs.TEMP_PREFIX not in line  # the file's place, out/<run>/<file>, not its hidden name
    assert line.startswith(f"meshtumble: error: {out}/t-handle_")
