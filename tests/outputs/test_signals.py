"""meshtumble.outputs.signals: stop signals raise Interrupted, deferred over a step that must not be cut."""

from __future__ import annotations

import os
import signal
import time

import pytest

import meshtumble.outputs as outputs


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
