"""Shared by the browser tests: headless Chromium (Debian's ``chromium``), a short run, servers on loopback.

Without Chromium every test that needs it (the ``browser`` fixture) is skipped with the reason
printed (``pytest -ra``). With ``MESHTUMBLE_REQUIRE_BROWSER=1`` (CI, which installs Debian's
chromium) a missing Chromium fails them instead, so they can never be skipped silently there. ``MESHTUMBLE_CHROMIUM``
names another executable.

Every process a test starts here (Chromium and its helpers, ``meshtumble replay --web`` and its
viewer, ``python -m http.server``) runs in a process group of its own and is stopped, the whole
group, when the test ends; a group still alive after that fails the test.
"""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest
from browser.chromium import Chromium, find_chromium, group_alive

#: why the tests are skipped where Chromium is missing
CHROMIUM_MISSING = "headless Chromium not found (apt-get install chromium, or set MESHTUMBLE_CHROMIUM)"


@pytest.fixture(scope="module")
def browser() -> Iterator[Chromium]:
    """One headless Chromium (a fresh profile) for the module; every process of it stopped after."""
    executable = find_chromium()
    if executable is None:
        if os.environ.get("MESHTUMBLE_REQUIRE_BROWSER") == "1":  # CI installs it: never skipped there
            pytest.fail(f"MESHTUMBLE_REQUIRE_BROWSER=1 but {CHROMIUM_MISSING}")
        pytest.skip(CHROMIUM_MISSING)
    # a guard against a hang, not a speed test: software WebGL on a loaded machine takes minutes per frame
    chromium = Chromium(executable, width=1600, height=1000, timeout=600.0)
    try:
        yield chromium
    finally:
        chromium.close()
    assert not group_alive(chromium.process.pid), "a Chromium process outlived close()"


@pytest.fixture(scope="module")
def run_folder(tmp_path_factory) -> Path:
    """A 2 s run of the titanium T-handle about its intermediate axis, made by ``meshtumble simulate``."""
    out = tmp_path_factory.mktemp("runs")
    command = [
        sys.executable, "-m", "meshtumble", "simulate", "t-handle", "--material", "titanium",
        "--duration", "2", "--out", str(out),
    ]  # fmt: skip
    done = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    (folder,) = out.iterdir()
    assert (folder / "tumble.rrd").is_file()
    return folder
