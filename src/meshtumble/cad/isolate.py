"""OpenCASCADE's work on a file done in a child process, where a signal can stop it and a crash
cannot take meshtumble with it.

A STEP file's translation, its solids' integration and their tessellation run in C++ for as long
as the file asks (a shell listing one face 200 000 times: over a minute), and Python runs no
signal handler until they return (a SIGTERM took 77 s to act). :func:`run_isolated` forks: the
child does the work and sends its result back through a pipe (pickled); the parent waits on the
pipe, where SIGINT, SIGTERM and SIGHUP act at once (:mod:`meshtumble.outputs.signals` raises
there), and then kills the child. A child that dies (OpenCASCADE crashed: a STEP file with a
dangling reference made it segfault) is a one-line refusal naming the cause the child said it
risked (:func:`risk`) before the crash.

Without ``os.fork`` (not POSIX) the work runs in this process.
"""

from __future__ import annotations

import faulthandler
import os
import pickle
import signal
from collections.abc import Callable
from typing import Any, TypeVar

from ..errors import MeshtumbleError
from ..outputs.signals import STOP_SIGNALS, Interrupted

T = TypeVar("T")

#: the pipe's write end in the child; None in the parent (and without fork)
_channel: dict[str, Any] = {"fd": None}


class Crashed(MeshtumbleError):
    """The child process died (OpenCASCADE crashed in it): the one-line refusal, which a caller
    may catch to try another way."""


def risk(cause: str) -> None:
    """Tell the parent why the work may crash next (the refusal it gives if the child dies;
    ``""``: no cause known beyond the crash itself); nothing when not in a child."""
    _send(("risk", cause))


def _send(message: tuple) -> None:
    fd = _channel["fd"]
    if fd is None:
        return
    data = pickle.dumps(message, protocol=pickle.HIGHEST_PROTOCOL)
    view = memoryview(len(data).to_bytes(8, "little") + data)
    while view:
        view = view[os.write(fd, view) :]


def _child(work: Callable[[], Any], fd: int, mask) -> None:
    """Run ``work`` in the forked child and send its outcome; never returns. ``mask``: the signal
    mask to restore once the stop signals' default actions are back."""
    code = 0
    try:
        faulthandler.disable()  # a crash is the parent's to report, in one line
        for signum in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
            signal.signal(signum, signal.SIG_DFL)  # the parent's handlers raise; here: die
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)
        _channel["fd"] = fd
        try:
            _send(("result", work()))
        except MeshtumbleError as exc:
            _send(("refused", str(exc)))
        except MemoryError:
            _send(("refused", "not enough memory to read it"))
        except BaseException as exc:  # any failure is the parent's to report
            _send(("failed", f"{type(exc).__name__}: {exc}"))
            code = 1
    finally:
        os._exit(code)


def _read_messages(fd: int) -> list[tuple]:
    """The messages of the child until it closes the pipe."""
    with os.fdopen(fd, "rb") as stream:
        messages: list[tuple] = []
        while True:
            head = stream.read(8)
            if len(head) < 8:
                return messages
            body = stream.read(int.from_bytes(head, "little"))
            messages.append(pickle.loads(body))


def run_isolated(work: Callable[[], T], where: str) -> T:
    """``work()`` run in a forked child process, its result (picklable) returned.

    Raises
    ------
    MeshtumbleError
        What ``work`` refused.
    Crashed
        ``"<where>: <risk>; OpenCASCADE crashed (<signal>)"`` when the child died, naming the last
        :func:`risk` it reported. (A child may fork children of its own: each reports to its parent.)
    meshtumble.outputs.signals.Interrupted
        A stop signal while waiting (the child is killed first).
    """
    if not hasattr(os, "fork"):
        return work()
    read_end, write_end = os.pipe()
    # the stop signals are held from the fork until the parent is inside ``try``: one that came in
    # between left the child working on, orphaned (found on a loaded machine by test_isolate)
    mask = signal.pthread_sigmask(signal.SIG_BLOCK, STOP_SIGNALS)
    pid = os.fork()
    if pid == 0:  # pragma: no cover - the child (its coverage is not collected)
        os.close(read_end)
        _child(work, write_end, mask)
    status = None
    try:
        os.close(write_end)
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)
        messages = _read_messages(read_end)
        _, status = os.waitpid(pid, 0)
    finally:
        if status is None:  # interrupted: the child is stopped at once, wherever it is
            os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
    return _outcome(messages, status, where)


def _outcome(messages: list[tuple], status: int, where: str) -> Any:
    """The child's result, or the refusal its messages and exit status say."""
    risks = [text for kind, text in messages if kind == "risk"]
    for kind, value in messages:
        if kind == "result":
            return value
        if kind == "refused":
            raise MeshtumbleError(value)
        if kind == "failed":
            raise MeshtumbleError(f"{where}: OpenCASCADE failed on it ({value})")
    if os.WIFSIGNALED(status) and os.WTERMSIG(status) in STOP_SIGNALS:  # the terminal's Ctrl-C reached both
        raise Interrupted(os.WTERMSIG(status))
    if os.WIFSIGNALED(status):
        died = f"OpenCASCADE crashed ({signal.Signals(os.WTERMSIG(status)).name})"
    else:
        died = f"OpenCASCADE's process ended with code {os.WEXITSTATUS(status)}"
    cause = f"{risks[-1]}; " if risks and risks[-1] else ""
    raise Crashed(f"{where}: {cause}{died}")
