"""``meshtumble shape t-handle --out t_handle.step``: the built-in T-handle as a B-rep (two cylinders
fused by OpenCASCADE), read back exactly: the closed form to 1e-9 relative on the volume, the area
and every central moment.

The closed form, by hand here (and the same as ``meshtumble.core.solids.t_handle_exact``, which is
compared too): radius r = 5 mm, a crossbar along z (|z| ≤ L_z/2, L_z = 100 mm) and a stem along +x
(0 ≤ x ≤ L_x, L_x = 50 mm), both axes through the origin. Their common part H = {x ≥ 0, x² + y² ≤ r²,
y² + z² ≤ r²} is half a Steinmetz bicylinder; sliced at fixed y it is the square 0 ≤ x ≤ s, |z| ≤ s,
s = √(r² − y²), so V_H = ∫2s² dy = 8r³/3, ∫x dV = ∫s³ dy = 3πr⁴/8, ∫x² = ∫z² = ∫(2/3)s⁴ dy = 32r⁵/45,
∫y² = ∫2s²y² dy = 8r⁵/15. The union's integrals are bar + stem − H; the area is both lateral surfaces
less the 4r² of each inside the other, plus three end disks (the stem's end at x = 0 is inside the
bar): A = 2πr(L_z + L_x) + 3πr² − 8r².
"""

import numpy as np
import pytest
from cad.reason import OCP_MISSING

pytest.importorskip("OCP", reason=OCP_MISSING)

from cad.meshcheck import assert_tessellation_agrees

from meshtumble.cli import main
from meshtumble.core.solids import t_handle_exact
from meshtumble.geometry import load_part

R, LX, LZ = 5e-3, 50e-3, 100e-3  # m
RTOL = 1e-9


def by_hand():
    """Volume, area, centroid x and the central moments (Ixx, Iyy, Izz) per unit density, SI."""
    disk, radial = np.pi * R**2, np.pi * R**4 / 4  # ∫dA and ∫y² dA over a disk of radius r
    volume = disk * (LZ + LX) - 8 * R**3 / 3
    cx = (disk * LX**2 / 2 - 3 * np.pi * R**4 / 8) / volume
    sxx = radial * LZ + disk * LX**3 / 3 - 32 * R**5 / 45  # ∫x² dV about the origin
    syy = radial * LZ + radial * LX - 8 * R**5 / 15
    szz = disk * LZ**3 / 12 + radial * LX - 32 * R**5 / 45
    moments = np.array([syy + szz, sxx + szz - volume * cx**2, sxx + syy - volume * cx**2])
    area = 2 * np.pi * R * (LZ + LX) + 3 * disk - 8 * R**2
    return volume, area, cx, moments


def test_the_closed_form_by_hand_is_meshtumbles():
    volume, area, cx, _ = by_hand()
    exact = t_handle_exact()
    assert exact.volume == pytest.approx(volume, rel=1e-14) and exact.area == pytest.approx(area, rel=1e-14)
    assert volume == pytest.approx(11447.6391e-9, rel=1e-9)  # docs/mass-properties.md §5
    assert exact.centroid[0] == pytest.approx(cx, rel=1e-14)


@pytest.fixture(scope="module")
def t_handle_step(tmp_path_factory):
    path = tmp_path_factory.mktemp("shape") / "t_handle.step"
    assert main(["shape", "t-handle", "--out", str(path)]) == 0
    return path


def test_shape_writes_a_step_that_reads_back_exactly(t_handle_step, analyze, capsys):
    text = t_handle_step.read_text()
    assert text.startswith("ISO-10303-21;") and "MANIFOLD_SOLID_BREP" in text
    data = analyze(t_handle_step, "--material", "titanium")
    volume, area, cx, moments = by_hand()
    density = data["material"]["density_kg_m3"]
    assert (data["units"], data["units_source"]) == ("mm", "file")
    assert data["brep"]["solids"] == 1
    assert data["volume_m3"] == pytest.approx(volume, rel=RTOL)
    assert data["area_m2"] == pytest.approx(area, rel=RTOL)
    assert data["mass_kg"] == pytest.approx(density * volume, rel=RTOL)
    np.testing.assert_allclose(data["centroid_m"], [cx, 0, 0], rtol=RTOL, atol=RTOL * cx)
    central = np.array(data["inertia_centroid_kg_m2"])
    np.testing.assert_allclose(np.diag(central), density * moments, rtol=RTOL)
    np.testing.assert_allclose(central - np.diag(np.diag(central)), 0.0, atol=RTOL * central.max())  # products zero
    # ... and against the core's exact solid, every central moment
    exact = t_handle_exact()
    np.testing.assert_allclose(np.diag(central), np.diag(exact.inertia_centroid(density)), rtol=RTOL)
    assert_tessellation_agrees(t_handle_step, data)
    # the file is never overwritten
    assert main(["shape", "t-handle", "--out", str(t_handle_step)]) == 2
    assert "already exists" in capsys.readouterr().err


def test_the_library_reads_it_with_its_brep(t_handle_step):
    part = load_part(t_handle_step)
    volume, area, _, _ = by_hand()
    assert part.brep is not None and part.brep.solids == 1
    assert part.brep.integrals.volume == pytest.approx(volume, rel=RTOL)
    assert part.brep.integrals.area == pytest.approx(area, rel=RTOL)
    assert 0 <= part.brep.error <= part.brep.tolerance
    assert part.brep.linear_deflection > 0 and part.brep.angular_deflection > 0
    assert part.vertices.shape[1] == 3 and np.abs(part.vertices).max() < 0.06  # metres, within the 50 mm bar


def test_shape_in_inches_is_the_same_solid(tmp_path, analyze, capsys):
    path = tmp_path / "t_in.step"
    assert main(["shape", "t-handle", "--out", str(path), "--units", "in"]) == 0
    capsys.readouterr()
    data = analyze(path)
    volume, _, _, moments = by_hand()
    assert data["units"] == "in"
    assert data["volume_m3"] == pytest.approx(volume, rel=RTOL)
    np.testing.assert_allclose(
        np.diag(data["inertia_centroid_kg_m2"]), data["material"]["density_kg_m3"] * moments, rtol=RTOL
    )
