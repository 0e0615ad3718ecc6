"""Run a dynamics method and build the run's diagnostics: :func:`simulate` and :class:`Simulation`
(the start: :mod:`meshtumble.dynamics.start`; the limits checked before a run and the exact
method's runner: :mod:`meshtumble.dynamics.exactrun`). Frames and the symmetric parts: the
package docstring. External torques and a damper (:func:`equations_of`,
:mod:`meshtumble.core.torques`) replace the torque-free verdicts by balances and the axis the
motion ends nearest to (:mod:`meshtumble.dynamics.torqued`). No printing, no file I/O.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..core import quaternion as quat
from ..core import rigidbody
from ..core.inertia import classify_symmetry, symmetrized_moments
from ..core.integrators import TORQUE_FREE
from ..core.tolerances import DOP853_ATOL, DOP853_RTOL, SYMMETRY_RTOL
from ..core.torques import Torques
from ..errors import MeshtumbleError
from .analysis import analyze, lists_flips
from .exactrun import check_cost, exact_solution_of, run_exact
from .methods import MAX_DOP853_RADIANS, Method, get_method
from .start import check_frame, initial_omega
from .torqued import balances, check_stiffness, equations_of, spin_bound, torqued_fields, torqued_summary

__all__ = [
    "MAX_DOP853_RADIANS",
    "Simulation",
    "check_cost",
    "check_frame",
    "equations_of",
    "initial_omega",
    "run_exact",
    "simulate",
]


@dataclass(frozen=True)
class Simulation:
    """A simulated tumble, in the part frame, with its diagnostics and analysis.

    Attributes
    ----------
    t : ndarray, shape (N,)
        Sample times, s.
    omega_part : ndarray, shape (N, 3)
        Body angular velocity in part axes, rad/s.
    q_part : ndarray, shape (N, 4)
        Attitude, scalar first, part frame (about the centroid) to inertial.
    principal_moments : ndarray, shape (3,)
        Ascending, kg·m², as simulated: the given ones, with those equal within the symmetry
        tolerance replaced by their mean.
    principal_axes : ndarray, shape (3, 3)
        Rows: principal axes in part coordinates.
    method : str
        The name of its :class:`~meshtumble.dynamics.methods.Method`.
    energy, angular_momentum_norm : ndarray, shape (N,)
        Kinetic energy (J) and |L| (kg·m²/s) at each sample.
    angular_momentum_inertial : ndarray, shape (N, 3)
        L in the inertial frame, kg·m²/s (constant for an exact solution).
    rel_energy_error, rel_momentum_error : ndarray, shape (N,)
        ``E/E(0) − 1`` and ``|L|/|L(0)| − 1`` (zero when the initial value is zero).
    momentum_angle : ndarray, shape (N,)
        Angle between inertial L(t) and L(0), rad.
    quaternion_norm_error : ndarray, shape (N,)
        ``|q| − 1``.
    nearest_axis : str
        "min", "intermediate" or "max": the principal axis L(0) is closest to. For an
        axisymmetric part "symmetry axis" or "equal-moment plane" (whichever holds the larger
        part of L(0)); for a spherical one "any".
    stable : bool
        True when the polhode circles the axis L(0) is nearest to (a wobble about the min or
        max axis, or a steady spin about it). False for a start nearest the intermediate axis
        (the polhode then circles the min or max axis in a wide orbit that turns the body over),
        for a start nearest the min or max axis that is past the separatrix (it cones about the
        other one), for a spin exactly about the intermediate axis (an unstable equilibrium)
        and on the separatrix. Always True for a symmetric part: free precession is neutrally
        stable.
    flip_interval : float or None
        2K/λ, the time between tennis-racket flips (sign changes of ω along the intermediate
        axis, for a start nearest it whose polhode circles the min or max axis); None otherwise
        (always None for a symmetric part).
    flip_times : ndarray, shape (F,)
        Times within the run where the ω component along the intermediate axis changes sign — for the
        article's x-axis run with its PRINTED moments (0.299, 0.408, 0.116) kg·cm², every
        3.857445 s from t ≈ 2.256 s; the meshed built-in T-handle flips every 3.8424 s from
        t ≈ 2.247 s. Exact to round-off for ``method="exact"``, linearly interpolated between
        samples otherwise.
    step : float or None
        The fixed step used, if any, s.
    dt : float or None
        The sample spacing the caller asked for, s (reported as ``dt_s``).
    symmetry : {"asymmetric", "axisymmetric", "spherical"}
        Of the moments, within ``symmetry_tolerance``.
    symmetry_tolerance : float
        Relative.
    models : tuple of str
        The models of the equations of motion (``("torque-free",)``, or those of the torques).
    torques : Torques or None
        The torques and damper of a torqued run (principal frame); None when torque-free.
    rel_energy_balance_error, rel_momentum_balance_error : ndarray, shape (N,)
        The balance residuals of :mod:`meshtumble.dynamics.torqued` (torque-free: E − E(0) over
        max E, |L(t) − L(0)| over max |L|). For a torqued run ``rel_energy_error`` and
        ``rel_momentum_error`` are these too (the change of E and |L| is no error then), and
        ``energy``, ``angular_momentum_*`` are the part's and the damper's together.
    torque_inertial : ndarray, shape (N, 3), or None
        The external torque in the inertial frame, N·m (torqued runs).
    work, dissipated : ndarray, shape (N,), or None
        ∫ ω·τ dt and the damper's ∫ C|σ|² dt from t = 0, J (torqued runs).
    damper_rate_part : ndarray, shape (N, 3), or None
        The damper's rate σ relative to the part, in part axes, rad/s.
    final_axis : str or None
        Torqued runs: the principal axis the motion ends nearest to (largest component of the
        final part + damper momentum); ``final_axis_fraction`` is |ω| about it over |ω| at the
        end. ``stable``, ``flip_interval`` and ``flip_times`` are torque-free verdicts: a torqued
        run has None, None and no flip times.
    encircled_axis : str or None
        Torque-free runs: "min" or "max", the axis the polhode circles (D = L²/2E below or above
        I_mid, :mod:`meshtumble.dynamics.analysis`); None on the separatrix, at zero spin, for a
        sphere, and for a steady spin in the plane of two equal moments or about a symmetry axis.
    separatrix_margin : float or None
        (D − I_mid)/I_mid, signed and dimensionless: how far the motion is from changing its kind.
    polhode_period : float or None
        Period of ω(t) in the body, s (4K/λ; 2π/|Ω| for free precession); None when ω is constant.
    cone_half_angle, cone_half_angle_min : float or None
        Greatest and least angle between the encircled axis and L over the motion, rad.
    precession_rate : float or None
        Axisymmetric part: the body-frame free-precession rate of ω about the symmetry axis
        (docs/stability.md §4), Ω = (I_s − I_p)/I_p · ω_s, with I_s the moment about the symmetry axis
        (the row of ``principal_axes`` whose moment differs), I_p the other two and ω_s the
        component of ω(0) along that row. Signed: ω's component across the axis turns by
        +Ω about that row (counter-clockwise seen from its tip), ω_perp' = Ω e_s × ω_perp; the
        period of ω(t) is 2π/|Ω|. 0.0 for a spherical part (ω constant in the body frame);
        None for an asymmetric one.
    """

    t: np.ndarray
    omega_part: np.ndarray
    q_part: np.ndarray
    principal_moments: np.ndarray
    principal_axes: np.ndarray
    method: str
    energy: np.ndarray
    angular_momentum_norm: np.ndarray
    angular_momentum_inertial: np.ndarray
    rel_energy_error: np.ndarray
    rel_momentum_error: np.ndarray
    momentum_angle: np.ndarray
    quaternion_norm_error: np.ndarray
    nearest_axis: str
    stable: bool | None
    flip_interval: float | None
    flip_times: np.ndarray = field(repr=False)
    step: float | None = None
    dt: float | None = None
    symmetry: str = "asymmetric"
    symmetry_tolerance: float = SYMMETRY_RTOL
    precession_rate: float | None = None
    models: tuple[str, ...] = ("torque-free",)
    torques: Torques | None = None
    rel_energy_balance_error: np.ndarray | None = field(default=None, repr=False)
    rel_momentum_balance_error: np.ndarray | None = field(default=None, repr=False)
    torque_inertial: np.ndarray | None = field(default=None, repr=False)
    work: np.ndarray | None = field(default=None, repr=False)
    dissipated: np.ndarray | None = field(default=None, repr=False)
    damper_rate_part: np.ndarray | None = field(default=None, repr=False)
    final_axis: str | None = None
    final_axis_fraction: float | None = None
    torque_settings: dict = field(default_factory=dict)
    encircled_axis: str | None = None
    separatrix_margin: float | None = None
    polhode_period: float | None = None
    cone_half_angle: float | None = None
    cone_half_angle_min: float | None = None

    @property
    def torque_free(self) -> bool:
        """Whether no external torque and no damper act."""
        return self.torques is None

    @property
    def flips(self) -> int | None:
        """Number of flips seen in the run (None for a torqued run: flips are a torque-free verdict)."""
        return None if self.torques is not None else int(self.flip_times.size)

    @property
    def omega_principal(self) -> np.ndarray:
        """ω in principal axes (ascending moments), shape (N, 3), rad/s."""
        return self.omega_part @ self.principal_axes.T

    def summary(self) -> dict:
        """JSON-ready digest of the run (Python scalars and lists only)."""
        t = self.t
        if self.dt is not None:
            dt = float(self.dt)
        elif self.step is not None:
            dt = float(self.step)
        else:
            dt = float(np.median(np.diff(t))) if t.size > 1 else 0.0
        return {
            "method": self.method,
            "principal_moments_kg_m2": [float(x) for x in self.principal_moments],
            "omega0_rad_s": [float(x) for x in self.omega_part[0]],
            "energy_J": float(self.energy[0]),
            "angular_momentum_kg_m2_s": float(self.angular_momentum_norm[0]),
            "symmetry": self.symmetry,
            "nearest_axis": self.nearest_axis,
            "stable": None if self.stable is None else bool(self.stable),
            "flip_interval_s": None if self.flip_interval is None else float(self.flip_interval),
            "flips": self.flips,
            "precession_rate_rad_s": (None if self.precession_rate is None else float(self.precession_rate)),
            "encircled_axis": self.encircled_axis,
            "separatrix_margin": _maybe(self.separatrix_margin),
            "polhode_period_s": _maybe(self.polhode_period),
            "cone_half_angle_rad": _maybe(self.cone_half_angle),
            "cone_half_angle_min_rad": _maybe(self.cone_half_angle_min),
            "max_rel_energy_error": float(np.abs(self.rel_energy_error).max()),
            "max_rel_momentum_error": float(np.abs(self.rel_momentum_error).max()),
            "max_momentum_angle_rad": float(self.momentum_angle.max()),
            "samples": int(t.size),
            "duration_s": float(t[-1] - t[0]) if t.size else 0.0,
            "dt_s": dt,
            **torqued_summary(self),
        }


def _maybe(value: float | None) -> float | None:
    return None if value is None else float(value)


def _relative(values: np.ndarray, reference: float) -> np.ndarray:
    return values / reference - 1 if reference > 0 else np.zeros_like(values)


def simulate(
    principal_moments,
    principal_axes,
    omega0_part,
    t,
    method: str = "exact",
    q0=None,
    rtol: float = DOP853_RTOL,
    atol: float = DOP853_ATOL,
    step: float | None = None,
    dt: float | None = None,
    progress: Callable[[float], None] | None = None,
    symmetry_tol: float = SYMMETRY_RTOL,
    torque_body=None,
    torque_inertial=None,
    orbit_altitude: float | None = None,
    damper: tuple[float, float] | None = None,
) -> Simulation:
    """Tumbling of a part, torque-free unless torques or a damper are given, sampled at ``t``.

    Methods refuse the models they cannot integrate in one line naming those that can
    (``exact`` is torque-free only).

    Parameters
    ----------
    principal_moments, principal_axes : array_like, shapes (3,) and (3, 3)
        The part's principal frame, as for :func:`initial_omega` (ascending moments, kg·m²; unit
        axes as rows in part coordinates, right-handed).
    omega0_part : array_like, shape (3,)
        Initial angular velocity in part axes, rad/s (see :func:`initial_omega`).
    t : array_like, shape (N,)
        Sample times, s; the initial state holds at t = 0. Ascending and ≥ 0 for the steppers.
    method : str
        A name of :data:`meshtumble.dynamics.methods.METHODS`: ``exact`` evaluates the
        elliptic-function solution directly (no stepping); ``splitting``, ``rk4``, ``dop853`` and
        ``euler`` are :mod:`meshtumble.core.integrators` (``splitting`` with the sub-rotation
        order min–mid–max–mid–min, z-x-y-x-z in the T-handle's part axes).
    q0 : array_like, shape (4,), optional
        Initial part-frame attitude (scalar first); identity by default.
    rtol, atol : float
        Tolerances, for the methods that take them (``dop853``).
    step : float, optional
        Fixed step, s, for the fixed-step methods; default the sample spacing.
    dt : float, optional
        The sample spacing the caller chose, s (``summary()["dt_s"]``); default the fixed step
        if any, else the median spacing of ``t``.
    progress : callable(fraction), optional
        Called with the completed fraction, for a progress bar.
    symmetry_tol : float
        Moments equal within this relative tolerance are made exactly equal (their mean) and
        the run gets the symmetric verdict (package docstring). 0 keeps them as given.
    torque_body : array_like, shape (3,), optional
        A constant torque in PART axes, N·m.
    torque_inertial : array_like, shape (3,), optional
        A constant torque in the inertial frame, N·m.
    orbit_altitude : float, optional
        Altitude of a circular Earth orbit, m: its gravity-gradient torque (the orbit frame and
        the attitude relative to it: :mod:`meshtumble.core.torques`).
    damper : (J, C), optional
        A spherical nutation damper: inner inertia J kg·m², damping C N·m·s.

    Returns
    -------
    Simulation
    """
    moments, axes, symmetry, symmetry_axis = _checked_frame(principal_moments, principal_axes, symmetry_tol)
    omega0_part = np.asarray(omega0_part, dtype=float)
    if omega0_part.shape != (3,) or not np.all(np.isfinite(omega0_part)):
        raise MeshtumbleError(f"initial angular velocity must be 3 finite numbers, got {omega0_part}")
    chosen = get_method(method)
    t = _checked_times(t, chosen)

    axes_quat = quat.from_rotation_matrix(axes)  # part → principal coordinates
    q0_part = quat.identity() if q0 is None else quat.normalize(np.asarray(q0, dtype=float))
    q0_principal = quat.multiply(q0_part, quat.conjugate(axes_quat))
    omega0 = axes @ omega0_part

    torques, settings = equations_of(axes, torque_body, torque_inertial, orbit_altitude, damper)
    equations = TORQUE_FREE if torques is None else torques
    solution = _checked_cost(chosen, torques, moments, omega0, q0_principal, symmetry, t, step)
    out = _run(chosen, moments, omega0, t, q0_principal, equations, progress, step=step, rtol=rtol, atol=atol)
    omega, q = out[0], out[1]
    omega_part = omega @ axes
    omega_part[0] = omega0_part  # the initial ω as given (its round trip through the axes is round-off)
    q_part = quat.multiply(q, axes_quat)
    common = dict(
        t=t,
        omega_part=omega_part,
        q_part=q_part,
        principal_moments=moments,
        principal_axes=axes,
        method=method,
        quaternion_norm_error=np.linalg.norm(q_part, axis=-1) - 1,
        step=step if chosen.fixed_step else None,
        dt=None if dt is None else float(dt),
        symmetry=symmetry,
        symmetry_tolerance=float(symmetry_tol),
    )
    if torques is not None:
        return Simulation(**common, **torqued_fields(torques, settings, moments, axes, t, omega, q, out[2]))
    verdict = analyze(moments, omega0, symmetry, symmetry_axis, solution, t, omega, chosen.exact)
    return Simulation(**common, **_torque_free_fields(moments, omega0, q0_principal, omega, q, verdict))


def _checked_frame(principal_moments, principal_axes, symmetry_tol: float):
    """The checked principal frame, its symmetry (moments equal within ``symmetry_tol`` made
    equal) and the symmetry axis: ``(moments (3,), axes (3, 3), symmetry, axis index or None)``."""
    moments, axes = check_frame(principal_moments, principal_axes)
    if not (np.isfinite(symmetry_tol) and 0 <= symmetry_tol < 1):
        raise MeshtumbleError(f"symmetry tolerance must be in [0, 1), got {symmetry_tol!r}")
    symmetry, symmetry_axis = classify_symmetry(moments, symmetry_tol)
    return symmetrized_moments(moments, symmetry, symmetry_axis), axes, symmetry, symmetry_axis


def _checked_times(t, method: Method) -> np.ndarray:
    """Sample times (N,) s as a checked 1-D float array (ascending and ≥ 0 for a stepper)."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    if t.ndim != 1 or t.size == 0 or not np.all(np.isfinite(t)):
        raise MeshtumbleError("sample times must be a non-empty 1-D array of finite numbers")
    if not method.exact and (np.any(np.diff(t) < 0) or t[0] < 0):
        raise MeshtumbleError(f"method {method.name!r} needs ascending sample times ≥ 0")
    return t


def _checked_cost(method: Method, torques, moments, omega0, q0, symmetry: str, t: np.ndarray, step):
    """The models, stiffness, memory and work of the run checked before it (one-line refusals);
    returns the start's exact solution (built once, shared with the ``exact`` runner)."""
    method.check_models(TORQUE_FREE.models if torques is None else torques.models)
    fixed = step if step is not None else (float(np.min(np.diff(t))) if t.size > 1 else None)
    check_stiffness(torques, moments, method, float(np.ptp(t)), fixed)
    solution = exact_solution_of(moments, omega0, q0)
    fastest = omega0 if torques is None else omega0 * spin_bound(torques, moments, omega0, float(np.ptp(t)))
    check_cost(
        solution, t, method, fastest, method.exact and lists_flips(moments, omega0, symmetry), torques is not None
    )
    return solution


def _run(method: Method, moments, omega0, t, q0, equations, progress, **options):
    """``method.run`` in the principal frame; an integrator that cannot step is a one-line refusal."""
    try:
        return method.run(moments, omega0, t, q0, equations=equations, progress=progress, **options)
    except RuntimeError as exc:  # an integrator could not step (DOP853: spacing below round-off)
        raise MeshtumbleError(
            f"--method {method.name}: {str(exc).splitlines()[0]}; use a lower --spin or another --method"
        ) from None


def _torque_free_fields(moments, omega0, q0, omega, q, verdict) -> dict:
    """A torque-free run's invariants, their errors and its verdict, as :class:`Simulation` fields.

    ``moments`` (3,) kg·m², ``omega0`` (3,) rad/s, ``q0`` (4,), ``omega`` (N, 3) and ``q`` (N, 4) in
    the principal frame; ``verdict`` from :func:`meshtumble.dynamics.analysis.analyze`.
    """
    energy = rigidbody.energy(moments, omega)
    norm = rigidbody.angular_momentum_norm(moments, omega)
    inertial = rigidbody.inertial_angular_momentum(moments, omega, q)
    l0 = moments * omega0
    inertial0 = quat.rotate(q0, l0)
    angle = np.arctan2(np.linalg.norm(np.cross(inertial, inertial0), axis=-1), inertial @ inertial0)
    balance = balances(energy, inertial)
    return dict(
        energy=energy,
        angular_momentum_norm=norm,
        angular_momentum_inertial=inertial,
        rel_energy_error=_relative(energy, float(rigidbody.energy(moments, omega0))),
        rel_momentum_error=_relative(norm, float(np.linalg.norm(l0))),
        momentum_angle=angle,
        nearest_axis=verdict.nearest_axis,
        stable=verdict.stable,
        flip_interval=verdict.flip_interval,
        flip_times=verdict.flip_times,
        precession_rate=verdict.precession_rate,
        encircled_axis=verdict.encircled_axis,
        separatrix_margin=verdict.separatrix_margin,
        polhode_period=verdict.polhode_period,
        cone_half_angle=verdict.cone_half_angle,
        cone_half_angle_min=verdict.cone_half_angle_min,
        rel_energy_balance_error=balance.energy,
        rel_momentum_balance_error=balance.momentum,
    )
