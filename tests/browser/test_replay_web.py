"""The recording in a real browser: ``meshtumble replay RUN --web`` and ``--export-html DIR`` in headless Chromium.

Each page is loaded in Debian's Chromium (software WebGL, WebGPU off, no host but loopback
resolvable), screenshots are taken until two in a row are the same (the viewer has loaded the
recording, played its 2 s and stopped), and the last one is judged from its pixels
(:mod:`pixels`): the part's color lit in the 3D view on the left, each of ω's three series and
the energy and |L| drawn across a plot of the column on the right (the recording's layout,
:func:`meshtumble.recording.layout.blueprint`: 3D view and plots side by side, 3 : 2), and each
plot labelled with nothing cut at the right edge.

The screenshots are kept in pytest's temporary folder (their path is printed).
"""

from __future__ import annotations

import sys
import time
from pathlib import Path
from urllib.parse import urlsplit

import numpy as np
import pytest
from browser.pixels import line_pixels, longest_column_run, part_pixels, plot_panels
from browser.servers import errors, first_line, started, wait_for_http

from meshtumble.outputs.drawing import PART_COLOR
from meshtumble.recording.log import _AXIS_COLORS, _E_COLOR, _L_COLOR
from meshtumble.replay import free_port
from meshtumble.webexport import VIEWER_FILES

#: longest wait for the viewer to load (43 MB of WebAssembly compiled on a shared CPU) and settle, s
SETTLE_TIMEOUT = 900.0
#: seconds between screenshots while waiting
POLL = 2.0

SERIES = {"ω_x": _AXIS_COLORS[0], "ω_y": _AXIS_COLORS[1], "ω_z": _AXIS_COLORS[2], "energy": _E_COLOR, "|L|": _L_COLOR}


def settled_screenshot(browser, url: str, save: Path) -> np.ndarray:
    """Open ``url`` and return the first screenshot equal to the one before it (saved as ``save``)."""
    browser.navigate(url)
    start, previous, shot = time.monotonic(), None, None
    while time.monotonic() - start < SETTLE_TIMEOUT:
        time.sleep(POLL)
        shot = browser.screenshot()
        # still (played to its end), and the part drawn (the page loading the viewer is still too)
        if previous is not None and np.array_equal(shot, previous) and part_pixels(shot, PART_COLOR).sum() >= 500:
            break
        previous = shot
    else:
        if shot is not None:
            _save(shot, save)
        pytest.fail(f"{url}: the page did not settle in {SETTLE_TIMEOUT:.0f} s (last screenshot {save})")
    _save(shot, save)
    print(f"{url}: settled after {time.monotonic() - start:.0f} s, screenshot {save}")
    return shot


def _save(shot: np.ndarray, path: Path) -> None:
    from PIL import Image

    Image.fromarray(shot).save(path)


def assert_mesh_and_series_drawn(shot: np.ndarray, where: Path) -> None:
    """The recording's layout drawn: the part in the 3D view on the left, every series across a plot
    on the right."""
    width = shot.shape[1]
    runs = {name: longest_column_run(line_pixels(shot, color)) for name, color in SERIES.items()}
    print("longest stretch of columns of each series (start, width):", runs)
    for name, (_, length) in runs.items():
        assert length >= 0.2 * width, f"{name}: no line of its color across a plot ({length} px wide; {where})"
    plots_left = min(start for start, _ in runs.values())
    # the plots' column starts past the middle (3 : 2), less its axis labels; Rerun's own layout
    # (used when the recording's is not applied) puts plots left of a 3D view in a grid
    assert plots_left > 0.5 * width, f"plots start at x = {plots_left}: not the recording's layout ({where})"

    part = part_pixels(shot, PART_COLOR)
    inside = part[:, : plots_left - 60].sum()
    print(f"part-colored pixels: {part.sum()}, {inside} of them left of the plots")
    assert inside >= 2000, f"the part is not drawn in the 3D view ({inside} pixels of its color; {where})"
    assert inside >= 0.95 * part.sum(), f"part-colored pixels outside the 3D view ({where})"


def assert_plots_readable(shot: np.ndarray, where: Path) -> None:
    """Issue 22: each of the four plots labelled (ω with its magnitudes, at least 3 value labels;
    every other at least 2: the issue's defect was a single "0") and no label or mark cut at the
    column's right edge. How many labels egui draws follows the plot's height, which follows the
    viewer's layout (it differs between runs), so the counts are floors, not the 8 seen."""
    panels = plot_panels(shot)
    print("plots (top, bottom, frame, tick labels, text px at the right edge):", panels)
    assert len(panels) == 4, f"{len(panels)} plots found in the column of plots, not 4 ({where})"
    assert panels[0].tick_labels >= 3, f"the ω plot has {panels[0].tick_labels} value labels ({where})"
    for panel in panels[1:]:
        rows = f"{panel.top}-{panel.bottom}"
        assert panel.tick_labels >= 2, f"the plot at rows {rows} has {panel.tick_labels} value labels ({where})"
    cut = [p for p in panels if p.text_at_right_edge]
    assert not cut, f"text cut at the right edge of the plots at rows {[(p.top, p.bottom) for p in cut]} ({where})"


def external_requests(browser) -> dict[str, str | None]:
    """URL -> why it failed (None: it did not), of the page's requests to any host but 127.0.0.1."""
    return {
        url: failure
        for url, failure in browser.requests().values()
        if urlsplit(url).scheme in ("http", "https", "ws", "wss") and urlsplit(url).hostname != "127.0.0.1"
    }


def test_replay_web_draws_the_part_and_the_plots(browser, run_folder, tmp_path):
    port = free_port()
    command = [sys.executable, "-m", "meshtumble", "replay", str(run_folder), "--web", "--port", str(port)]
    with started(command) as replay:
        line = first_line(replay)
        assert line.startswith(f"meshtumble: web viewer at http://127.0.0.1:{port}/?url="), line
        url = line.split(" at ", 1)[1].split()[0]
        wait_for_http(f"http://127.0.0.1:{port}/", replay)
        shot = settled_screenshot(browser, url, tmp_path / "replay-web.png")
        assert replay.poll() is None, "the viewer stopped while the page was open"
    assert_mesh_and_series_drawn(shot, tmp_path / "replay-web.png")
    assert_plots_readable(shot, tmp_path / "replay-web.png")
    # Rerun's own page and viewer ask for Google's web fonts, GitHub's latest release and its
    # analytics: nothing of it is needed (no host but loopback resolves here)
    print("requests to other hosts (and why they failed):", external_requests(browser))


def test_export_html_is_hosted_by_a_static_server(browser, run_folder, tmp_path):
    folder = tmp_path / "shared" / "tumble-web"
    folder.parent.mkdir()
    command = [sys.executable, "-m", "meshtumble", "replay", str(run_folder), "--export-html", str(folder)]
    with started(command) as export:
        assert export.wait(timeout=300) == 0, errors(export)
        assert export.stdout.read().decode().startswith(f"meshtumble: web viewer and tumble.rrd in {folder}")
    assert sorted(p.name for p in folder.iterdir()) == sorted([*VIEWER_FILES, "tumble.rrd"])
    assert (folder / "tumble.rrd").read_bytes() == (run_folder / "tumble.rrd").read_bytes()
    assert [p.name for p in folder.parent.iterdir()] == ["tumble-web"]  # no temporary left beside it

    port = free_port()
    server_command = [sys.executable, "-m", "http.server", str(port), "--bind", "127.0.0.1", "--directory", str(folder)]
    before = len(browser.events)
    with started(server_command) as server:
        wait_for_http(f"http://127.0.0.1:{port}/", server)
        shot = settled_screenshot(browser, f"http://127.0.0.1:{port}/", tmp_path / "export-html.png")
        assert browser.evaluate("window.location.search").startswith("?url=http%3A%2F%2F127.0.0.1"), (
            "index.html did not point the viewer at the recording beside it"
        )
    assert_mesh_and_series_drawn(shot, tmp_path / "export-html.png")
    assert_plots_readable(shot, tmp_path / "export-html.png")
    browser.events[:before] = []
    external = external_requests(browser)
    refused = [line for line in browser.browser_log() if "Content Security Policy" in line]
    print("requests to other hosts:", external, "refused by the page's policy:", refused, sep="\n")
    # the page's policy stops the viewer's calls home before they reach the network (or DNS)
    assert external == {}, f"requests to other hosts got past the page's policy: {external}"
    assert any("api.github.com" in line for line in refused), "the viewer's update check was not refused"
    assert not any("fonts.googleapis.com" in line for line in refused), "the page still links web fonts"
