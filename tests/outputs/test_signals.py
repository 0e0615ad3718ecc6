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


@pytest.mark.parametrize("signum", outputs.STOP_SIGNALS)
def test_each_stop_signal_raises_interrupted_naming_it(signum):
    with pytest.raises(outputs.Interrupted) as caught:
        with outputs.handle_signals():
            os.kill(os.getpid(), signum)
            time.sleep(1.0)  # the handler raises here
    assert caught.value.signum == signum and caught.value.name == signal.Signals(signum).name
    assert set(outputs.STOP_SIGNALS) == {signal.SIGINT, signal.SIGTERM, signal.SIGHUP}


def test_nested_blocks_defer_the_signal_to_the_end_of_the_outermost():
    steps = []
    with outputs.handle_signals():
        with pytest.raises(outputs.Interrupted) as caught:
            with outputs.uninterrupted():
                with outputs.uninterrupted():
                    os.kill(os.getpid(), signal.SIGHUP)
                    time.sleep(0.05)
                steps.append("inner ended")  # still deferred: the outer block is not over
                time.sleep(0.05)
                steps.append("outer ending")
    assert steps == ["inner ended", "outer ending"] and caught.value.signum == signal.SIGHUP


def test_leaving_handle_signals_removes_this_processs_unpublished_temporaries(tmp_path):
    with outputs.handle_signals():
        run = outputs.RunFolder(tmp_path, "t-handle_min_20261216_170005").__enter__()  # never published
        (run.tmp / "omega.csv").write_text("t_s\n")
        assert run.tmp.exists()
    assert list(tmp_path.iterdir()) == []
