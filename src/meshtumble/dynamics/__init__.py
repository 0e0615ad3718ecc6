"""Dynamics stage: from a part's principal frame and an initial spin to its tumbling, torque-free
or with external torques and a nutation damper (:mod:`meshtumble.core.torques`).

Modules
-------
``methods``
    The method registry (:data:`METHODS`, a :class:`meshtumble.registry.Registry`;
    :func:`get_method`): what each method is, its options, what it conserves, how it runs.
    Import-light (the CLI's ``--help``).
``simulation``
    :func:`simulate` runs a method and builds the diagnostics (:class:`Simulation`).
``start``
    The checked principal frame and the article's initial condition (:func:`initial_omega`).
``exactrun``
    The ``exact`` method's runner and :func:`check_cost` (limits checked before a run).
``analysis``
    The torque-free verdicts apart from integration: nearest axis, stability, flips, precession.
``torqued``
    A torqued run's diagnostics: energy and momentum balances, the axis the motion ends nearest
    to, the part-frame torque settings (:func:`~meshtumble.dynamics.torqued.equations_of`).

Everything but the registry is imported on first use (module ``__getattr__``), so that
``import meshtumble.dynamics.methods`` stays free of numpy and scipy.

Frames. ``principal_axes`` (3, 3) has the unit principal axes, in part coordinates, as ROWS
(ascending moments, right-handed), so ``A = principal_axes`` maps part to principal components:
``ω_principal = A ω_part``. The motion is computed in the principal frame and returned in the
part frame: ``ω_part = Aᵀ ω_principal`` and ``R_part(t) = R(t) A``, so the attitude quaternion
``q_part`` (scalar first) maps PART-frame vectors, measured from the centroid, to the inertial
frame, with ``q_part(0) = q0`` (identity by default).

Symmetric parts. Principal moments equal within ``symmetry_tol`` (relative, default 1e-6: the
tessellation leaves ~1e-8 between the equal moments of a torus, rod or cube) make the part
axisymmetric or spherical (:func:`meshtumble.core.inertia.classify_symmetry`). :func:`simulate`
then symmetrises the moments (the equal ones replaced by their mean, a change within the
tolerance) before any method runs, and gives the symmetric verdict: free precession, never
"unstable", no flips (docs/stability.md §4). Symmetrising is chosen over evaluating the slightly
unequal moments so that the motion agrees with that verdict however long the run: with
I1 < I2 by 1e-8, a spin in the plane of the equal moments is an intermediate-axis spin whose
"flip" after thousands of seconds is tessellation noise, not physics. The exact solution handles
equal moments without NaN (k = 0, or ω constant for a sphere or a spin in the equal-moment plane).

No printing and no file I/O here.
"""

from __future__ import annotations

import importlib

from ..names import AXES, PRINCIPAL_NAMES
from .methods import METHODS, Method, get_method

# imported on first access (numpy, scipy); METHODS is the registry itself (name → Method)
_LAZY = {
    "Simulation": "simulation",
    "simulate": "simulation",
    "initial_omega": "start",
    "check_cost": "exactrun",
    "check_frame": "start",
    "MAX_DOP853_RADIANS": "methods",
    "TorqueFreeAnalysis": "analysis",
    "analyze": "analysis",
}

__all__ = [
    "AXES",
    "MAX_DOP853_RADIANS",
    "METHODS",
    "PRINCIPAL_NAMES",
    "Method",
    "Simulation",
    "check_cost",
    "get_method",
    "initial_omega",
    "simulate",
]


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(importlib.import_module(f"{__name__}.{_LAZY[name]}"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
