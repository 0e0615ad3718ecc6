"""``--hull``: the convex hull's mass properties (meshtumble.core.hull, meshtumble.geometry.surfaces),
against trimesh's convex hull, MuJoCo's mesh ``inertia="convex"``, a closed form, and real open
meshes of the corpus (tests/data/corpus/SOURCES.tsv)."""

from pathlib import Path

import numpy as np
import pytest
import trimesh
from surfacefiles import MUJOCO_RTOL, mujoco_body, open_sphere

from meshtumble.api import load_part as load
from meshtumble.core.hull import convex_hull
from meshtumble.errors import MeshtumbleError
from meshtumble.geometry import load_part
from meshtumble.massprops import analyze
from meshtumble.materials import Material
from meshtumble.requests import SurfaceMethod

CORPUS = Path(__file__).resolve().parents[1] / "data" / "corpus"
HULL = SurfaceMethod("hull")
STEEL = Material("steel", 7850.0, "test")


def trimesh_hull(vertices):
    """trimesh's convex hull's (volume, centre of mass, inertia tensor about it) at unit density."""
    hull = trimesh.Trimesh(vertices).convex_hull
    return hull.volume, hull.center_mass, hull.moment_inertia


@pytest.mark.parametrize("seed", range(4))
def test_the_hull_of_random_points_is_trimeshs(seed):
    points = np.random.default_rng(seed).normal(size=(300, 3)) * [0.03, 0.02, 0.01] + [0.5, -0.2, 0.1]
    faces = np.arange(len(points) // 3 * 3).reshape(-1, 3)  # a soup of triangles, no surface at all
    part = load((points, faces), units="m", surface=HULL)
    p = analyze(part, Material("unit", 1.0, "test")).properties
    volume, centre, tensor = trimesh_hull(points)
    assert part.method == "hull" and part.closed and part.error_bound_rel is None
    assert p.volume == pytest.approx(volume, rel=1e-12)
    np.testing.assert_allclose(p.centroid, centre, rtol=0, atol=1e-14)
    np.testing.assert_allclose(p.inertia_centroid, tensor, rtol=0, atol=1e-11 * np.abs(tensor).max())


def test_the_hull_is_mujocos_convex_inertia():
    vertices, faces = open_sphere()
    p = analyze(load((vertices, faces), units="m", surface=HULL), STEEL).properties
    mass, centre, tensor = mujoco_body(vertices, faces, "convex", STEEL.density)
    assert p.mass == pytest.approx(mass, rel=MUJOCO_RTOL)
    np.testing.assert_allclose(p.centroid, centre, rtol=0, atol=MUJOCO_RTOL * 0.05)
    np.testing.assert_allclose(p.inertia_centroid, tensor, rtol=0, atol=MUJOCO_RTOL * np.abs(tensor).max())


def l_prism(a: float, b: float, height: float) -> tuple[np.ndarray, np.ndarray]:
    """A closed prism on the L of an a × a square less its b × b corner: (vertices, faces)."""
    outline = np.array([[0, 0], [a, 0], [a, a - b], [a - b, a - b], [a - b, a], [0, a]], dtype=float)
    fan = np.array([[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 5]])  # the L is star-shaped from its corner 0
    mesh = trimesh.creation.extrude_triangulation(outline, fan, height)
    return mesh.vertices, mesh.faces


def test_the_error_bound_of_a_closed_surface_is_the_volume_the_hull_adds():
    # the hull of the L is the square less half the missing corner: (a² − b²/2) h against (a² − b²) h
    a, b, h = 0.02, 0.01, 0.005
    part = load(l_prism(a, b, h), units="m", surface=HULL)
    assert part.integrals.volume == pytest.approx((a * a - b * b / 2) * h, rel=1e-12)
    assert part.error_bound_rel == pytest.approx((b * b / 2) / (a * a - b * b), rel=1e-12)
    box = trimesh.creation.box((a, a, h))
    convex = load((box.vertices, box.faces), units="m", surface=HULL)
    assert convex.error_bound_rel == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize(
    ("name", "units", "bounded"),
    [
        ("trimesh_teapot.stl", "mm", True),  # trimesh's teapot, six holes
        ("assimp_sphereWithHole.stl", "mm", True),  # assimp's test sphere, one small hole
        ("kuka_lwr_arm_flanche.stl", "m", False),  # a KUKA arm's visual mesh: a cup, open across its width
        ("mujoco_forearm_0.obj", "mm", False),  # MuJoCo's test forearm, open across its width
    ],
)
def test_real_open_meshes_hulls_agree_with_mujoco_and_trimesh(name, units, bounded):
    part = load_part(CORPUS / name, units, surface=HULL)
    p = analyze(part, STEEL).properties
    source = trimesh.load(CORPUS / name, force="mesh")
    volume, centre, tensor = trimesh_hull(source.vertices * (1e-3 if units == "mm" else 1.0))
    # open: the hull's excess over the surface with its holes fanned shut (what --fill-holes makes of
    # it), unless the holes are half its area or more
    assert part.method == "hull"
    if bounded:
        filled = load_part(CORPUS / name, units, surface=SurfaceMethod("filled", max_hole=1e3))
        assert "with its holes fanned shut added" in part.warnings[0]
        assert part.error_bound_rel == pytest.approx(part.integrals.volume / filled.integrals.volume - 1, rel=1e-9)
        assert part.error_bound_rel >= 0
    else:
        assert part.error_bound_rel is None and "its own volume is not known" in part.warnings[0]
        said = analyze(part, STEEL).to_dict()
        assert "error_bound_rel" in said and said["error_bound_rel"] is None  # said, as not known
    assert p.volume == pytest.approx(volume, rel=1e-9)
    np.testing.assert_allclose(p.centroid, centre, rtol=0, atol=1e-9 * np.ptp(part.vertices))
    np.testing.assert_allclose(
        p.inertia_centroid, tensor * STEEL.density, rtol=0, atol=1e-9 * np.abs(tensor).max() * STEEL.density
    )
    mass, centre, tensor = mujoco_body(part.vertices, part.faces, "convex", STEEL.density)
    assert p.mass == pytest.approx(mass, rel=MUJOCO_RTOL)
    np.testing.assert_allclose(p.inertia_centroid, tensor, rtol=0, atol=MUJOCO_RTOL * np.abs(tensor).max())


def test_points_in_one_plane_have_no_hull():
    assert convex_hull(np.random.default_rng(0).normal(size=(50, 3)) * [1, 1, 0]) is None
    assert convex_hull(np.eye(3)) is None
    with pytest.raises(MeshtumbleError, match=r"trimesh_plane\.ply: --hull: its vertices lie in one plane"):
        load_part(CORPUS / "trimesh_plane.ply", surface=HULL)


def test_hull_with_union_or_on_a_built_in_shape_is_refused():
    with pytest.raises(MeshtumbleError, match="--union and --hull are two ways to make the solid: choose one"):
        load_part(CORPUS / "trimesh_teapot.stl", union=True, surface=HULL)
    with pytest.raises(MeshtumbleError, match="t-handle: --hull applies to files, not to a built-in shape"):
        load_part("t-handle", surface=HULL)
