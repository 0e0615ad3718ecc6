"""Tests of meshtumble.geometry.checks: closed or not, windings, bodies, degenerate faces, plausible size."""

import numpy as np
import pytest
from cubes import cube_soup
from partfiles import refusal, signed_volume, t_junction_cube_soup, write

from meshtumble.geometry import load_part


def test_t_junction_mesh_is_accepted(tmp_path):
    part = load_part(write(tmp_path / "tj.stl", t_junction_cube_soup()), units="m")
    assert part.closed and part.bodies == 1
    assert any("T-junction" in w for w in part.warnings)
    assert signed_volume(part) == pytest.approx(1.0)


def test_inverted_body_is_fixed(tmp_path):
    part = load_part(write(tmp_path / "inv.stl", cube_soup()[:, ::-1]), units="m")
    assert part.inverted_fixed == 1
    assert part.warnings[0] == "reversed the winding of 1 of 1 body"
    assert signed_volume(part) == pytest.approx(1.0)


def test_mixed_winding_bodies_are_fixed_per_body(tmp_path):
    soup = np.concatenate([cube_soup(), cube_soup(offset=(3, 0, 0), size=2)[:, ::-1]])
    part = load_part(write(tmp_path / "two.stl", soup), units="m")
    assert part.bodies == 2 and part.inverted_fixed == 1
    assert "reversed the winding of 1 of 2 bodies" in part.warnings
    assert signed_volume(part) == pytest.approx(9.0)


def test_cavity_of_a_hollow_part_stays_a_void(tmp_path):
    soup = np.concatenate([cube_soup(size=3), cube_soup(offset=(1, 1, 1))[:, ::-1]])
    part = load_part(write(tmp_path / "hollow.stl", soup), units="m")
    assert part.bodies == 2 and part.inverted_fixed == 0
    assert signed_volume(part) == pytest.approx(26.0)
    # the whole file wound inside out: both bodies reversed, still a hollow cube
    inside_out = load_part(write(tmp_path / "hollow_inv.stl", soup[:, ::-1]), units="m")
    assert inside_out.inverted_fixed == 2
    assert signed_volume(inside_out) == pytest.approx(26.0)


def test_degenerate_triangles_are_ignored_and_counted(tmp_path):
    flat = np.array([[[0, 0, 0], [1, 0, 0], [0.5, 0, 0]], [[0, 0, 0], [0, 0, 0], [0, 1, 0]]])
    part = load_part(write(tmp_path / "deg.stl", np.concatenate([cube_soup(), flat])), units="m")
    assert part.degenerate == 2 and len(part.faces) == 12
    # a routine repair, a note; the collinear sliver along a cube edge crowds no edge and touches nothing
    assert "ignored 2 zero-area triangles" in part.notes
    assert not any("non-manifold" in w or "touch" in w for w in part.warnings), part.warnings


def test_open_mesh_is_refused_saying_how_open(tmp_path):
    path = write(tmp_path / "open.stl", cube_soup()[1:])
    message = refusal(path)
    # the missing triangle of a unit cube (in mm): its 3 edges, one hole as wide as its hypotenuse
    assert "not closed" in message and "3 boundary edges in 1 hole" in message
    assert "the widest spanning 1.41 mm" in message
    part = load_part(path, allow_open=True)
    assert not part.closed and "not closed" in part.warnings[0]


def test_zero_volume_is_refused(tmp_path):
    sheet = np.array([[[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 0, 0], [0, 1, 0], [1, 0, 0]]])
    assert "encloses no volume" in refusal(write(tmp_path / "sheet.stl", sheet))


def test_a_two_sided_sheet_encloses_no_volume(tmp_path):
    sheet = np.array([[[0, 0, 0], [10, 0, 0], [10, 10, 0]], [[0, 0, 0], [10, 10, 0], [0, 10, 0]]], float)
    soup = np.concatenate([sheet, sheet[:, ::-1]])
    assert "encloses no volume" in refusal(write(tmp_path / "sheet.stl", soup))


def test_non_manifold_edge_is_accepted_and_warned(tmp_path):
    soup = np.concatenate([cube_soup(size=10.0), cube_soup(offset=(10.0, 10.0, 0.0), size=10.0)])
    part = load_part(write(tmp_path / "touching.stl", soup), units="mm")
    assert part.closed and "1 non-manifold edge " in " ".join(part.warnings)
    assert part.integrals.volume == pytest.approx(2e-6, rel=1e-12)


def test_a_part_implausibly_small_in_the_default_unit_is_warned(tmp_path):
    path = write(tmp_path / "sensor.stl", cube_soup(size=0.076))  # a 76 mm sensor written in metres
    part = load_part(path)
    assert part.units_source == "default" and "pass --units m" in " ".join(part.warnings)
    explicit = load_part(path, units="m")
    assert explicit.units_source == "option" and not any("--units" in w for w in explicit.warnings)


def test_solids_touching_at_a_vertex_are_not_silently_one_body(tmp_path):
    """A 4 mm cube in the corner of a 10 mm cube, sharing that corner vertex: the weld makes them
    one body (χ = V − F/2 = 3, which no closed manifold has), so their overlap cannot be judged:
    the volume counted (1064 mm³) comes with a warning saying so, never silently."""
    soup = np.concatenate([cube_soup(size=10.0), cube_soup(size=4.0)])
    part = load_part(write(tmp_path / "corner.stl", soup), units="mm")
    assert part.integrals.volume == pytest.approx(1064e-9, rel=1e-12)
    assert any("solids touch at an edge or a vertex" in w for w in part.warnings)
    # a lone cube, a torus-like genus, a hollow part: no such warning
    assert not any("touch" in w for w in load_part(write(tmp_path / "c.stl", cube_soup()), units="mm").warnings)


def test_an_inside_out_copy_beside_a_body_is_reversed_not_called_empty(tmp_path):
    """Two disjoint equal cubes, the second inside out: together they sum to zero volume, but each
    encloses 1000 mm³; the second is reversed (2000 mm³), not refused as 'encloses no volume'."""
    soup = np.concatenate([cube_soup(size=10.0), cube_soup(offset=(20, 0, 0), size=10.0)[:, ::-1]])
    part = load_part(write(tmp_path / "pair.stl", soup), units="mm")
    assert part.integrals.volume == pytest.approx(2000e-9, rel=1e-12)
    assert "reversed the winding of 1 of 2 bodies" in part.warnings
