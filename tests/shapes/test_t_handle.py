"""meshtumble.shapes.t_handle: the T-handle's entry, its builder at other dimensions judged against
its own exact solid (docs/mass-properties.md §5), and its Inventor reference values shipped as package data."""

import dataclasses
import fnmatch
import math
import os
import tomllib
from pathlib import Path

import pytest

from meshtumble.compare import compare
from meshtumble.core.solids import t_handle_exact
from meshtumble.geometry import Part, load_part
from meshtumble.massprops import analyze
from meshtumble.materials import find_material
from meshtumble.shapes import SHAPES, build_t_handle, exact_solid
from meshtumble.tomlfile import read_toml

REPO = Path(__file__).resolve().parents[2]
TITANIUM = find_material("titanium")


def test_the_t_handle_entry():
    entry = SHAPES["t-handle"]
    assert dataclasses.is_dataclass(entry) and entry.builder is build_t_handle
    with pytest.raises(dataclasses.FrozenInstanceError):
        entry.exact = None
    # the article's dimensions (docs/mass-properties.md §5), in metres
    assert entry.defaults() == {"diameter": 0.010, "stem_length": 0.050, "bar_length": 0.100}
    assert all(p.unit == "m" for p in entry.parameters.values())
    assert entry.exact is t_handle_exact
    # the Inventor values ship as package data: the article's printed moments (docs/mass-properties.md §5)
    values = read_toml(entry.reference)["center_of_gravity_inertia"]
    assert (values["Ixx"], values["Iyy"], values["Izz"]) == ("0.299", "0.408", "0.116")


def test_a_t_handle_of_other_dimensions_is_judged_against_its_own_exact_solid():
    """Before: analyze(build_t_handle(diameter=0.02)) reported +288 % in volume (the 10 mm solid's)."""
    part = build_t_handle(diameter=0.02, segments=256)
    assert isinstance(part, Part) and part.shape == "t-handle"
    assert part.parameters == {"diameter": 0.02, "stem_length": 0.05, "bar_length": 0.1}
    analysis = analyze(part, TITANIUM)
    # the closed-form volume of docs/mass-properties.md §5, π r² (L_bar + L_stem) − (8/3) r³, at r = 10 mm
    r = 0.01
    assert analysis.exact.volume == pytest.approx(math.pi * r * r * 0.15 - 8 / 3 * r**3, rel=1e-14)
    errors = analysis.tessellation_error()
    # an inscribed 256-gon loses (2π/256)²/6 = 1.0e-4 of the area of each section: so the volume
    assert errors["volume"] == pytest.approx(-((2 * math.pi / 256) ** 2) / 6, rel=0.05)
    assert all(abs(e) < 2e-4 for e in errors.values())


def test_dimensions_outside_the_closed_form_have_no_exact_reference():
    part = build_t_handle(diameter=0.12, segments=16)  # radius 60 mm > the 50 mm stem
    assert exact_solid(part) is None and analyze(part, TITANIUM).tessellation_error() is None


def test_compare_reads_package_data():
    rows = compare(analyze(load_part("t-handle"), TITANIUM), SHAPES["t-handle"].reference)
    assert len(rows) == 6 and all(row.agrees for row in rows)


def test_top_level_file_is_a_relative_link_to_the_package_data():
    link = REPO / "shapes" / "t_handle.iproperties.toml"
    assert link.is_symlink() and not os.path.isabs(os.readlink(link))
    assert link.resolve() == (REPO / "src" / "meshtumble" / "shapes" / "t_handle.iproperties.toml")
    assert link.read_bytes() == SHAPES["t-handle"].reference.read_bytes()


def test_pyproject_ships_the_reference_as_package_data():
    config = tomllib.loads((REPO / "pyproject.toml").read_text())
    patterns = config["tool"]["setuptools"]["package-data"]["meshtumble.shapes"]
    assert any(fnmatch.fnmatch("t_handle.iproperties.toml", pattern) for pattern in patterns)
