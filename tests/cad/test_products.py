"""Each product of a STEP assembly is worked on once, however often it is placed (issue 21,
item 3): a product placed many times gives the closed form of all its placements, and is
integrated and tessellated once.

Closed forms by hand: n boxes a·b·c at x = 0, d, 2d, ...: V = n abc, centroid at the mean of
the boxes' centres, the tensor by the parallel-axis theorem (``stepfiles.combined``)."""

from __future__ import annotations

import numpy as np
import pytest
from cad.reason import OCP_MISSING

pytest.importorskip("OCP", reason=OCP_MISSING)

from cad import stepfiles as sf

from meshtumble.readers import cad as cad_reader

MM = 1e-3
COUNT = 50


def row_of_pins(tmp_path, count: int = COUNT, pitch: float = 5.0):
    pin = sf.box(2, 3, 4)
    parts = [("pin", pin, sf.trsf(translation_mm=(i * pitch, 0, 0))) for i in range(count)]
    return sf.write_assembly(tmp_path / "pins.step", parts)


def test_a_product_placed_many_times_gives_the_closed_form(tmp_path, analyze):
    found = analyze(row_of_pins(tmp_path), "--density", "1000 kg/m^3")
    exact = sf.combined(*[(sf.box_exact(2 * MM, 3 * MM, 4 * MM, (5 * i * MM, 0, 0)), 1.0) for i in range(COUNT)])
    assert found["volume_m3"] == pytest.approx(exact.volume, rel=1e-12)
    assert np.allclose(found["centroid_m"], exact.centroid, rtol=1e-12, atol=1e-15)
    assert np.allclose(found["inertia_centroid_kg_m2"], 1000 * exact.inertia, rtol=1e-9, atol=1e-18)
    assert found["overlap_m3"] == 0.0


def test_a_product_is_integrated_and_tessellated_once(tmp_path, monkeypatch):
    """Counted in this process (the reader's own work, without its child process)."""
    from meshtumble.cad import solids, tessellate

    calls = {"integrate": 0, "tessellate": 0}

    def counted(name, function):
        def wrapper(*args, **kwargs):
            calls[name] += 1
            return function(*args, **kwargs)

        return wrapper

    monkeypatch.setattr(solids, "integrate", counted("integrate", solids.integrate))
    monkeypatch.setattr(tessellate, "tessellate", counted("tessellate", tessellate.tessellate))
    data = cad_reader._read_here(row_of_pins(tmp_path), None, False, False)
    assert len(data.body_names) == COUNT and len(data.brep) == COUNT
    assert calls == {"integrate": 1, "tessellate": 1}
    volumes = [brep.integrals.volume for brep in data.brep]
    assert volumes == [volumes[0]] * COUNT and volumes[0] == pytest.approx(24.0, rel=1e-12)  # mm³


def test_a_mirrored_placement_keeps_its_triangles_facing_outwards():
    """A product mirrored (det −1) by its placement: its triangles wound the other way round, so
    their signed volume stays positive (by hand: a unit right tetrahedron, 1/6)."""
    from meshtumble.cad.products import placed_triangles

    tetrahedron = np.array(
        [[[0, 0, 0], [0, 1, 0], [1, 0, 0]], [[0, 0, 0], [1, 0, 0], [0, 0, 1]], [[0, 0, 0], [0, 0, 1], [0, 1, 0]],
         [[1, 0, 0], [0, 1, 0], [0, 0, 1]]], dtype=float)  # fmt: skip
    mirror = np.diag([-1.0, 1.0, 1.0, 1.0])

    def volume(t):
        return float(np.sum(np.einsum("ij,ij->i", t[:, 0], np.cross(t[:, 1], t[:, 2]))) / 6)

    assert volume(tetrahedron) == pytest.approx(1 / 6)
    assert volume(placed_triangles(tetrahedron, mirror)) == pytest.approx(1 / 6)
