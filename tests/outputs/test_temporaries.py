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


def test_a_temporary_name_says_host_pid_and_keeps_the_suffix():
    name = outputs.temporary_name("tumble.rrd")
    host, pid, rest = name[len(outputs.TEMP_PREFIX) :].split("-", 2)
    token, _, kept = rest.partition(".")
    assert name.startswith(".meshtumble-tmp-") and host == outputs.temporaries._HOST and pid == str(os.getpid())
    assert len(token) == 8 and int(token, 16) >= 0 and kept == "tumble.rrd" and name.endswith(".rrd")
    assert outputs.temporary_name("tumble.rrd") != name  # a fresh random part each time


def test_only_temporaries_of_this_host_whose_process_is_gone_are_judged_gone(tmp_path):
    now = time.time()
    host = outputs.temporaries._HOST
    assert outputs.owner_is_gone(f"{outputs.TEMP_PREFIX}{host}-{dead_pid()}-0123abcd.x", now)
    assert not outputs.owner_is_gone(f"{outputs.TEMP_PREFIX}{host}-{os.getpid()}-0123abcd.x", now)  # this process
    assert not outputs.owner_is_gone(f"{outputs.TEMP_PREFIX}otherhost-{dead_pid()}-0123abcd.x", now)
    assert not outputs.owner_is_gone(f"{outputs.TEMP_PREFIX}{host}-{dead_pid()}-nothex12.x", now)  # not our pattern
    assert not outputs.owner_is_gone(".t-handle_min_20261216_170000.abcdefgh.tmp", now)


def test_the_sweep_returns_what_it_removed(tmp_path):
    dead = fake_temporary(tmp_path, dead_pid(), "dead")
    mine = fake_temporary(tmp_path, os.getpid(), "mine")
    assert outputs.sweep_stale_temporaries(tmp_path) == [dead]
    assert not dead.exists() and mine.exists()
    assert outputs.sweep_stale_temporaries(tmp_path / "missing") == []


def test_a_path_inside_a_temporary_is_shown_as_the_path_it_stands_for(tmp_path):
    with outputs.RunFolder(tmp_path, "t-handle_min_20261216_170005") as run:
        inside = run.tmp / "omega.csv"
        assert outputs.display_path(inside) == tmp_path / "t-handle_min_20261216_170005" / "omega.csv"
        assert outputs.display_path(run.tmp) == tmp_path / "t-handle_min_20261216_170005"
    assert outputs.display_path(inside) == inside  # published: no longer a temporary of this process
    assert outputs.display_path(tmp_path / "other.csv") == tmp_path / "other.csv"
