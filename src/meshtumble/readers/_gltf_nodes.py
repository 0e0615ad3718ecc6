"""The node hierarchy of a glTF 2.0 scene: which primitive is placed where, and under what name.

Names and transforms are made as trimesh (5.2) makes them (so that a glTF file's bodies, their
names and their transforms to the bit stayed what they were when glTF was read through trimesh):
a node's name, or its index when it has none, made unique in file order (``"a"``, ``"a_1"``...);
a node whose mesh has several primitives gives each a body of its own, named from the node's;
a node's local transform is ``matrix @ T @ R @ S``, its global one the product of its ancestors'
(those within 1e-8 of the identity left out of the product) and nearly rigid ones (within 1e-5)
made exactly rigid. The scene is the file's ``scene``, else its first; a file without scenes
places nothing. A node reached twice (a cycle, or a node with two parents) is refused.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ._gltf_data import Document, refused

#: the name of the scene's root frame, which no node's name may take
WORLD = "world"
_EYE = np.eye(4)
_EPS = np.finfo(float).eps * 4.0


@dataclass(frozen=True)
class Placement:
    """One body of a glTF scene: primitive ``primitive`` of mesh ``mesh``, placed by ``transform``.

    Attributes
    ----------
    node, mesh, primitive : int
        Indices of the node, of its mesh, and of the primitive in the mesh's ``primitives``.
    name : str
        The body's name (unique in the file).
    transform : (4, 4) float64 array
        The node's global transform (column vectors, metres).
    """

    node: int
    mesh: int
    primitive: int
    name: str
    transform: np.ndarray


def unique_name(start: str, taken, counts: dict[str, int] | None = None) -> str:
    """``start``, or ``start_<k>`` for the first ``k`` that is not in ``taken`` (trimesh's
    ``util.unique_name``: a trailing ``_<digits>`` is counted on from; ``counts`` remembers the
    last ``k`` tried for each ``start``; an empty name becomes ``geometry_<k>``)."""
    if start and start not in taken:
        return start
    increment = 0 if counts is None else counts.get(start, 0)
    if start:
        formatter = start + "_{}"
        head, sep, tail = start.rpartition("_")
        if sep and increment == 0:
            try:
                increment, formatter = int(tail), head + "_{}"
            except ValueError:
                pass
    else:
        formatter = "geometry_{}"
    for i in range(increment + 1, 2 + increment + len(taken)):
        check = formatter.format(i)
        if check not in taken:
            if counts is not None:
                counts[start] = i
            return check
    raise ValueError(f"no unique name for {start!r}")  # pragma: no cover - the loop always finds one


def placements(document: Document, kept: Callable[[object, str], list[int]]) -> list[Placement]:
    """The bodies of the document's scene, in the order trimesh lists them (depth first, the
    last root first). ``kept(mesh, what)`` gives the indices of a mesh's primitives that make a
    geometry (triangles, strips, lines or points), in file order."""
    nodes = document.items("nodes")
    names, counts = _node_names(document, nodes)
    frames = {*names, WORLD}
    queue = [(-1, root) for root in _roots(document)]
    consumed: set[tuple[int, int]] = set()
    parent: dict[int, int] = {}
    local: dict[int, np.ndarray] = {}
    found = []
    while queue:
        edge = queue.pop()
        if edge in consumed:
            continue
        consumed.add(edge)
        above, index = edge
        node = document.item("nodes", index, "the scene" if above < 0 else f"node {above}'s children")
        if index in parent:
            raise refused(
                document.path,
                f"node {index} ({names[index]!r}) is reached twice, from {_named(parent[index])} and "
                f"{_named(above)}: the node hierarchy has a cycle or a node with two parents",
            )
        parent[index] = above
        children = node.get("children", [])
        if not isinstance(children, list):
            raise refused(document.path, f"node {index}'s children are not an array")
        queue.extend((index, child) for child in children)
        local[index] = local_matrix(document, index, node)
        if "mesh" not in node:
            continue
        primitives = kept(node["mesh"], f"node {index}")
        chain = _chain(index, parent, local)
        for primitive in primitives:
            name = names[index]
            if len(primitives) > 1:  # a frame of its own below the node's, named from it
                name = unique_name(names[index], frames, counts)
                frames.add(name)
            found.append(Placement(index, node["mesh"], primitive, name, _global(chain, len(primitives) > 1)))
    return found


def _named(index: int) -> str:
    """``"node <i>"``, or ``"the scene"`` for its root (-1)."""
    return "the scene" if index < 0 else f"node {index}"


def _node_names(document: Document, nodes: list) -> tuple[list[str], dict[str, int]]:
    """Each node's unique name, and the counts :func:`unique_name` kept (frames go on from them)."""
    taken: dict[str, int] = {}
    counts: dict[str, int] = {}
    for index, node in enumerate(nodes):
        if not isinstance(node, dict):
            raise refused(document.path, f"nodes[{index}] is not an object")
        name = node.get("name", str(index))
        taken[unique_name(name if isinstance(name, str) else str(name), taken, counts)] = index
    names = [""] * len(nodes)
    for name, index in taken.items():
        names[index] = name
    if WORLD in taken:  # the root frame's name: the node is renamed
        names[taken[WORLD]] = unique_name(WORLD, set(names))
    return names, counts


def _roots(document: Document) -> list:
    """The root nodes of the file's ``scene`` (else of scene 0); none when it has no scenes."""
    if "scenes" not in document.json:
        return []
    index = document.json.get("scene", 0)
    roots = document.item("scenes", index, "'scene'").get("nodes", [])
    if not isinstance(roots, list):
        raise refused(document.path, f"scene {index}'s nodes are not an array")
    return roots


def _numbers(document: Document, index: int, node: dict, key: str, size: int) -> np.ndarray:
    """Node ``index``'s ``key``: ``size`` numbers, float64."""
    values = node[key]
    if (
        not isinstance(values, list)
        or len(values) != size
        or not all(isinstance(v, int | float) and not isinstance(v, bool) for v in values)
    ):
        raise refused(document.path, f"node {index}'s {key} is not {size} numbers")
    return np.array(values, dtype=np.float64)


def local_matrix(document: Document, index: int, node: dict) -> np.ndarray:
    """Node ``index``'s transform (4, 4) relative to its parent: ``matrix @ T @ R @ S``, multiplied
    in trimesh's order (a node gives a matrix or TRS; both are taken when it gives both)."""
    matrix = _numbers(document, index, node, "matrix", 16).reshape((4, 4)).T if "matrix" in node else _EYE
    if "translation" in node:
        translation = np.eye(4)
        translation[:3, 3] = _numbers(document, index, node, "translation", 3)
        matrix = np.dot(matrix, translation)
    if "rotation" in node:  # (x, y, z, w)
        matrix = np.dot(matrix, quaternion_matrix(_numbers(document, index, node, "rotation", 4)[[3, 0, 1, 2]]))
    if "scale" in node:
        matrix = np.dot(matrix, np.diag(np.concatenate((_numbers(document, index, node, "scale", 3), [1.0]))))
    return np.array(matrix, dtype=np.float64)


def quaternion_matrix(quaternion: np.ndarray) -> np.ndarray:
    """The rotation (4, 4) of a quaternion (w, x, y, z), normalised (trimesh's
    ``transformations.quaternion_matrix``, operation for operation)."""
    q = np.array(quaternion, dtype=np.float64).reshape((-1, 4))
    n = np.dot(q * q, [1.0] * q.shape[1])
    keep = ~(n < _EPS)
    q[keep, :] *= np.sqrt(2.0 / n[keep, None])
    q = q[:, None, :] * q[:, :, None]
    out = np.zeros((1, 4, 4))
    out[:, 0, 0] = 1.0 - q[:, 2, 2] - q[:, 3, 3]
    out[:, 0, 1] = q[:, 1, 2] - q[:, 3, 0]
    out[:, 0, 2] = q[:, 1, 3] + q[:, 2, 0]
    out[:, 1, 0] = q[:, 1, 2] + q[:, 3, 0]
    out[:, 1, 1] = 1.0 - q[:, 1, 1] - q[:, 3, 3]
    out[:, 1, 2] = q[:, 2, 3] - q[:, 1, 0]
    out[:, 2, 0] = q[:, 1, 3] - q[:, 2, 0]
    out[:, 2, 1] = q[:, 2, 3] + q[:, 1, 0]
    out[:, 2, 2] = 1.0 - q[:, 1, 1] - q[:, 2, 2]
    out[:, 3, 3] = 1.0
    return out[0]


def _chain(index: int, parent: dict[int, int], local: dict[int, np.ndarray]) -> list[np.ndarray]:
    """The local transforms from the scene's root down to node ``index``."""
    chain = []
    while index >= 0:
        chain.append(local[index])
        index = parent[index]
    return chain[::-1]


def _global(chain: list[np.ndarray], own_frame: bool) -> np.ndarray:
    """The product of ``chain`` as trimesh's scene graph makes it: one edge taken as it is;
    along a longer path (``own_frame`` adds an identity edge) the transforms within 1e-8 of the
    identity are left out and the rest multiplied by :func:`numpy.linalg.multi_dot`; then a
    rotation within 1e-5 of rigid is made rigid."""
    if len(chain) == 1 and not own_frame:
        matrix = chain[0]
    else:
        kept = [m for m in chain if np.abs(m - _EYE).max() > 1e-8]
        matrix = _EYE if not kept else kept[0] if len(kept) == 1 else np.linalg.multi_dot(kept)
    return _rigid(matrix)


def _rigid(matrix: np.ndarray, deviance: float = 1e-5) -> np.ndarray:
    """``matrix`` with a rotation part whose ``R Rᵀ`` is within ``deviance`` (but not 1e-13) of
    the identity replaced by the nearest rotation (trimesh's ``fix_rigid``)."""
    check = np.abs(np.dot(matrix[:3, :3], matrix[:3, :3].T) - _EYE[:3, :3]).max()
    if not 1e-13 < check < deviance:
        return matrix
    u, _, v = np.linalg.svd(matrix[:3, :3])
    repaired = np.eye(4)
    repaired[:3, :3] = np.dot(u, v)
    repaired[:3, 3] = matrix[:3, 3]
    return repaired if np.allclose(repaired, matrix, atol=deviance) else matrix
