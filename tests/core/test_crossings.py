"""Tests of meshtumble.core.predicates, .boxpairs and .crossings: exact signs, every overlapping box
pair, crossing told from touching."""

from fractions import Fraction

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from meshtumble.core.boxpairs import overlapping_pairs
from meshtumble.core.crossings import APART, CROSS, TOUCH, classify_neighbours, classify_pairs, find_crossings
from meshtumble.core.predicates import orient2d, orient3d


def _exact_sign(a, b, c, d) -> int:
    """det[b − a, c − a, d − a] in fractions: the reference."""
    fa, fb, fc, fd = ([Fraction(float(x)) for x in p] for p in (a, b, c, d))
    u = [fb[i] - fa[i] for i in range(3)]
    v = [fc[i] - fa[i] for i in range(3)]
    w = [fd[i] - fa[i] for i in range(3)]
    det = u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0])
    return (det > 0) - (det < 0)


def test_orient3d_is_exact_on_nearly_coplanar_points():
    rng = np.random.default_rng(7)
    a, b, c = rng.integers(-1000, 1000, size=(3, 3000, 3)) * 2.0**-10
    s, t = rng.integers(-3, 4, size=(2, 3000, 1))
    d = a + s * (b - a) + t * (c - a)  # on the plane abc exactly (small dyadic numbers)
    d[1::3] = np.nextafter(d[1::3], np.inf)  # off it by an ulp
    d[2::3] = d[2::3] * (1 + 1e-15)  # off it by rounding noise
    signs = orient3d(a, b, c, d)
    assert [int(x) for x in signs] == [_exact_sign(*p) for p in zip(a, b, c, d)]
    assert 0 < np.count_nonzero(signs == 0) < len(signs)  # both kinds were decided


def test_orient2d_is_exact_on_collinear_points():
    a = np.array([[0.1, 0.1]] * 3)
    b = np.array([[0.3, 0.3]] * 3)
    c = np.array([[0.7, 0.7], [0.7, np.nextafter(0.7, 1)], [0.7, np.nextafter(0.7, 0)]])
    assert orient2d(a, b, c).tolist() == [0, 1, -1]


@settings(deadline=None, max_examples=40)  # each example unites meshes: time varies, never a result
@given(st.integers(0, 2**32 - 1), st.integers(2, 300))
def test_every_overlapping_box_pair_is_found_once(seed, count):
    rng = np.random.default_rng(seed)
    low = rng.integers(0, 20, size=(count, 3)).astype(float)  # integer corners: many exact touches
    high = low + rng.integers(0, 4, size=(count, 3))
    first, second = overlapping_pairs(low, high)
    found = set(zip(first.tolist(), second.tolist()))
    assert len(found) == len(first)
    i, j = np.triu_indices(count, 1)
    meet = np.all((low[i] <= high[j]) & (low[j] <= high[i]), axis=1)
    assert found == set(zip(i[meet].tolist(), j[meet].tolist()))


def _segment_overlap(p, q) -> bool:
    """Float reference in general position: the segments of the common line inside p and q overlap."""

    def cut(tri, other):
        normal = np.cross(other[1] - other[0], other[2] - other[0])
        d = (tri - other[0]) @ normal
        return [
            tri[a] + d[a] / (d[a] - d[(a + 1) % 3]) * (tri[(a + 1) % 3] - tri[a])
            for a in range(3)
            if d[a] * d[(a + 1) % 3] < 0
        ]

    a, b = cut(p, q), cut(q, p)
    if len(a) < 2 or len(b) < 2:
        return False
    line = np.cross(np.cross(p[1] - p[0], p[2] - p[0]), np.cross(q[1] - q[0], q[2] - q[0]))
    ia, ib = sorted(x @ line for x in a), sorted(x @ line for x in b)
    return max(ia[0], ib[0]) < min(ia[1], ib[1])


def _beyond_shared_corner(p, q) -> bool:
    """Float reference: triangles sharing corner 0 meet along a segment that leaves it (their far
    edges cross the other's plane on the same side of the corner)."""
    corner = p[0]
    normal_p, normal_q = np.cross(p[1] - corner, p[2] - corner), np.cross(q[1] - corner, q[2] - corner)
    d, e = (p[1:] - corner) @ normal_q, (q[1:] - corner) @ normal_p
    if d[0] * d[1] >= 0 or e[0] * e[1] >= 0:
        return False
    x = p[1] + d[0] / (d[0] - d[1]) * (p[2] - p[1])
    y = q[1] + e[0] / (e[0] - e[1]) * (q[2] - q[1])
    return bool((x - corner) @ (y - corner) > 0)


def test_pairs_in_general_position_cross_as_the_float_construction_says():
    rng = np.random.default_rng(3)
    p, q = rng.normal(size=(2, 4000, 3, 3))
    kinds = classify_pairs(p, q)
    assert set(kinds.tolist()) <= {APART, CROSS}
    assert [k == CROSS for k in kinds] == [_segment_overlap(a, b) for a, b in zip(p, q)]
    # neighbours sharing corner 0
    q[:, 0] = p[:, 0]
    shared = classify_neighbours(p, q)
    assert [k == CROSS for k in shared] == [_beyond_shared_corner(a, b) for a, b in zip(p, q)]
    assert 0 < np.count_nonzero(shared == CROSS) < len(p)


def test_touching_is_told_from_crossing_exactly():
    face = np.array([[0.0, 0, 0], [4, 0, 0], [0, 4, 0]])
    cases = {
        "corner on the face, the rest above": ([[1, 1, 0], [1, 1, 3], [2, 1, 3]], TOUCH),
        "edge on the face": ([[1, 1, 0], [2, 1, 0], [1, 1, 3]], TOUCH),
        "through the face": ([[1, 1, -1], [1, 1, 3], [2, 1, 3]], CROSS),
        "through the face's edge only": ([[2, 0, -1], [2, 0, 1], [2, -1, 0]], TOUCH),
        "coplanar, overlapping": ([[1, 1, 0], [3, 0, 0], [1, 2, 0]], TOUCH),
        "coplanar, apart": ([[5, 5, 0], [6, 5, 0], [5, 6, 0]], APART),
        "above": ([[1, 1, 1], [3, 0, 1], [1, 2, 1]], APART),
    }
    q = np.array([c for c, _ in cases.values()], dtype=float)
    p = np.broadcast_to(face, q.shape).copy()
    assert dict(zip(cases, classify_pairs(p, q).tolist())) == {k: v for k, (_, v) in cases.items()}


def test_a_closed_surface_does_not_cross_itself():
    import trimesh

    sphere = trimesh.creation.icosphere(subdivisions=3)
    found = find_crossings(np.asarray(sphere.vertices), np.asarray(sphere.faces))
    assert len(found.crossing) == 0 and len(found.touching) == 0
    assert found.candidates >= len(sphere.faces)  # the neighbours' boxes overlap
