"""Overlapping solids in one B-rep (issue 21, item 2): found exactly, warned of with their common
volume, ``overlap_m3`` in ``--json``, refused by ``--strict``, fused by ``--union``; solids of an
assembly placed by the file (instances of one product) are checked the same way.

Closed forms by hand: a pin (cylinder r, through a plate of thickness t) shares πr²t with it; two
100×10×10 bars crossing as a "+" share a 10 mm cube; touching boxes share nothing."""

from __future__ import annotations

import math

import pytest
from cad.reason import OCP_MISSING

pytest.importorskip("OCP", reason=OCP_MISSING)

from cad import stepfiles as sf

MM3 = 1e-9  # m³ per mm³


def pin_through_plate(tmp_path):
    """A 100×100×5 mm plate and a cylinder r = 20 mm, 40 mm long, through it (two solids)."""
    plate, pin = sf.box(100, 100, 5), sf.cylinder(20, 40, (50, 50, -17.5))
    return sf.write_step(tmp_path / "pin.step", sf.compound(plate, pin))


def test_a_pin_through_a_plate_is_found_with_its_common_volume(tmp_path, analyze):
    found = analyze(pin_through_plate(tmp_path))
    common = math.pi * 20**2 * 5
    summed = 100 * 100 * 5 + math.pi * 20**2 * 40
    assert found["volume_m3"] == pytest.approx(summed * MM3, rel=1e-9)  # summed, as asked: said, not hidden
    assert isinstance(found["overlap_m3"], float)
    assert found["overlap_m3"] == pytest.approx(common * MM3, rel=1e-9)
    warning = next(w for w in found["mesh"]["warnings"] if "overlap" in w and "found exactly" in w)
    assert f"{common:.6g} mm³ in common" in warning


def test_union_gives_the_solid_and_no_overlap(tmp_path, analyze):
    found = analyze(pin_through_plate(tmp_path), "--union")
    truth = 100 * 100 * 5 + math.pi * 20**2 * 35
    assert found["volume_m3"] == pytest.approx(truth * MM3, rel=1e-9)
    assert found["overlap_m3"] == 0.0


def test_strict_refuses_overlapping_solids(tmp_path, refused):
    message = refused(pin_through_plate(tmp_path), "--strict")
    assert "overlap" in message and "--strict" in message and f"{math.pi * 400 * 5:.6g} mm³" in message


def test_the_plus_of_two_bars_shares_a_cube(tmp_path, analyze):
    plus = sf.compound(sf.box(100, 10, 10, (-50, -5, 0)), sf.box(10, 100, 10, (-5, -50, 0)))
    found = analyze(sf.write_step(tmp_path / "plus.step", plus))
    assert found["overlap_m3"] == pytest.approx(1000 * MM3, rel=1e-9)
    assert analyze(tmp_path / "plus.step", "--union")["volume_m3"] == pytest.approx(19000 * MM3, rel=1e-9)


def test_instances_of_one_product_that_overlap_are_found(tmp_path, analyze):
    """One 10 mm cube product placed at x = 0 and x = 5 (two instances): 500 mm³ in common."""
    cube = sf.box(10, 10, 10)
    parts = [("cube", cube, sf.trsf(translation_mm=(x, 0, 0))) for x in (0.0, 5.0)]
    found = analyze(sf.write_assembly(tmp_path / "two.step", parts))
    assert found["overlap_m3"] == pytest.approx(500 * MM3, rel=1e-9)


def test_touching_solids_do_not_overlap(tmp_path, analyze):
    """Two cubes sharing a face, and a cube sharing an edge: nothing in common, no warning."""
    shapes = sf.compound(sf.box(10, 10, 10), sf.box(10, 10, 10, (10, 0, 0)), sf.box(10, 10, 10, (20, 10, 0)))
    found = analyze(sf.write_step(tmp_path / "touch.step", shapes))
    assert found["overlap_m3"] == 0.0
    assert not [w for w in found["mesh"]["warnings"] if "found exactly" in w]
    assert found["volume_m3"] == pytest.approx(3000 * MM3, rel=1e-12)


def test_candidate_pairs_are_the_boxes_that_overlap():
    """The sweep against all pairs by hand: boxes overlap when their intervals do on every axis."""
    import numpy as np

    from meshtumble.cad.overlap import candidate_pairs

    rng = np.random.default_rng(3)
    low = rng.uniform(0, 10, (60, 3))
    boxes = np.stack([low, low + rng.uniform(0.1, 3, (60, 3))], axis=1)
    every = {
        (i, j)
        for i in range(60)
        for j in range(i + 1, 60)
        if np.all(boxes[i, 0] < boxes[j, 1]) and np.all(boxes[j, 0] < boxes[i, 1])
    }
    assert set(candidate_pairs(boxes)) == every and every


def test_a_strict_step_part_of_an_assembly_toml_is_refused(tmp_path, capsys):
    """The pin through the plate as a ``[[part]]`` with ``strict = true``: refused as ``analyze
    --strict`` refuses the file (πr²t = π·20²·5 mm³ in common), naming the entry and its key;
    without the key the assembly is measured, overlap summed."""
    from meshtumble.assembly import load_toml
    from meshtumble.cli import main

    pin_through_plate(tmp_path)
    toml = tmp_path / "a.toml"
    toml.write_text('[[part]]\nfile = "pin.step"\nmaterial = "steel"\nstrict = true\n')
    assert main(["analyze", str(toml)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith(f"meshtumble: error: {toml}: part 1: ")
    assert f"{math.pi * 400 * 5:.6g} mm³ in common" in err and "refused by strict = true in part 1" in err
    toml.write_text('[[part]]\nfile = "pin.step"\nmaterial = "steel"\n')
    part = load_toml(toml).components[0].part
    summed = 100 * 100 * 5 + math.pi * 20**2 * 40
    assert part.mass_integrals.volume == pytest.approx(summed * MM3, rel=1e-9)
