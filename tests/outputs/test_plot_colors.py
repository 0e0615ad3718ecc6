"""One color per axis in the PNG plots (x red, y green, z blue: Rerun's convention)."""

import pytest

from meshtumble.outputs.plots import AXIS_COLORS, series_color


@pytest.mark.parametrize("label, color", [("ωx", "#d62728"), ("σy", "#2ca02c"), ("qz", "#1f77b4"), ("qw", "#555555")])
def test_each_axis_has_its_color(label, color):
    assert series_color(label, 0) == AXIS_COLORS[label[-1]] == color


def test_other_series_do_not_take_an_axis_color():
    assert series_color("kinetic energy (part + damper)", 0) not in AXIS_COLORS.values()
