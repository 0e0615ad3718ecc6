"""One colour per axis in the PNG plots (x red, y green, z blue: Rerun's convention)."""

import pytest

from meshtumble.outputs.plots import AXIS_COLOURS, series_colour


@pytest.mark.parametrize("label, colour", [("ωx", "#d62728"), ("σy", "#2ca02c"), ("qz", "#1f77b4"), ("qw", "#555555")])
def test_each_axis_has_its_colour(label, colour):
    assert series_colour(label, 0) == AXIS_COLOURS[label[-1]] == colour


def test_other_series_do_not_take_an_axis_colour():
    assert series_colour("kinetic energy (part + damper)", 0) not in AXIS_COLOURS.values()
