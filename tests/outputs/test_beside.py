"""Tests of meshtumble.outputs.beside: work in a forked child beside the block, its failures
raised here, a failure here killing it; and a run folder written the same in one process or two."""

from __future__ import annotations

import os

import pytest

from meshtumble.errors import MeshtumbleError
from meshtumble.outputs.beside import beside


def test_the_work_runs_in_another_process_while_the_block_runs(tmp_path):
    ready_read, ready_write = os.pipe()

    def work():
        (tmp_path / "pid").write_text(str(os.getpid()))
        os.write(ready_write, b"x")  # the block below waits for this: both ran at once

    with beside(work):
        assert os.read(ready_read, 1) == b"x"
    assert int((tmp_path / "pid").read_text()) != os.getpid()


def test_a_failure_in_the_child_is_raised_here_as_the_same_exception():
    def work():
        raise MeshtumbleError("omega.png: cannot write (No space left on device)")

    with pytest.raises(MeshtumbleError, match=r"^omega\.png: cannot write \(No space left on device\)$"):
        with beside(work):
            pass

    class Unpicklable(Exception):
        def __reduce__(self):
            raise TypeError("no")

    def odd():
        raise Unpicklable("odd")

    with pytest.raises(RuntimeError, match="Unpicklable: odd"):
        with beside(odd):
            pass


def test_a_failure_here_kills_the_child(tmp_path):
    block_read, _block_write = os.pipe()

    def work():
        (tmp_path / "pid").write_text(str(os.getpid()))
        os.read(block_read, 1)  # never written: it would wait for ever

    with pytest.raises(ValueError, match="here"):
        with beside(work):
            while not (tmp_path / "pid").exists() or not (tmp_path / "pid").read_text():
                os.sched_yield()
            raise ValueError("here")
    with pytest.raises(ProcessLookupError):  # killed and reaped
        os.kill(int((tmp_path / "pid").read_text()), 0)


def test_without_enabled_the_work_runs_here_after_the_block():
    order = []
    with beside(lambda: order.append(("work", os.getpid())), enabled=False):
        order.append(("block", os.getpid()))
    assert order == [("block", os.getpid()), ("work", os.getpid())]


def test_a_run_folder_is_the_same_in_one_process_or_two(tmp_path, monkeypatch):
    """The same files with the drawings beside the rest or after them: the tables and the config
    equal, the pictures of the same size (their bytes are matplotlib's)."""
    import matplotlib.image

    from meshtumble import writers
    from meshtumble.cli import main

    folders = {}
    for processes in (1, 2):
        monkeypatch.setattr(writers, "RUN_PROCESSES", processes)
        out = tmp_path / str(processes)
        assert main(["simulate", "t-handle", "--duration", "2", "--no-record", "--out", str(out)]) == 0
        (folders[processes],) = out.iterdir()
    one, two = folders[1], folders[2]
    names = sorted(p.name for p in one.iterdir())
    assert names == sorted(p.name for p in two.iterdir())
    assert {"omega.png", "quaternion.png", "part.png", "omega.csv", "config.toml", "tumble.glb"} <= set(names)
    for name in ("omega.csv", "quaternion.csv", "config.toml"):
        assert (one / name).read_bytes() == (two / name).read_bytes()
    for name in ("omega.png", "quaternion.png", "part.png"):
        assert matplotlib.image.imread(one / name).shape == matplotlib.image.imread(two / name).shape
