"""OpenCASCADE's work in a child process (:mod:`meshtumble.cad.isolate`): its result comes back,
its refusal too, its crash is a one-line refusal naming the cause it risked, and a stop signal
ends the parent while the child works (the child is killed, not waited for).

No timing: the signal test waits for the child to say it is working (a byte on a pipe), then
signals, then waits for the exit; it asserts the exit code and that the child is gone."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from meshtumble.cad.isolate import risk, run_isolated
from meshtumble.errors import MeshtumbleError

pytestmark = pytest.mark.skipif(not hasattr(os, "fork"), reason="the child process needs os.fork")


def test_the_result_comes_back_from_the_child():
    value = run_isolated(lambda: {"pid": os.getpid(), "a": np.arange(5.0)}, "here")
    assert value["pid"] != os.getpid()
    assert np.array_equal(value["a"], np.arange(5.0))


def test_a_refusal_in_the_child_is_the_same_refusal():
    def work():
        raise MeshtumbleError("part.step: holds no solid")

    with pytest.raises(MeshtumbleError, match=r"^part\.step: holds no solid$"):
        run_isolated(work, "part.step")


def test_a_crash_names_the_cause_the_child_risked():
    def work():
        risk("a broken STEP file: Unresolved Reference")
        os.kill(os.getpid(), signal.SIGSEGV)

    with pytest.raises(MeshtumbleError) as caught:
        run_isolated(work, "part.step")
    assert str(caught.value) == "part.step: a broken STEP file: Unresolved Reference; OpenCASCADE crashed (SIGSEGV)"


SCRIPT = textwrap.dedent(
    """
    import os, sys, time
    from meshtumble.cad.isolate import run_isolated
    from meshtumble.outputs.signals import Interrupted, handle_signals

    ready = int(sys.argv[1])

    def work():
        os.write(ready, str(os.getpid()).encode() + b"\\n")
        while True:  # the parent must not wait for this
            time.sleep(1)

    try:
        with handle_signals():
            run_isolated(work, "slow.step")
    except Interrupted as stop:
        sys.exit(128 + stop.signum)
    """
)


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT])
def test_a_stop_signal_ends_the_parent_and_kills_the_child(tmp_path, signum):
    script = tmp_path / "slow.py"
    script.write_text(SCRIPT)
    read_end, write_end = os.pipe()
    process = subprocess.Popen([sys.executable, str(script), str(write_end)], pass_fds=(write_end,))
    os.close(write_end)
    with os.fdopen(read_end) as ready:
        child = int(ready.readline())  # the child is working
    process.send_signal(signum)
    assert process.wait(timeout=60) == 128 + signum
    with pytest.raises(ProcessLookupError):  # killed and reaped by the parent
        os.kill(child, 0)
