"""The unit cube [0, 1]³ as an indexed mesh, counter-clockwise seen from outside: the one test
shape whose volume, centroid and inertia every test knows in closed form."""

import numpy as np

CUBE_VERTICES = np.array(
    [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], float
)
CUBE_FACES = np.array(
    [
        [0, 2, 1],
        [0, 3, 2],
        [4, 5, 6],
        [4, 6, 7],
        [0, 1, 5],
        [0, 5, 4],
        [2, 3, 7],
        [2, 7, 6],
        [1, 2, 6],
        [1, 6, 5],
        [3, 0, 4],
        [3, 4, 7],
    ]
)


def cube_soup(offset=(0.0, 0.0, 0.0), size=1.0):
    """(12, 3, 3) triangles of the cube of edge ``size`` with its low corner at ``offset``."""
    return (CUBE_VERTICES * size + np.asarray(offset))[CUBE_FACES]
