"""External torques and a nutation damper as equations of motion for the steppers of
:mod:`meshtumble.core.integrators` (the seam of :class:`~meshtumble.core.integrators.TorqueFree`).

Everything is in the PRINCIPAL frame of the part (moments diagonal, kg·m²); ``q`` (scalar first)
maps principal-frame vectors to the inertial frame, ``R(q)`` its rotation matrix.

Models (combinable, :class:`Torques`)
-------------------------------------
``body-torque``
    A constant torque τ_b fixed in the part's axes, N·m.
``inertial-torque``
    A constant torque τ_i fixed in the inertial frame, N·m; on the part ``R(q)ᵀ τ_i``.
``gravity-gradient``
    The torque of a circular Earth orbit at rate ``n = √(μ / r³)``, ``r = R + altitude``
    (:data:`MU_EARTH`, :data:`R_EARTH`): ``τ = 3 n² ĉ × (I ĉ)``, ĉ the unit radial vector in
    the part's axes (Hughes, *Spacecraft Attitude Dynamics*, on gravitational torques). The orbit frame: the
    inertial frame is the orbit's frame at t = 0, X radial (zenith), Y along the velocity, Z the
    orbit normal (r × v); the radial direction turns about Z, ``r̂(t) = (cos nt, sin nt, 0)``.
    The part's attitude q(0) is relative to that frame (identity: part axes along X, Y, Z).
    The orbit is a given, not integrated: the part's motion does not disturb it.
``damper``
    A viscous spherical nutation damper (Hughes, on energy dissipation): an isotropic inner body of inertia J
    (kg·m², added at the centroid to the part's own inertia) in a spherical cavity, coupled by
    the viscous torque C·σ (C in N·m·s), σ its rate relative to the part (body axes):
    ``I ω' + ω × I ω = τ + C σ`` and ``J (ω' + σ') = −C σ − J ω × σ``. The part + damper
    momentum ``h = I ω + J (ω + σ)`` changes only by the external torque, and the energy
    ``T = ½ ωᵀ I ω + ½ J |ω + σ|²`` at the rate ``ω·τ − C |σ|²``. σ(0) = 0 (the damper turns
    with the part at the start).

Extra state. Beside (ω, q) the steppers integrate ``extra`` (:attr:`Torques.extra_names`): σ
(damper only), the work ``W = ∫ ω·τ dt`` (J), the dissipated energy ``D = ∫ C|σ|² dt`` (J) and
the inertial impulse ``P = ∫ R(q) τ dt`` (N·m·s), so that the energy and momentum balances
``E − E(0) − W + D`` and ``L − L(0) − P`` measure the integrator's error, not a quadrature's.

The rate functions take plain floats (one body, ``fns`` = :mod:`math`) or arrays (B,) (``fns``
= :mod:`numpy`) like the torque-free ones. No I/O.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .rate_source import QUATERNION_RATES, RateSource

__all__ = [
    "MODELS",
    "MU_EARTH",
    "R_EARTH",
    "Torques",
    "orbit_rate",
]

#: Earth's gravitational parameter GM, m³/s² (WGS 84, IERS Conventions 2010)
MU_EARTH = 3.986004418e14
#: Earth's equatorial radius, m (WGS 84)
R_EARTH = 6378.137e3
#: the models an equations object may combine, by name (what a method declares it supports)
MODELS = ("torque-free", "body-torque", "inertial-torque", "gravity-gradient", "damper")


def orbit_rate(altitude: float) -> float:
    """Mean motion ``n = √(μ / (R + altitude)³)`` of a circular Earth orbit, rad/s (altitude in m)."""
    return math.sqrt(MU_EARTH / (R_EARTH + altitude) ** 3)


def _to_body(a, b, c, d, x, y, z):
    """``R(q)ᵀ v``: an inertial vector in body axes (q scalar first, body to inertial)."""
    # R(q)ᵀ v = v + 2 w × (w × v) − 2 a (w × v) with w = (b, c, d)  (rotation by the conjugate)
    tx, ty, tz = c * z - d * y, d * x - b * z, b * y - c * x  # w × v
    ux, uy, uz = c * tz - d * ty, d * tx - b * tz, b * ty - c * tx  # w × (w × v)
    return x - 2 * a * tx + 2 * ux, y - 2 * a * ty + 2 * uy, z - 2 * a * tz + 2 * uz


def _to_inertial(a, b, c, d, x, y, z):
    """``R(q) v``: a body vector in inertial axes."""
    tx, ty, tz = c * z - d * y, d * x - b * z, b * y - c * x
    ux, uy, uz = c * tz - d * ty, d * tx - b * tz, b * ty - c * tx
    return x + 2 * a * tx + 2 * ux, y + 2 * a * ty + 2 * uy, z + 2 * a * tz + 2 * uz


@dataclass(frozen=True)
class Torques:
    """Equations of motion with external torques and a damper (module docstring), principal frame.

    Attributes
    ----------
    body : tuple of 3 floats
        Constant torque in the principal axes, N·m.
    inertial : tuple of 3 floats
        Constant torque in the inertial frame, N·m.
    orbit_rate : float
        n of the gravity-gradient orbit, rad/s; 0: no gravity gradient.
    damper_inertia : float
        J of the damper's inner body, kg·m²; 0: no damper.
    damper_damping : float
        C of the damper, N·m·s.
    """

    body: tuple[float, float, float] = (0.0, 0.0, 0.0)
    inertial: tuple[float, float, float] = (0.0, 0.0, 0.0)
    orbit_rate: float = 0.0
    damper_inertia: float = 0.0
    damper_damping: float = 0.0

    def __post_init__(self):
        for name in ("body", "inertial"):
            value = tuple(float(x) for x in getattr(self, name))
            if len(value) != 3 or not all(math.isfinite(x) for x in value):
                raise ValueError(f"{name} torque must be three finite numbers (N·m)")
            object.__setattr__(self, name, value)
        if not (math.isfinite(self.orbit_rate) and self.orbit_rate >= 0):
            raise ValueError("orbit rate must be finite and ≥ 0 (rad/s)")
        if not (math.isfinite(self.damper_inertia) and self.damper_inertia >= 0):
            raise ValueError("damper inertia must be finite and ≥ 0 (kg·m²)")
        if not (math.isfinite(self.damper_damping) and self.damper_damping >= 0):
            raise ValueError("damper damping must be finite and ≥ 0 (N·m·s)")
        if (self.damper_inertia > 0) != (self.damper_damping > 0):
            raise ValueError("a damper needs both its inertia J > 0 and its damping C > 0")

    @property
    def name(self) -> str:
        """The models, joined by '+' ("torque-free" when none acts)."""
        return "+".join(self.models)

    @property
    def models(self) -> tuple[str, ...]:
        """Names (of :data:`MODELS`) of the models that act; ``("torque-free",)`` when none does."""
        acting = []
        if any(self.body):
            acting.append("body-torque")
        if any(self.inertial):
            acting.append("inertial-torque")
        if self.orbit_rate > 0:
            acting.append("gravity-gradient")
        if self.has_damper:
            acting.append("damper")
        return tuple(acting) or ("torque-free",)

    @property
    def has_damper(self) -> bool:
        return self.damper_inertia > 0

    @property
    def extra_names(self) -> tuple[str, ...]:
        """The extra state beside (ω, q), in order: σ (damper), W, D, P (module docstring)."""
        sigma = ("sigma1", "sigma2", "sigma3") if self.has_damper else ()
        return (*sigma, "work", "dissipated", "impulse1", "impulse2", "impulse3")

    @property
    def extra_state(self) -> tuple[float, ...]:
        """The extra state at t = 0: all zero (σ(0) = 0, nothing done yet)."""
        return (0.0,) * len(self.extra_names)

    def torque_function(self, i1, i2, i3, fns):
        """``torque(t, a, b, c, d) -> (τ1, τ2, τ3)``: the external torque in body axes, N·m."""
        b1, b2, b3 = self.body
        x, y, z = self.inertial
        inertial = any(self.inertial)
        n = self.orbit_rate
        k = 3.0 * n * n
        cos, sin = fns.cos, fns.sin

        def torque(t, a, b, c, d):
            t1, t2, t3 = b1, b2, b3
            if inertial:
                u1, u2, u3 = _to_body(a, b, c, d, x, y, z)
                t1, t2, t3 = t1 + u1, t2 + u2, t3 + u3
            if n:
                c1, c2, c3 = _to_body(a, b, c, d, cos(n * t), sin(n * t), 0.0)
                t1 = t1 + k * (i3 - i2) * c2 * c3  # ĉ × I ĉ
                t2 = t2 + k * (i1 - i3) * c3 * c1
                t3 = t3 + k * (i2 - i1) * c1 * c2
            return t1, t2, t3

        return torque

    def angular_acceleration(self, i1, i2, i3, fns):
        """``rates(t, ω, q, *extra) -> (ω', *extra')`` (rad/s², and the extras' rates)."""
        torque = self.torque_function(i1, i2, i3, fns)
        k1, k2, k3 = (i2 - i3) / i1, (i3 - i1) / i2, (i1 - i2) / i3

        if not self.has_damper:

            def rates(t, w1, w2, w3, a, b, c, d, *extra):
                t1, t2, t3 = torque(t, a, b, c, d)
                p1, p2, p3 = _to_inertial(a, b, c, d, t1, t2, t3)
                return (
                    k1 * w2 * w3 + t1 / i1,
                    k2 * w3 * w1 + t2 / i2,
                    k3 * w1 * w2 + t3 / i3,
                    w1 * t1 + w2 * t2 + w3 * t3,
                    0.0 * w1,
                    p1,
                    p2,
                    p3,
                )

            return rates
        damping, inner = self.damper_damping, self.damper_inertia
        decay = damping / inner

        def damped(t, w1, w2, w3, a, b, c, d, s1, s2, s3, *extra):
            t1, t2, t3 = torque(t, a, b, c, d)
            p1, p2, p3 = _to_inertial(a, b, c, d, t1, t2, t3)
            d1 = k1 * w2 * w3 + (t1 + damping * s1) / i1
            d2 = k2 * w3 * w1 + (t2 + damping * s2) / i2
            d3 = k3 * w1 * w2 + (t3 + damping * s3) / i3
            return (
                d1,
                d2,
                d3,
                -decay * s1 - (w2 * s3 - w3 * s2) - d1,
                -decay * s2 - (w3 * s1 - w1 * s3) - d2,
                -decay * s3 - (w1 * s2 - w2 * s1) - d3,
                w1 * t1 + w2 * t2 + w3 * t3,
                damping * (s1 * s1 + s2 * s2 + s3 * s3),
                p1,
                p2,
                p3,
            )

        return damped

    def state_rates(self, i1, i2, i3, fns):
        """``rates(t, ω, q, *extra) -> (ω', q', *extra')``: the whole state's rates in one function
        (what :func:`angular_acceleration` gives, with ``q' = ½ Ξ(q) ω`` inline: the steppers' hot
        loop, about twice as fast as composing them)."""
        source = self.rate_source(i1, i2, i3, fns)
        if source is not None:  # the damper: compiled from the source the RK4 step inlines
            return source.compile()
        torque = self.torque_function(i1, i2, i3, fns)
        k1, k2, k3 = (i2 - i3) / i1, (i3 - i1) / i2, (i1 - i2) / i3

        def rates(t, w1, w2, w3, a, b, c, d, *extra):
            t1, t2, t3 = torque(t, a, b, c, d)
            p1, p2, p3 = _to_inertial(a, b, c, d, t1, t2, t3)
            return (
                k1 * w2 * w3 + t1 / i1,
                k2 * w3 * w1 + t2 / i2,
                k3 * w1 * w2 + t3 / i3,
                0.5 * (-b * w1 - c * w2 - d * w3),
                0.5 * (a * w1 - d * w2 + c * w3),
                0.5 * (d * w1 + a * w2 - b * w3),
                0.5 * (-c * w1 + b * w2 + a * w3),
                w1 * t1 + w2 * t2 + w3 * t3,
                0.0 * w1,
                p1,
                p2,
                p3,
            )

        return rates

    def rate_source(self, i1, i2, i3, fns) -> RateSource | None:
        """The whole state's rates with the damper as source (:meth:`state_rates`), for a stepper
        to compile inline; None without a damper. With the damper alone the work and the impulse
        have rate ±0 (``still``): no external torque."""
        if not self.has_damper:
            return None
        external = self.models != ("damper",)
        constants = dict(
            k1=(i2 - i3) / i1,
            k2=(i3 - i1) / i2,
            k3=(i1 - i2) / i3,
            i1=i1,
            i2=i2,
            i3=i3,
            damping=self.damper_damping,
            minus_decay=-(self.damper_damping / self.damper_inertia),
        )
        if external:
            constants.update(torque=self.torque_function(i1, i2, i3, fns), to_inertial=_to_inertial)
            body = [
                "t1, t2, t3 = torque(t, a, b, c, d)",
                "p1, p2, p3 = to_inertial(a, b, c, d, t1, t2, t3)",
                "d1 = k1 * w2 * w3 + (t1 + damping * s1) / i1",
                "d2 = k2 * w3 * w1 + (t2 + damping * s2) / i2",
                "d3 = k3 * w1 * w2 + (t3 + damping * s3) / i3",
            ]
            work, impulse = "w1 * t1 + w2 * t2 + w3 * t3", ("p1", "p2", "p3")
        else:  # the damper alone: no torque, no work, no impulse
            body = [
                "d1 = k1 * w2 * w3 + damping * s1 / i1",
                "d2 = k2 * w3 * w1 + damping * s2 / i2",
                "d3 = k3 * w1 * w2 + damping * s3 / i3",
            ]
            work, impulse = "0.0 * w1", ("0.0 * w1",) * 3
        rates = (
            "d1",
            "d2",
            "d3",
            *QUATERNION_RATES,
            "minus_decay * s1 - (w2 * s3 - w3 * s2) - d1",
            "minus_decay * s2 - (w3 * s1 - w1 * s3) - d2",
            "minus_decay * s3 - (w1 * s2 - w2 * s1) - d3",
            work,
            "damping * (s1 * s1 + s2 * s2 + s3 * s3)",
            *impulse,
        )
        state = ("w1", "w2", "w3", "a", "b", "c", "d", "s1", "s2", "s3", "work", "dissipated", "m1", "m2", "m3")
        return RateSource(state, tuple(body), rates, constants, still=() if external else (10, 12, 13, 14))

    def kick(self, i1, i2, i3, fns):
        """``kick(t, h, state) -> state``: the exact flow for time h of the torque alone, q frozen.

        With q (and t) held, the torque is constant, so ``m += h τ`` exactly; the work done is the
        change of ``Σ mᵢ²/(2Iᵢ)`` and the impulse ``h R(q) τ``, both exact for the sub-flow. For
        the Lie–Poisson splitting (:func:`meshtumble.core.integrators.splitting`); no damper.
        """
        if self.has_damper:
            raise ValueError("the damper's coupling is not a torque kick with q frozen")
        torque = self.torque_function(i1, i2, i3, fns)

        def kick(t, h, state):
            w1, w2, w3, a, b, c, d, work, dissipated, p1, p2, p3 = state
            t1, t2, t3 = torque(t, a, b, c, d)
            v1, v2, v3 = w1 + h * t1 / i1, w2 + h * t2 / i2, w3 + h * t3 / i3
            # ΔT = Σ ½ Iᵢ (vᵢ² − wᵢ²) = Σ ½ h τᵢ (vᵢ + wᵢ): the exact work of the sub-flow
            done = 0.5 * h * (t1 * (v1 + w1) + t2 * (v2 + w2) + t3 * (v3 + w3))
            u1, u2, u3 = _to_inertial(a, b, c, d, t1, t2, t3)
            return v1, v2, v3, a, b, c, d, work + done, dissipated, p1 + h * u1, p2 + h * u2, p3 + h * u3

        return kick

    def body_torques(self, moments, q, t) -> np.ndarray:
        """The external torque (N, 3) in body axes, N·m, at the samples ``q`` (N, 4), ``t`` (N,) s."""
        q = np.asarray(q, dtype=float)
        i1, i2, i3 = (float(m) for m in moments)
        torque = self.torque_function(i1, i2, i3, np)
        values = torque(np.asarray(t, dtype=float), q[:, 0], q[:, 1], q[:, 2], q[:, 3])
        return np.column_stack([np.broadcast_to(np.asarray(v, dtype=float), q.shape[:1]) for v in values])

    def energy(self, moments, omega, sigma=None) -> np.ndarray:
        """The kinetic energy (N,) J of the part (ω (N, 3)) and the damper (σ (N, 3), if any)."""
        omega = np.asarray(omega, dtype=float)
        energy = 0.5 * np.einsum("...i,i,...i->...", omega, np.asarray(moments, dtype=float), omega)
        if sigma is not None and self.has_damper:
            absolute = omega + sigma
            energy = energy + 0.5 * self.damper_inertia * np.einsum("...i,...i->...", absolute, absolute)
        return energy

    def body_momentum(self, moments, omega, sigma=None) -> np.ndarray:
        """The angular momentum (N, 3) kg·m²/s in body axes of the part and the damper (if any)."""
        momentum = np.asarray(omega, dtype=float) * np.asarray(moments, dtype=float)
        if sigma is not None and self.has_damper:
            momentum = momentum + self.damper_inertia * (omega + sigma)
        return momentum
