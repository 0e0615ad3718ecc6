"""Containment of bodies by winding number, and what their windings mean.

References: cubes placed by hand (which is inside which is known by construction) and a brute-force
point-in-box check for a grid of bodies.
"""

import numpy as np
from cubes import CUBE_FACES, CUBE_VERTICES

from meshtumble.core import nesting


def cubes(placements):
    """Vertices, faces, labels and signed volumes of cubes given as (offset, size, sign)."""
    vertices, faces, volumes = [], [], []
    for k, (offset, size, sign) in enumerate(placements):
        vertices.append(CUBE_VERTICES * size + offset)
        f = CUBE_FACES + 8 * k
        faces.append(f if sign > 0 else f[:, [0, 2, 1]])
        volumes.append(sign * size**3)
    labels = np.repeat(np.arange(len(placements)), 12)
    return np.vstack(vertices), np.vstack(faces), labels, np.array(volumes)


def test_a_cavity_inside_a_solid_and_a_ball_inside_the_cavity():
    v, f, labels, vol = cubes([((0, 0, 0), 10, +1), ((2, 2, 2), 6, -1), ((4, 4, 4), 2, +1)])
    n = nesting.body_nesting(v, f, labels, 3, vol)
    assert n.parent.tolist() == [-1, 0, 1] and n.depth.tolist() == [0, 1, 2]
    w = nesting.interpret_windings(vol, n.parent)
    assert w.flip.tolist() == [False] * 3
    assert w.cavity.tolist() == [False, True, True] and not w.overlapping.any()


def test_same_winding_inside_is_an_overlapping_solid():
    v, f, labels, vol = cubes([((0, 0, 0), 10, +1), ((2, 2, 2), 6, +1)])
    n = nesting.body_nesting(v, f, labels, 2, vol)
    w = nesting.interpret_windings(vol, n.parent)
    assert w.overlapping.tolist() == [False, True] and not w.cavity.any()


def test_an_inverted_outer_body_is_flipped_with_what_it_encloses():
    v, f, labels, vol = cubes([((0, 0, 0), 10, -1), ((2, 2, 2), 6, +1), ((20, 0, 0), 1, +1)])
    n = nesting.body_nesting(v, f, labels, 3, vol)
    w = nesting.interpret_windings(vol, n.parent)
    assert w.flip.tolist() == [True, True, False]
    assert w.cavity.tolist() == [False, True, False]


def test_a_body_inside_the_box_but_outside_the_surface_is_not_nested():
    """An outer tetrahedron's box holds a small cube that lies outside the tetrahedron itself."""
    tet = np.array([[0, 0, 0], [10, 0, 0], [0, 10, 0], [0, 0, 10]], float)
    tet_faces = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    v = np.vstack([tet, CUBE_VERTICES + [7, 7, 7]])
    f = np.vstack([tet_faces, CUBE_FACES + 4])
    labels = np.repeat([0, 1], [4, 12])
    vol = np.array([1000 / 6, 1.0])
    n = nesting.body_nesting(v, f, labels, 2, vol)
    assert n.parent.tolist() == [-1, -1] and len(n.intersecting) == 0
    # a cube straddling the tetrahedron's slanted face: some of its points inside, some outside
    v[4:] = CUBE_VERTICES * 2 + [2.5, 2.5, 2.5]
    n = nesting.body_nesting(v, f, labels, 2, vol)
    assert n.parent.tolist() == [-1, -1] and n.intersecting.tolist() == [[0, 1]]


def test_a_grid_of_hollow_cubes_matches_brute_force():
    placements = []
    for k in range(60):
        offset = np.array([k % 5, (k // 5) % 4, k // 20], float) * 20
        placements.append((offset, 10, +1))
        if k % 3 == 0:
            placements.append((offset + 2, 6, -1))
    v, f, labels, vol = cubes(placements)
    n = nesting.body_nesting(v, f, labels, len(placements), vol)
    expected = [-1 if p[2] > 0 else i - 1 for i, p in enumerate(placements)]
    assert n.parent.tolist() == expected
    assert n.depth.sum() == sum(p[2] < 0 for p in placements)
