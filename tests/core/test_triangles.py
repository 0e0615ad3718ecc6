"""Mass properties of triangle soups against closed forms and physical invariants.

References: the box, cylinder and sphere formulas are the textbook closed forms (e.g. Meriam &
Kraige, Engineering Mechanics: Dynamics, Table D/4); invariants follow from the definitions.
"""

import numpy as np
import pytest
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st

from meshtumble.core.inertia import parallel_axis
from meshtumble.core.triangles import (
    face_integrals,
    inertia_from_second_moments,
    mass_properties,
    properties_from_integrals,
    properties_from_totals,
    summed_integrals,
)

DENSITY = 2700.0


def box_triangles(extents):
    return np.asarray(trimesh.creation.box(extents=extents).triangles)


def box_inertia(extents, mass):
    a, b, c = extents
    return mass / 12.0 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])


def rotation(angles):
    """R = Rz·Ry·Rx for angles (rx, ry, rz) in radians."""
    rx, ry, rz = angles
    cx, sx, cy, sy, cz, sz = np.cos(rx), np.sin(rx), np.cos(ry), np.sin(ry), np.cos(rz), np.sin(rz)
    x = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    y = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    z = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return z @ y @ x


def moved(triangles, r, t):
    return triangles @ r.T + t


def test_box_closed_form():
    extents = (0.02, 0.03, 0.05)
    p = mass_properties(box_triangles(extents), DENSITY)
    volume = np.prod(extents)
    assert p.volume == pytest.approx(volume, rel=1e-14)
    assert p.area == pytest.approx(2 * (0.02 * 0.03 + 0.02 * 0.05 + 0.03 * 0.05), rel=1e-14)
    assert p.mass == pytest.approx(DENSITY * volume, rel=1e-14)
    np.testing.assert_allclose(p.centroid, 0.0, atol=1e-17)
    np.testing.assert_allclose(
        p.inertia_centroid, box_inertia(extents, p.mass), rtol=0, atol=1e-12 * p.inertia_centroid.max()
    )
    np.testing.assert_allclose(p.principal_moments, np.sort(np.diag(box_inertia(extents, p.mass))), rtol=1e-13)


def test_rotated_translated_box_has_the_rotated_tensor_with_products():
    extents = (0.02, 0.03, 0.05)
    r = rotation((0.3, -0.7, 1.1))
    t = np.array([0.11, -0.05, 0.27])
    p = mass_properties(moved(box_triangles(extents), r, t), DENSITY)
    expected = r @ box_inertia(extents, DENSITY * np.prod(extents)) @ r.T
    assert np.abs(expected - np.diag(expected.diagonal())).max() > 0.1 * expected.max()  # real products
    np.testing.assert_allclose(p.centroid, t, rtol=1e-13)
    np.testing.assert_allclose(p.inertia_centroid, expected, rtol=0, atol=1e-12 * expected.max())
    origin = expected + p.mass * (t @ t * np.eye(3) - np.outer(t, t))
    np.testing.assert_allclose(p.inertia_origin, origin, rtol=0, atol=1e-12 * origin.max())


def test_tensor_convention_products_are_minus_the_integral():
    # a box in the first octant: ∫xy dm > 0, so the tensor's Ixy must be negative
    extents = np.array([0.02, 0.03, 0.05])
    p = mass_properties(box_triangles(extents) + extents / 2, DENSITY)
    integral_xy = p.mass * (extents[0] / 2) * (extents[1] / 2)
    assert p.inertia_origin[0, 1] == pytest.approx(-integral_xy, rel=1e-12)


RADIUS, HEIGHT = 0.01, 0.04


def cylinder(n):
    return trimesh.creation.cylinder(radius=RADIUS, height=HEIGHT, sections=n).triangles


def sphere(n):
    # icosphere subdivided until about n edges around the equator (5·2^k of them)
    return trimesh.creation.icosphere(subdivisions=int(np.log2(n / 5)), radius=RADIUS).triangles


CYLINDER_MASS = DENSITY * np.pi * RADIUS**2 * HEIGHT
SPHERE_MASS = DENSITY * 4 / 3 * np.pi * RADIUS**3


@pytest.mark.parametrize(
    "maker, mass, moments",
    [
        (cylinder, CYLINDER_MASS, CYLINDER_MASS * np.array([(3 * RADIUS**2 + HEIGHT**2) / 12] * 2 + [RADIUS**2 / 2])),
        (sphere, SPHERE_MASS, np.full(3, 0.4 * SPHERE_MASS * RADIUS**2)),
    ],
)
def test_cylinder_and_sphere_converge_to_closed_form(maker, mass, moments):
    errors = []
    for n in (16, 64, 256):  # segments around the axis / the equator
        p = mass_properties(maker(n), DENSITY)
        errors.append(max(abs(p.mass / mass - 1), np.abs(p.inertia_centroid.diagonal() / moments - 1).max()))
    # second-order convergence in the segment count: each 4x refinement gains ~16x
    assert errors[0] / errors[1] > 10
    assert errors[1] / errors[2] > 10
    assert errors[2] < 1e-3


def test_far_from_origin_keeps_every_digit():
    tri = box_triangles((0.02, 0.03, 0.05)) @ rotation((0.2, 0.4, 0.6)).T
    near = mass_properties(tri, DENSITY)
    far = mass_properties(tri + np.array([10.0, -10.0, 10.0]), DENSITY)  # 1e4 mm away
    np.testing.assert_allclose(
        far.inertia_centroid, near.inertia_centroid, rtol=0, atol=1e-9 * np.abs(near.inertia_centroid).max()
    )
    np.testing.assert_allclose(far.principal_moments, near.principal_moments, rtol=1e-9)


def test_indexed_mesh_gives_the_same_as_the_soup():
    mesh = trimesh.creation.icosphere(subdivisions=3, radius=0.02)
    vertices = (mesh.vertices * [1.0, 1.5, 2.0]) @ rotation((0.3, 0.2, 0.1)).T + [0.1, 0.2, 0.3]
    soup = mass_properties(vertices[mesh.faces], DENSITY)
    reference = vertices[mesh.faces[0, 0]]
    indexed = properties_from_integrals(face_integrals(vertices, reference, faces=mesh.faces).integrals, DENSITY)
    for key, value in soup.to_dict().items():
        np.testing.assert_allclose(
            indexed.to_dict()[key], value, rtol=1e-11, atol=1e-11 * np.abs(value).max(), err_msg=key
        )


def test_inverted_winding_gives_negative_volume():
    tri = box_triangles((0.02, 0.03, 0.05))[:, ::-1]
    volume = face_integrals(tri, np.zeros(3)).integrals.volume
    assert volume == pytest.approx(-0.02 * 0.03 * 0.05)


angles = st.tuples(*[st.floats(-np.pi, np.pi)] * 3)
offsets = st.tuples(*[st.floats(-1.0, 1.0)] * 3)
extents3 = st.tuples(*[st.floats(0.005, 0.1)] * 3)


@settings(max_examples=40, deadline=None)
@given(extents=extents3, ang=angles, offset=offsets)
def test_rigid_motion_moves_tensor_as_r_i_rt(extents, ang, offset):
    base = mass_properties(box_triangles(extents) @ rotation((0.1, 0.2, 0.3)).T, DENSITY)
    r = rotation(ang)
    moved_p = mass_properties(moved(box_triangles(extents) @ rotation((0.1, 0.2, 0.3)).T, r, np.array(offset)), DENSITY)
    scale = np.abs(base.inertia_centroid).max()
    np.testing.assert_allclose(moved_p.inertia_centroid, r @ base.inertia_centroid @ r.T, rtol=0, atol=1e-11 * scale)
    np.testing.assert_allclose(moved_p.principal_moments, base.principal_moments, rtol=1e-10)
    np.testing.assert_allclose(moved_p.centroid, r @ base.centroid + offset, rtol=0, atol=1e-13)
    assert moved_p.mass == pytest.approx(base.mass, rel=1e-12)


@settings(max_examples=40, deadline=None)
@given(extents=extents3, s=st.floats(0.01, 100.0), ang=angles)
def test_scaling_multiplies_mass_by_s3_and_moments_by_s5(extents, s, ang):
    tri = box_triangles(extents) @ rotation(ang).T + 0.01
    a = mass_properties(tri, DENSITY)
    b = mass_properties(tri * s, DENSITY)
    assert b.mass == pytest.approx(a.mass * s**3, rel=1e-12)
    assert b.area == pytest.approx(a.area * s**2, rel=1e-12)
    np.testing.assert_allclose(b.principal_moments, a.principal_moments * s**5, rtol=1e-10)
    np.testing.assert_allclose(b.centroid, a.centroid * s, rtol=1e-12, atol=1e-15 * s)


@settings(max_examples=40, deadline=None)
@given(e1=extents3, e2=extents3, ang=angles)
def test_two_disjoint_bodies_add(e1, e2, ang):
    t1, t2 = np.array([-0.3, 0.0, 0.1]), np.array([0.3, 0.2, -0.1])
    b1 = moved(box_triangles(e1), rotation(ang), t1)
    b2 = moved(box_triangles(e2), rotation(ang[::-1]), t2)
    p1, p2 = mass_properties(b1, DENSITY), mass_properties(b2, DENSITY)
    # One reference point serves both bodies, so the far one (0.6 m away, ≥ 5 mm in size) loses
    # about (0.6 / 0.005)² ≈ 1.4e4 ulps to cancellation: 1e-10 relative is the honest bound.
    both = mass_properties(np.concatenate([b1, b2]), DENSITY)
    assert both.mass == pytest.approx(p1.mass + p2.mass, rel=1e-12)
    assert both.area == pytest.approx(p1.area + p2.area, rel=1e-12)
    np.testing.assert_allclose(
        both.centroid, (p1.mass * p1.centroid + p2.mass * p2.centroid) / both.mass, rtol=0, atol=1e-10 * 0.3
    )
    np.testing.assert_allclose(
        both.inertia_origin,
        p1.inertia_origin + p2.inertia_origin,
        rtol=0,
        atol=1e-10 * np.abs(both.inertia_origin).max(),
    )


@settings(max_examples=40, deadline=None)
@given(extents=extents3, ang=angles, offset=st.tuples(*[st.floats(-0.1, 0.1)] * 3))
def test_parallel_axis_between_origin_and_centroid(extents, ang, offset):
    # the direct integration about the origin is the less accurate side: it loses
    # (distance / size)² ulps to cancellation, so parts stay within 0.1 m of the origin here
    tri = moved(box_triangles(extents), rotation(ang), np.array(offset))
    p = mass_properties(tri, DENSITY)
    # independent path: integrate about the origin directly
    second = face_integrals(tri, np.zeros(3)).integrals.second
    direct = inertia_from_second_moments(DENSITY * second)
    scale = np.abs(direct).max()
    np.testing.assert_allclose(p.inertia_origin, direct, rtol=0, atol=1e-10 * scale)
    np.testing.assert_allclose(
        parallel_axis(p.inertia_centroid, p.mass, p.centroid), direct, rtol=0, atol=1e-10 * scale
    )


def test_face_pass_of_a_float32_soup_equals_the_indexed_mesh_scaled():
    from meshtumble.core import mesh as meshes

    ico = trimesh.creation.icosphere(subdivisions=3, radius=20.0)  # mm
    soup = ((ico.vertices @ rotation((0.3, 0.2, 0.1)).T + [100.0, -40.0, 7.0])[ico.faces]).astype(np.float32)
    soup = np.concatenate([soup[:1, [0, 0, 1]], soup])  # and one zero-area face
    welded = meshes.weld(soup)
    vertices, faces = welded.vertices, welded.faces
    metres = vertices.astype(np.float64) * 1e-3
    reference = 0.5 * (metres.min(0) + metres.max(0))
    from_soup = face_integrals(soup, reference, scale=1e-3, tetra_volumes=True, zero_area=True)
    indexed = face_integrals(metres, reference, faces=faces, tetra_volumes=True, zero_area=True)
    np.testing.assert_array_equal(from_soup.tetra_volumes, indexed.tetra_volumes)  # same corners, bitwise
    np.testing.assert_array_equal(from_soup.zero_area, indexed.zero_area)
    assert from_soup.zero_area[0] and from_soup.zero_area.sum() == 1 and from_soup.tetra_volumes[0] == 0
    for key in ("area", "volume", "first", "second"):
        np.testing.assert_array_equal(getattr(from_soup.integrals, key), getattr(indexed.integrals, key))
    # the chunking changes only the order of the sums
    chunked = face_integrals(soup, reference, scale=1e-3, chunk=37).integrals
    size, volume = 0.02, from_soup.integrals.volume
    for key, scale in (("area", size**2), ("volume", volume), ("first", volume * size), ("second", volume * size**2)):
        np.testing.assert_allclose(getattr(chunked, key), getattr(from_soup.integrals, key), rtol=0, atol=1e-13 * scale)
    # against independent per-face formulas: (b − a) × (c − a) and (a − reference) · that / 6
    a, b, c = (metres[faces[:, k]] for k in range(3))
    doubled = np.cross(b - a, c - a)
    np.testing.assert_allclose(from_soup.vector_area, 0.5 * doubled.sum(axis=0), rtol=0, atol=1e-18)
    np.testing.assert_allclose(
        from_soup.tetra_volumes / 6, np.einsum("fi,fi->f", a - reference, doubled) / 6, rtol=1e-12
    )
    p = properties_from_integrals(face_integrals(metres, metres[faces[0, 0]], faces=faces).integrals, DENSITY)
    assert from_soup.integrals.volume == pytest.approx(p.volume, rel=1e-13)
    assert from_soup.integrals.area == pytest.approx(p.area, rel=1e-13)


def test_reversed_integrals_are_those_of_the_reversed_surface():
    tri = box_triangles((0.02, 0.03, 0.05)) + [0.1, 0.2, 0.3]
    forward = face_integrals(tri, np.array([0.1, 0.2, 0.3])).integrals
    backward = face_integrals(tri[:, ::-1], np.array([0.1, 0.2, 0.3])).integrals
    reversed_ = forward.reversed()
    assert reversed_.area == backward.area and reversed_.volume == pytest.approx(backward.volume, rel=1e-15)
    np.testing.assert_allclose(reversed_.second, backward.second, rtol=0, atol=1e-14 * np.abs(backward.second).max())


def test_properties_from_totals_are_those_of_the_integrals():
    triangles = box_triangles((0.3, 0.2, 0.1)) + [1.0, 2.0, 3.0]
    integrals = face_integrals(triangles, triangles[0, 0]).integrals
    single = properties_from_integrals(integrals, DENSITY)
    mass = DENSITY * 0.3 * 0.2 * 0.1
    totals = properties_from_totals(
        mass, 0.006, integrals.area, np.array([1.0, 2.0, 3.0]), box_inertia((0.3, 0.2, 0.1), mass)
    )
    assert totals.density == pytest.approx(DENSITY)  # mass / volume when no density is given
    for key, value in single.to_dict().items():
        atol = 1e-9 if key.endswith("deg") else 1e-15  # degrees: round-off about 0
        np.testing.assert_allclose(totals.to_dict()[key], value, rtol=1e-9, atol=atol, err_msg=key)


def test_summed_integrals_are_those_of_the_merged_surface():
    first = box_triangles((0.3, 0.2, 0.1)) + [1.0, 0.0, 0.0]
    second = box_triangles((0.1, 0.1, 0.4)) + [-2.0, 1.0, 0.5]
    parts = [face_integrals(first, first[0, 0]).integrals, face_integrals(second, second[3, 1]).integrals]
    summed = summed_integrals(parts)
    merged = face_integrals(np.concatenate([first, second]), parts[0].reference).integrals
    np.testing.assert_allclose(summed.reference, merged.reference)
    assert summed.area == pytest.approx(merged.area) and summed.volume == pytest.approx(merged.volume)
    np.testing.assert_allclose(summed.first, merged.first, rtol=1e-12)
    np.testing.assert_allclose(summed.second, merged.second, rtol=1e-12)
