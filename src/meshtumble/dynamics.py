"""Dynamics stage: from a part's principal frame and an initial spin to its torque-free tumbling.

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
"unstable", no flips (physics.md §10). Symmetrising is chosen over evaluating the slightly
unequal moments so that the motion agrees with that verdict however long the run: with
I1 < I2 by 1e-8, a spin in the plane of the equal moments is an intermediate-axis spin whose
"flip" after thousands of seconds is tessellation noise, not physics. The exact solution handles
equal moments without NaN (k = 0, or ω constant for a sphere or a spin in the equal-moment plane).

No printing and no file I/O here.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from .core import integrators, rigidbody
from .core import quaternion as quat
from .core.inertia import classify_symmetry, symmetrized_moments
from .errors import MeshtumbleError
from .names import AXES, METHODS, PRINCIPAL_NAMES
from .options import SYMMETRY_RTOL

__all__ = ["AXES", "METHODS", "Simulation", "initial_omega", "simulate"]


def _check_frame(principal_moments, principal_axes):
    moments = np.asarray(principal_moments, dtype=float)
    axes = np.asarray(principal_axes, dtype=float)
    if moments.shape != (3,) or not np.all(np.isfinite(moments)) or np.any(moments <= 0):
        raise MeshtumbleError(f"principal moments must be 3 positive numbers, got {moments}")
    if np.any(np.diff(moments) < 0):
        raise MeshtumbleError(f"principal moments must be ascending, got {moments}")
    if axes.shape != (3, 3) or not np.allclose(axes @ axes.T, np.eye(3), atol=1e-9):
        raise MeshtumbleError("principal axes must be a 3x3 matrix of orthonormal rows")
    if np.linalg.det(axes) < 0:
        raise MeshtumbleError("principal axes must be right-handed (det = +1)")
    return moments, axes


def initial_omega(
    principal_moments, principal_axes, axis: str = "intermediate", spin: float = 4.0, perturb: float = 0.1
) -> np.ndarray:
    """The article's initial condition: ``spin`` about one axis, ``perturb`` about the others.

    Parameters
    ----------
    principal_moments : array_like, shape (3,)
        Ascending principal moments, kg·m².
    principal_axes : array_like, shape (3, 3)
        Unit principal axes as rows, in part coordinates, right-handed.
    axis : {"min", "intermediate", "max", "x", "y", "z"}
        Principal axis (the other two get ``perturb``) or part axis (the other two part axes
        get ``perturb``).
    spin, perturb : float
        rad/s. The article uses 4 and 0.1.

    Returns
    -------
    ndarray, shape (3,)
        ω0 in PART axes, rad/s.
    """
    _, axes = _check_frame(principal_moments, principal_axes)
    if axis not in AXES:
        raise MeshtumbleError(f"unknown axis {axis!r} (choose from {', '.join(AXES)})")
    index = AXES.index(axis) % 3
    omega = np.full(3, float(perturb))
    omega[index] = float(spin)
    return axes.T @ omega if axis in PRINCIPAL_NAMES else omega


@dataclass(frozen=True)
class Simulation:
    """A simulated tumble, in the part frame, with its diagnostics and analysis.

    Attributes
    ----------
    t_s : ndarray, shape (N,)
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
    energy_J, angular_momentum_norm : ndarray, shape (N,)
        Kinetic energy (J) and |L| (kg·m²/s) at each sample.
    angular_momentum_inertial : ndarray, shape (N, 3)
        L in the inertial frame, kg·m²/s (constant for an exact solution).
    rel_energy_error, rel_momentum_error : ndarray, shape (N,)
        ``E/E(0) − 1`` and ``|L|/|L(0)| − 1`` (zero when the initial value is zero).
    momentum_angle_rad : ndarray, shape (N,)
        Angle between inertial L(t) and L(0).
    quaternion_norm_error : ndarray, shape (N,)
        ``|q| − 1``.
    nearest_axis : str
        "min", "intermediate" or "max": the principal axis L(0) is closest to. For an
        axisymmetric part "symmetry axis" or "equal-moment plane" (whichever holds the larger
        part of L(0)); for a spherical one "any".
    stable : bool
        True when L circulates the axis it starts nearest to (a small wobble about the min or
        max axis, or a steady spin). False for a start near the intermediate axis: L is then on
        the far side of the separatrix from it, circulating the min or max axis in a wide orbit
        that carries the body through 180° flips; also False for a spin exactly about the
        intermediate axis (an unstable equilibrium) or a start on the separatrix. Always True
        for a symmetric part: free precession is neutrally stable.
    flip_interval_s : float or None
        2K/λ, the time between flips (sign changes of the ω component along the nearest axis),
        when not stable and periodic; None otherwise (always None for a symmetric part).
    flip_times_s : ndarray, shape (F,)
        Times within the run where the ω component along the nearest axis changes sign — for the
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
    precession_rate_rad_s : float or None
        Axisymmetric part: the body-frame free-precession rate of ω about the symmetry axis
        (physics.md §10), Ω = (I_s − I_p)/I_p · ω_s, with I_s the moment about the symmetry axis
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
    stable: bool
    flip_interval: float | None
    flip_times: np.ndarray = field(repr=False)
    step: float | None = None
    dt: float | None = None
    symmetry: str = "asymmetric"
    symmetry_tolerance: float = SYMMETRY_RTOL
    precession_rate: float | None = None

    @property
    def flips(self) -> int:
        """Number of flips seen in the run."""
        return int(self.flip_times.size)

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
            "stable": bool(self.stable),
            "flip_interval_s": None if self.flip_interval is None else float(self.flip_interval),
            "flips": self.flips,
            "precession_rate_rad_s": (None if self.precession_rate is None else float(self.precession_rate)),
            "max_rel_energy_error": float(np.abs(self.rel_energy_error).max()),
            "max_rel_momentum_error": float(np.abs(self.rel_momentum_error).max()),
            "max_momentum_angle_rad": float(self.momentum_angle.max()),
            "samples": int(t.size),
            "duration_s": float(t[-1] - t[0]) if t.size else 0.0,
            "dt_s": dt,
        }


def _relative(values: np.ndarray, reference: float) -> np.ndarray:
    return values / reference - 1 if reference > 0 else np.zeros_like(values)


def simulate(
    principal_moments,
    principal_axes,
    omega0_part,
    t,
    method: str = "exact",
    q0=None,
    rtol: float = 1e-12,
    atol: float = 1e-14,
    step: float | None = None,
    dt: float | None = None,
    progress: Callable[[float], None] | None = None,
    symmetry_tol: float = SYMMETRY_RTOL,
) -> Simulation:
    """Torque-free tumbling of a part, sampled at ``t``.

    Parameters
    ----------
    principal_moments : array_like, shape (3,)
        Ascending principal moments, kg·m².
    principal_axes : array_like, shape (3, 3)
        Unit principal axes as rows, in part coordinates, right-handed.
    omega0_part : array_like, shape (3,)
        Initial angular velocity in part axes, rad/s (see :func:`initial_omega`).
    t : array_like, shape (N,)
        Sample times, s; the initial state holds at t = 0. Ascending and ≥ 0 for the steppers.
    method : {"exact", "splitting", "rk4", "dop853", "euler"}
        ``exact`` evaluates the elliptic-function solution directly (no stepping); the others are
        :mod:`meshtumble.core.integrators`. ``splitting`` uses the sub-rotation order
        min–mid–max–mid–min (z-x-y-x-z in the T-handle's part axes).
    q0 : array_like, shape (4,), optional
        Initial part-frame attitude (scalar first); identity by default.
    rtol, atol : float
        Tolerances for ``dop853``.
    step : float, optional
        Fixed step for ``splitting``, ``rk4`` and ``euler``, s; default the sample spacing.
    dt : float, optional
        The sample spacing the caller chose, s (``summary()["dt_s"]``); default the fixed step
        if any, else the median spacing of ``t``.
    progress : callable(fraction), optional
        Called with the completed fraction, for a progress bar.
    symmetry_tol : float
        Moments equal within this relative tolerance are made exactly equal (their mean) and
        the run gets the symmetric verdict (module docstring). 0 keeps them as given.

    Returns
    -------
    Simulation
    """
    moments, axes = _check_frame(principal_moments, principal_axes)
    if not (np.isfinite(symmetry_tol) and 0 <= symmetry_tol < 1):
        raise MeshtumbleError(f"symmetry tolerance must be in [0, 1), got {symmetry_tol!r}")
    symmetry, symmetry_axis = classify_symmetry(moments, symmetry_tol)
    moments = symmetrized_moments(moments, symmetry, symmetry_axis)
    omega0_part = np.asarray(omega0_part, dtype=float)
    if omega0_part.shape != (3,) or not np.all(np.isfinite(omega0_part)):
        raise MeshtumbleError(f"initial angular velocity must be 3 finite numbers, got {omega0_part}")
    if method not in METHODS:
        raise MeshtumbleError(f"unknown method {method!r} (choose from {', '.join(METHODS)})")
    t = np.atleast_1d(np.asarray(t, dtype=float))
    if t.ndim != 1 or t.size == 0 or not np.all(np.isfinite(t)):
        raise MeshtumbleError("sample times must be a non-empty 1-D array of finite numbers")
    if method != "exact" and (np.any(np.diff(t) < 0) or t[0] < 0):
        raise MeshtumbleError(f"method {method!r} needs ascending sample times ≥ 0")

    axes_quat = quat.from_rotation_matrix(axes)  # part → principal coordinates
    q0_part = quat.identity() if q0 is None else quat.normalize(np.asarray(q0, dtype=float))
    q0_principal = quat.multiply(q0_part, quat.conjugate(axes_quat))
    omega0 = axes @ omega0_part

    solution = rigidbody.TorqueFreeSolution(moments, omega0, q0_principal)
    l0 = moments * omega0
    # the exact method lists the flip times when L(0) is nearest the intermediate axis
    lists_flips = (
        method == "exact" and symmetry == "asymmetric" and bool(np.any(l0)) and int(np.argmax(np.abs(l0))) == 1
    )
    check_cost(solution, t, method, omega0, lists_flips)
    if method == "exact":
        omega, q = solution.evaluate(t, progress=progress)
    elif method == "splitting":
        omega, q = integrators.splitting(
            moments, omega0, t, q0_principal, step=step, progress=progress, order=(0, 1, 2)
        )
    else:
        try:
            omega, q = integrators.integrate(
                method, moments, omega0, t, q0_principal, step=step, rtol=rtol, atol=atol, progress=progress
            )
        except RuntimeError as exc:  # DOP853 could not step (spacing below round-off)
            raise MeshtumbleError(
                f"--method {method}: {str(exc).splitlines()[0]}; use a lower --spin or another --method"
            ) from None

    omega_part = omega @ axes
    q_part = quat.multiply(q, axes_quat)
    energy = rigidbody.energy(moments, omega)
    norm = rigidbody.angular_momentum_norm(moments, omega)
    inertial = rigidbody.inertial_angular_momentum(moments, omega, q)
    l0 = moments * omega0
    inertial0 = quat.rotate(q0_principal, l0)
    angle = np.arctan2(np.linalg.norm(np.cross(inertial, inertial0), axis=-1), inertial @ inertial0)

    precession = None
    if symmetry == "asymmetric":
        nearest = int(np.argmax(np.abs(l0))) if np.any(l0) else 2
        nearest_name = PRINCIPAL_NAMES[nearest]
        circulated = int(solution.circulated_axis[0])
        stable = nearest != 1 and (circulated == nearest or solution.regime[0] == "stationary")
        interval = float(solution.half_period[0])
        flip_interval = None if stable or not np.isfinite(interval) else interval
    else:  # free precession (or none): neutrally stable, nothing flips
        stable, flip_interval = True, None
        if symmetry == "spherical":
            nearest_name, precession = "any", 0.0
        else:
            s = symmetry_axis
            plane = [1, 2] if s == 0 else [0, 1]
            across = float(np.linalg.norm(l0[plane]))
            nearest_name = "symmetry axis" if abs(l0[s]) >= across else "equal-moment plane"
            i_s, i_p = moments[s], moments[plane[0]]
            precession = float((i_s - i_p) / i_p * omega0[s]) + 0.0  # + 0.0: no −0.0
    if stable:
        flip_times = np.empty(0)
    elif method == "exact" and nearest == 1:
        flip_times = solution.intermediate_axis_zeros(t.max(), t.min())[0]
    else:
        flip_times = _sign_changes(t, omega[:, nearest])

    return Simulation(
        t=t,
        omega_part=omega_part,
        q_part=q_part,
        principal_moments=moments,
        principal_axes=axes,
        method=method,
        energy=energy,
        angular_momentum_norm=norm,
        angular_momentum_inertial=inertial,
        rel_energy_error=_relative(energy, rigidbody.energy(moments, omega0)),
        rel_momentum_error=_relative(norm, float(np.linalg.norm(l0))),
        momentum_angle=angle,
        quaternion_norm_error=np.linalg.norm(q_part, axis=-1) - 1,
        nearest_axis=nearest_name,
        stable=bool(stable),
        flip_interval=flip_interval,
        flip_times=flip_times,
        step=None if method in ("exact", "dop853") else step,
        dt=None if dt is None else float(dt),
        symmetry=symmetry,
        symmetry_tolerance=float(symmetry_tol),
        precession_rate=precession,
    )


#: most radians a DOP853 run may turn: its work grows with the angle (measured ~0.8 ms per radian
#: at rtol 1e-12, so about 3 minutes); the exact method costs the same at any spin
MAX_DOP853_RADIANS = 2e5


def check_cost(solution, t: np.ndarray, method: str, omega0: np.ndarray, lists_flips: bool = True) -> None:
    """Refuse a run whose memory or work would exceed the limits, before doing it.

    Memory: the samples, and for the exact method the flip times it lists, which grow with
    spin × duration (the interval 2K/λ between flips shrinks as the spin grows), through
    :func:`meshtumble.options.estimate_memory`. Work: DOP853's steps grow with the angle turned.
    """
    from .options import check_memory, estimate_memory, fmt

    span = float(t.max() - t.min())
    flips = 0.0
    if method == "exact" and lists_flips:
        interval = float(solution.half_period[0])
        if np.isfinite(interval) and interval > 0:
            flips = span / interval
        elif interval == 0:
            flips = np.inf
    needed = estimate_memory(samples=t.size, flips=flips)
    what = (
        f"{t.size} samples and {fmt(flips)} flips (spin × duration: {fmt(span)} s at "
        f"{fmt(float(np.linalg.norm(omega0)))} rad/s)"
        if flips
        else f"{t.size} samples"
    )
    if not np.isfinite(needed):
        raise MeshtumbleError(f"{what}: too many to list")
    check_memory(what, needed)
    if method == "dop853":
        angle = float(np.linalg.norm(omega0)) * span
        if angle > MAX_DOP853_RADIANS:
            raise MeshtumbleError(
                f"--method dop853 at {fmt(float(np.linalg.norm(omega0)))} rad/s for {fmt(span)} s "
                f"turns {fmt(angle)} rad, more than the {fmt(MAX_DOP853_RADIANS)} rad it may "
                f"(its work grows with the angle); use --method exact or a shorter --duration"
            )


def _sign_changes(t: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Linearly interpolated times where ``values`` changes sign between samples."""
    order = np.argsort(t, kind="stable")
    t, values = t[order], values[order]
    crossing = np.flatnonzero(np.signbit(values[:-1]) != np.signbit(values[1:]))
    v0, v1 = values[crossing], values[crossing + 1]
    return t[crossing] + (t[crossing + 1] - t[crossing]) * v0 / (v0 - v1)
