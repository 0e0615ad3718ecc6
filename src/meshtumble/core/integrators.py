"""Time steppers for the rigid body on (ω, q), for comparison with the exact solution: torque-free
(:class:`TorqueFree`, the default) or with the external torques and damper of
:class:`meshtumble.core.torques.Torques` (the ``equations`` argument; its extra state, such as a
damper's rate and the torques' work, is integrated beside ω and q and returned as a third array).

All work in the principal frame (moments in any order, kg·m²; ω in rad/s; q scalar first, body to
inertial; the initial state holds at t = 0). Output is sampled at the requested times ``t``
(ascending, ≥ 0). Fixed-step methods split each output interval into equal steps no longer than
``step`` (default: the smallest output spacing, i.e. one step per sample on a uniform grid).

Methods
-------
``euler``
    The source article's forward Euler (with Euler's equations corrected and the quaternion
    update done as ``q += dt·½ Ξ(q) ω`` with the freshly updated ω, no renormalisation). First
    order; drifts (≈ 15 % in energy over 100 s at 1 ms on the intermediate-axis case).
``rk4``
    Classical fixed-step Runge–Kutta on (ω, q), q renormalised after each step. Fourth order;
    the energy drifts slowly and steadily.
``splitting``
    Strang Lie–Poisson splitting of ``T = Σ mᵢ²/(2Iᵢ)`` into three exactly solvable rotations about
    the principal axes, ordered outer–middle–inner–middle–outer (default z-x-y-x-z): McLachlan,
    "Explicit Lie–Poisson integration and the Euler equations", Phys. Rev. Lett. 71 (1993); Touma &
    Wisdom, Astron. J. 107 (1994); Dullweber, Leimkuhler & McLachlan, J. Chem. Phys. 107 (1997)
    (NO_SQUISH). Second order, symplectic and Poisson: |L| exact to round-off, energy error
    bounded with no drift. Advances q exactly along each sub-rotation. With a torque that depends
    on q and t only (constant body or inertial torque, gravity gradient) the step is Strang's
    kick(h/2) free(h) kick(h/2), the kick exact with q frozen: still second order, L's balance
    kept to round-off; a damper has no such kick.
``dop853``
    scipy's adaptive 8th-order Dormand–Prince with dense output at ``t``.

Fixed-step inner loops use plain Python floats for one body (50–70× faster than numpy on
3-vectors); for B bodies the same loop runs on numpy arrays of shape (B,).
"""

from __future__ import annotations

import array
import inspect
import math
import types
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .rate_source import QUATERNION_RATES, RateSource, rk4_step
from .rigidbody import as_bodies
from .tolerances import DOP853_ATOL, DOP853_RTOL  # defaults of dop853, defined once (import-light)

__all__ = [
    "DOP853_ATOL",
    "DOP853_RTOL",
    "STEPPERS",
    "TORQUE_FREE",
    "TorqueFree",
    "dop853",
    "euler",
    "integrate",
    "rk4",
    "splitting",
]

Progress = Callable[[float], None] | None


@dataclass(frozen=True)
class TorqueFree:
    """The torque-free Euler equations ``I ω' = I ω × ω`` in the principal frame: the equations of
    motion the steppers integrate unless given others.

    The seam for others (:class:`meshtumble.core.torques.Torques`): an object with a ``name``,
    ``models`` (the names a method must support), ``extra_state`` (the initial values of any
    state beside ω and q, e.g. a damper's rate) and ``angular_acceleration(i1, i2, i3, fns)``
    returning ``rates(t, w1, w2, w3, a, b, c, d, *extra) -> (ω1', ω2', ω3', *extra')`` in
    rad/s², where the moments (kg·m²) and the state are plain floats for one body or arrays (B,)
    for many, and ``fns`` is :mod:`math` or :mod:`numpy` accordingly. The splitting also needs
    ``kick(i1, i2, i3, fns) -> kick(t, h, state) -> state`` (the exact flow of the torque alone).
    A stepper given equations with extra state returns ``(omega, q, extra)``.
    """

    name: str = "torque-free"
    models: tuple[str, ...] = ("torque-free",)
    extra_state: tuple[float, ...] = ()

    def angular_acceleration(self, i1, i2, i3, fns):
        """``rates(t, ω, q)`` of Euler's equations, ``I1 ω1' = (I2 − I3) ω2 ω3`` and cyclic."""
        k1, k2, k3 = (i2 - i3) / i1, (i3 - i1) / i2, (i1 - i2) / i3

        def rates(t, w1, w2, w3, a, b, c, d):
            return k1 * w2 * w3, k2 * w3 * w1, k3 * w1 * w2

        return rates

    def rate_source(self, i1, i2, i3, fns) -> RateSource:
        """The whole state's rates (Euler's equations as in :meth:`angular_acceleration`, then
        ``q' = ½ Ξ(q) ω``) as source, for a stepper to compile inline."""
        k1, k2, k3 = (i2 - i3) / i1, (i3 - i1) / i2, (i1 - i2) / i3
        return RateSource(
            state=("w1", "w2", "w3", "a", "b", "c", "d"),
            body=(),
            rates=("k1 * w2 * w3", "k2 * w3 * w1", "k3 * w1 * w2", *QUATERNION_RATES),
            constants={"k1": k1, "k2": k2, "k3": k3},
        )


#: the equations of motion by default
TORQUE_FREE = TorqueFree()


def _prepare(moments, omega0, t, q0):
    moments, omega0, q0, batched = as_bodies(moments, omega0, q0)
    t = np.atleast_1d(np.asarray(t, dtype=float))
    if t.ndim != 1 or np.any(np.diff(t) < 0) or t[0] < 0:
        raise ValueError("t must be a 1-D ascending array of times ≥ 0")
    return moments, omega0, q0, t, batched


def _schedule(t: np.ndarray, step: float | None) -> list[tuple[int, float]]:
    """(number of steps, step length) covering each interval between output times (from 0)."""
    gaps = np.diff(t, prepend=0.0)
    if step is None:
        positive = gaps[gaps > 0]
        step = positive.min() if positive.size else 1.0
    if not step > 0:
        raise ValueError("step must be positive")
    counts = np.where(gaps > 0, np.maximum(1, np.ceil(gaps / step * (1 - 1e-6))), 0).astype(int)
    lengths = np.divide(gaps, counts, out=np.zeros_like(gaps), where=counts > 0)
    return list(zip(counts.tolist(), lengths.tolist()))


def _run_fixed(make_step, moments, omega0, t, q0, step, progress, equations=TORQUE_FREE, **options):
    """Drive a fixed-step method; returns (omega (B?, N, 3), q (B?, N, 4))."""
    moments, omega0, q0, t, batched = _prepare(moments, omega0, t, q0)
    schedule = _schedule(t, step)
    extra = tuple(float(x) for x in getattr(equations, "extra_state", ()))
    single = moments.shape[0] == 1
    fns: types.ModuleType
    if single:  # plain floats: the fast path for one body
        consts = tuple(float(x) for x in moments[0])
        state = tuple(float(x) for x in np.concatenate((omega0[0], q0[0]))) + tuple(extra)
        fns = math
    else:
        consts = tuple(moments.T.copy())
        start = np.concatenate((omega0, q0, np.tile(extra, (len(moments), 1))), axis=1)
        state = tuple(start.T.copy())
        fns = np
    advance = make_step(*consts, fns, equations, **options)
    return _outputs(_march(advance, state, schedule, progress, single), batched, bool(extra))


def _march(advance, state: tuple, schedule: list, progress, single: bool) -> np.ndarray:
    """The states (B, N, 7 + E) after each interval of ``schedule`` from ``state``, stepped by
    ``advance``; ``single``: the state is plain floats (B = 1), else arrays (B,)."""
    flat = array.array("d")  # one body: the numbers straight into C doubles, no floats kept alive
    stack: list = []
    append = flat.extend if single else stack.append
    n = len(schedule)
    report_every = max(1, n // 100)
    time = 0.0
    for first in range(0, n, report_every):  # progress after each hundredth, outside the hot loop
        for count, h in schedule[first : first + report_every]:
            if count == 1:  # one step per sample: no range() to make
                state = advance(state, time, h)
                time += h
            else:
                for _ in range(count):
                    state = advance(state, time, h)
                    time += h
            append(state)
        if progress is not None:
            progress(min(first + report_every, n) / n)
    if single:
        return np.frombuffer(flat, dtype=np.float64).reshape(1, n, len(state)).copy()
    return np.moveaxis(np.asarray(stack, dtype=float), 2, 0)  # (N, 7 + E, B) -> (B, N, 7 + E)


def _outputs(out: np.ndarray, batched: bool, extra: bool):
    """(omega, q) or (omega, q, extra) of the stacked states (B, N, 7 + E)."""
    parts = (out[..., :3], out[..., 3:7], out[..., 7:])
    if not batched:
        parts = tuple(part[0] for part in parts)
    return parts if extra else parts[:2]


def _quaternion_rates(a, b, c, d, w1, w2, w3):
    """``½ Ξ(q) ω`` (docs/euler.md §2, the article's matrix with its row-2 typo fixed: §4)."""
    return (
        0.5 * (-b * w1 - c * w2 - d * w3),
        0.5 * (a * w1 - d * w2 + c * w3),
        0.5 * (d * w1 + a * w2 - b * w3),
        0.5 * (-c * w1 + b * w2 + a * w3),
    )


def _state_rates_of(equations, i1, i2, i3, fns):
    """``rates(t, ω, q, *extra)`` of the whole state: the equations' own ``state_rates`` when they
    have one (one function per evaluation, the steppers' hot loop), else built from their angular
    acceleration."""
    if hasattr(equations, "state_rates"):
        return equations.state_rates(i1, i2, i3, fns)
    return _state_rates(equations.angular_acceleration(i1, i2, i3, fns), _has_extra(equations))


def _state_rates(accel, extra: bool = False):
    """``rates(t, ω, q, *extra)`` of the whole state (ω', q', extra') from the equations' angular
    acceleration (the torque-free path without the extras' packing: it is the hot loop)."""

    def free(t, w1, w2, w3, a, b, c, d):
        return (*accel(t, w1, w2, w3, a, b, c, d), *_quaternion_rates(a, b, c, d, w1, w2, w3))

    if not extra:
        return free

    def rates(t, w1, w2, w3, a, b, c, d, *extra):
        d1, d2, d3, *rest = accel(t, w1, w2, w3, a, b, c, d, *extra)
        return (d1, d2, d3, *_quaternion_rates(a, b, c, d, w1, w2, w3), *rest)

    return rates


def _has_extra(equations) -> bool:
    return bool(getattr(equations, "extra_state", ()))


def _euler_step_factory(i1, i2, i3, fns, equations):
    accel = equations.angular_acceleration(i1, i2, i3, fns)

    def advance(state, t, h):
        w1, w2, w3, a, b, c, d, *extra = state
        d1, d2, d3, *rest = accel(t, *state)
        w1, w2, w3 = w1 + h * d1, w2 + h * d2, w3 + h * d3
        qa, qb, qc, qd = _quaternion_rates(a, b, c, d, w1, w2, w3)  # with the updated ω
        extra = [x + h * k for x, k in zip(extra, rest)]
        return w1, w2, w3, a + h * qa, b + h * qb, c + h * qc, d + h * qd, *extra

    return advance


def _rk4_step_factory(i1, i2, i3, fns, equations):
    size = 7 + len(getattr(equations, "extra_state", ()))
    source = equations.rate_source(i1, i2, i3, fns) if hasattr(equations, "rate_source") else None
    if source is not None:  # the equations compiled into the step: no call per stage
        return rk4_step(size, source.key)(None, fns.sqrt, **source.constants)
    return rk4_step(size)(_state_rates_of(equations, i1, i2, i3, fns), fns.sqrt)


def _splitting_step_factory(i1, i2, i3, fns, equations, order=(2, 0, 1)):
    kick = None
    if not isinstance(equations, TorqueFree):
        if not hasattr(equations, "kick"):
            raise ValueError(f"splitting integrates the torque-free equations only, not {equations.name} (no kick)")
        kick = equations.kick(i1, i2, i3, fns)
    cos, sin = fns.cos, fns.sin
    moments = (i1, i2, i3)
    outer, middle, inner = order
    if sorted(order) != [0, 1, 2]:
        raise ValueError("order must be a permutation of (0, 1, 2)")

    def flow(axis, tau, m, q):
        """Exact flow of mᵢ²/(2Iᵢ) for time τ: m turns by −θ about eᵢ, q by +θ (body frame)."""
        m1, m2, m3 = m
        a, b, c, d = q
        theta = m[axis] / moments[axis] * tau
        ct, st = cos(theta), sin(theta)
        ch, sh = cos(0.5 * theta), sin(0.5 * theta)
        if axis == 0:
            return (
                (m1, ct * m2 + st * m3, ct * m3 - st * m2),
                (a * ch - b * sh, a * sh + b * ch, c * ch + d * sh, d * ch - c * sh),
            )
        if axis == 1:
            return (
                (ct * m1 - st * m3, m2, st * m1 + ct * m3),
                (a * ch - c * sh, b * ch - d * sh, a * sh + c * ch, b * sh + d * ch),
            )
        return (
            (ct * m1 + st * m2, ct * m2 - st * m1, m3),
            (a * ch - d * sh, b * ch + c * sh, c * ch - b * sh, a * sh + d * ch),
        )

    def free(state, h):
        w1, w2, w3, a, b, c, d = state
        m, q = (i1 * w1, i2 * w2, i3 * w3), (a, b, c, d)
        half = 0.5 * h
        m, q = flow(outer, half, m, q)
        m, q = flow(middle, half, m, q)
        m, q = flow(inner, h, m, q)
        m, q = flow(middle, half, m, q)
        m, q = flow(outer, half, m, q)
        return (m[0] / i1, m[1] / i2, m[2] / i3, *q)

    if kick is None:

        def advance(state, t, h):
            return free(state, h)

        return advance

    def kicked(state, t, h):
        """Strang: the torque's kick for h/2 at t, the free flow for h, the kick for h/2 at t + h."""
        state = kick(t, 0.5 * h, state)
        return kick(t + h, 0.5 * h, (*free(state[:7], h), *state[7:]))

    return kicked


def euler(moments, omega0, t, q0=None, step=None, progress: Progress = None, equations=TORQUE_FREE):
    """The article's forward Euler, corrected (see module docstring).

    Parameters
    ----------
    moments : array_like, shape (3,) or (B, 3)
        Principal moments, kg·m².
    omega0 : array_like, shape (3,) or (B, 3)
        Body angular velocity at t = 0, rad/s.
    t : array_like, shape (N,)
        Ascending output times ≥ 0, s.
    q0 : array_like, shape (4,) or (B, 4), optional
        Initial attitude, scalar first; identity by default.
    step : float, optional
        Largest step, s; default the smallest output spacing.
    progress : callable(fraction), optional
    equations : equations of motion, optional
        What ω' is (:class:`TorqueFree` by default; see it for the interface).

    Returns
    -------
    omega : ndarray, shape (N, 3) or (B, N, 3)
    q : ndarray, shape (N, 4) or (B, N, 4)
    """
    return _run_fixed(_euler_step_factory, moments, omega0, t, q0, step, progress, equations)


def rk4(moments, omega0, t, q0=None, step=None, progress: Progress = None, equations=TORQUE_FREE):
    """Classical RK4 with renormalised q; arguments and returns as in :func:`euler`."""
    return _run_fixed(_rk4_step_factory, moments, omega0, t, q0, step, progress, equations)


def splitting(
    moments,
    omega0,
    t,
    q0=None,
    step=None,
    progress: Progress = None,
    order: tuple[int, int, int] = (2, 0, 1),
    equations=TORQUE_FREE,
):
    """Strang Lie–Poisson splitting with exact principal-axis rotations.

    Arguments and returns as in :func:`euler`, plus ``order = (outer, middle, inner)``: the axis
    indices of the sub-rotations, applied outer(h/2) middle(h/2) inner(h) middle(h/2) outer(h/2).
    The default (2, 0, 1) is z-x-y-x-z in the frame of ``moments``. Torque-free equations, or
    equations with a ``kick`` (a torque that depends on q and t only, not on ω: the kick is exact
    with q frozen), taken as kick(h/2) free(h) kick(h/2): second order, and the torque-free part
    stays Poisson. A damper has no such kick.
    """
    return _run_fixed(_splitting_step_factory, moments, omega0, t, q0, step, progress, equations, order=tuple(order))


def dop853(
    moments,
    omega0,
    t,
    q0=None,
    rtol=DOP853_RTOL,
    atol=DOP853_ATOL,
    progress: Progress = None,
    equations=TORQUE_FREE,
):
    """scipy DOP853 (adaptive) sampled at ``t``; arguments and returns as in :func:`euler`.

    ``rtol`` and ``atol`` are passed to :func:`scipy.integrate.solve_ivp`; q is not renormalised.
    """
    from scipy.integrate import solve_ivp  # here: the fixed-step methods need no scipy

    moments, omega0, q0, t, batched = _prepare(moments, omega0, t, q0)
    extra = np.asarray(getattr(equations, "extra_state", ()), dtype=float)
    out = np.empty((moments.shape[0], t.size, 7 + extra.size))
    for body in range(moments.shape[0]):
        i1, i2, i3 = (float(x) for x in moments[body])
        rates = _state_rates_of(equations, i1, i2, i3, math)

        def rhs(time, y, rates=rates):
            return rates(time, *y.tolist())

        y0 = np.concatenate((omega0[body], q0[body], extra))
        if t[-1] > 0:
            sol = solve_ivp(rhs, (0.0, t[-1]), y0, method="DOP853", t_eval=t, rtol=rtol, atol=atol)
            if not sol.success:
                raise RuntimeError(f"DOP853 failed: {sol.message}")
            y = sol.y.T
        else:
            y = np.tile(y0, (t.size, 1))
        out[body] = y
        if progress is not None:
            progress((body + 1) / moments.shape[0])
    return _outputs(out, batched, bool(extra.size))


#: the steppers by name (the user-facing registry is :data:`meshtumble.dynamics.methods.METHODS`)
STEPPERS: dict[str, Callable[..., tuple[np.ndarray, np.ndarray]]] = {
    "euler": euler,
    "rk4": rk4,
    "splitting": splitting,
    "dop853": dop853,
}


def integrate(method: str, moments, omega0, t, q0=None, *, progress: Progress = None, **options):
    """Run one of :data:`STEPPERS` by name, passing it the ``options`` it takes (others ignored).

    ``options`` are any of ``step`` (fixed-step methods), ``rtol``, ``atol`` (``dop853``),
    ``order`` (``splitting``) and ``equations``; ``None`` means the method's default.
    """
    try:
        stepper = STEPPERS[method]
    except KeyError:
        raise ValueError(f"unknown method {method!r} (choose from {', '.join(STEPPERS)})") from None
    takes = inspect.signature(stepper).parameters
    given = {key: value for key, value in options.items() if key in takes and value is not None}
    return stepper(moments, omega0, t, q0, progress=progress, **given)
