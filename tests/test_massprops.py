"""The mass-properties stage: physical validity of the result, what the report says of units, and
boxes (offset, sheared, turned) against closed forms derived in the tests."""

import dataclasses

import numpy as np
import pytest
import trimesh
from cubes import CUBE_FACES, CUBE_VERTICES

from meshtumble.errors import MeshtumbleError
from meshtumble.geometry import load_part
from meshtumble.massprops import analyze, displayed_tensor
from meshtumble.materials import find_material, resolve_material
from meshtumble.report import analysis_report

STEEL = find_material("steel")


def bowtie_prism(right, left, length):
    """A prism over the self-intersecting quadrilateral (-xl, hl), (xr, -hr), (xr, hr), (-xl, -hl), mm.

    Its diagonals cross at the origin: the right lobe is wound outwards, the left one inwards,
    so the closed, edge-paired surface has a positive total volume but a negative-density lobe.
    """
    (xr, hr), (xl, hl) = right, left
    polygon = [(-xl, hl), (xr, -hr), (xr, hr), (-xl, -hl)]
    vertices = np.array([[x, y, z] for z in (0.0, length) for x, y in polygon])
    faces = [(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7)]
    for i in range(4):
        j = (i + 1) % 4
        faces += [(i, j, j + 4), (i, j + 4, i + 4)]
    return vertices, np.array(faces)


def write_ascii_stl(path, vertices, faces):
    lines = ["solid bowtie"]
    for triangle in vertices[faces]:
        lines += [
            "facet normal 0 0 0",
            "outer loop",
            *(f"vertex {float(x)!r} {float(y)!r} {float(z)!r}" for x, y, z in triangle),
            "endloop",
            "endfacet",
        ]
    path.write_text("\n".join(lines + ["endsolid bowtie"]) + "\n")
    return path


@pytest.mark.parametrize(
    "right, left, length, violated",
    [
        ((20, 20), (10, 10), 5, "I1 > 0 violated"),  # trimesh: two negative moments
        ((10, 10), (5, 3), 10, "I1 + I2 ≥ I3 violated"),  # trimesh: positive, but I1 + I2 < I3
    ],
)
def test_self_intersecting_surface_is_refused(tmp_path, right, left, length, violated):
    vertices, faces = bowtie_prism(right, left, length)
    # trimesh's integrals (Eberly's, an independent implementation) of the same surface
    reference = trimesh.Trimesh(vertices, faces, process=False)
    assert reference.volume > 0
    moments = np.linalg.eigvalsh(reference.moment_inertia)
    assert (moments[0] <= 0) == (violated == "I1 > 0 violated")
    assert moments[0] + moments[1] < moments[2]
    path = write_ascii_stl(tmp_path / "bowtie.stl", vertices, faces)
    part = load_part(path, units="mm")
    assert part.closed and part.bodies == 1  # the mesh checks cannot see it: it is edge-paired
    with pytest.raises(MeshtumbleError) as info:
        analyze(part, STEEL)
    message = str(info.value)
    assert message.startswith(f"{path}: not a physically valid solid: principal moments I1, I2, I3 = ")
    assert f"kg·m² ({violated}); the surface probably intersects itself" in message
    assert "\n" not in message


def test_a_thin_plate_at_the_triangle_inequality_is_accepted(tmp_path):
    """A 100 × 100 × 0.01 mm plate: I1 + I2 − I3 = 2·m·t²/12, 2e-8 of I3, far above round-off."""
    plate = trimesh.creation.box(extents=(100.0, 100.0, 0.01))
    path = tmp_path / "plate.stl"
    plate.export(path)
    analysis = analyze(load_part(path, units="mm"), STEEL)
    i1, i2, i3 = analysis.properties.principal_moments
    mass = analysis.properties.mass
    assert i1 + i2 - i3 == pytest.approx(2 * mass * (0.01e-3) ** 2 / 12, rel=1e-3)


@pytest.mark.parametrize(
    "source, label", [("default", "(default)"), ("file", "(from the file)"), ("option", "(--units)")]
)
def test_report_and_json_say_where_the_length_unit_came_from(source, label):
    part = dataclasses.replace(load_part("t-handle", segments=16), units_source=source)
    analysis = analyze(part, STEEL)
    first = analysis_report(analysis).splitlines()[0]
    assert first.endswith(f"(built-in; lengths in mm {label})")
    data = analysis.to_dict()
    assert data["units"] == "mm" and data["units_source"] == source


@pytest.mark.parametrize(
    "moments, expected",
    [
        ((1.0, 2.0, 3.0), ("asymmetric", None)),
        ((1.0, 1.0 + 5e-9, 1.94), ("axisymmetric", 2)),  # a torus: the symmetry axis is the max
        ((2e-3, 1.0, 1.0 + 3e-8), ("axisymmetric", 0)),  # a rod: the symmetry axis is the min
        ((1.0, 1.0 + 3e-8, 1.0 + 7e-8), ("spherical", None)),  # a cube
        ((1.0, 1.0 + 2e-6, 1.0 + 2e-6 + 3e-7), ("axisymmetric", 0)),  # a chain: the closer pair is equal
        ((1.0, 1.0 + 2e-6, 3.0), ("asymmetric", None)),  # 2e-6 apart: beyond the 1e-6 default
    ],
)
def test_symmetry_within_the_default_tolerance(moments, expected):
    from meshtumble.core.inertia import classify_symmetry
    from meshtumble.core.tolerances import SYMMETRY_RTOL

    assert classify_symmetry(moments, SYMMETRY_RTOL) == expected


def test_analysis_of_the_t_handle_is_asymmetric_unless_the_tolerance_is_huge():
    part = load_part("t-handle", segments=16)
    assert analyze(part, STEEL).symmetry == "asymmetric"
    assert analyze(part, STEEL).to_dict()["symmetry_tolerance"] == 1e-6
    with pytest.raises(MeshtumbleError, match="--symmetry-tol"):
        analyze(part, STEEL, symmetry_tol=0.5)


# ------------------------------------------------------------------------------------------
# closed forms: boxes whose corners are whole millimetres (exact in an STL's float32), 1000 kg/m³


def box_analysis(path, corners_mm):
    """The analysis of the unit cube's faces moved to ``corners_mm`` (8, 3), written as binary STL."""
    trimesh.Trimesh(np.asarray(corners_mm, float), CUBE_FACES, process=False).export(path)
    return analyze(load_part(path, units="mm"), resolve_material(None, "1000 kg/m^3"))


def test_a_box_off_the_origin_obeys_the_parallel_axis_theorem(tmp_path):
    """A 20 × 30 × 50 mm box with its low corner at (7, −20, 3) mm (centroid (17, −5, 28) mm). About
    its centroid the tensor is m/12 · diag(b² + c², a² + c², a² + b²); about the origin
    I_O = I_G + m (|c|² E − c cᵀ), so that the tensor products there are −m cx cy, −m cy cz, −m cx cz."""
    low, edges = np.array([7.0, -20.0, 3.0]), np.array([20.0, 30.0, 50.0])
    p = box_analysis(tmp_path / "box.stl", CUBE_VERTICES * edges + low).properties
    a, b, c = edges * 1e-3  # m
    mass = 1000.0 * a * b * c
    centroid = (low + edges / 2) * 1e-3
    at_cog = mass / 12 * np.diag([b**2 + c**2, a**2 + c**2, a**2 + b**2])
    cx, cy, cz = centroid
    at_origin = at_cog + mass * np.array(
        [
            [cy**2 + cz**2, -cx * cy, -cx * cz],
            [-cx * cy, cx**2 + cz**2, -cy * cz],
            [-cx * cz, -cy * cz, cx**2 + cy**2],
        ]
    )
    assert p.mass == pytest.approx(mass, rel=1e-12) and p.density == 1000.0
    assert p.volume == pytest.approx(a * b * c, rel=1e-12)
    assert p.area == pytest.approx(2 * (a * b + b * c + a * c), rel=1e-12)
    np.testing.assert_allclose(p.centroid, centroid, rtol=1e-12)
    np.testing.assert_allclose(p.inertia_centroid, at_cog, rtol=1e-10, atol=1e-12 * at_cog.max())
    np.testing.assert_allclose(p.inertia_origin, at_origin, rtol=1e-10, atol=1e-12 * at_origin.max())
    assert p.inertia_origin[0, 1] == pytest.approx(-mass * cx * cy, rel=1e-10)
    assert p.inertia_origin[0, 1] > 0 and p.inertia_origin[1, 2] > 0 > p.inertia_origin[0, 2]  # cy < 0 < cx, cz
    np.testing.assert_allclose(p.principal_moments, np.sort(np.diag(at_cog)), rtol=1e-10)
    np.testing.assert_allclose(p.radii_of_gyration, np.sqrt(np.sort(np.diag(at_cog)) / mass), rtol=1e-10)
    np.testing.assert_allclose(p.inventor_moments, np.diag(at_cog), rtol=1e-10)  # axes nearest x, y, z
    np.testing.assert_allclose(p.rotation_to_principal_deg, 0.0, atol=1e-6)
    # ascending: z (a² + b²), y (a² + c²), x (b² + c²); rows are the axes, right-handed
    np.testing.assert_allclose(np.abs(p.principal_axes), np.eye(3)[[2, 1, 0]], atol=1e-12)
    assert np.linalg.det(p.principal_axes) == pytest.approx(1.0)


def test_the_tensor_convention_on_a_sheared_box(tmp_path):
    """The box |x| ≤ a/2, |y| ≤ b/2, |z| ≤ c/2 sheared by x → x + s·y (volume kept). With x' = x + s y:
    ∫x'y' dm = s ∫y² dm = s m b²/12, so the tensor product is Ixy = −∫x'y' dm = −s m b²/12;
    ∫x'² dm = m (a² + s² b²)/12. The slanted faces have area b c √(1 + s²)."""
    a, b, c, s = 20.0, 10.0, 8.0, 1.0  # mm, and the shear
    box = (CUBE_VERTICES - 0.5) * [a, b, c]
    corners = box + np.outer(box[:, 1], [s, 0, 0])  # whole millimetres
    p = box_analysis(tmp_path / "sheared.stl", corners).properties
    a, b, c = a * 1e-3, b * 1e-3, c * 1e-3
    mass = 1000.0 * a * b * c
    xx, yy, zz = mass * (a**2 + s**2 * b**2) / 12, mass * b**2 / 12, mass * c**2 / 12  # ∫x'², ∫y², ∫z² dm
    xy = s * mass * b**2 / 12  # ∫x'y' dm
    expected = np.array([[yy + zz, -xy, 0.0], [-xy, xx + zz, 0.0], [0.0, 0.0, xx + yy]])
    assert p.mass == pytest.approx(mass, rel=1e-12)
    assert p.area == pytest.approx(2 * a * b + 2 * a * c + 2 * b * c * np.sqrt(1 + s**2), rel=1e-12)
    np.testing.assert_allclose(p.centroid, 0.0, atol=1e-15)
    np.testing.assert_allclose(p.inertia_centroid, expected, rtol=1e-10, atol=1e-12 * expected.max())
    assert p.inertia_centroid[0, 1] < 0  # ∫x'y' > 0 for a positive shear: the tensor product is negative
    np.testing.assert_allclose(p.principal_moments, np.linalg.eigvalsh(expected), rtol=1e-10)
    shown = displayed_tensor(p.inertia_centroid, "positive")
    assert shown[0, 1] == pytest.approx(xy, rel=1e-10) and shown[1, 0] == pytest.approx(xy, rel=1e-10)
    np.testing.assert_array_equal(np.diag(shown), np.diag(p.inertia_centroid))
    np.testing.assert_array_equal(displayed_tensor(p.inertia_centroid, "tensor"), p.inertia_centroid)


def test_a_turned_box_has_the_turned_tensor_and_axes(tmp_path):
    """A 10 × 20 × 30 mm box turned about z by θ (cos θ = 4/5, sin θ = 3/5): its edges lie along
    u = (4, 3, 0)/5, v = (−3, 4, 0)/5 and z, so the tensor about the CoG is
    A u uᵀ + B v vᵀ + C z zᵀ with A = m (b² + c²)/12 ... (A about u), and the principal axes are
    ±z, ±v, ±u (ascending), right-handed."""
    u, v, z = np.array([4.0, 3.0, 0.0]) / 5, np.array([-3.0, 4.0, 0.0]) / 5, np.array([0.0, 0.0, 1.0])
    corners = [(2 * x - 1) * 5 * u + (2 * y - 1) * 10 * v + w * 30 * z for x, y, w in CUBE_VERTICES]
    p = box_analysis(tmp_path / "turned.stl", np.round(corners)).properties
    ea, eb, ec = 10e-3, 20e-3, 30e-3
    mass = 1000.0 * ea * eb * ec
    moments = mass / 12 * np.array([eb**2 + ec**2, ea**2 + ec**2, ea**2 + eb**2])  # about u, v, z
    expected = sum(m * np.outer(axis, axis) for m, axis in zip(moments, (u, v, z)))
    assert expected[0, 1] == pytest.approx(12 * (moments[0] - moments[1]) / 25)  # tensor Ixy = 12 (A − B)/25
    np.testing.assert_allclose(p.centroid, [0.0, 0.0, 15e-3], atol=1e-15)
    np.testing.assert_allclose(p.inertia_centroid, expected, rtol=1e-10, atol=1e-12 * expected.max())
    np.testing.assert_allclose(p.principal_moments, np.sort(moments), rtol=1e-10)
    for row, axis in zip(p.principal_axes, (z, v, u)):
        assert abs(row @ axis) == pytest.approx(1.0, abs=1e-12)
    assert np.linalg.det(p.principal_axes) == pytest.approx(1.0)
    np.testing.assert_allclose(p.inventor_moments, moments, rtol=1e-10)  # I1 about u, nearest x
    np.testing.assert_allclose(p.rotation_to_principal_deg, [0.0, 0.0, np.degrees(np.arctan2(3, 4))], atol=1e-9)
    # and trimesh (Eberly's integrals) agrees on the same mesh
    reference = trimesh.Trimesh(np.round(corners) * 1e-3, CUBE_FACES, process=False)
    reference.density = 1000.0
    np.testing.assert_allclose(p.inertia_centroid, reference.moment_inertia, rtol=1e-9, atol=1e-12 * expected.max())
