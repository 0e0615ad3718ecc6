"""The diagnostics of a run with external torques or a damper: balances instead of conservation.

A torqued run changes its energy and its angular momentum, so their drift is no error. What
must hold is the balance (the integrators carry W, D and P, :mod:`meshtumble.core.torques`):

- energy: ``E(t) − E(0) − W(t) + D(t) = 0``, W = ∫ ω·τ dt the work of the external torque, D =
  ∫ C|σ|² dt the energy the damper dissipated, E the part's and the damper's kinetic energy;
- momentum: ``L(t) − L(0) − P(t) = 0`` in the inertial frame, P = ∫ R(q) τ dt the impulse, L the
  part's and the damper's angular momentum.

Each residual is relative to the largest magnitude the balance's terms take in the run (for E:
max of E, |W| and D; for L: max of |L| and |P|), so that a run from rest (E(0) = 0) has a
finite relative error. The torque-free runs get the same balances with W = D = P = 0.

Stability and flips are torque-free notions (:mod:`meshtumble.dynamics.analysis`); a torqued run
says instead which principal axis the motion ends nearest to (:func:`final_axis`). No I/O.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..core import quaternion as quat
from ..core.torques import Torques, orbit_rate
from ..errors import MeshtumbleError
from ..names import PRINCIPAL_NAMES

__all__ = [
    "Balances",
    "TorquedRun",
    "balances",
    "check_stiffness",
    "equations_of",
    "final_axis",
    "torqued_fields",
    "torqued_run",
    "torqued_summary",
]


@dataclass(frozen=True)
class Balances:
    """Relative residuals (N,) of the energy balance (signed) and the momentum balance (≥ 0)."""

    energy: np.ndarray
    momentum: np.ndarray


def _scale(*arrays) -> float:
    largest = max(float(np.max(np.abs(a))) if np.size(a) else 0.0 for a in arrays)
    return largest if largest > 0 else 1.0


def balances(energy, inertial, work=None, dissipated=None, impulse=None) -> Balances:
    """The relative balance residuals (module docstring).

    Parameters
    ----------
    energy : ndarray, shape (N,)
        Kinetic energy, J.
    inertial : ndarray, shape (N, 3)
        Angular momentum in the inertial frame, kg·m²/s.
    work, dissipated : ndarray, shape (N,), optional
        W and D, J (zero when None).
    impulse : ndarray, shape (N, 3), optional
        P, N·m·s (zero when None).
    """
    energy = np.asarray(energy, dtype=float)
    inertial = np.asarray(inertial, dtype=float)
    work = np.zeros_like(energy) if work is None else work
    dissipated = np.zeros_like(energy) if dissipated is None else dissipated
    impulse = np.zeros_like(inertial) if impulse is None else impulse
    residual = energy - energy[0] - work + dissipated
    miss = np.linalg.norm(inertial - inertial[0] - impulse, axis=-1)
    return Balances(
        energy=residual / _scale(energy, work, dissipated),
        momentum=miss / _scale(np.linalg.norm(inertial, axis=-1), np.linalg.norm(impulse, axis=-1)),
    )


def spin_bound(torques: Torques, moments, omega0, span: float) -> float:
    """How many times |ω(0)| the spin may reach within ``span`` s (≥ 1), for the cost checks:
    |L| grows at most by the largest torque times the time (the gravity gradient's is at most
    3n²(I_max − I_min)/2, a damper's internal one adds none), and |ω| ≤ |L| / I_min.

    Parameters
    ----------
    torques : Torques
    moments : ndarray, shape (3,)
        Ascending principal moments, kg·m².
    omega0 : ndarray, shape (3,)
        rad/s.
    span : float
        s.
    """
    moments = np.asarray(moments, dtype=float)
    largest = np.linalg.norm(torques.body) + np.linalg.norm(torques.inertial)
    largest += 1.5 * torques.orbit_rate**2 * (moments[-1] - moments[0])
    spin = float(np.linalg.norm(omega0))
    reach = (float(np.linalg.norm(moments * omega0)) + largest * span) / moments[0]
    return max(1.0, reach / spin) if spin > 0 else 1.0


#: |h·λ| up to which the fixed-step methods are stable on a decaying mode e^(−λt) (the real
#: axis of their stability regions: forward Euler 2, classical RK4 2.785)
FIXED_STEP_STABILITY = {"euler": 2.0, "rk4": 2.785}


def damper_decay_rate(torques: Torques, moments) -> float:
    """The fastest rate (1/s) at which a damper's motion relative to the part decays,
    ``C (1/J + 1/I_min)``: from ``J σ' = −C σ − J ω'`` and ``I ω' ∋ C σ`` (0 without a damper)."""
    if not torques.has_damper:
        return 0.0
    return torques.damper_damping * (1.0 / torques.damper_inertia + 1.0 / float(np.min(moments)))


def check_stiffness(torques: Torques | None, moments, method, span: float, step: float | None) -> None:
    """Refuse a damper too stiff for the method, before any work, in one line with the reason and
    the bound: a fixed step above its stability limit over the decay rate (it would blow up), or
    for an adaptive method with a work budget (DOP853's ``max_radians``) more than that budget of
    ``rate × duration`` (its steps shrink to ~6/rate, however slow the tumble).

    Parameters
    ----------
    torques : Torques or None
    moments : ndarray, shape (3,)
        Principal moments, kg·m².
    method : Method
    span : float
        The run's duration, s.
    step : float or None
        The fixed step, s (fixed-step methods).
    """
    from ..limits import fmt

    if torques is None or not torques.has_damper:
        return
    rate = damper_decay_rate(torques, moments)
    what = (
        f"--damper {fmt(torques.damper_inertia)},{fmt(torques.damper_damping)}: stiff, its motion relative "
        f"to the part decays at C(1/J + 1/I_min) = {fmt(rate)} 1/s"
    )
    if method.fixed_step and step is not None:
        limit = FIXED_STEP_STABILITY.get(method.name, 2.0)
        if not rate * step <= limit:
            raise MeshtumbleError(
                f"{what}: --method {method.name} is unstable above a step of {limit:g}/rate = {fmt(limit / rate)} s "
                f"(the step is {fmt(step)} s); use a smaller --dt, or a weaker damper (lower C, higher J)"
            )
    elif method.max_radians is not None and not rate * span <= method.max_radians:
        raise MeshtumbleError(
            f"{what}: --method {method.name} would step at ~1/rate for {fmt(span)} s, rate × duration = "
            f"{fmt(rate * span)}, more than the {fmt(method.max_radians)} its work may take; "
            f"use a weaker damper (lower C, higher J) or a shorter --duration"
        )


def final_axis(moments: np.ndarray, body_momentum: np.ndarray, omega: np.ndarray) -> tuple[str, float]:
    """The principal axis the motion ends nearest to, and the fraction of |ω| about it at the end.

    Parameters
    ----------
    moments : ndarray, shape (3,)
        Ascending principal moments as simulated (equal ones exactly equal, symmetrised), kg·m².
    body_momentum : ndarray, shape (N, 3)
        Angular momentum (part and damper) in principal axes, kg·m²/s.
    omega : ndarray, shape (N, 3)
        ω in principal axes, rad/s.

    Returns
    -------
    name : str
        "min", "intermediate" or "max": the axis holding the largest part of the final momentum
        (of the final ω when the momentum is zero; "max" when both are). Axes of equal moments
        count as one: their plane is named "max" when it holds the largest moment, "min" when it
        holds the two smallest; "any" for three equal moments.
    fraction : float
        ``|ω| about that axis (or in that plane) / |ω|`` at the end (1: a pure spin; 0 when ω = 0).
    """
    groups: list[list[int]] = []
    for index in range(3):
        if groups and moments[index] == moments[groups[-1][0]]:
            groups[-1].append(index)
        else:
            groups.append([index])
    last, rate = body_momentum[-1], omega[-1]
    pick = last if np.any(last) else rate
    sizes = [float(np.linalg.norm(pick[group])) for group in groups]
    group = groups[int(np.argmax(sizes))] if any(sizes) else groups[-1]
    if len(group) == 3:
        name = "any"
    else:
        name = PRINCIPAL_NAMES[group[-1] if 2 in group else group[0]]
    size = float(np.linalg.norm(rate))
    return name, (float(np.linalg.norm(rate[group])) / size if size > 0 else 0.0)


@dataclass(frozen=True)
class TorquedRun:
    """What a torqued run adds to a ``Simulation`` (all in SI; (N, ...) per sample).

    Attributes
    ----------
    energy : ndarray (N,)
        Kinetic energy of the part and the damper, J.
    body_momentum : ndarray (N, 3)
        Part + damper angular momentum in principal axes, kg·m²/s.
    inertial : ndarray (N, 3)
        The same in the inertial frame.
    work, dissipated : ndarray (N,)
        W and D, J.
    impulse : ndarray (N, 3)
        P, N·m·s.
    torque_principal : ndarray (N, 3)
        The external torque in principal axes, N·m.
    torque_inertial : ndarray (N, 3)
        The same in the inertial frame.
    sigma : ndarray (N, 3) or None
        The damper's rate relative to the part, principal axes, rad/s.
    balances : Balances
    """

    energy: np.ndarray
    body_momentum: np.ndarray
    inertial: np.ndarray
    work: np.ndarray
    dissipated: np.ndarray
    impulse: np.ndarray
    torque_principal: np.ndarray
    torque_inertial: np.ndarray
    sigma: np.ndarray | None
    balances: Balances


def torqued_run(equations, moments, t, omega, q, extra) -> TorquedRun:
    """The diagnostics of a run of :class:`meshtumble.core.torques.Torques` equations.

    Parameters
    ----------
    equations : Torques
    moments : ndarray, shape (3,)
        Principal moments, kg·m².
    t : ndarray, shape (N,)
        s.
    omega, q : ndarray, shapes (N, 3) and (N, 4)
        Principal-frame ω (rad/s) and attitude (principal to inertial).
    extra : ndarray, shape (N, E)
        The extra state, laid out as ``equations.extra_names``.
    """
    names = equations.extra_names
    column = {name: extra[:, i] for i, name in enumerate(names)}
    sigma = np.column_stack([column[f"sigma{k}"] for k in (1, 2, 3)]) if equations.has_damper else None
    impulse = np.column_stack([column[f"impulse{k}"] for k in (1, 2, 3)])
    energy = equations.energy(moments, omega, sigma)
    body = equations.body_momentum(moments, omega, sigma)
    inertial = quat.rotate(q, body)
    torque = equations.body_torques(moments, q, t)
    return TorquedRun(
        energy=energy,
        body_momentum=body,
        inertial=inertial,
        work=column["work"],
        dissipated=column["dissipated"],
        impulse=impulse,
        torque_principal=torque,
        torque_inertial=quat.rotate(q, torque),
        sigma=sigma,
        balances=balances(energy, inertial, column["work"], column["dissipated"], impulse),
    )


def equations_of(
    axes, torque_body=None, torque_inertial=None, orbit_altitude=None, damper=None
) -> tuple[Torques | None, dict]:
    """The principal-frame :class:`Torques` of part-frame settings, and those settings for the
    summary (SI, unit-suffixed keys); (None, {}) when no model acts (a zero torque is none).

    Parameters
    ----------
    axes : ndarray, shape (3, 3)
        Principal axes as rows, part coordinates.
    torque_body, torque_inertial, orbit_altitude, damper
        As for :func:`simulate` (N·m in part axes, N·m inertial, m, (kg·m², N·m·s)).
    """

    def vector(value, name):
        if value is None:
            return np.zeros(3)
        vector = np.asarray(value, dtype=float)
        if vector.shape != (3,) or not np.all(np.isfinite(vector)):
            raise MeshtumbleError(f"--torque {name}: expected three finite numbers (N·m), got {value!r}")
        return vector

    body, inertial = vector(torque_body, "body"), vector(torque_inertial, "inertial")
    rate = 0.0
    if orbit_altitude is not None:
        if not (np.isfinite(orbit_altitude) and orbit_altitude > 0):
            raise MeshtumbleError(f"--orbit-altitude {orbit_altitude!r}: must be a positive altitude")
        rate = orbit_rate(float(orbit_altitude))
    from ..limits import check_damper

    inner, damping = (0.0, 0.0) if damper is None else check_damper(tuple(damper))
    torques = Torques(tuple(axes @ body), tuple(inertial), rate, inner, damping)
    if torques.models == ("torque-free",):
        return None, {}
    settings: dict = {"models": list(torques.models)}
    if any(body):
        settings["body_N_m"] = [float(x) for x in body]
    if any(inertial):
        settings["inertial_N_m"] = [float(x) for x in inertial]
    if rate:
        settings.update(orbit_altitude_m=float(orbit_altitude), orbit_rate_rad_s=rate, orbit_period_s=2 * np.pi / rate)
    if torques.has_damper:
        settings.update(damper_inertia_kg_m2=inner, damper_damping_N_m_s=damping)
    return torques, settings


def _momentum_angle(inertial: np.ndarray) -> np.ndarray:
    """Angle (N,) rad between L(t) (N, 3) and L(0)."""
    first = inertial[0]
    return np.arctan2(np.linalg.norm(np.cross(inertial, first), axis=-1), inertial @ first)


def torqued_fields(torques: Torques, settings: dict, moments, axes, t, omega, q, extra) -> dict:
    """The fields of a torqued run's ``Simulation`` beyond the common ones (its samples and frame):
    energy and momentum of part + damper, the balances as its errors, the torque, the damper's
    rate in part axes, the axis it ends nearest to, and no torque-free verdicts."""
    run = torqued_run(torques, moments, t, omega, q, extra)
    norm = np.linalg.norm(run.body_momentum, axis=-1)
    axis, fraction = final_axis(moments, run.body_momentum, omega)
    nearest = final_axis(moments, run.body_momentum[:1], omega[:1])[0]  # the same naming at the start
    return dict(
        energy=run.energy,
        angular_momentum_norm=norm,
        angular_momentum_inertial=run.inertial,
        rel_energy_error=run.balances.energy,
        rel_momentum_error=run.balances.momentum,
        momentum_angle=_momentum_angle(run.inertial),
        nearest_axis=nearest,
        stable=None,
        flip_interval=None,
        flip_times=np.empty(0),
        models=torques.models,
        torques=torques,
        rel_energy_balance_error=run.balances.energy,
        rel_momentum_balance_error=run.balances.momentum,
        torque_inertial=run.torque_inertial,
        work=run.work,
        dissipated=run.dissipated,
        damper_rate_part=None if run.sigma is None else run.sigma @ axes,
        final_axis=axis,
        final_axis_fraction=fraction,
        torque_settings=settings,
    )


def torqued_summary(sim) -> dict:
    """What a torqued ``Simulation`` adds to its summary: balances, torques, work, damper and the
    final axis; nothing for a torque-free run (its summary is unchanged: its errors are the balances)."""
    if sim.torques is None or sim.work is None or sim.dissipated is None:
        return {}
    out = {
        "models": list(sim.models),
        "max_rel_energy_balance_error": float(np.abs(sim.rel_energy_error).max()),
        "max_rel_momentum_balance_error": float(np.abs(sim.rel_momentum_error).max()),
        "torques": dict(sim.torque_settings),
        "final_energy_J": float(sim.energy[-1]),
        "final_angular_momentum_kg_m2_s": float(sim.angular_momentum_norm[-1]),
        "work_J": float(sim.work[-1]),
        "final_axis": sim.final_axis,
        "final_axis_rate_fraction": sim.final_axis_fraction,
    }
    if sim.torques.has_damper:
        out["energy_dissipated_J"] = float(sim.dissipated[-1])
    return out
