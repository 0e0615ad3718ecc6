"""Tests of ``--solid winding`` (meshtumble.geometry.surfaces, docs/open-meshes.md §5): the solid
where the winding number's magnitude is at least ½. References: the cube's closed form (a planar
hole's fan is the level set w = ½ itself), a Monte Carlo integral of the exact solid-angle winding
number (Van Oosterom and Strackee, meshtumble.core.winding.solid_angle_winding, not the octree and
not libigl), the union's result for a closed self-crossing body, trimesh's convex hull of a real
convex mesh with a hole (assimp's test sphere, tests/data/corpus/SOURCES.tsv)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import trimesh
from cubes import CUBE_FACES, CUBE_VERTICES

from meshtumble.api import load_part as load
from meshtumble.core.holes import find_holes, patch_holes
from meshtumble.core.triangles import properties_from_integrals
from meshtumble.core.winding import solid_angle_winding
from meshtumble.errors import MeshtumbleError
from meshtumble.geometry import load_part
from meshtumble.geometry.load import part_from_soup
from meshtumble.requests import SurfaceMethod

CORPUS = Path(__file__).resolve().parents[1] / "data" / "corpus"
WINDING = SurfaceMethod("winding")


def test_a_cube_less_a_face_is_the_cube():
    # the square hole is planar: its fan is the level set w = ½, so the solid is the cube (closed
    # form); the octree finds nothing beside the fan but round-off of the winding numbers next to it
    side = 0.02
    vertices = CUBE_VERTICES * side
    a, b, c = (vertices[CUBE_FACES[:, k]] for k in range(3))
    faces = CUBE_FACES[np.cross(b - a, c - a)[:, 2] <= 0]
    part = load((vertices, faces), units="m", surface=WINDING)
    p = properties_from_integrals(part.integrals)
    bound = part.error_bound_rel
    assert part.method == "winding" and 0 <= bound < 1e-3
    assert p.volume == pytest.approx(side**3, rel=bound + 1e-12)
    np.testing.assert_allclose(p.centroid, side / 2, rtol=bound + 1e-12)
    np.testing.assert_allclose(p.inertia_centroid, np.eye(3) * side**5 / 6, rtol=0, atol=(2 * bound + 1e-12) * side**5)


def _box_with_a_hole_over_an_edge():
    """A 10 mm box (subdivided) less the faces near one of its edges: a rim over two faces, not in a plane."""
    box = trimesh.creation.box([10.0, 10.0, 10.0]).subdivide().subdivide()
    c = box.triangles_center
    keep = ~((c[:, 0] > 2.0) & (c[:, 2] > 2.0) & (np.abs(c[:, 1]) < 2.6))
    return np.asarray(box.vertices), np.asarray(box.faces[keep])


def test_a_hole_over_an_edge_is_corrected_as_the_exact_winding_number_says():
    """The correction beside the fan (the winding solid less the fanned-shut one) against a Monte
    Carlo integral of the exact winding numbers of the open and the closed surface."""
    vertices, faces = _box_with_a_hole_over_an_edge()
    holes = find_holes(vertices, faces)
    assert holes.count == 1
    winding = load((vertices, faces), units="mm", surface=WINDING)
    filled = load((vertices, faces), units="mm", surface=SurfaceMethod("filled", max_hole=0.1))
    correction = (winding.integrals.volume - filled.integrals.volume) * 1e9  # mm³
    patched = patch_holes(vertices, faces, holes)
    rng = np.random.default_rng(20)
    low, high = np.array([0.0, -4.0, 0.0]), np.array([5.0, 4.0, 5.0])  # holds the fan's reach here
    points = rng.uniform(low, high, (60_000, 3))
    w_open = solid_angle_winding(vertices[faces], points)
    w_closed = solid_angle_winding(patched.vertices[patched.faces], points)
    d = (np.abs(w_open) >= 0.5).astype(float) - (np.abs(w_closed) >= 0.5)
    box = float(np.prod(high - low))
    estimate = box * d.mean()
    sigma = box * np.sqrt(np.abs(d).mean() / len(d))
    bound = winding.error_bound_rel * winding.integrals.volume * 1e9
    assert abs(estimate) > 5 * sigma  # a real correction (the level set dips below the fan): the rim is not planar
    assert abs(correction - estimate) <= bound + 5 * sigma
    assert 0 < winding.error_bound_rel < 0.02


def test_a_closed_self_crossing_body_is_its_union():
    # a bow tie: its right lobe is wound inside out (w = −1); |w| ≥ ½ takes both lobes, as --union does
    outline = np.array([[-10.0, -8.0], [6.0, 3.0], [6.0, -3.0], [-10.0, 8.0]])
    n, height = len(outline), 10.0
    corners = np.vstack([np.c_[outline, np.zeros(n)], np.c_[outline, np.full(n, height)]])
    faces = [[0, i + 1, i] for i in range(1, n - 1)] + [[n, n + i, n + i + 1] for i in range(1, n - 1)]
    faces += [f for i in range(n) for f in ([i, (i + 1) % n, n + (i + 1) % n], [i, n + (i + 1) % n, n + i])]
    soup = corners[np.array(faces)]
    named = dict(name="t", source="t.stl", units="mm", units_source="option")
    united = part_from_soup(soup.copy(), union=True, **named)
    winding = part_from_soup(soup.copy(), surface=WINDING, **named)
    assert winding.method == "winding" and winding.error_bound_rel == 0.0
    u, w = properties_from_integrals(united.integrals), properties_from_integrals(winding.integrals)
    assert w.volume == pytest.approx(u.volume, rel=1e-12)
    np.testing.assert_allclose(
        w.inertia_centroid, u.inertia_centroid, rtol=1e-12, atol=1e-12 * u.inertia_centroid.max()
    )
    with pytest.raises(MeshtumbleError, match="--strict"):
        part_from_soup(soup.copy(), surface=WINDING, strict=True, **named)


def test_a_real_convex_mesh_with_a_hole_is_its_hull_within_the_bound():
    # assimp's test sphere (one hole of 9 edges): convex, so its hull (trimesh) is the sphere whole
    part = load_part(CORPUS / "assimp_sphereWithHole.stl", surface=WINDING)
    hull = trimesh.load(CORPUS / "assimp_sphereWithHole.stl", force="mesh").convex_hull.volume * 1e-9
    assert part.method == "winding" and 0 < part.error_bound_rel < 0.01
    assert abs(part.integrals.volume - hull) <= part.error_bound_rel * part.integrals.volume


def test_a_teapot_whose_fanned_shut_surface_cannot_be_united_is_measured_by_the_octree_alone():
    """trimesh's teapot (six holes; its spout and handle pass into its body): manifold3d cannot unite
    it fanned shut, so the octree measures the whole solid, with a bound to match; the holes'
    fans (--fill-holes) give a volume inside both bounds."""
    path = CORPUS / "trimesh_teapot.stl"
    part = load_part(path, surface=WINDING)
    filled = load_part(path, surface=SurfaceMethod("filled", max_hole=0.039))
    assert part.method == "winding" and 0 < part.error_bound_rel < 0.5
    assert "the octree measures the whole solid, as cannot take the solid" in part.warnings[0]
    gap = abs(part.integrals.volume - filled.integrals.volume) / part.integrals.volume
    assert gap <= part.error_bound_rel + filled.error_bound_rel


def test_a_surface_of_holes_is_refused_naming_the_shell():
    # triangles apart from each other: each one's hole fanned shut is the triangle again (ratio 1)
    rng = np.random.default_rng(5)
    soup = rng.uniform(0, 50, (40, 1, 3)) + rng.uniform(-1, 1, (40, 3, 3))
    named = dict(name="t", source="soup.stl", units="mm", units_source="option")
    with pytest.raises(MeshtumbleError, match=r"soup\.stl: --solid winding: its 40 holes fanned shut are 1 of its own"):
        part_from_soup(soup, surface=WINDING, **named)
