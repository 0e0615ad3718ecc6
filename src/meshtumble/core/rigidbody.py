"""Torque-free rigid body in its principal frame: invariants and the exact solution.

Everything is SI: principal moments in kg·m², angular velocities in rad/s (body frame), time in
s. Attitudes are scalar-first unit quaternions mapping body-frame vectors to the inertial frame
(see :mod:`meshtumble.core.quaternion`).

The exact solution follows Landau & Lifshitz, *Mechanics*, §37 (ω(t) in Jacobi elliptic
functions) and Celledoni, Fassò, Säfström & Zanna, "The exact computation of the free rigid body
motion and its use in splitting methods", SIAM J. Sci. Comput. 30 (2008) 2084–2112 (attitude as a
rotation taking the body angular momentum to a fixed axis, then a precession about that axis
whose angle is an elliptic integral of the third kind). It is evaluated directly at any times,
with no stepping, and is vectorised over times and over bodies.

Derivation notes (the working frame)
------------------------------------
Each body is relabelled by a proper signed permutation ``P`` (``ω_work = P ω``) so that axis 3 is
the axis the angular momentum circulates (max axis if ``L² > 2E·I_mid``, min axis otherwise),
axis 2 the intermediate one, and ``ω3 > 0``. With ``σ = sign(J3 − J1)``::

    ω = (a1 cn u, σ a2 sn u, a3 dn u),   u = λ t + u0,

which solves Euler's equations whichever way the moments are ordered. All the coefficients are
formed from sums of non-negative terms (``2E·J3 − L² = Σ Ji ωi² (J3 − Ji)`` etc.), so they carry
no cancellation; the complementary parameter ``k'² = 1 − k²`` is computed directly, and ``u0`` and
``K`` come from Carlson's ``R_F`` with ``k'²`` as an argument, so nothing is lost near the
separatrix.

Attitude: ``R(t) = C · Rz(φ(t)) · B(t)``, where ``B(t)`` is the shortest-arc rotation taking
``n = Iω/|L|`` to ``e3`` (never singular: ``n3 > 0``) and ``C`` is fixed by ``R(0)``. From
``Rᵀ R' = [ω]×`` one finds::

    φ' = 2E/L − σ J1 J2 a1 a2 λ dn / (L (L + c dn)),   c = J3 a3,

whose integral over ``u`` is written with ``α = L² − c² = J1² a1²``, ``β = c² k²`` as
(evaluated as ``α·G``, finite as ``α → 0``)::

    G(u) = L·A(am u) − (c/α) u + (L² β / (3 c α²)) sn³ R_J(cn², dn², 1, 1 + (β/α) sn²),
    A(φ) = ∫₀^φ dθ / (α + β sin²θ)  (elementary),

for ``|u| ≤ K``, extended by ``G(u + 2K) = G(u) + 2 G(K)``. On the separatrix (``k = 1``)
``G(u) = (2/√α) arctan(√α tanh(u/2) / (L + c))``. Then
``φ(t) = (2E/L) t − τ·α (G(u) − G(u0))`` with ``τ = σ J1 J2 a1 a2 / (α L)``.

Accuracy: round-off, times the condition number of the motion itself. Near the separatrix a
perturbation of the initial state grows by ~1/k' between passages near the unstable axis; that
factor (≈ 40 for the article's intermediate-axis case) applies to any method.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np
from scipy import special

from . import quaternion as quat

__all__ = [
    "TorqueFreeSolution",
    "angular_momentum_norm",
    "energy",
    "euler_rates",
    "exact_solution",
    "inertial_angular_momentum",
]


def energy(moments: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """Rotational kinetic energy ``E = ½ Σ Iᵢ ωᵢ²`` in J.

    Parameters
    ----------
    moments : array_like, shape (..., 3)
        Principal moments, kg·m².
    omega : array_like, shape (..., 3)
        Body angular velocity in the principal frame, rad/s.

    Returns
    -------
    ndarray, shape (...)
    """
    moments = np.asarray(moments, dtype=float)
    omega = np.asarray(omega, dtype=float)
    return 0.5 * np.sum(moments * omega * omega, axis=-1)


def angular_momentum_norm(moments: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """``|L| = |I ω|`` in kg·m²/s. Shapes as in :func:`energy`."""
    moments = np.asarray(moments, dtype=float)
    return np.linalg.norm(moments * np.asarray(omega, dtype=float), axis=-1)


def inertial_angular_momentum(moments: np.ndarray, omega: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Angular momentum in the inertial frame, ``R(q) I ω`` in kg·m²/s.

    Parameters
    ----------
    moments : array_like, shape (..., 3)
    omega : array_like, shape (..., 3)
    q : array_like, shape (..., 4)
        Body-to-inertial attitude, scalar first.

    Returns
    -------
    ndarray, shape (..., 3)
        Constant in time for a torque-free body; the test that catches wrong kinematics.
    """
    moments = np.asarray(moments, dtype=float)
    return quat.rotate(q, moments * np.asarray(omega, dtype=float))


def euler_rates(moments: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """Torque-free Euler equations ``ω' = I⁻¹ (I ω × ω)`` in the principal frame, rad/s².

    ``I1 ω1' = (I2 − I3) ω2 ω3`` and cyclic (Landau & Lifshitz §36, eq. 36.5).

    Parameters
    ----------
    moments : array_like, shape (..., 3)
    omega : array_like, shape (..., 3)

    Returns
    -------
    ndarray, shape (..., 3)
    """
    i1, i2, i3 = np.moveaxis(np.asarray(moments, dtype=float), -1, 0)
    w1, w2, w3 = np.moveaxis(np.asarray(omega, dtype=float), -1, 0)
    return np.stack(((i2 - i3) / i1 * w2 * w3, (i3 - i1) / i2 * w3 * w1, (i1 - i2) / i3 * w1 * w2), axis=-1)


# Proper signed permutations used to build the working frame (rows map old axes to new).
_SWAP_1_3 = np.array([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]])
_FLIP_2_3 = np.diag([1.0, -1.0, -1.0])
_FLIP_1_2 = np.diag([-1.0, -1.0, 1.0])

#: elements per evaluation chunk (keeps temporaries small; chunks run on a thread pool)
_CHUNK_ELEMENTS = 1 << 16
#: below this many samples in total, evaluate on the calling thread
_THREAD_MIN_ELEMENTS = 1 << 16


@dataclass(frozen=True)
class _Group:
    """Per-body constants of one regime, as (b, 1) columns ready to broadcast against t."""

    index: np.ndarray
    columns: dict


def _subgroup(group: _Group, rows) -> _Group:
    """The bodies ``rows`` (a slice or an index array into the group) of a group."""
    return _Group(group.index[rows], {k: v[rows] for k, v in group.columns.items()})


def _uniform_tasks(group: _Group, halves: np.ndarray, n_times: int) -> list:
    """Chunks of a uniform-grid evaluation: rows of bodies × whole blocks of samples.

    Rows stay in the caller's order (contiguous rows are written in place); a chunk uses the
    smallest block any of its bodies needs.
    """
    tasks = []
    rows = max(1, _UNIFORM_CHUNK_ELEMENTS // n_times)
    for start in range(0, group.index.size, rows):
        half = int(halves[start : start + rows].min())
        block = 2 * half + 1
        n_blocks = -(-n_times // block)
        per_chunk = -(-_UNIFORM_CHUNK_ELEMENTS // (rows * block))  # blocks per chunk
        n_chunks = -(-n_blocks // per_chunk)
        cols = -(-n_blocks // n_chunks) * block  # equal chunks, none nearly empty
        sub = _subgroup(group, slice(start, start + rows))
        for t0 in range(0, n_times, cols):
            tasks.append(("circulating", sub, slice(t0, t0 + cols), half))
    return tasks


class TorqueFreeSolution:
    """Exact torque-free motion of one or many rigid bodies, evaluated at any times.

    Parameters
    ----------
    moments : array_like, shape (3,) or (B, 3)
        Principal moments of inertia, kg·m², positive, in any order (relabelled internally).
    omega0 : array_like, shape (3,) or (B, 3)
        Body angular velocity at ``t = 0`` in the same principal frame, rad/s.
    q0 : array_like, shape (4,) or (B, 4), optional
        Attitude at ``t = 0`` (scalar first, body to inertial); identity by default.

    Notes
    -----
    Regimes, per body (:attr:`regime`): ``"circulating"`` (the generic case, including spin
    exactly about the min or max axis and symmetric bodies, where ``k = 0``), ``"separatrix"``
    (``L² = 2E·I_mid`` exactly with motion off the axis: the sech/tanh heteroclinic orbit) and
    ``"stationary"`` (zero spin, a sphere, spin exactly about the intermediate axis, or spin in the
    degenerate plane of a symmetric body: ω is constant and the body turns uniformly about it).
    See the module docstring for the formulas and sources.
    """

    def __init__(self, moments, omega0, q0=None):
        moments = np.asarray(moments, dtype=float)
        omega0 = np.asarray(omega0, dtype=float)
        self._batched = moments.ndim == 2 or omega0.ndim == 2 or (q0 is not None and np.ndim(q0) == 2)
        shape = np.broadcast_shapes(moments.shape, omega0.shape)
        if shape[-1] != 3 or len(shape) > 2:
            raise ValueError(f"moments and omega0 must have shape (3,) or (B, 3), got {shape}")
        moments = np.broadcast_to(moments, shape).reshape(-1, 3)
        omega0 = np.broadcast_to(omega0, shape).reshape(-1, 3)
        if q0 is None:
            q0 = quat.identity((moments.shape[0],))
        q0 = np.broadcast_to(np.asarray(q0, dtype=float), (moments.shape[0], 4)).copy()
        if moments.shape[0] != q0.shape[0]:
            raise ValueError("q0 must have shape (4,) or (B, 4) matching the bodies")
        if not np.all(np.isfinite(moments)) or np.any(moments <= 0):
            raise ValueError("principal moments must be finite and positive")
        if not np.all(np.isfinite(omega0)):
            raise ValueError("omega0 must be finite")
        self.moments = moments
        self.omega0 = omega0
        self.q0 = quat.normalize(q0)
        self._setup()

    # ------------------------------------------------------------------ construction
    def _setup(self) -> None:
        n_bodies = self.moments.shape[0]
        order = np.argsort(self.moments, axis=1, kind="stable")
        perm = np.zeros((n_bodies, 3, 3))
        np.put_along_axis(perm, order[:, :, None], 1.0, axis=2)
        perm[:, 1, :] *= np.rint(np.linalg.det(perm))[:, None]  # make it a proper rotation
        sorted_moments = np.take_along_axis(self.moments, order, axis=1)
        w = np.einsum("bij,bj->bi", perm, self.omega0)
        i1, i2, i3 = sorted_moments.T
        w1, _w2, w3 = w.T
        # L² − 2E·I_mid from non-negative pieces: > 0 circulates the max axis, < 0 the min axis.
        separatrix_gap = i3 * w3 * w3 * (i3 - i2) - i1 * w1 * w1 * (i2 - i1)
        about_min = separatrix_gap < 0
        separatrix = (separatrix_gap == 0) & (w1 != 0) & (w3 != 0) & (i1 < i2) & (i2 < i3)
        stationary = (separatrix_gap == 0) & ~separatrix

        perm = np.where(about_min[:, None, None], _SWAP_1_3 @ perm, perm)
        work_moments = np.where(about_min[:, None], sorted_moments[:, ::-1], sorted_moments)
        w = np.einsum("bij,bj->bi", perm, self.omega0)
        perm = np.where((w[:, 2] < 0)[:, None, None], _FLIP_2_3 @ perm, perm)
        w = np.einsum("bij,bj->bi", perm, self.omega0)
        perm = np.where((separatrix & (w[:, 0] < 0))[:, None, None], _FLIP_1_2 @ perm, perm)
        w = np.einsum("bij,bj->bi", perm, self.omega0)

        self._perm = perm
        self._perm_quat = quat.from_rotation_matrix(perm)
        self.regime = np.where(stationary, "stationary", np.where(separatrix, "separatrix", "circulating"))
        #: index (into the caller's axes) of the axis L circulates; -1 when not circulating
        self.circulated_axis = np.where(stationary | separatrix, -1, np.where(about_min, order[:, 0], order[:, 2]))
        self.energy = energy(self.moments, self.omega0)
        self.angular_momentum_norm = angular_momentum_norm(self.moments, self.omega0)

        moving = ~stationary
        with np.errstate(divide="ignore", invalid="ignore"):
            c = self._elliptic_constants(work_moments, w)
        nan = np.full(n_bodies, np.nan)
        self.modulus_squared = np.where(moving, c["m"], nan)
        self.complementary_modulus_squared = np.where(moving, c["mc"], nan)
        self.rate = np.where(moving, c["lam"], nan)
        self.quarter_period = np.where(moving, c["K"], np.inf)
        #: period of ω(t), 4K/λ (inf when not periodic)
        self.omega_period = np.where(moving & ~separatrix, 4 * c["K"] / c["lam"], np.inf)
        #: time between sign changes of the intermediate-axis component of ω, 2K/λ
        self.half_period = self.omega_period / 2

        q_work0 = quat.multiply(self.q0, quat.conjugate(self._perm_quat))
        self._groups = {}
        for name, mask in (("circulating", moving & ~separatrix), ("separatrix", separatrix)):
            index = np.flatnonzero(mask)
            if index.size:
                columns = {key: value[index, None] for key, value in c.items()}
                columns["perm"] = perm[index]
                columns["p"] = self._perm_quat[index]
                group = _Group(index, columns)
                # φ(0) = 0 and C = R_work(0) B(0)ᵀ: evaluate the phase at t = 0 once.
                _, b0, g0 = self._phase(name, group, np.zeros(1))
                columns["G0"] = g0
                columns["c0"] = quat.multiply(q_work0[index], quat.conjugate(b0[:, 0]))
                if name == "circulating":
                    columns.update(_uniform_constants(columns))
                self._groups[name] = group
        index = np.flatnonzero(stationary)
        if index.size:
            self._groups["stationary"] = _Group(index, {})

    @staticmethod
    def _elliptic_constants(j: np.ndarray, w: np.ndarray) -> dict:
        """Constants of the elliptic solution in the working frame (see module docstring)."""
        j1, j2, j3 = j.T
        w1, w2, w3 = w.T
        sigma = np.sign(j3 - j1)
        two_e = j1 * w1 * w1 + j2 * w2 * w2 + j3 * w3 * w3
        l2 = (j1 * w1) ** 2 + (j2 * w2) ** 2 + (j3 * w3) ** 2
        ell = np.sqrt(l2)
        p3 = j1 * w1 * w1 * (j3 - j1) + j2 * w2 * w2 * (j3 - j2)  # 2E·J3 − L², sign σ
        p1 = j2 * w2 * w2 * (j2 - j1) + j3 * w3 * w3 * (j3 - j1)  # L² − 2E·J1, sign σ
        gap = j3 * w3 * w3 * (j3 - j2) - j1 * w1 * w1 * (j2 - j1)  # L² − 2E·J2, sign σ
        a1 = np.sqrt(p3 / (j1 * (j3 - j1)))
        a2 = np.sqrt(p3 / (j2 * (j3 - j2)))
        a3 = np.sqrt(p1 / (j3 * (j3 - j1)))
        lam = np.sqrt((j3 - j2) * p1 / (j1 * j2 * j3))
        m = (j2 - j1) * p3 / ((j3 - j2) * p1)
        mc = (j3 - j1) * gap / ((j3 - j2) * p1)
        # Near the separatrix take m = 1 − k'² (to half an ulp) so that ellipj's quarter period
        # is the K computed from k'²: the quotient above can land an ulp or two off, even above
        # 1 (ellipj: NaN), which shifts sn's period when k'² is below ~1e-16.
        m = np.minimum(np.where(mc < 0.5, 1.0 - mc, m), 1.0)
        # Initial amplitude φ0: cos φ0 = ω1/a1, sin φ0 = σ ω2/a2 (scaled to avoid 0/0).
        phi0 = np.arctan2(sigma * w2 * np.sqrt(j2 * (j3 - j2) * sigma), w1 * np.sqrt(j1 * (j3 - j1) * sigma))
        s0, c0 = np.sin(phi0), np.cos(phi0)
        big_k = special.elliprf(0.0, mc, 1.0)
        # elliprf overflows for subnormal k'²; there K = ln(4/k') to all digits
        big_k = np.where(np.isinf(big_k) & (mc > 0), np.log(4.0) - 0.5 * np.log(mc), big_k)
        f_reduced = s0 * special.elliprf(c0 * c0, c0 * c0 + mc * s0 * s0, 1.0)
        u0 = np.where(c0 >= 0, f_reduced, np.copysign(2.0, s0) * big_k - f_reduced)
        cc = j3 * a3
        alpha = (j1 * a1) ** 2
        beta = cc * cc * m
        # Below this, B(t) is constant to round-off (the twist is O(α/L²)); α = 0 is spin
        # exactly about axis 3.
        has_twist = alpha > 1e-200 * l2
        # τ = twist/α = σ J2 a2 / (J1 a1 L), finite as a1 → 0
        tau = sigma * j2 / (j1 * ell) * np.sqrt(j1 * (j3 - j1) / (j2 * (j3 - j2)))
        constants = dict(
            sigma=sigma,
            a1=a1,
            a2=a2,
            a3=a3,
            lam=lam,
            m=m,
            mc=mc,
            K=big_k,
            u0=u0,
            ell=ell,
            nu=two_e / ell,
            c=cc,
            alpha=np.where(has_twist, alpha, 1.0),
            beta=beta,
            beta_over_alpha=np.where(has_twist, beta / alpha, 0.0),
            tau=np.where(has_twist, tau, 0.0),
            j1=j1,
            j2=j2,
            j3=j3,
        )
        constants["half_period"] = 2 * big_k / lam
        # P(K) (see _twist_integral), by doubling where R_J would lose digits
        ratio = constants["beta_over_alpha"]
        p_k = ratio / 3 * special.elliprj(0.0, mc, 1.0, 1.0 + ratio)
        fix = (mc < _RJ_SAFE_DN2) & (ratio > 0) & np.isfinite(big_k)
        if np.any(fix):
            p_k[fix] = _third_kind_by_doubling(big_k[fix], m[fix], mc[fix], ratio[fix], big_k[fix])
        constants["P_K"] = p_k
        # G over one period of dn, 2·G(K): sn = 1, cn = 0, dn = k'.
        constants["G_period"] = 2 * _twist_integral(
            constants, big_k, np.ones_like(big_k), np.zeros_like(big_k), np.sqrt(mc)
        )
        return constants

    # ------------------------------------------------------------------ evaluation
    @staticmethod
    def _phase(kind: str, group: _Group, t: np.ndarray):
        """ω in the working frame, B(t) and the twist integral G(u(t)); shapes (b, n, ·)."""
        c = group.columns
        if kind == "circulating":
            sn, cn, dn, g = _circulating_state(c, t)
        else:
            u = c["lam"] * t + c["u0"]
            decay = np.exp(-np.abs(u))
            sn = np.sign(u) * (1 - decay * decay) / (1 + decay * decay)
            cn = dn = 2 * decay / (1 + decay * decay)
            root_alpha = np.sqrt(c["alpha"])
            g = 2 * root_alpha * np.arctan(root_alpha * np.tanh(0.5 * u) / (c["ell"] + c["c"]))
        omega = np.stack((c["a1"] * cn, c["sigma"] * c["a2"] * sn, c["a3"] * dn), axis=-1)
        n1 = c["j1"] * omega[..., 0] / c["ell"]
        n2 = c["j2"] * omega[..., 1] / c["ell"]
        n3 = c["j3"] * omega[..., 2] / c["ell"]
        b = np.stack((1 + n3, n2, -n1, np.zeros_like(n1)), axis=-1)
        return omega, quat.normalize(b), g

    def _evaluate_group(self, kind, group, t, omega_out, q_out):
        c = group.columns
        omega_work, b, g = self._phase(kind, group, t[None, :])
        phi = c["nu"] * t - c["tau"] * (g - c["G0"])
        bp = quat.multiply(b, c["p"][:, None, :])
        half = 0.5 * phi
        cz, sz = np.cos(half), np.sin(half)
        rotated = np.stack(
            (
                cz * bp[..., 0] - sz * bp[..., 3],
                cz * bp[..., 1] - sz * bp[..., 2],
                cz * bp[..., 2] + sz * bp[..., 1],
                cz * bp[..., 3] + sz * bp[..., 0],
            ),
            axis=-1,
        )
        omega_out[...] = np.einsum("bji,bnj->bni", c["perm"], omega_work)
        q_out[...] = quat.multiply(c["c0"][:, None, :], rotated)

    def evaluate(
        self, t, progress: Callable[[float], None] | None = None, workers: int | None = None, *, method: str = "auto"
    ):
        """Angular velocity and attitude at the times ``t``.

        Parameters
        ----------
        t : array_like, shape (N,) or scalar
            Times in s (any order, any sign; the initial state holds at t = 0).
        progress : callable(fraction), optional
            Called with the completed fraction after each chunk.
        workers : int, optional
            Threads for the chunks (numpy and scipy release the GIL); default: CPU count.
            Small evaluations run on the calling thread.
        method : {"auto", "direct"}, keyword-only
            ``"auto"`` (default) detects a uniform grid ``t[i] = t[0] + i·dt`` (to 4 ulps of
            ``max |t|``) and evaluates the elliptic functions exactly only every M samples,
            filling in with the addition theorems (:func:`_evaluate_uniform`); it agrees with
            ``"direct"``, which evaluates every sample independently, to round-off.

        Returns
        -------
        omega : ndarray, shape (B, N, 3) or (N, 3)
            Body angular velocity in the caller's principal axes, rad/s.
        q : ndarray, shape (B, N, 4) or (N, 4)
            Body-to-inertial attitude, scalar first.
        """
        t = np.atleast_1d(np.asarray(t, dtype=float))
        if t.ndim != 1:
            raise ValueError("t must be a scalar or a 1-D array")
        n_bodies, n_times = self.moments.shape[0], t.size
        omega = np.empty((n_bodies, n_times, 3))
        q = np.empty((n_bodies, n_times, 4))
        if "stationary" in self._groups:
            index = self._groups["stationary"].index
            w = self.omega0[index]
            omega[index] = w[:, None, :]
            turn = quat.from_rotation_vector(w[:, None, :] * t[None, :, None])
            q[index] = quat.multiply(self.q0[index][:, None, :], turn)

        tasks = []
        if method not in ("auto", "direct"):
            raise ValueError(f"method must be 'auto' or 'direct', got {method!r}")
        dt = None
        if method == "auto" and "circulating" in self._groups:
            dt = _uniform_step(t)
        for kind in ("circulating", "separatrix"):
            if kind not in self._groups:
                continue
            group = self._groups[kind]
            if kind == "circulating" and dt is not None:
                blocks = _block_half_length(group.columns, dt, n_times)
                fast = np.flatnonzero(blocks)
                tasks += _uniform_tasks(_subgroup(group, fast), blocks[fast], n_times)
                group = _subgroup(group, np.flatnonzero(blocks == 0))
                if not group.index.size:
                    continue
            rows = max(1, _CHUNK_ELEMENTS // max(n_times, 1))
            cols = min(n_times, max(1, _CHUNK_ELEMENTS // rows))
            for start in range(0, group.index.size, rows):
                sub = _subgroup(group, slice(start, start + rows))
                for t0 in range(0, n_times, cols):
                    tasks.append((kind, sub, slice(t0, t0 + cols), 0))

        def run(task):
            kind, sub, cols, block = task
            rows = sub.index
            if rows[-1] - rows[0] == rows.size - 1:  # contiguous: a view, not a scatter
                rows = slice(rows[0], rows[-1] + 1)
                w_chunk, q_chunk = omega[rows, cols], q[rows, cols]
            else:
                w_chunk = np.empty((sub.index.size, t[cols].size, 3))
                q_chunk = np.empty((sub.index.size, t[cols].size, 4))
            if block:
                _evaluate_uniform(sub.columns, t[cols], dt, block, w_chunk, q_chunk)
            else:
                self._evaluate_group(kind, sub, t[cols], w_chunk, q_chunk)
            if not isinstance(rows, slice):
                omega[rows, cols] = w_chunk
                q[rows, cols] = q_chunk

        workers = min(workers or os.cpu_count() or 1, len(tasks))
        # threads pay only when there is enough work to share out
        if n_times * sum(task[1].index.size for task in tasks) < _THREAD_MIN_ELEMENTS:
            workers = 1
        pool = ThreadPoolExecutor(max_workers=workers) if workers > 1 else None
        try:
            results = pool.map(run, tasks) if pool else map(run, tasks)
            for done, _ in enumerate(results, start=1):  # progress reported on this thread
                if progress is not None:
                    progress(done / len(tasks))
        finally:
            if pool:
                pool.shutdown()
        if not tasks and progress is not None:
            progress(1.0)
        if not self._batched:
            return omega[0], q[0]
        return omega, q

    def intermediate_axis_zeros(self, t_end: float, t_start: float = 0.0) -> list[np.ndarray]:
        """Times in ``[t_start, t_end]`` where ω along the intermediate axis changes sign.

        These are the zeros of ``sn(λt + u0)``, ``t = (2Kn − u0)/λ``, exact to round-off.

        Returns
        -------
        list of ndarray
            One array of times (s) per body; empty unless the body is circulating with a
            non-zero intermediate component (for a body circulating the min or max axis after a
            start near the intermediate axis, these are the 180° flips of the tennis racket).
        """
        zeros = [np.empty(0) for _ in range(self.moments.shape[0])]
        group = self._groups.get("circulating")
        if group is None:
            return zeros
        c = group.columns
        for row, body in enumerate(group.index):
            lam, u0, big_k = c["lam"][row, 0], c["u0"][row, 0], c["K"][row, 0]
            if c["a2"][row, 0] == 0:
                continue
            first = np.ceil((lam * t_start + u0) / (2 * big_k))
            last = np.floor((lam * t_end + u0) / (2 * big_k))
            zeros[body] = (2 * big_k * np.arange(first, last + 1) - u0) / lam
        return zeros


# ---------------------------------------------------------------------- uniform time grids
#: grids shorter than this are evaluated directly
_UNIFORM_MIN_SAMPLES = 64
#: bounds on the offsets each side of an anchor (block 2H + 1 samples) on a uniform grid
_BLOCK_MIN, _BLOCK_MAX = 4, 128
#: elements per fast-path chunk (its temporaries stay in cache)
_UNIFORM_CHUNK_ELEMENTS = 1 << 14


def _uniform_step(t: np.ndarray) -> float | None:
    """``dt`` if ``t[i] = t[0] + i·dt`` to within 4 ulps of ``max |t|``, else None."""
    n = t.size
    if n < _UNIFORM_MIN_SAMPLES:
        return None
    t0, t1 = float(t[0]), float(t[-1])
    dt = (t1 - t0) / (n - 1)
    if not (np.isfinite(t0) and np.isfinite(t1) and np.isfinite(dt)):
        return None
    grid = np.arange(n, dtype=float)
    grid *= dt
    grid += t0
    grid -= t
    tolerance = 4 * np.spacing(max(abs(t0), abs(t1)))
    return dt if np.abs(grid).max() <= tolerance else None


def _uniform_constants(c: dict) -> dict:
    """Per-body constants of the uniform-grid evaluation (:func:`_evaluate_uniform`)."""
    rho = c["beta_over_alpha"]  # β/α = J3 (J2 − J1) / (J1 (J3 − J2)): moments only
    root_rho = np.sqrt(rho)
    big_r = np.sqrt((c["m"] + rho) * (1 + rho))
    corr_scale = np.where(big_r > 0, root_rho / np.where(big_r > 0, big_r, 1.0), 0.0)
    scale = np.concatenate((c["a1"], c["sigma"] * c["a2"], c["a3"]), axis=1)  # ω = scale·(cn, sn, dn)
    jn = np.concatenate((c["j1"], c["j2"], c["j3"]), axis=1) * scale / c["ell"]  # n = jn·(cn, sn, dn)
    # q = c0 ⊗ x ⊗ p is linear in x; row j of this matrix is c0 ⊗ e_j ⊗ p. With
    # x = (cz b0, cz n2 + sz n1, sz n2 − cz n1, sz b0) and n1 = jn1 cn, n2 = jn2 sn, q is the
    # product of (cz b0, sz b0, cz sn, sz cn, sz sn, cz cn) with the rows below.
    basis = np.eye(4)[None, :, :]
    rows = quat.multiply(c["c0"][:, None, :], quat.multiply(basis, c["p"][:, None, :]))
    jn1, jn2 = jn[:, 0, None], jn[:, 1, None]
    q_matrix = np.stack(
        (rows[:, 0], rows[:, 3], jn2 * rows[:, 1], jn1 * rows[:, 1], jn2 * rows[:, 2], -jn1 * rows[:, 2]), axis=1
    )
    # Largest |λ·v| the addition formulas take (see _evaluate_uniform).
    with np.errstate(divide="ignore"):
        reach = np.minimum(
            1.2, np.minimum(3.0 / np.sqrt(1 + rho), 3.0 / (root_rho * np.sqrt((c["m"] + rho) / (1 + rho))))
        )
    return dict(
        rho=rho,
        one_p_rho=1 + rho,
        root_1p_rho=np.sqrt(1 + rho),
        corr_q=root_rho * big_r,
        half_psi=-0.5 * c["tau"] * c["ell"] / np.sqrt(1 + rho),
        half_corr=-0.5 * c["tau"] * c["ell"] ** 2 / c["c"] * corr_scale,
        pi_coeff=c["tau"] * c["ell"] ** 2 / c["c"],
        reach=reach,
        omega_matrix=scale[:, :, None] * c["perm"],
        jn=jn,
        q_matrix=q_matrix,
    )


def _block_half_length(c: dict, dt: float, n: int) -> np.ndarray:
    """Offsets each side of an anchor, per body (block 2H + 1); 0: evaluate directly."""
    target = int(np.clip(np.sqrt(n / 2), _BLOCK_MIN, _BLOCK_MAX))
    step = c["lam"][:, 0] * abs(dt)
    with np.errstate(divide="ignore", invalid="ignore"):
        fit = np.floor(c["reach"][:, 0] / step)
    fit = np.where(step > 0, fit, target)
    return np.where(fit >= _BLOCK_MIN, np.minimum(fit, target), 0).astype(int)


def _evaluate_uniform(c: dict, t: np.ndarray, dt: float, half: int, omega_out, q_out):
    """ω and q of circulating bodies on the grid ``t[i] = t[0] + i·dt``.

    Blocks of ``2H + 1`` samples around anchors ``t_a = t[0] + (a(2H+1) + H)·dt``: sn, cn, dn
    and the twist integral are evaluated exactly (as in the direct path) at the anchors and at
    the offsets ``v_j = λ·j·dt``, ``0 ≤ j ≤ H`` (sn and P are odd, cn and dn even); every sample
    then follows from the addition theorems, with ``(s1, c1, d1)`` at the anchor,
    ``(s2, c2, d2)`` at the offset and ``(s, c, d)`` at the sum (DLMF 22.8.1–2)::

        s = (s1 c2 d2 + s2 c1 d1)/D,   c = (c1 c2 − s1 s2 d1 d2)/D,   D = 1 − k² s1² s2²,

    ``d = √(c² + k'² s²)`` as in the direct path. For the twist integral
    ``α·G = L·ψ/√(1+ρ) − c·u + (L²/c)·P(u)``, ``ψ = atan2(√(1+ρ) sn, cn)``, ``ρ = β/α``,
    ``P(u) = ∫₀^u ρ sn²/(1 + ρ sn²)`` (the ``R_J`` term), ψ advances by the angle between the
    vectors ``(c1, √(1+ρ) s1)`` and ``(c, √(1+ρ) s)``, and P obeys the addition theorem of the
    integral of the third kind (Whittaker & Watson §22.741 with ``k² sn²a = −ρ``, a imaginary)::

        P(u+v) = P(u) + P(v) + (√ρ/R) atan2(√ρ R s1 s2 s, 1 + ρ s² − ρ s1 s2 c d),
        R = √((k² + ρ)(1 + ρ)).

    Conditioning and branches, for ``|v| ≤ reach ≤ 1.2``: ``D ≥ 1 − k² sn²v = dn²v ≥ sech²v
    ≥ 0.33`` whatever k (near the separatrix D could otherwise fall to k'²), and each numerator
    is a sum of two terms bounded by 1, so s and c carry a few ulps of absolute error, like
    ellipj's. ``ψ' = √(1+ρ) dn/(1 + ρ sn²)`` moves ψ by at most ``√(1+ρ)|v|``; since
    ``0 ≤ P' ≤ ρ/(1+ρ)`` the P-term's angle is at most ``|v|√ρ √((k²+ρ)/(1+ρ))``. ``reach``
    keeps both below 3 < π, so each atan2 is on its principal branch. Bodies that would need
    ``H < 4`` are evaluated directly. The grid matches ``t`` to 4 ulps of ``max |t|``, no more
    than the rounding of the times themselves.
    """
    n = t.size
    block = 2 * half + 1
    n_anchor = -(-n // block)
    ta = t[0] + (np.arange(n_anchor) * block + half) * dt
    s1, c1, d1, g1 = _circulating_state(c, ta[None, :])
    phase_a = 0.5 * (c["nu"] * ta - c["tau"] * (g1 - c["G0"]))
    steps = np.arange(half + 1) * dt
    v = c["lam"] * steps
    s2, c2, d2, _ = special.ellipj(v, c["m"])
    d2 = np.sqrt(c2 * c2 + c["mc"] * s2 * s2)
    rho = c["rho"]
    p2 = rho / 3 * s2**3 * special.elliprj(c2 * c2, d2 * d2, 1.0, 1.0 + rho * s2 * s2)
    h = c["nu"] * steps + (c["tau"] * c["c"]) * v - c["pi_coeff"] * p2

    def odd(x):
        return np.concatenate((-x[:, :0:-1], x), axis=1)[:, None, :]

    def even(x):
        return np.concatenate((x[:, :0:-1], x), axis=1)[:, None, :]

    s2, c2, d2, phase_v = odd(s2), even(c2), even(d2), odd(0.5 * h)

    def anchor(x):
        return x[:, :, None]

    def col(key):
        return c[key][:, :, None]

    shape = (s1.shape[0], n_anchor, block)
    tmp = np.empty(shape)
    den = np.multiply(anchor(c["m"] * s1 * s1), s2 * s2)
    np.subtract(1.0, den, out=den)
    sn = np.multiply(anchor(s1), c2 * d2)
    sn += np.multiply(anchor(c1 * d1), s2, out=tmp)
    sn /= den
    cn = np.multiply(anchor(c1), c2)
    cn -= np.multiply(anchor(s1 * d1), s2 * d2, out=tmp)
    cn /= den
    s_sq = np.multiply(sn, sn)
    dn = np.multiply(cn, cn, out=den)
    dn += np.multiply(col("mc"), s_sq, out=tmp)
    np.sqrt(dn, out=dn)
    # ψ(u) − ψ(anchor): the angle from (c1, r s1) to (cn, r sn), r = √(1+ρ)
    r = c["root_1p_rho"]
    cross = np.multiply(anchor(r * c1), sn)
    cross -= np.multiply(anchor(r * s1), cn, out=tmp)
    dot = np.multiply(anchor(c["one_p_rho"] * s1), sn)
    dot += np.multiply(anchor(c1), cn, out=tmp)
    phase = np.arctan2(cross, dot)
    phase *= col("half_psi")
    # the third-kind addition term
    num = np.multiply(anchor(c["corr_q"] * s1), s2, out=cross)
    num *= sn
    prod = np.multiply(anchor(s1), s2, out=dot)
    prod *= cn
    prod *= dn
    s_sq -= prod
    s_sq *= col("rho")
    s_sq += 1.0
    corr = np.arctan2(num, s_sq, out=tmp)
    corr *= col("half_corr")
    phase += corr
    phase += anchor(phase_a)
    phase += phase_v

    b = shape[0]
    flat = (b, n_anchor * block)
    ys = [x.reshape(flat)[:, :n] for x in (cn, sn, dn)]
    # ω_out[i] = Σ_j matrix[j, i] y_j: a signed, scaled permutation per body, so usually one
    # term per output axis (two where the chunk mixes bodies about the min and max axes)
    matrix = c["omega_matrix"]
    used = np.any(matrix != 0, axis=0)
    for i in range(3):
        terms = np.flatnonzero(used[:, i])
        out = omega_out[..., i]
        if not terms.size:
            out[...] = 0.0
            continue
        np.multiply(matrix[:, terms[0], i, None], ys[terms[0]], out=out)
        for j in terms[1:]:
            out += matrix[:, j, i, None] * ys[j]

    # B(t) = (1 + n3, n2, −n1, 0)/|·|; products with (cos, sin)(φ/2), then the fixed rotations.
    jn = c["jn"][:, :, None, None]
    b0 = np.multiply(dn, jn[:, 2], out=dn)
    b0 += 1.0
    norm = np.multiply(b0, b0, out=num)
    norm += np.multiply(cn, cn * jn[:, 0] ** 2, out=tmp)
    norm += np.multiply(sn, sn * jn[:, 1] ** 2, out=tmp)
    np.sqrt(norm, out=norm)
    cz = np.cos(phase)
    sz = np.sin(phase, out=phase)
    cz /= norm
    sz /= norm
    x = np.empty(shape + (6,))
    for k, (f, g) in enumerate(((cz, b0), (sz, b0), (cz, sn), (sz, cn), (sz, sn), (cz, cn))):
        np.multiply(f, g, out=x[..., k])
    x = x.reshape(b, -1, 6)[:, :n]
    np.matmul(x, c["q_matrix"], out=q_out)


def _jacobi(r, m, mc, big_k):
    """sn, cn, dn for ``|r| ≤ K``, with ellipj called at ``|argument| ≤ K/2`` only."""
    far = np.abs(r) > 0.5 * big_k
    w = np.where(far, big_k - np.abs(r), r)
    s_w, c_w, _, _ = special.ellipj(w, m)
    d_w = np.sqrt(c_w * c_w + mc * s_w * s_w)  # accurate where dn is small
    k_c = np.sqrt(mc)
    sn = np.where(far, np.copysign(c_w / d_w, r), s_w)
    cn = np.where(far, k_c * s_w / d_w, c_w)
    dn = np.where(far, k_c / d_w, d_w)
    return sn, cn, dn


def _circulating_state(c: dict, t):
    """sn, cn, dn of ``u = λt + u0`` and the twist integral ``α·G(u)``, directly (any t)."""
    turns = np.rint((c["lam"] * t + c["u0"]) / (2 * c["K"]))
    r = c["lam"] * (t - turns * c["half_period"]) + c["u0"]  # |r| ≤ K
    # ellipj loses digits towards u = K as k → 1 (~3e-13 at k'² = 1e-8, 1e-11 at 1e-12), but
    # not below K/2: beyond it use w = K − |r| (exact) and sn = cd w, cn = k' sd w, dn = k' nd w,
    # which also gives cn and dn to full relative accuracy where they are small.
    sn, cn, dn = _jacobi(r, c["m"], c["mc"], c["K"])
    g = turns * c["G_period"] + _twist_integral(c, r, sn, cn, dn)
    parity = 1.0 - 2.0 * np.mod(turns, 2.0)  # sn, cn change sign every 2K
    return parity * sn, parity * cn, dn, g


def _twist_integral(c: dict, r, sn, cn, dn):
    """``α·G(r)``, ``G(r) = ∫₀^r dn/(L + c dn) du``, for ``|r| ≤ K`` (module docstring).

    Scaled by α so that every term stays finite as α → 0 (spin close to axis 3).
    """
    alpha, beta, ell, cc = c["alpha"], c["beta"], c["ell"], c["c"]
    ratio = c["beta_over_alpha"]
    amplitude_part = np.sqrt(alpha / (alpha + beta)) * np.arctan2(np.sqrt(alpha + beta) * sn, np.sqrt(alpha) * cn)
    third_kind = ratio * special.elliprj(cn * cn, dn * dn, 1.0, 1.0 + ratio * sn * sn)
    third_kind = sn**3 * third_kind  # 3·P(r)
    # scipy's elliprj loses digits when two arguments are small (cn², dn² → 0 near r = ±K close
    # to the separatrix: P off by ~1e-12 at k'² = 1e-5, 1e-9 at 1e-8); redo those by doubling.
    fix = (dn * dn < _RJ_SAFE_DN2) & (ratio > 0) & np.isfinite(r)
    if np.any(fix):
        shape = np.broadcast_shapes(np.shape(r), np.shape(ratio))
        pick = np.broadcast_to(fix, shape)

        def take(x):
            return np.broadcast_to(x, shape)[pick]

        third_kind = np.array(np.broadcast_to(third_kind, shape))
        third_kind[pick] = 3 * _third_kind_accurate(
            take(r), take(c["m"]), take(c["mc"]), take(ratio), take(c["K"]), take(c["P_K"])
        )
    return ell * amplitude_part - cc * r + (ell * ell / (3 * cc)) * third_kind


#: R_J(cn², dn², 1, p) is used directly where dn² ≥ this (P then good to ~2e-14 for any k';
#: dn ≥ k', so only orbits with k'² below it ever take the doubling route)
_RJ_SAFE_DN2 = 5e-3


def _third_kind_accurate(r, m, mc, rho, big_k, p_k):
    """``P(r)`` (1-D arrays, ``|r| ≤ K``) where ``R_J`` at ``r`` itself would lose digits.

    Beyond K/2, reflect: the addition theorem at ``u = K`` (sn = 1, cn = 0, dn = k') gives
    ``P(K − w) = P(K) − P(w) − (√ρ/R) atan(√ρ R sn w cd w / (1 + ρ))`` (its second argument is
    1 + ρ > 0), with ``w = K − |r| ≤ K/2`` where dn² ≥ k'; below that, or where dn²(w) is still
    small, double (:func:`_third_kind_by_doubling`).
    """
    far = np.abs(r) > 0.5 * big_k
    w = np.where(far, big_k - np.abs(r), np.abs(r))
    s_w, c_w, d_w = _jacobi(w, m, mc, big_k)
    # P(w): from R_J where dn²(w) is safe (only beyond K/2), by doubling elsewhere
    easy = far & (d_w * d_w >= _RJ_SAFE_DN2)
    hard = ~easy
    p = np.empty_like(r)
    rho_e = rho[easy]
    s_e, c_e, d_e = s_w[easy], c_w[easy], d_w[easy]
    p[easy] = rho_e / 3 * s_e**3 * special.elliprj(c_e * c_e, d_e * d_e, 1.0, 1.0 + rho_e * s_e * s_e)
    if np.any(hard):
        p[hard] = _third_kind_by_doubling(w[hard], m[hard], mc[hard], rho[hard], big_k[hard])
    # beyond K/2, reflect: P(r) = P(K) − P(w) − (√ρ/R) atan(√ρ R sn w cd w / (1 + ρ))
    rho_f = rho[far]
    big_r = np.sqrt((m[far] + rho_f) * (1 + rho_f))
    p[far] = (
        p_k[far]
        - p[far]
        - np.sqrt(rho_f) / big_r * np.arctan(np.sqrt(rho_f) * big_r * s_w[far] * c_w[far] / (d_w[far] * (1 + rho_f)))
    )
    return np.copysign(p, r)


def _third_kind_by_doubling(r, m, mc, rho, big_k):
    """``P(r) = ∫₀^r ρ sn²/(1 + ρ sn²) du`` (1-D arrays), halving r until ``|r|/2^j ≤ 2``.

    ``P`` there comes from ``R_J`` at arguments ≥ sech² 2 = 0.07, then the
    duplication case of the third-kind addition theorem (:func:`_evaluate_uniform`)::

        P(2u) = 2 P(u) + (√ρ/R) atan2(√ρ R sn²u sn 2u, 1 + ρ sn²2u − ρ sn²u cn 2u dn 2u),

    whose second argument is ≥ 1 for |u| ≤ K (principal branch). The error doubles per level
    (≤ 8 levels even for k'² ~ 1e-300).
    """
    with np.errstate(divide="ignore"):  # r = 0: one level, harmlessly
        level = np.clip(np.ceil(np.log2(np.abs(r) / 2.0)), 1.0, 1100.0)  # finite r only
    big_r = np.sqrt((m + rho) * (1 + rho))
    kappa, q_scale = np.sqrt(rho) / big_r, np.sqrt(rho) * big_r
    s, c, d, _ = special.ellipj(np.ldexp(r, -level.astype(int)), m)
    d = np.sqrt(c * c + mc * s * s)
    p = rho / 3 * s**3 * special.elliprj(c * c, d * d, 1.0, 1.0 + rho * s * s)
    while np.any(level > 0):
        act = level > 0
        level[act] -= 1
        s_half = s[act]
        s2, c2, d2 = _jacobi(np.ldexp(r[act], -level[act].astype(int)), m[act], mc[act], big_k[act])
        rho_a = rho[act]
        p[act] = 2 * p[act] + kappa[act] * np.arctan2(
            q_scale[act] * s_half * s_half * s2, 1 + rho_a * s2 * s2 - rho_a * s_half * s_half * c2 * d2
        )
        s[act] = s2
    return p


def exact_solution(moments, omega0, t, q0=None, progress=None):
    """Exact ω(t) and q(t) of a torque-free rigid body (one or many).

    Parameters
    ----------
    moments : array_like, shape (3,) or (B, 3)
        Principal moments, kg·m², positive, any order.
    omega0 : array_like, shape (3,) or (B, 3)
        Body angular velocity at t = 0 in the principal frame, rad/s.
    t : array_like, shape (N,)
        Times, s.
    q0 : array_like, shape (4,) or (B, 4), optional
        Initial attitude (scalar first, body to inertial); identity by default.
    progress : callable(fraction), optional

    Returns
    -------
    omega : ndarray, shape (N, 3) or (B, N, 3)
    q : ndarray, shape (N, 4) or (B, N, 4)

    See Also
    --------
    TorqueFreeSolution : the same, keeping the constants (k², λ, periods) for reuse.
    """
    return TorqueFreeSolution(moments, omega0, q0).evaluate(t, progress=progress)
