"""Connected components in numpy (issue 23: no scipy to import for a small part) against scipy's
``csgraph.connected_components`` (the independent reference), and the other numpy stand-ins for
scipy's k-d tree (box overlaps of the nesting, points near edges of the T-junction split) against
the k-d tree paths they replace on small inputs."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import sparse
from scipy.sparse import csgraph

from meshtumble.core import components, nesting, weld
from meshtumble.core.components import connected_components, propagated_roots


def scipy_components(n, a, b):
    graph = sparse.coo_matrix((np.ones(len(a)), (a, b)), shape=(n, n))
    return csgraph.connected_components(graph, directed=False)


def random_graph(seed, n, m):
    rng = np.random.default_rng(seed)
    a = rng.integers(0, n, m)
    b = rng.integers(0, n, m)
    if m > 4:  # self loops and repeated edges
        b[:2] = a[:2]
        a[-2:], b[-2:] = a[2:4], b[2:4]
    return a, b


@pytest.mark.parametrize("seed", range(12))
@pytest.mark.parametrize(("n", "m"), [(1, 0), (5, 0), (10, 3), (200, 150), (2000, 1900), (3000, 6000)])
def test_components_are_scipys_label_for_label(seed, n, m):
    """Same count and the same labels (numbered by smallest node) as csgraph, on sparse graphs
    of many components, dense ones of few, with self loops, repeated edges and isolated nodes."""
    a, b = random_graph(seed, n, m)
    count, labels = connected_components(n, a, b)
    expected_count, expected = scipy_components(n, a, b)
    assert count == expected_count
    np.testing.assert_array_equal(labels, expected)


def test_a_long_chain_is_one_component():
    """A path of 50k nodes given in a scrambled order (the worst case of label propagation)."""
    order = np.random.default_rng(1).permutation(50_000)
    count, labels = connected_components(50_000, order[:-1], order[1:])
    assert count == 1 and not labels.any()
    roots = propagated_roots(50_000, order[:-1], order[1:])
    assert not roots.any()


def test_large_graphs_go_to_scipy_with_the_same_labels(monkeypatch):
    a, b = random_graph(3, 4000, 3000)
    small = connected_components(4000, a, b)
    monkeypatch.setattr(components, "SMALL_GRAPH", 0)
    large = connected_components(4000, a, b)
    assert small[0] == large[0]
    np.testing.assert_array_equal(small[1], large[1])


def test_box_overlaps_are_the_kd_trees(monkeypatch):
    """All pairs compared (few bodies) or a k-d tree's candidates compared: the same pairs in the
    same order; and both are every overlapping pair of a double loop."""
    rng = np.random.default_rng(5)
    low = rng.uniform(0, 10, (300, 3))
    high = low + rng.uniform(0, 2, (300, 3))
    high[:5] = low[:5]  # flat boxes
    low[10], high[10] = low[11], high[11]  # the same box twice
    pairs = nesting.overlapping_boxes(low, high)
    monkeypatch.setattr(nesting, "ALL_PAIRS_BODIES", 0)
    tree = nesting.overlapping_boxes(low, high)
    np.testing.assert_array_equal(pairs[0], tree[0])
    np.testing.assert_array_equal(pairs[1], tree[1])
    loop = [
        (i, j)
        for i in range(300)
        for j in range(300)
        if i != j and np.all(low[j] <= high[i]) and np.all(high[j] >= low[i])
    ]
    assert list(zip(pairs[0].tolist(), pairs[1].tolist())) == loop


def test_points_near_edges_are_a_superset_of_the_kd_trees(monkeypatch):
    """Every distance measured finds what the k-d tree finds (and in the same order); what it adds
    lies within 1e-9 of the radius."""
    rng = np.random.default_rng(7)
    points = rng.uniform(-1, 1, (400, 3))
    centres = rng.uniform(-1, 1, (300, 3))
    radii = rng.uniform(0, 0.3, 300)
    radii[:20] = np.linalg.norm(points[:20] - centres[:20], axis=1)  # points exactly on the sphere
    edge_of, point = weld._near_edges(points, centres, radii)
    monkeypatch.setattr(weld, "_ALL_DISTANCES", 0)
    tree_edge, tree_point = weld._near_edges(points, centres, radii)
    found = set(zip(edge_of.tolist(), point.tolist()))
    assert set(zip(tree_edge.tolist(), tree_point.tolist())) <= found
    keys = edge_of * 1000 + point
    assert np.all(np.diff(keys) > 0)  # edge ascending, then point
    extra = found - set(zip(tree_edge.tolist(), tree_point.tolist()))
    for e, p in extra:
        assert np.linalg.norm(points[p] - centres[e]) <= radii[e] * (1 + 1e-9)
