"""The screenshot readers of tests/browser/pixels.py on drawn images and stored screenshots: they
find what they look for and refuse what merely resembles it (no browser needed)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from browser.pixels import line_pixels, longest_column_run, part_pixels, plot_panels

from meshtumble.outputs.drawing import PART_COLOR
from meshtumble.recording.log import _AXIS_COLORS

WHITE = np.full((100, 400, 3), 255, dtype=np.uint8)


def blend(color, alpha, background=(255, 255, 255)) -> np.ndarray:
    return np.round(alpha * np.asarray(color, float) + (1 - alpha) * np.asarray(background, float)).astype(np.uint8)


def test_a_plotted_line_is_found_across_its_width_at_any_coverage_above_the_threshold():
    image = WHITE.copy()
    red = _AXIS_COLORS[0]
    for x in range(50, 350):  # a curve, anti-aliased over two rows
        y = int(50 + 30 * np.sin(x / 40))
        image[y, x] = blend(red, 0.7)
        image[y + 1, x] = blend(red, 0.4)
    assert longest_column_run(line_pixels(image, red)) == (50, 300)
    assert longest_column_run(line_pixels(image, _AXIS_COLORS[1])) == (0, 0)  # another series' color


def test_a_lit_arrow_of_the_lines_color_or_a_faint_edge_is_not_a_line():
    image = WHITE.copy()
    red = np.asarray(_AXIS_COLORS[0], float)
    image[10, 0:300] = np.round(0.6 * red).astype(np.uint8)  # shaded darker: no blend with white
    image[20, 0:300] = blend(red, 0.2)  # a faint anti-aliased edge
    image[30, 0:300] = blend(red, 0.7, background=(0, 0, 0))  # over black, not the plot's white
    assert not line_pixels(image, red).any()


def test_the_parts_color_is_found_at_any_lighting_and_grey_is_not():
    image = WHITE.copy()
    for k, row in zip(np.linspace(0.3, 1.3, 10), range(10, 20), strict=True):
        image[row, 100:200] = np.clip(np.round(k * 255 * np.asarray(PART_COLOR)), 0, 255).astype(np.uint8)
    image[40, :] = (140, 140, 140)  # the viewer's grey panels and text
    image[41, :] = (150, 160, 200)  # a blue close to, but not, the part's
    image[42, :] = (10, 11, 12)  # near black
    found = part_pixels(image, PART_COLOR)
    assert found[10:20, 100:200].all()
    assert found.sum() == 10 * 100


def test_longest_column_run_of_nothing_and_of_everything():
    assert longest_column_run(np.zeros((3, 5), bool)) == (0, 0)
    assert longest_column_run(np.ones((3, 5), bool)) == (0, 5)
    mask = np.zeros((2, 10), bool)
    mask[0, 1:3] = mask[1, 5:9] = True
    assert longest_column_run(mask) == (5, 4)


DATA = Path(__file__).parents[1] / "data" / "browser"


def _screenshot(name: str) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(DATA / name).convert("RGB"))


def test_the_plots_are_read_from_screenshots_before_and_after_issue_22():
    """Three screenshots of the recording's column of plots in Rerun 0.41's web viewer (cropped from
    this suite's own browser tests, tests/data/browser): before issue 22 the relative errors had no
    value labels, and the last time label and the time cursor were cut at the right edge; after,
    every plot is labelled and nothing touches the edge, in the tall layout and in a shorter one
    where egui draws the crowded ω labels faded (grey 218-232: a run of this suite once missed them).
    The reader tells them apart."""
    before = plot_panels(_screenshot("plots-before.png"), search_from=0)
    assert len(before) == 4
    assert before[3].tick_labels < 2
    assert all(p.text_at_right_edge > 100 for p in before)
    for name in ("plots-after.png", "plots-faded.png"):
        after = plot_panels(_screenshot(name), search_from=0)
        assert [p.tick_labels for p in after] == [8, 4, 2, 4], name  # ω 4 … −3; 0.0003 … 0; 0.0001, 0; −14 … −17
        assert all(p.text_at_right_edge == 0 for p in after), name


def test_a_drawn_panel_has_its_labels_counted_and_a_cut_label_found():
    """A drawn column: border, two panels with frames and grey label rows, one label touching the edge."""
    image = np.full((400, 300, 3), 255, dtype=np.uint8)
    image[:, 100] = 223  # the border column
    for y in (10, 200, 390):
        image[y, 101:] = 223  # panel borders
    image[35:197, 140] = 230  # first panel's frame
    image[225:387, 130] = 230  # second panel's frame
    for y in (60, 90, 120, 150):  # four labels in the first panel
        image[y : y + 8, 110:130] = 120
    image[260:268, 110:125] = 120  # one in the second
    image[300:308, 290:300] = 120  # a label cut at the right edge
    first, second = plot_panels(image, search_from=50)
    assert (first.tick_labels, second.tick_labels) == (4, 1)
    assert (first.frame_left, second.frame_left) == (140, 130)
    assert first.text_at_right_edge == 0 and second.text_at_right_edge == 8 * 3
