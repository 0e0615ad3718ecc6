"""Signals, stale temporaries, failed writes and pipes: one line, the right exit code, nothing left.

Faults are injected without privileges (a writer that fails with ENOSPC, a fake ffmpeg, a
pipe whose reader is gone, /dev/full), so these tests run anywhere CI does.
"""

from __future__ import annotations

import errno
import io
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import meshtumble.outputs as outputs
from meshtumble.cli import main

ROOT = Path(__file__).resolve().parents[1]
ARTICLE = ["simulate", "t-handle", "--material", "titanium"]
#: the command line in a child process, as the ``meshtumble`` entry point runs it
MESHTUMBLE = [sys.executable, "-c", "import sys; from meshtumble.cli import main; sys.exit(main())"]


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def one_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


def everything_under(folder: Path) -> list[str]:
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*")) if folder.exists() else []


# --------------------------------------------------------------------------------------------
# Signals
# --------------------------------------------------------------------------------------------


def wait_for(folder: Path, pattern: str, limit_s: float = 60.0) -> bool:
    deadline = time.monotonic() + limit_s
    while time.monotonic() < deadline:
        if folder.exists() and any(True for _ in folder.glob(pattern)):
            return True
        time.sleep(0.005)
    return False


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGHUP, signal.SIGINT])
def test_a_stop_signal_while_writing_removes_the_run_and_exits_128_plus_n(tmp_path, signum):
    out = tmp_path / "out"
    child = subprocess.Popen(
        MESHTUMBLE + [*ARTICLE, "--out", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=tmp_path,
    )
    try:
        assert wait_for(out, ".meshtumble-tmp-*/omega.csv"), "the run never started writing"
        child.send_signal(signum)
        _, err = child.communicate(timeout=60)
    finally:
        if child.poll() is None:
            child.kill()
            child.communicate()
    assert child.returncode == 128 + signum
    line = one_line(err)
    assert line == (
        "meshtumble: interrupted"
        if signum == signal.SIGINT
        else f"meshtumble: stopped by {signal.Signals(signum).name}"
    )
    assert not out.exists()  # the folder it made for the run is gone too


def test_signals_are_deferred_over_publishing_and_handlers_restored():
    before = signal.getsignal(signal.SIGTERM)
    with outputs.handle_signals():
        assert signal.getsignal(signal.SIGTERM) is not before
        with pytest.raises(outputs.Interrupted) as caught:
            with outputs.uninterrupted():
                os.kill(os.getpid(), signal.SIGTERM)
                time.sleep(0.05)  # delivered, but deferred: nothing raised inside the block
                reached = True
        assert reached and caught.value.signum == signal.SIGTERM and isinstance(caught.value, KeyboardInterrupt)
    assert signal.getsignal(signal.SIGTERM) is before


def test_tumble_interrupted_after_its_first_run_leaves_nothing(capsys, tmp_path, monkeypatch):
    import meshtumble.writers as writers

    real = writers.publish_run
    calls = []

    def second_run_interrupted(*args, **kwargs):
        calls.append(1)
        if len(calls) == 2:
            raise outputs.Interrupted(signal.SIGTERM)
        return real(*args, **kwargs)

    monkeypatch.setattr(writers, "publish_run", second_run_interrupted)
    code, out, err = run(capsys, "tumble", "--duration", "0.2", "--out", str(tmp_path / "out"), "--no-record")
    assert code == 143 and one_line(err) == "meshtumble: stopped by SIGTERM" and out == ""
    assert everything_under(tmp_path / "out") == []  # the first, complete run is removed too


# --------------------------------------------------------------------------------------------
# Temporaries of processes that are gone
# --------------------------------------------------------------------------------------------


def dead_pid() -> int:
    child = subprocess.Popen([sys.executable, "-c", "pass"])
    child.wait()
    return child.pid


def fake_temporary(folder: Path, pid: int, name: str = "t-handle_intermediate_x", *, host=None) -> Path:
    host = host or outputs.temporaries._HOST
    path = folder / f"{outputs.TEMP_PREFIX}{host}-{pid}-0123abcd.{name}"
    path.mkdir(parents=True)
    (path / "omega.csv").write_text("t_s\n")
    return path


def test_a_later_run_removes_temporaries_whose_owner_is_gone_and_keeps_the_others(capsys, tmp_path):
    out = tmp_path / "out"
    sleeper = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        dead = fake_temporary(out, dead_pid(), "dead")
        alive = fake_temporary(out, sleeper.pid, "alive")
        reused = fake_temporary(out, sleeper.pid, "reused")  # older than the process that has its pid now
        past = time.time() - 3600
        os.utime(reused, (past, past))
        elsewhere = fake_temporary(out, dead_pid(), "elsewhere", host="otherhost")
        mine = fake_temporary(out, os.getpid(), "mine")
        stranger = out / ".t-handle_min_20261216_170000.abcdefgh.tmp"  # not ours to judge
        stranger.mkdir()
        code, _, err = run(capsys, *ARTICLE, "--duration", "0.1", "--no-record", "--out", str(out))
        assert code == 0, err
        assert not dead.exists() and not reused.exists()
        assert alive.exists() and elsewhere.exists() and mine.exists() and stranger.exists()
    finally:
        sleeper.kill()
        sleeper.wait()


def test_kill_9_leaves_a_temporary_that_the_next_run_removes(tmp_path):
    out = tmp_path / "out"
    child = subprocess.Popen(
        MESHTUMBLE + [*ARTICLE, "--out", str(out)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=tmp_path
    )
    try:
        assert wait_for(out, ".meshtumble-tmp-*/omega.csv")
    finally:
        child.kill()
        child.wait()
    (left,) = out.glob(".meshtumble-tmp-*")
    assert f"-{child.pid}-" in left.name
    done = subprocess.run(
        MESHTUMBLE + [*ARTICLE, "--duration", "0.1", "--no-record", "--out", str(out)],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    assert not left.exists() and [p.name.startswith("t-handle_") for p in out.iterdir()] == [True]


# --------------------------------------------------------------------------------------------
# A full disk while writing each output
# --------------------------------------------------------------------------------------------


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
    line = one_line(err)
    assert "No space left on device" in line and f"/{file_name}:" in line, line
    assert outputs.TEMP_PREFIX not in line  # the file's place, out/<run>/<file>, not its hidden name
    assert line.startswith(f"meshtumble: error: {out}/t-handle_")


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


def test_a_full_disk_while_writing_the_recording_is_one_line_and_no_hang(capsys, tmp_path, monkeypatch):
    import meshtumble.recording.stream as recording  # where the bytes are written

    monkeypatch.setattr(recording, "open", full_disk_open(4096, ("tumble.rrd",)), raising=False)
    out = tmp_path / "out"
    start = time.monotonic()
    code, _, err = run(capsys, *ARTICLE, "--duration", "0.5", "--out", str(out))
    assert code == 2 and time.monotonic() - start < 60
    assert_refused_naming(err, out, "tumble.rrd")
    assert not out.exists()


def test_tumble_full_disk_on_its_study_recording_leaves_nothing(capsys, tmp_path, monkeypatch):
    import meshtumble.recording.stream as recording  # where the bytes are written

    real = recording._write
    calls = []

    def study_fails(path, **kwargs):
        calls.append(path)
        if kwargs["recording_name"] == "combined":
            monkeypatch.setattr(recording, "open", full_disk_open(100, ("tumble.rrd",)), raising=False)
        return real(path, **kwargs)

    monkeypatch.setattr(recording, "_write", study_fails)
    out = tmp_path / "out"
    code, _, err = run(capsys, "tumble", "--duration", "0.2", "--out", str(out))
    assert code == 2 and len(calls) == 4
    line = one_line(err)
    assert "t-handle_study_" in line and "tumble.rrd: No space left on device" in line
    assert everything_under(out) == []  # the three complete runs went with it


def fake_ffmpeg(tmp_path: Path, message: str, code: int) -> str:
    script = tmp_path / "ffmpeg"
    script.write_text(f"#!/bin/sh\ncat > /dev/null\necho '{message}' >&2\nexit {code}\n")
    script.chmod(0o755)
    return str(script)


def test_a_full_disk_while_ffmpeg_writes_the_video_is_one_line_naming_it(capsys, tmp_path, monkeypatch):
    import imageio_ffmpeg

    # ffmpeg reports a full disk at the trailer and exits 1: imageio-ffmpeg's writer ignored it
    # and a truncated tumble.mp4 was published
    monkeypatch.setattr(
        imageio_ffmpeg,
        "get_ffmpeg_exe",
        lambda: fake_ffmpeg(tmp_path, "[out#0/mp4 @ 0x1] Error writing trailer: No space left on device", 1),
    )
    out = tmp_path / "out"
    code, _, err = run(capsys, *ARTICLE, "--duration", "0.5", "--no-record", "--video", "--out", str(out))
    assert code == 2
    assert_refused_naming(err, out, "tumble.mp4")
    assert not out.exists()


def test_ffmpeg_failing_for_another_reason_gives_its_reason(tmp_path, monkeypatch):
    import imageio_ffmpeg
    import numpy as np

    from meshtumble.errors import MeshtumbleError
    from meshtumble.video import render_video

    monkeypatch.setattr(imageio_ffmpeg, "get_ffmpeg_exe", lambda: fake_ffmpeg(tmp_path, "Unknown encoder: libx264", 1))
    vertices = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float) * 0.01
    faces = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    t = np.linspace(0, 0.2, 11)
    q = np.tile([1.0, 0, 0, 0], (11, 1))
    with pytest.raises(
        MeshtumbleError,
        match=r"a\.mp4: ffmpeg failed: libx264; nothing was kept|"
        r"a\.mp4: ffmpeg failed: Unknown encoder: libx264",
    ):
        render_video(
            tmp_path / "a.mp4", vertices=vertices, faces=faces, t=t, q_part=q, angular_momentum_inertial=[0, 0, 1.0]
        )
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ffmpeg"]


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
    from meshtumble.errors import MeshtumbleError

    numpy_words = OSError("4092 requested and 326 written")  # numpy's tofile: no errno
    with pytest.raises(MeshtumbleError, match=r"x\.stl: 4092 requested"):
        with outputs.atomic_output(tmp_path / "x.stl"):
            raise numpy_words
    monkeypatch.setattr(shutil, "disk_usage", lambda path: shutil._ntuple_diskusage(1 << 20, 1 << 20, 0))
    with pytest.raises(MeshtumbleError, match=r"x.stl: No space left on device \(4092 requested and 326 written\)"):
        with outputs.atomic_output(tmp_path / "x.stl"):
            raise numpy_words
    assert list(tmp_path.iterdir()) == []


# --------------------------------------------------------------------------------------------
# Pipes, standard output, warnings, --out ''
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "argv",
    [["materials", "--json"], ["materials"], ["--help"], ["analyze", "t-handle", "--material", "titanium", "--json"]],
)
def test_a_closed_pipe_ends_quietly_with_141(argv):
    read_end, write_end = os.pipe()
    os.close(read_end)  # the reader (| head -1) has gone before anything is written
    try:
        child = subprocess.run(MESHTUMBLE + argv, stdout=write_end, stderr=subprocess.PIPE, text=True, timeout=120)
    finally:
        os.close(write_end)
    # argparse itself drops a failed write of --help (exit 0); everything else is 128 + SIGPIPE
    assert child.returncode == (0 if argv == ["--help"] else 141) and child.stderr == ""


def test_a_full_standard_output_is_one_line():
    with open("/dev/full", "w") as full:
        child = subprocess.run(
            MESHTUMBLE + ["materials", "--json"], stdout=full, stderr=subprocess.PIPE, text=True, timeout=120
        )
    assert child.returncode == 2
    assert one_line(child.stderr) == "meshtumble: error: standard output: cannot write (No space left on device)"


def test_library_warnings_do_not_reach_the_terminal(tmp_path):
    """A part named in CJK: matplotlib warns of missing glyphs for every plot title."""
    part = tmp_path / "零件.stl"
    shutil.copy(ROOT / "shapes" / "t_handle.stl", part)
    child = subprocess.run(
        MESHTUMBLE
        + [
            "simulate",
            str(part),
            "--material",
            "titanium",
            "--duration",
            "0.1",
            "--no-record",
            "--out",
            str(tmp_path / "out"),
        ],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=tmp_path,
    )
    assert child.returncode == 0 and child.stderr == ""
    with_warnings = subprocess.run(
        [
            sys.executable,
            "-W",
            "default",
            *MESHTUMBLE[1:],
            "simulate",
            str(part),
            "--material",
            "titanium",
            "--duration",
            "0.1",
            "--no-record",
            "--out",
            str(tmp_path / "out"),
        ],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=tmp_path,
    )
    assert with_warnings.returncode == 0 and "Glyph" in with_warnings.stderr  # -W brings them back


@pytest.mark.parametrize(
    "argv",
    [
        ["simulate", "t-handle", "--material", "titanium", "--duration", "0.1", "--no-record", "--out", ""],
        ["tumble", "--duration", "0.1", "--no-record", "--out", ""],
        ["tumble", "--duration", "0.1", "--no-record", "--out", "  "],
        ["shape", "t-handle", "--out", ""],
    ],
)
def test_an_empty_out_is_refused(capsys, tmp_path, monkeypatch, argv):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == ""
    assert "--out" in one_line(err) and "empty" in err
    assert list(tmp_path.iterdir()) == []


def test_json_refusal_on_a_broken_pipe_is_quiet():
    read_end, write_end = os.pipe()
    os.close(read_end)
    try:
        child = subprocess.run(
            MESHTUMBLE + ["analyze", "no-such-part.stl", "--material", "steel", "--json"],
            stdout=write_end,
            stderr=subprocess.PIPE,
            text=True,
            timeout=120,
        )
    finally:
        os.close(write_end)
    assert child.returncode in (2, 141) and "Traceback" not in child.stderr
    assert len(child.stderr.strip().splitlines()) <= 1


def test_strict_json_of_a_run_summary(capsys, tmp_path):
    code, out, err = run(capsys, *ARTICLE, "--duration", "0.1", "--no-record", "--json", "--out", str(tmp_path))
    assert code == 0, err

    def no_constants(name):
        raise ValueError(f"{name} in JSON")

    json.loads(out, parse_constant=no_constants)


def test_a_signal_during_a_c_extension_import_is_still_a_clean_stop(capsys, monkeypatch):
    """A signal landing inside a C extension's init comes out as ImportError caused by it."""
    import meshtumble.cli.materials as materials

    def import_interrupted(args):
        try:
            raise outputs.Interrupted(signal.SIGTERM)
        except outputs.Interrupted as exc:
            raise ImportError("initialization failed") from exc

    monkeypatch.setattr(materials, "run", import_interrupted)
    code, _out, err = run(capsys, "materials")
    assert code == 143 and one_line(err) == "meshtumble: stopped by SIGTERM"


def test_rerun_not_finishing_its_encoding_is_one_line_not_a_hang(capsys, tmp_path, monkeypatch):
    import rerun

    def timed_out(self, *, flush=True, flush_timeout_sec=None):
        assert flush_timeout_sec is not None and flush_timeout_sec < 1e6  # the flush is bounded
        raise RuntimeError("flush timed out\nsecond line")

    monkeypatch.setattr(rerun.BinaryStream, "read", timed_out)
    out = tmp_path / "out"
    code, _, err = run(capsys, *ARTICLE, "--duration", "0.1", "--out", str(out))
    assert code == 2
    line = one_line(err)
    assert "tumble.rrd: Rerun did not finish encoding the recording (flush timed out)" in line
    assert not out.exists()
