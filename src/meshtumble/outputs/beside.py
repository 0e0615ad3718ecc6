"""Work done in a second process beside the rest, so that both cores work: the run writers that
draw with matplotlib (the plots, the part's picture) while this process writes the recording, the
glTF and the tables (:func:`meshtumble.writers.publish_run`), half a video's frames, a B-rep's area
while its volume is integrated.

:func:`started` forks a child that runs the work and sends back through a pipe its result or
its exception (pickled); :meth:`Pending.result` waits for it and returns the one or raises the
other (an exception that does not pickle comes back as a ``RuntimeError`` with its text).
:meth:`Pending.stop` kills the child and reaps it. The child's stop signals (Ctrl-C, SIGTERM,
SIGHUP) take their default action, and on Linux it dies with its parent, so nothing outlives a
run that is stopped or fails. :func:`beside` runs work in a child while a ``with`` block runs here.
"""

from __future__ import annotations

import os
import pickle
import signal
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

from .signals import STOP_SIGNALS, parent_death_signal

__all__ = ["Pending", "beside", "started"]


class Pending:
    """A child process doing work: :meth:`result` waits for it, :meth:`stop` kills it."""

    def __init__(self, pid: int, read: int):
        self.pid, self.read = pid, read

    def result(self) -> Any:
        """The work's result, or its exception raised here."""
        with os.fdopen(self.read, "rb") as stream:
            report = stream.read()  # until the child ends (it closes its end by exiting)
        _, status = os.waitpid(self.pid, 0)
        if not report:
            raise RuntimeError(f"the helper process ended with status {status:#x} and no result")
        failed, value = pickle.loads(report)
        if failed:
            raise value
        return value

    def stop(self) -> None:
        """Kill the child and reap it."""
        try:
            os.kill(self.pid, signal.SIGKILL)
        except ProcessLookupError:  # pragma: no cover - it had ended already
            pass
        os.waitpid(self.pid, 0)
        os.close(self.read)


def started(work: Callable[[], Any]) -> Pending:
    """``work`` started in a forked child process (see the module docstring)."""
    die_with_parent = parent_death_signal(signal.SIGKILL)
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: do the work, send how it ended, and leave without unwinding the parent's frames
        os.close(read)
        code = 0
        try:
            for signum in STOP_SIGNALS:
                signal.signal(signum, signal.SIG_DFL)
            if die_with_parent is not None:
                die_with_parent()
            _report(write, False, work())
        except BaseException as exc:  # reported to the parent, which raises it
            code = 1
            _report(write, True, exc)
        finally:
            os._exit(code)
    os.close(write)
    return Pending(pid, read)


@contextmanager
def beside(work: Callable[[], None], enabled: bool = True) -> Iterator[None]:
    """Run ``work`` in a forked child while the ``with`` block runs here; on leaving the block,
    wait for it and raise its exception, if any. Without ``enabled`` (or ``os.fork``), ``work``
    runs here after the block."""
    if not enabled or not hasattr(os, "fork"):
        yield
        work()
        return
    pending = started(work)
    try:
        yield
    except BaseException:
        pending.stop()
        raise
    pending.result()


def _report(fd: int, failed: bool, value: Any) -> None:
    """Write ``(failed, value)`` to ``fd``; an exception that does not pickle as its text."""
    try:
        data = pickle.dumps((failed, value))
        pickle.loads(data)
    except Exception:
        data = pickle.dumps((True, RuntimeError(f"{type(value).__name__}: {value}")))
    with os.fdopen(fd, "wb") as stream:
        stream.write(data)
