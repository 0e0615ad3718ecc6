"""What a screenshot of the Rerun viewer shows, read from its pixels (RGB uint8 arrays (H, W, 3)).

- :func:`part_pixels`: pixels of the part's own color as the 3D view lights it: a shaded color
  is the albedo scaled, so its direction in RGB space is the albedo's (a grey UI element is
  ~1.9° away from the part's bluish grey, the mesh's lit faces within 0.3°).
- :func:`line_pixels`: pixels of a plotted series' color, anti-aliased over the plot's
  background: p = a·c + (1 − a)·bg, the same coverage a in every channel (a lit 3D arrow of
  the same color is darker than c, so it is no blend of c and the background).
- :func:`longest_column_run`: the widest stretch of consecutive columns holding such a pixel: a
  time series spans its plot's width, a label or a legend dot does not.
- :func:`plot_panels`: the plots of the viewer's column of plots, each with its tick labels (rows
  of grey text left of the plot's frame) counted and the text that touches the column's right
  edge (a label cut there) measured.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: the viewer's plot background in its light theme (the tests force ``prefers-color-scheme: light``)
PLOT_BACKGROUND = (255, 255, 255)


def part_pixels(image: np.ndarray, albedo, *, within_deg: float = 0.6) -> np.ndarray:
    """Mask (H, W) bool of pixels whose color is ``albedo`` (RGB, any scale) lit: its direction in
    RGB space within ``within_deg`` of the albedo's, more than twice that from grey, not black or white."""
    pixels = image.astype(float)
    norm = np.linalg.norm(pixels, axis=2)
    direction = np.asarray(albedo, dtype=float)
    direction = direction / np.linalg.norm(direction)
    with np.errstate(invalid="ignore", divide="ignore"):
        to_albedo = np.degrees(np.arccos(np.clip(pixels @ direction / norm, -1.0, 1.0)))
        to_grey = np.degrees(np.arccos(np.clip(pixels.sum(axis=2) / (np.sqrt(3.0) * norm), -1.0, 1.0)))
    return (to_albedo < within_deg) & (to_grey > 2 * within_deg) & (norm > 60) & (norm < 430)


def line_pixels(image: np.ndarray, color, *, background=PLOT_BACKGROUND, coverage: float = 0.35) -> np.ndarray:
    """Mask (H, W) bool of pixels that are ``color`` (RGB uint8) over ``background`` at a coverage of at
    least ``coverage``, the same in every channel that differs from the background by more than 60."""
    pixels = image.astype(float)
    c = np.asarray(color, dtype=float)
    bg = np.asarray(background, dtype=float)
    channels = np.abs(bg - c) > 60
    alphas = (bg[channels] - pixels[..., channels]) / (bg - c)[channels]  # (H, W, k)
    alpha = alphas.mean(axis=2)
    predicted = alpha[..., None] * c + (1 - alpha[..., None]) * bg
    return (
        (alpha >= coverage)
        & (alpha <= 1.1)
        & (np.ptp(alphas, axis=2) <= 0.12)
        & np.all(np.abs(predicted - pixels) <= 12, axis=2)
    )


def longest_column_run(mask: np.ndarray) -> tuple[int, int]:
    """(start, length) of the longest stretch of consecutive columns of ``mask`` with a True pixel."""
    columns = np.concatenate([[False], mask.any(axis=0), [False]])
    edges = np.flatnonzero(np.diff(columns.astype(np.int8)))
    if len(edges) == 0:
        return 0, 0
    starts, stops = edges[::2], edges[1::2]
    best = int(np.argmax(stops - starts))
    return int(starts[best]), int(stops[best] - starts[best])


#: the viewer's panel borders and plot frames are one neutral grey in this range (light theme)
BORDER_GREY = (200, 245)
#: rows of a panel taken by its title bar, above the plot
TITLE_ROWS = 25
#: a value label's pixels are darker than this (the faded ones too), on the white plot background
FAINT = 245


@dataclass(frozen=True)
class PlotPanel:
    """One plot of the column of plots: its rows, the column of its frame's left edge, the number
    of its tick labels and the text pixels it has in the column's last three columns."""

    top: int
    bottom: int
    frame_left: int
    tick_labels: int
    text_at_right_edge: int


def text_pixels(image: np.ndarray) -> np.ndarray:
    """Mask (H, W) of the viewer's grey text (labels, titles) and near-black marks: neutral and darker than 190."""
    pixels = image.astype(int)
    return (pixels.max(axis=2) < 190) & (np.ptp(pixels, axis=2) < 40)


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(start, stop) of each run of True in a 1-D mask."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], mask.astype(np.int8), [0]])))
    return list(zip(edges[::2].tolist(), edges[1::2].tolist()))


def plot_panels(image: np.ndarray, search_from: int | None = None) -> list[PlotPanel]:
    """The plots of the column of plots right of the first full-height border column at or past
    ``search_from`` (default: the image's middle), top to bottom.

    Panels are the stretches between rows that are border grey across the whole column; a plot's
    frame is the first column past the border that is light grey over half the plot's rows (its
    left edge or first grid line); its tick labels are the runs of at least 5 rows of text, faded
    or not, between the border and the frame, below the title bar.
    """
    pixels = image.astype(int)
    height, width, _ = pixels.shape
    neutral = np.ptp(pixels, axis=2) < 4
    grey = neutral & (pixels[..., 0] > BORDER_GREY[0]) & (pixels[..., 0] < BORDER_GREY[1])
    start = width // 2 if search_from is None else search_from
    columns = [x for x in range(start, width) if grey[int(0.06 * height) : int(0.7 * height), x].mean() > 0.9]
    if not columns:
        return []
    x0 = columns[0] + 1
    borders = [y for y in range(height) if grey[y, x0:].mean() > 0.99]
    light = neutral & (pixels[..., 0] >= 200) & (pixels[..., 0] <= 250)
    text = text_pixels(image)
    # a value label may be drawn faded (egui fades labels that crowd a short plot: grey 218-232);
    # left of the frame nothing else but labels is darker than the white background
    faint = (pixels.max(axis=2) < FAINT) & (np.ptp(pixels, axis=2) < 40)
    panels = []
    for top, bottom in zip(borders, borders[1:]):
        if bottom - top < 4 * TITLE_ROWS:
            continue
        rows = slice(top + TITLE_ROWS, bottom - 3)
        frame = light[rows, x0 + 5 :].mean(axis=0) >= 0.5
        if not frame.any():
            continue
        left = x0 + 5 + int(np.argmax(frame))
        labels = [run for run in _runs(faint[rows, x0 + 3 : left - 1].any(axis=1)) if run[1] - run[0] >= 5]
        panels.append(PlotPanel(top, bottom, left, len(labels), int(text[top + 1 : bottom, width - 3 :].sum())))
    return panels
