"""Work done in a second process beside the rest: the run writers that draw with matplotlib (the
plots, the part's picture) run in a forked child while this process writes the recording, the
glTF and the tables, so that both cores work (:func:`meshtumble.writers.publish_run`).

The child shares nothing but the memory it was forked with: it writes its own files into the
run's temporary folder and reports how it ended through a pipe. A failure there is raised here as
the same exception (its message, not its traceback); a failure or a stop signal here kills the
child before the temporary folder is cleaned up. A stop signal (Ctrl-C, SIGTERM, SIGHUP) kills
the child outright (its handlers are the default ones), and this process unwinds as usual.
"""

from __future__ import annotations

import os
import pickle
import signal
from collections.abc import Callable, Iterator
from contextlib import contextmanager

from .signals import STOP_SIGNALS

__all__ = ["beside"]


@contextmanager
def beside(work: Callable[[], None], enabled: bool = True) -> Iterator[None]:
    """Run ``work`` in a forked child process while the ``with`` block runs here; on leaving the
    block, wait for it and raise its exception, if any. Without ``enabled`` (or ``os.fork``),
    ``work`` runs here after the block."""
    if not enabled or not hasattr(os, "fork"):
        yield
        work()
        return
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: do the work, say how it ended, and leave without unwinding the parent's frames
        os.close(read)
        for signum in STOP_SIGNALS:
            signal.signal(signum, signal.SIG_DFL)
        code = 0
        try:
            work()
        except BaseException as exc:  # reported to the parent, which raises it
            code = 1
            _report(write, exc)
        finally:
            os._exit(code)
    os.close(write)
    try:
        yield
    except BaseException:
        _stop(pid)
        os.close(read)
        raise
    with os.fdopen(read, "rb") as stream:
        report = stream.read()  # until the child ends (it closes its end by exiting)
    _, status = os.waitpid(pid, 0)
    if report:
        raise pickle.loads(report)
    if status != 0:
        raise RuntimeError(f"the plotting process ended with status {status:#x}")


def _report(fd: int, exc: BaseException) -> None:
    """Write ``exc`` (or, if it does not pickle, a ``RuntimeError`` with its text) to ``fd``."""
    try:
        data = pickle.dumps(exc)
        pickle.loads(data)
    except Exception:
        data = pickle.dumps(RuntimeError(f"{type(exc).__name__}: {exc}"))
    with os.fdopen(fd, "wb") as stream:
        stream.write(data)


def _stop(pid: int) -> None:
    """Kill the child ``pid`` and reap it."""
    try:
        os.kill(pid, signal.SIGKILL)
    except ProcessLookupError:  # pragma: no cover - it had ended already
        pass
    os.waitpid(pid, 0)
