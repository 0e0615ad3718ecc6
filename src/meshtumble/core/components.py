"""Connected components of an undirected graph given as edge lists, numbered by their smallest node.

:func:`connected_components` is scipy's ``csgraph.connected_components`` (undirected) for what
meshtumble needs of it: the same labels, numbered in the order of each component's smallest node.
A small graph is settled here in numpy (:func:`propagated_roots`), so that a small part never
imports scipy's sparse package (a quarter of a second of start-up, more than all the work on a
small mesh); a large one goes to csgraph, which is faster there.

No I/O, no printing.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "SMALL_GRAPH",
    "connected_components",
    "face_vertex_components",
    "propagated_roots",
    "reaches_every_vertex",
]

#: nodes + edges up to which a graph is settled in numpy rather than by scipy's csgraph
SMALL_GRAPH = 1 << 18


def propagated_roots(n_nodes: int, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The smallest node (n_nodes,) int64 of each node's component, for the edges ``a[i]``–``b[i]``.

    Minimum-label propagation with hooking and pointer jumping: each pass lowers both ends of
    every edge, and the old label of each end (the root of its tree), to the smaller of the two
    labels, then follows the labels to their roots. A label is always a node of the same component,
    never above the node itself; at the fixed point both ends of every edge have the same label,
    which is then the component's smallest node (the only one labelled with itself).
    """
    label = np.arange(n_nodes, dtype=np.int64)
    a = np.asarray(a, dtype=np.int64)
    b = np.asarray(b, dtype=np.int64)
    if len(a) == 0:
        return label
    while True:
        at_a, at_b = label[a], label[b]
        low = np.minimum(at_a, at_b)
        new = label.copy()
        for ends in (a, b, at_a, at_b):
            np.minimum.at(new, ends, low)
        while True:  # pointer jumping, to the roots
            jumped = new[new]
            if np.array_equal(jumped, new):
                break
            new = jumped
        if np.array_equal(new, label):
            return label
        label = new


def connected_components(n_nodes: int, a: np.ndarray, b: np.ndarray) -> tuple[int, np.ndarray]:
    """Components of the undirected graph on ``n_nodes`` nodes with edges ``a[i]``–``b[i]``.

    Returns
    -------
    count : int
    labels : (n_nodes,) int32 array
        ``0 .. count - 1``, numbered in the order of each component's smallest node (as scipy's
        ``csgraph.connected_components`` numbers them, which settles a large graph).
    """
    a = np.asarray(a)
    b = np.asarray(b)
    if n_nodes + len(a) > SMALL_GRAPH:
        from scipy import sparse
        from scipy.sparse import csgraph

        graph = sparse.coo_matrix((np.ones(len(a)), (a, b)), shape=(n_nodes, n_nodes))
        count, labels = csgraph.connected_components(graph, directed=False)
        return int(count), labels
    roots = propagated_roots(n_nodes, a, b)
    is_root = roots == np.arange(n_nodes)
    number = np.cumsum(is_root, dtype=np.int32) - 1
    return int(np.count_nonzero(is_root)), number[roots]


def reaches_every_vertex(faces: np.ndarray, n_vertices: int, corners: np.ndarray, starts: np.ndarray) -> bool:
    """Whether one breadth-first search over the faces' directed cycles reaches every used vertex."""
    if max(n_vertices, 3 * len(faces)) >= 2**31:
        return False
    from scipy import sparse
    from scipy.sparse import csgraph

    following = np.empty((len(faces), 3), dtype=np.int32)
    following[:, 0] = faces[:, 1]
    following[:, 1] = faces[:, 2]
    following[:, 2] = faces[:, 0]
    indices: np.ndarray = np.take(following.ravel(), corners)
    del following
    cycles = sparse.csr_matrix(
        (np.broadcast_to(np.float64(1.0), indices.shape), indices, starts.astype(np.int32)),
        shape=(n_vertices, n_vertices),
    )
    reached = csgraph.breadth_first_order(cycles, int(faces[0, 0]), directed=True, return_predecessors=False)
    return len(reached) == np.count_nonzero(np.diff(starts))


def face_vertex_components(faces: np.ndarray, n_vertices: int) -> np.ndarray:
    """csgraph's weak components (n_faces + n_vertices,) of the graph with a node per face and per
    vertex (the face rows are ``faces`` itself; csgraph builds the transpose)."""
    from scipy import sparse
    from scipy.sparse import csgraph

    n_faces = len(faces)
    n_nodes = n_faces + n_vertices
    index_type: type[np.signedinteger] = np.int32 if n_nodes < 2**31 and 3 * n_faces < 2**31 else np.int64
    indices = faces.astype(index_type).ravel()
    indices += index_type(n_faces)
    indptr = np.empty(n_nodes + 1, dtype=index_type)
    indptr[: n_faces + 1] = np.arange(0, 3 * n_faces + 1, 3, dtype=index_type)
    indptr[n_faces + 1 :] = 3 * n_faces
    graph = sparse.csr_matrix(
        (np.broadcast_to(np.float64(1.0), indices.shape), indices, indptr),
        shape=(n_nodes, n_nodes),
    )
    return csgraph.connected_components(graph, directed=True, connection="weak")[1]
