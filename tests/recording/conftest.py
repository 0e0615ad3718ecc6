"""Rerun in strict mode for every recording test (a logging mistake raises instead of warning)."""

import pytest
import rerun as rr


@pytest.fixture(autouse=True)
def strict_rerun():
    rr.set_strict_mode(True)
    yield
    rr.set_strict_mode(False)
