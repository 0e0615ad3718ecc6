"""``--shell``: a thin wall on a surface (meshtumble.core.shell, meshtumble.geometry.surfaces),
against closed forms (a polygonal tube, a cube's faces, Descartes' theorem), MuJoCo's mesh
``inertia="shell"`` and real open meshes of the corpus (tests/data/corpus/SOURCES.tsv)."""

import math
from pathlib import Path

import numpy as np
import pytest
import trimesh
from cubes import CUBE_FACES, CUBE_VERTICES
from surfacefiles import MUJOCO_RTOL, mujoco_body, open_sphere, tube

from meshtumble.api import load_part as load
from meshtumble.core.shell import area_moments, shell_bound
from meshtumble.errors import MeshtumbleError
from meshtumble.geometry import load_part
from meshtumble.massprops import analyze
from meshtumble.materials import Material
from meshtumble.requests import SurfaceMethod

CORPUS = Path(__file__).resolve().parents[1] / "data" / "corpus"


def shell_analysis(vertices, faces, thickness, density=1000.0):
    part = load((vertices, faces), units="m", surface=SurfaceMethod("shell", thickness=thickness))
    return part, analyze(part, Material("wall", density, "test")).properties


@pytest.mark.parametrize("sections", [3, 8, 64])
def test_a_polygonal_tube_has_the_closed_form_of_its_strips(sections):
    # N flat strips of width w = 2R sin(π/N) at the apothem d = R cos(π/N), length L: about the
    # tube's centre Izz = ρ t N w L (d² + w²/12); in the plane ∫x² = ∫y² (N-fold symmetry, N ≥ 3)
    radius, length, t, rho = 0.02, 0.08, 1e-3, 2700.0
    part, p = shell_analysis(*tube(radius, length, sections), t, rho)
    w, d = 2 * radius * math.sin(math.pi / sections), radius * math.cos(math.pi / sections)
    area = sections * w * length
    radial = rho * t * sections * w * length * (d * d + w * w / 12)
    mass = rho * t * area
    assert part.method == "shell" and not part.closed
    assert p.mass == pytest.approx(mass, rel=1e-12)
    np.testing.assert_allclose(p.centroid, 0.0, atol=1e-15)
    expected = np.diag([radial / 2 + mass * length**2 / 12] * 2 + [radial])
    np.testing.assert_allclose(p.inertia_centroid, expected, rtol=1e-11, atol=1e-12 * radial)


def test_a_cubes_faces_as_a_wall_bound_its_first_order_error_exactly():
    # the solid of thickness t centred on a cube's faces (side L), by Steiner's formula (the outer
    # box's rounded edges, a sharp inner box): 6L²t + (3 − 3π/4) L t² + O(t³); the edge term of
    # the bound is the second term exactly (12 edges of (t/2)² L (tan 45° − π/4)), the corners'
    # angle defects (π/2 each, 4π in all) the O(t³) term's estimate
    side, t = 0.1, 1e-3
    vertices = CUBE_VERTICES * side
    bound = shell_bound(vertices, CUBE_FACES, t)
    area = 6 * side**2
    assert bound.edges * t * area == pytest.approx((3 - 3 * math.pi / 4) * side * t**2, rel=1e-12)
    assert bound.vertices * t * area == pytest.approx(t**3 / 12 * 4 * math.pi, rel=1e-12)
    steiner = side**3 + 3 * side**2 * t + 3 * math.pi / 4 * side * t**2 + math.pi / 6 * t**3 - (side - t) ** 3
    assert abs(steiner - t * area) <= bound.total * t * area  # the true wall's difference is inside the bound
    assert bound.reach == pytest.approx(t * math.tan(math.pi / 4) / side, rel=1e-12)  # heights L over an edge


@pytest.mark.parametrize("level", [2, 4])
def test_a_spheres_curvature_term_is_descartes_4pi(level):
    # the angle defects of a closed polyhedron of genus 0 add to 4π (Descartes); for a sphere of
    # radius R the term t²/12 · 4π / A is the smooth shell's exact relative excess t²/(12R²)
    radius, t = 0.05, 2e-3
    sphere = trimesh.creation.icosphere(level, radius=radius)
    bound = shell_bound(sphere.vertices, sphere.faces, t)
    assert bound.vertices == pytest.approx(t**2 / 12 * 4 * math.pi / sphere.area, rel=1e-10)
    assert bound.vertices == pytest.approx(t**2 / (12 * radius**2), rel=0.05)


def test_a_fine_sphere_wall_tends_to_the_thin_spherical_shell():
    # closed form of a thin spherical shell: m = ρ t 4πR², I = (2/3) m R²
    radius, t, rho = 0.05, 1e-4, 7850.0
    sphere = trimesh.creation.icosphere(6, radius=radius)
    _, p = shell_analysis(sphere.vertices, sphere.faces, t, rho)
    mass = rho * t * 4 * math.pi * radius**2
    assert p.mass == pytest.approx(mass, rel=2e-4)  # the inscribed mesh's area: O(h²)
    np.testing.assert_allclose(p.principal_moments, 2 / 3 * mass * radius**2, rtol=5e-4)


def test_the_wall_is_mujocos_shell_inertia():
    # MuJoCo's inertia="shell" takes the geom's density per area: ρ t here
    vertices, faces = open_sphere()
    t, rho = 1e-3, 1000.0
    _, p = shell_analysis(vertices, faces, t, rho)
    mass, centre, tensor = mujoco_body(vertices, faces, "shell", rho * t)
    assert p.mass == pytest.approx(mass, rel=MUJOCO_RTOL)
    np.testing.assert_allclose(p.centroid, centre, rtol=0, atol=MUJOCO_RTOL * 0.05)
    np.testing.assert_allclose(p.inertia_centroid, tensor, rtol=0, atol=MUJOCO_RTOL * np.abs(tensor).max())


def test_area_moments_of_one_triangle_are_its_closed_form():
    # the right triangle (0,0), (a,0), (0,b): ∫x² dA = a³b/12, ∫xy dA = a²b²/24
    a, b = 3.0, 2.0
    moments = area_moments(np.array([[[0, 0, 0], [a, 0, 0], [0, b, 0]]], dtype=float), np.zeros(3))
    assert moments.area == pytest.approx(a * b / 2)
    np.testing.assert_allclose(moments.first, [a * a * b / 6, a * b * b / 6, 0])
    np.testing.assert_allclose(
        moments.second[:2, :2], [[a**3 * b / 12, a * a * b * b / 24], [a * a * b * b / 24, a * b**3 / 12]]
    )


def test_a_flat_sheet_has_no_error_bound_and_a_wall_too_thick_is_refused():
    sheet = load_part(CORPUS / "trimesh_plane.ply", surface=SurfaceMethod("shell", thickness=5e-4))
    assert sheet.method == "shell" and sheet.error_bound_rel == 0.0
    vertices, faces = tube(0.02, 0.08, 64)
    shell_analysis(vertices, faces, 0.039)  # the inner wall meets itself only past t/2 = R
    with pytest.raises(MeshtumbleError, match=r"not a thin wall on this surface .*reaches 1\.0"):
        shell_analysis(vertices, faces, 0.041)


@pytest.mark.parametrize("thickness", [0.0, -1e-3, math.nan, math.inf, None])
def test_a_thickness_that_is_not_a_length_is_refused(thickness):
    vertices, faces = tube(0.02, 0.08, 8)
    with pytest.raises(MeshtumbleError, match="thickness must be a positive length"):
        shell_analysis(vertices, faces, thickness)


@pytest.mark.parametrize(
    ("name", "units", "thickness"),
    [
        ("assimp_sphereWithHole.stl", "mm", 0.05e-3),  # assimp's test sphere, one hole
        ("kuka_lwr_arm_flanche.stl", "m", 0.5e-3),  # a KUKA arm's visual mesh, one hole
        ("trimesh_teapot.stl", "mm", 0.01e-3),  # trimesh's teapot, six holes
        ("mujoco_cap.obj", "m", 1e-3),  # MuJoCo's test cap, open
    ],
)
def test_real_open_meshes_as_walls_agree_with_mujoco(name, units, thickness):
    part = load_part(CORPUS / name, units, surface=SurfaceMethod("shell", thickness=thickness))
    p = analyze(part, Material("wall", 1000.0, "test")).properties
    mass, centre, tensor = mujoco_body(part.vertices, part.faces, "shell", 1000.0 * thickness)
    assert part.method == "shell" and 0 <= part.error_bound_rel < 0.05
    assert p.mass == pytest.approx(mass, rel=MUJOCO_RTOL)
    np.testing.assert_allclose(p.centroid, centre, rtol=0, atol=MUJOCO_RTOL * np.ptp(part.vertices))
    np.testing.assert_allclose(p.inertia_centroid, tensor, rtol=0, atol=MUJOCO_RTOL * np.abs(tensor).max())


def test_the_faces_windings_change_nothing():
    # a surface need not be wound consistently to be a wall: areas are unsigned, and a shared edge's
    # bend is measured with the two faces made to agree
    vertices, faces = tube(0.02, 0.08, 12)
    flipped = faces.copy()
    flipped[::3] = flipped[::3][:, [0, 2, 1]]
    t = 1e-3
    (_, p), (_, q) = shell_analysis(vertices, faces, t), shell_analysis(vertices, flipped, t)
    assert q.mass == p.mass
    np.testing.assert_allclose(q.inertia_centroid, p.inertia_centroid, rtol=0, atol=1e-14 * p.principal_moments.max())
    one, two = shell_bound(vertices, faces, t), shell_bound(vertices, flipped, t)
    assert two.edges == pytest.approx(one.edges, rel=1e-12) and one.edges > 0
    assert two.reach == pytest.approx(one.reach, rel=1e-12)
