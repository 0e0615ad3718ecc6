"""Torque-free rigid body in its principal frame: invariants and the exact solution.

Modules
-------
``invariants``
    Energy, |L|, inertial L, the torque-free Euler equations, and the one check of principal
    moments and of a batch of bodies that every solver (here and :mod:`meshtumble.core.integrators`)
    uses.
``solution``
    :class:`TorqueFreeSolution` and :func:`exact_solution`: the Jacobi-elliptic motion (Landau &
    Lifshitz §37; Celledoni et al. 2008), its regimes and working frame, evaluated at any times
    (the derivation is in its docstring).
``scheduling``
    The chunks of bodies × samples of an evaluation and their running on a thread pool.
``uniform_grid``
    The fast path on uniform time grids (addition theorems between exactly evaluated anchors,
    for the split twist and for Gauss's sum alike).
``elliptic``
    The elliptic numerics: orbit constants, sn/cn/dn, the third-kind twist integral.

SI throughout (kg·m², rad/s, s); attitudes are scalar-first quaternions, part frame to inertial.
"""

from .invariants import (
    angular_momentum_norm,
    as_bodies,
    check_moments,
    energy,
    euler_rates,
    inertial_angular_momentum,
)
from .solution import TorqueFreeSolution, exact_solution

__all__ = [
    "TorqueFreeSolution",
    "angular_momentum_norm",
    "as_bodies",
    "check_moments",
    "energy",
    "euler_rates",
    "exact_solution",
    "inertial_angular_momentum",
]
