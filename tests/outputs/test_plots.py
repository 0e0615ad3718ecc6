"""meshtumble.outputs.plots: a run's time series as a PNG of the documented size; a failed write names the file."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from meshtumble.errors import MeshtumbleError
from meshtumble.outputs import plot_series


def test_a_plot_is_a_png_of_9_by_4_5_inches_at_120_dpi(tmp_path):
    t = np.linspace(0.0, 2.0, 201)
    series = np.column_stack([np.sin(3 * t), np.cos(3 * t), 0 * t + 3.0])
    path = plot_series(tmp_path / "omega.png", t, series, ["ω_x", "ω_y", "ω_z"], "ω in the part frame", "ω (rad/s)")
    assert path == tmp_path / "omega.png"
    with Image.open(path) as image:  # read back by Pillow
        assert image.format == "PNG" and image.size == (9 * 120, round(4.5 * 120))
        pixels = np.asarray(image.convert("RGB")).reshape(-1, 3).astype(int)
    colored = np.ptp(pixels, axis=1) > 60  # lines in color, not only black text on white
    assert colored.sum() > 1000


def test_a_plot_that_cannot_be_written_is_refused_naming_it(tmp_path):
    t = np.linspace(0.0, 1.0, 11)
    missing = tmp_path / "nope" / "energy.png"
    with pytest.raises(MeshtumbleError, match=rf"^{missing}: No such file or directory; nothing was kept$"):
        plot_series(missing, t, np.column_stack([t]), ["E"], "energy", "E (J)")
    assert list(tmp_path.iterdir()) == []
