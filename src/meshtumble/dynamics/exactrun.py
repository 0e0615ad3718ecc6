"""The exact method's runs and what a run may cost: :func:`run_exact` (the ``exact`` method's
runner, the solution built once per start by :func:`exact_solution_of`) and :func:`check_cost`
(memory and work refused before a run). No printing, no file I/O."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..core import rigidbody
from ..errors import MeshtumbleError
from .methods import Method, get_method

__all__ = ["check_cost", "exact_solution_of", "run_exact"]


def exact_solution_of(moments, omega0, q0) -> rigidbody.TorqueFreeSolution:
    """The exact solution of one start (moments (3,) kg·m², ω0 (3,) rad/s, q0 (4,)), built once for
    the analysis and the ``exact`` runner of the same run (its setup is ~4 ms, a fifth of a 20 s run)."""
    return _solution(*(tuple(float(x) for x in np.ravel(a)) for a in (moments, omega0, q0)))


@lru_cache(maxsize=1)
def _solution(moments: tuple, omega0: tuple, q0: tuple) -> rigidbody.TorqueFreeSolution:
    return rigidbody.TorqueFreeSolution(moments, omega0, q0)


def run_exact(name, moments, omega0, t, q0, *, equations, progress=None):
    """The ``exact`` method's runner (:mod:`meshtumble.dynamics.methods`): the elliptic solution at ``t``."""
    return exact_solution_of(moments, omega0, q0).evaluate(t, progress=progress)


def check_cost(
    solution, t: np.ndarray, method: Method | str, omega0: np.ndarray, lists_flips: bool = True, torqued: bool = False
) -> None:
    """Refuse a run whose memory or work would exceed the limits, before doing it.

    Memory: the samples, and for an exact method the flip times it lists (when ``lists_flips``),
    which grow with spin × duration (the interval 2K/λ between flips shrinks as the spin grows),
    through :func:`meshtumble.limits.estimate_memory`. Work: a method with ``max_radians``
    (DOP853, whose steps grow with the angle turned) may turn no more.

    Parameters
    ----------
    solution : TorqueFreeSolution
        The exact solution of the run's start (one body).
    t : ndarray, shape (N,)
        Sample times, s.
    method : Method or str
        The method, or its name.
    omega0 : ndarray, shape (3,)
        ω(0), rad/s.
    lists_flips : bool
        Whether the run lists its flip times.
    torqued : bool
        A torqued run (``omega0`` then the fastest spin its torques may reach): the refusal
        suggests RK4, the exact method being torque-free only.
    """
    from ..limits import check_memory, estimate_memory, fmt

    method = get_method(method) if isinstance(method, str) else method
    span = float(t.max() - t.min())
    spin = float(np.linalg.norm(omega0))
    flips = 0.0
    if method.exact and lists_flips:
        interval = float(solution.half_period[0])
        if np.isfinite(interval) and interval > 0:
            flips = span / interval
        elif interval == 0:
            flips = np.inf
    needed = estimate_memory(samples=t.size, flips=flips)
    what = (
        f"{t.size} samples and {fmt(flips)} flips (spin × duration: {fmt(span)} s at {fmt(spin)} rad/s)"
        if flips
        else f"{t.size} samples"
    )
    if not np.isfinite(needed):
        raise MeshtumbleError(f"{what}: too many to list")
    check_memory(what, needed)
    if method.max_radians is not None and spin * span > method.max_radians:
        raise MeshtumbleError(
            f"--method {method.name} at {fmt(spin)} rad/s for {fmt(span)} s "
            f"turns {fmt(spin * span)} rad, more than the {fmt(method.max_radians)} rad it may "
            f"(its work grows with the angle{'; the torques may spin it up so far' if torqued else ''}); "
            f"use --method {'rk4' if torqued else 'exact'} or a shorter --duration"
        )
