"""End to end through the CLI: a stop signal while `meshtumble simulate` or `tumble` writes, a closed
pipe, a full standard output, library warnings, an empty --out: one line, the right exit code,
nothing left.

The faults of one module are tested beside it: publishing and full disks in
tests/outputs/test_publish.py, temporaries in test_temporaries.py, signal deferral in
test_signals.py, the recording in tests/recording/test_stream.py, ffmpeg in tests/test_video_faults.py.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys

import pytest
from faults import ARTICLE, MESHTUMBLE, ROOT, everything_under, one_line, run, wait_for

import meshtumble.outputs as outputs

# --------------------------------------------------------------------------------------------
# Signals
# --------------------------------------------------------------------------------------------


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
    argv = ["simulate", str(part), "--material", "titanium", "--duration", "0.1", "--no-record"]
    argv += ["--out", str(tmp_path / "out")]

    def meshtumble(*python_options):
        command = [sys.executable, *python_options, *MESHTUMBLE[1:], *argv]
        return subprocess.run(command, capture_output=True, text=True, timeout=120, cwd=tmp_path)

    child = meshtumble()
    assert child.returncode == 0 and child.stderr == ""
    with_warnings = meshtumble("-W", "default")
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
