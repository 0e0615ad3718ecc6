"""Stop signals: SIGINT, SIGTERM and SIGHUP unwind like Ctrl-C, so every ``with`` block cleans up.

:func:`handle_signals` turns them into :class:`Interrupted`; :func:`uninterrupted` defers them
over a step that must not be cut in two (publishing a folder, removing a temporary).
"""

from __future__ import annotations

import signal
import sys
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from .temporaries import remove_own_temporaries

#: the signals that stop a run cleanly (exit code 128 + signal number)
STOP_SIGNALS = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, name))


class Interrupted(KeyboardInterrupt):
    """Raised in the main thread by SIGINT, SIGTERM or SIGHUP under :func:`handle_signals`.

    A ``KeyboardInterrupt``, so code that cleans up on Ctrl-C cleans up on ``kill`` too;
    ``signum`` says which signal (the exit code is ``128 + signum``).
    """

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum

    @property
    def name(self) -> str:
        return signal.Signals(self.signum).name


_signals: dict[str, Any] = {"depth": 0, "pending": None, "stopping": False}


def _on_stop_signal(signum, frame) -> None:
    if _signals["stopping"]:  # already unwinding: let the clean-up finish
        return
    if _signals["depth"]:  # inside uninterrupted(): raise when it ends
        _signals["pending"] = signum
        return
    _signals["stopping"] = True
    raise Interrupted(signum)


@contextmanager
def handle_signals() -> Iterator[None]:
    """While the block runs, SIGINT, SIGTERM and SIGHUP raise :class:`Interrupted` (main thread only).

    The first signal raises; later ones are ignored while the program unwinds. The previous
    handlers are restored afterwards, and any temporary folder or file of this process still
    registered is removed (:func:`remove_own_temporaries`).
    """
    installed = {}
    if threading.current_thread() is threading.main_thread():
        for signum in STOP_SIGNALS:
            try:
                installed[signum] = signal.signal(signum, _on_stop_signal)
            except (OSError, ValueError):  # pragma: no cover - a signal this platform refuses
                pass
    saved = dict(_signals)
    _signals.update(depth=0, pending=None, stopping=False)
    try:
        yield
    finally:
        _signals["stopping"] = True  # a signal now must not cut the clean-up short
        try:
            remove_own_temporaries()
        finally:
            for signum, previous in installed.items():
                signal.signal(signum, previous)
            _signals.update(saved)


@contextmanager
def uninterrupted() -> Iterator[None]:
    """Defer a stop signal until the block ends (then it raises :class:`Interrupted`)."""
    _signals["depth"] += 1
    try:
        yield
    finally:
        _signals["depth"] -= 1
        pending = _signals["pending"]
        if not _signals["depth"] and pending is not None and not _signals["stopping"]:
            _signals["pending"] = None
            _signals["stopping"] = True
            raise Interrupted(pending)


def parent_death_signal(signum: int):
    """A function that, called in a forked child, asks Linux to send it ``signum`` when its parent
    dies (``PR_SET_PDEATHSIG``); None elsewhere. libc is loaded here, in the parent: the function
    run in the child only calls it (a ``preexec_fn``, or the first thing a forked child does)."""
    if not sys.platform.startswith("linux"):
        return None
    import ctypes

    try:
        prctl = ctypes.CDLL(None, use_errno=True).prctl
    except (OSError, AttributeError):
        return None
    PR_SET_PDEATHSIG = 1
    return lambda: prctl(PR_SET_PDEATHSIG, signum)
