"""The tolerance weld: close groups, vertex merging, T-junction splitting.

References: brute force (the connected components of every pair's distance) and hand-made edges.
"""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.sparse.csgraph import connected_components

from meshtumble.core import topology, weld


def brute_groups(points, tolerance):
    d = np.linalg.norm(points[:, None] - points[None], axis=-1) <= tolerance
    return connected_components(d.astype(np.int8), directed=False)[1]


def same_partition(a, b):
    return len(set(zip(a, b))) == len(set(a)) == len(set(b))


@settings(max_examples=80, deadline=None)
@given(st.integers(2, 80), st.floats(1e-6, 1e-1), st.integers(0, 2**31), st.sampled_from([1.0, 1e3, -7.5e4]))
def test_close_groups_are_the_components_of_the_distance_graph(n, tolerance, seed, shift):
    rng = np.random.default_rng(seed)
    points = rng.random((n, 3)) * rng.choice([tolerance, 10 * tolerance, 1.0])
    near = points[: n // 2] + rng.normal(0.0, tolerance / 3, (n // 2, 3))
    points = np.vstack([points, near, np.repeat(points[:1], 5, axis=0) + 1e-18])
    reference = brute_groups(points, tolerance)
    assert same_partition(weld.close_groups(points, tolerance), reference)
    # where no pair sits within round-off of the tolerance, the groups do not depend on position
    d = np.linalg.norm(points[:, None] - points[None], axis=-1)
    if not np.any(np.abs(d - tolerance) < 1e-9 * (1 + abs(shift))):
        assert same_partition(weld.close_groups(points + shift, tolerance), reference)


def test_close_groups_straddling_a_cell_and_a_dense_cluster():
    tolerance = 1e-3
    # two points 0.9 tolerance apart on either side of every cell boundary, and 500 points 1e-15 apart
    a = np.array([[0.5e-3 - 0.45e-3, 0.0, 0.0], [0.5e-3 + 0.45e-3, 0.0, 0.0]])
    cluster = np.array([[1.0, 1.0, 1.0]]) + 1e-15 * np.arange(500)[:, None]
    groups = weld.close_groups(np.vstack([a, cluster]), tolerance)
    assert groups[0] == groups[1] and len(set(groups[2:])) == 1 and groups[0] != groups[2]


def test_merge_within_maps_each_group_to_its_lowest_vertex():
    vertices = np.array([[0, 0, 0], [1, 0, 0], [1e-12, 0, 0], [1 + 2e-12, 0, 0], [5, 5, 5]], float)
    mapping = weld.merge_within(vertices, [0, 1, 2, 3], 1e-11)
    assert mapping.tolist() == [0, 1, 0, 1, 4]
    assert weld.merge_within(vertices, [0, 1, 4], 1e-11) is None


def test_t_junction_edges_are_split_at_the_vertices_lying_on_them():
    # A→B (0→1) with M (2) on it, and M off by a tolerance's fraction; D (3) off the edge
    vertices = np.array([[0, 0, 0], [2, 0, 0], [1, 1e-9, 0], [1, 1e-3, 0]], float)
    edges = np.array([[0, 1], [1, 2], [2, 0]])
    got = weld.split_t_junctions(vertices, edges, 1e-6)
    assert got.tolist() == [[0, 2], [2, 1], [1, 2], [2, 0]]
    assert weld.split_t_junctions(vertices, np.empty((0, 2), int), 1e-6).shape == (0, 2)
    # the long edge's halves cancel the short ones: nothing stays open
    assert len(topology.cancel_directed_edges(got, len(vertices))) == 0


def test_the_weld_has_one_home():
    assert not hasattr(topology, "close_groups") and not hasattr(topology, "merge_within")
