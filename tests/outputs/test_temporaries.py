"""meshtumble.outputs.temporaries: a later run removes the temporaries whose owner process is gone
(killed with kill -9), and only those."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

from faults import ARTICLE, MESHTUMBLE, run, wait_for

import meshtumble.outputs as outputs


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
