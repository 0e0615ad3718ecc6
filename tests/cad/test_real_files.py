"""Real STEP files written by other CAD systems (tests/data/step/, sources and licences in its
README.md): two SolidWorks parts in inches and an Onshape file of two products in metres.

Each is read with its declared unit; the B-rep integration's error estimate is small; the
tessellation, integrated by trimesh, differs from the B-rep by exactly the reported error; and
MuJoCo, an independent referee, computes the same mesh volume and inertia from an STL of that
tessellation. The Onshape file is also checked against its closed form (a 10 mm cube and a
cylinder r = 5 mm, h = 10 mm, read off the file's CARTESIAN_POINTs), as one part and as two.
"""

from pathlib import Path

import numpy as np
import pytest
from cad.reason import OCP_MISSING

pytest.importorskip("OCP", reason=OCP_MISSING)

import mujoco
import trimesh
from cad import stepfiles as sf
from cad.meshcheck import assert_tessellation_agrees, mesh_properties

from meshtumble.geometry import load_part

DATA = Path(__file__).resolve().parents[1] / "data" / "step"

#: file -> (declared length unit, MANIFOLD_SOLID_BREPs and ADVANCED_FACEs counted in the file's text)
FILES = {
    "featuretype.step": ("in", 1, 96),  # SolidWorks 2013 (trimesh's models/)
    "base_interface_ap214.step": ("in", 1, 30),  # SolidWorks 2018 (trimesh's models/BREP/)
    "base_interface_ap203.step": ("in", 1, 30),  # SolidWorks 2018, AP203 (trimesh's models/BREP/)
    "red_cube_blue_cylinder.step": ("m", 2, 9),  # Onshape (CadQuery's tests/testdata/)
}

#: MuJoCo reads an STL's float32 corners: its values are the float32 mesh's (1e-12), within 1e-6 of the float64 one
FLOAT32_RTOL = 1e-6


def mujoco_mesh_properties(stl: Path, density: float = 1000.0) -> tuple[float, np.ndarray, np.ndarray]:
    """MuJoCo's volume, centroid and principal moments (unit density) of a closed mesh from an STL,
    as its compiler computes them for a free body of one mesh geom (``inertia="exact"``)."""
    xml = f"""<mujoco><compiler meshdir="{stl.parent}"/>
      <asset><mesh name="part" file="{stl.name}" inertia="exact"/></asset>
      <worldbody><body name="part"><freejoint/><geom type="mesh" mesh="part" density="{density}"/></body></worldbody>
    </mujoco>"""
    model = mujoco.MjModel.from_xml_string(xml)
    body = model.body("part").id
    return model.body_mass[body] / density, model.body_ipos[body].copy(), np.sort(model.body_inertia[body]) / density


@pytest.mark.parametrize("name", list(FILES))
def test_a_real_file_reads_and_its_tessellation_agrees(name, analyze, tmp_path):
    units, solids, faces = FILES[name]
    path = DATA / name
    assert path.stat().st_size < 300_000
    data = analyze(path, "--material", "al6061")
    assert (data["units"], data["units_source"]) == (units, "file")
    brep = data["brep"]
    assert (brep["method"], brep["solids"], brep["faces"]) == ("brep", solids, faces)
    assert brep["error_estimate"] < 1e-9
    assert data["mesh"]["closed"] and data["mesh"]["bodies"] == solids
    measured = assert_tessellation_agrees(path, data, limit=1e-3)
    print(f"{name}: V = {data['volume_m3']:.10e} m³, A = {data['area_m2']:.10e} m²,", end=" ")
    print(f"error estimate {brep['error_estimate']:.1e}, {data['mesh']['triangles']} triangles,", end=" ")
    print("tessellation error " + ", ".join(f"{k} {v:+.2e}" for k, v in measured.items()))

    # MuJoCo, from an STL of the same tessellation (in metres, float32 corners)
    part = load_part(path)
    stl = tmp_path / "tessellation.stl"
    trimesh.Trimesh(part.vertices, part.faces, process=False).export(stl)
    volume, centroid, moments = mujoco_mesh_properties(stl)
    v32, _, c32, j32 = mesh_properties(part.vertices.astype(np.float32).astype(float), part.faces)
    assert volume == pytest.approx(v32, rel=1e-12)
    np.testing.assert_allclose(moments, np.linalg.eigvalsh(j32), rtol=1e-12)
    np.testing.assert_allclose(centroid, c32, rtol=0, atol=1e-12 * np.ptp(part.vertices, axis=0).max())
    # ... and the mesh meshtumble reports: the B-rep value × (1 + tessellation error)
    density, error = data["material"]["density_kg_m3"], data["tessellation_error"]
    assert volume == pytest.approx(data["volume_m3"] * (1 + error["volume"]), rel=FLOAT32_RTOL)
    mesh_central = np.linalg.eigvalsh(density * mesh_properties(part.vertices, part.faces)[3])
    np.testing.assert_allclose(density * moments, mesh_central, rtol=FLOAT32_RTOL)
    # the B-rep's principal moments are the mesh's within the tessellation error (1e-3 here)
    np.testing.assert_allclose(density * moments, data["principal_moments_kg_m2"], rtol=1e-3)
    ratios = density * moments / np.array(data["principal_moments_kg_m2"]) - 1
    print(f"  MuJoCo: V/brep − 1 = {volume / data['volume_m3'] - 1:+.3e}, principal moments/brep − 1 =", end=" ")
    print(", ".join(f"{r:+.3e}" for r in ratios))


def onshape_exact() -> dict[str, sf.Exact]:
    """red_cube_blue_cylinder.step by its coordinates: the cube [−10, 0]×[0, 10]×[0, 10] mm and the
    cylinder of axis z through (10, 5) mm, r = 5 mm, 0 ≤ z ≤ 10 mm (disjoint); SI."""
    mm = sf.MM
    return {
        "red_cube": sf.box_exact(10 * mm, 10 * mm, 10 * mm, (-10 * mm, 0.0, 0.0)),
        "blue_cylinder": sf.cylinder_exact(5 * mm, 10 * mm, (10 * mm, 5 * mm, 0.0)),
    }


def test_the_onshape_file_against_its_closed_form(analyze):
    data = analyze(DATA / "red_cube_blue_cylinder.step")
    exact = sf.combined(*((e, 1) for e in onshape_exact().values()))
    density = data["material"]["density_kg_m3"]
    assert data["volume_m3"] == pytest.approx((1000 + 250 * np.pi) * 1e-9, rel=1e-12)  # 10³ + π 5² 10 mm³
    assert data["area_m2"] == pytest.approx((600 + 150 * np.pi) * 1e-6, rel=1e-9)  # 6·10² + 2π5·10 + 2π5² mm²
    np.testing.assert_allclose(data["centroid_m"], exact.centroid, rtol=1e-9)
    central = density * exact.inertia
    np.testing.assert_allclose(data["inertia_centroid_kg_m2"], central, rtol=1e-9, atol=1e-9 * np.abs(central).max())


def test_the_onshape_products_as_parts(analyze):
    data = analyze(DATA / "red_cube_blue_cylinder.step", "--material-map", "red*=steel,blue*=al6061")
    parts = {p["name"]: p for p in data["parts"]}
    assert sorted(parts) == ["blue_cylinder", "red_cube"]
    assert parts["red_cube"]["material"]["name"] != parts["blue_cylinder"]["material"]["name"]
    for name, exact in onshape_exact().items():
        part, density = parts[name], parts[name]["material"]["density_kg_m3"]
        assert part["volume_m3"] == pytest.approx(exact.volume, rel=1e-12)
        assert part["mass_kg"] == pytest.approx(density * exact.volume, rel=1e-12)
        np.testing.assert_allclose(part["centroid_m"], exact.centroid, rtol=1e-9)
        central = density * exact.inertia
        np.testing.assert_allclose(
            part["inertia_centroid_kg_m2"], central, rtol=1e-9, atol=1e-9 * np.abs(central).max()
        )
    assert data["mass_kg"] == pytest.approx(sum(p["mass_kg"] for p in parts.values()), rel=1e-12)


def occt_direct(path: Path) -> tuple[float, np.ndarray, np.ndarray]:
    """OpenCASCADE alone, the reference: ``STEPControl_Reader`` (no XCAF, none of meshtumble's
    checks), each solid integrated by ``BRepGProp.VolumeProperties`` at Eps 1e-12 and the solids
    summed by ``GProp_GProps.Add`` (per solid, not the compound in one call, which differs by up
    to 3.6e-5); volume mm³, centroid mm, inertia about it mm⁵ (unit density)."""
    from OCP.BRepGProp import BRepGProp
    from OCP.GProp import GProp_GProps
    from OCP.STEPControl import STEPControl_Reader
    from OCP.TopAbs import TopAbs_SOLID
    from OCP.TopExp import TopExp_Explorer

    reader = STEPControl_Reader()
    reader.ReadFile(str(path))
    reader.TransferRoots()
    total, explorer = GProp_GProps(), TopExp_Explorer(reader.OneShape(), TopAbs_SOLID)
    while explorer.More():
        props = GProp_GProps()
        BRepGProp.VolumeProperties_s(explorer.Current(), props, 1e-12)
        total.Add(props)
        explorer.Next()
    m = total.MatrixOfInertia()
    inertia = np.array([[m.Value(i, j) for j in (1, 2, 3)] for i in (1, 2, 3)])
    return total.Mass(), np.array(total.CentreOfMass().Coord()), inertia


@pytest.mark.parametrize("name", list(FILES))
def test_a_real_file_agrees_with_opencascades_own_integration(name, analyze):
    """Every file here against OpenCASCADE's direct read and integration (:func:`occt_direct`)."""
    data = analyze(DATA / name, "--density", "1 kg/m^3")
    volume, centroid, inertia = occt_direct(DATA / name)
    mm = 1e-3
    assert data["volume_m3"] == pytest.approx(volume * mm**3, rel=1e-9)
    size = volume ** (1 / 3) * mm  # a length of the part's (its centroid may lie at the origin)
    np.testing.assert_allclose(data["centroid_m"], centroid * mm, rtol=0, atol=1e-9 * size)
    reference = inertia * mm**5
    np.testing.assert_allclose(data["inertia_centroid_kg_m2"], reference, rtol=0, atol=1e-8 * np.abs(reference).max())
    worst = np.abs(np.array(data["inertia_centroid_kg_m2"]) - reference).max() / np.abs(reference).max()
    print(f"{name}: V/OCCT − 1 = {data['volume_m3'] / (volume * mm**3) - 1:+.1e}, inertia {worst:.1e} of its largest")
