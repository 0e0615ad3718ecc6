"""The exact torque-free motion of one or many rigid bodies: :class:`TorqueFreeSolution` (its
regimes, its working frame, the evaluation and its scheduling on threads) and :func:`exact_solution`.

Everything is SI: principal moments in kg·m², angular velocities in rad/s (part frame, principal
axes), time in s. Attitudes are scalar-first unit quaternions mapping part-frame vectors to the inertial frame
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
``φ(t) = (2E/L) t − τ·α (G(u) − G(u0))`` with ``τ = σ J1 J2 a1 a2 / (α L)``. Where J3 is close
to J2 (``(J3 − J1)/(J3 − J2) > 1e2``) those terms cancel, and ``α·G`` is Gauss's sum instead
(:func:`~meshtumble.core.rigidbody.elliptic.gauss_twist`; docs/exact-solution.md §4).

Accuracy: round-off, times the condition number of the motion itself. Near the separatrix a
perturbation of the initial state grows by ~1/k' between passages near the unstable axis; that
factor (≈ 40 for the article's intermediate-axis case) applies to any method.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .. import quaternion as quat
from .elliptic import circulating_state, elliptic_constants
from .invariants import angular_momentum_norm, as_bodies, energy
from .scheduling import Group, direct_tasks, run_tasks, subgroup, uniform_tasks
from .uniform_grid import block_half_length, evaluate_uniform, uniform_constants, uniform_step

__all__ = ["TorqueFreeSolution", "exact_solution"]

_SWAP_1_3 = np.array([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]])
_FLIP_2_3 = np.diag([1.0, -1.0, -1.0])
_FLIP_1_2 = np.diag([-1.0, -1.0, 1.0])


def _steady_turn(w: np.ndarray, t: np.ndarray) -> np.ndarray:
    """``exp(½ (0, w t))`` (B, N, 4) of steady spins ``w`` (B, 3) rad/s at times ``t`` (N,) s, with
    sin and cos of the half angle itself (a unit quaternion to round-off at any angle)."""
    rate = np.linalg.norm(w, axis=-1, keepdims=True)
    axis = np.divide(w, rate, out=np.zeros_like(w), where=rate > 0)
    half = 0.5 * rate * t[None, :]
    return np.concatenate((np.cos(half)[..., None], np.sin(half)[..., None] * axis[:, None, :]), axis=-1)


def _working_frame(moments: np.ndarray, omega0: np.ndarray):
    """Each body's working frame and regime (module docstring): the sorting ``order`` (B, 3), the
    proper signed permutation ``perm`` (B, 3, 3) with ``ω_work = perm ω``, the working moments and
    ω (B, 3), and the masks ``about_min`` (L circulates the min axis), ``separatrix`` and
    ``stationary`` (B,)."""
    n_bodies = moments.shape[0]
    order = np.argsort(moments, axis=1, kind="stable")
    perm = np.zeros((n_bodies, 3, 3))
    np.put_along_axis(perm, order[:, :, None], 1.0, axis=2)
    perm[:, 1, :] *= np.rint(np.linalg.det(perm))[:, None]  # make it a proper rotation
    sorted_moments = np.take_along_axis(moments, order, axis=1)
    w = np.einsum("bij,bj->bi", perm, omega0)
    i1, i2, i3 = sorted_moments.T
    w1, _w2, w3 = w.T
    # L² − 2E·I_mid from non-negative pieces: > 0 circulates the max axis, < 0 the min axis.
    separatrix_gap = i3 * w3 * w3 * (i3 - i2) - i1 * w1 * w1 * (i2 - i1)
    about_min = separatrix_gap < 0
    separatrix = (separatrix_gap == 0) & (w1 != 0) & (w3 != 0) & (i1 < i2) & (i2 < i3)
    stationary = (separatrix_gap == 0) & ~separatrix

    perm = np.where(about_min[:, None, None], _SWAP_1_3 @ perm, perm)
    work_moments = np.where(about_min[:, None], sorted_moments[:, ::-1], sorted_moments)
    w = np.einsum("bij,bj->bi", perm, omega0)
    perm = np.where((w[:, 2] < 0)[:, None, None], _FLIP_2_3 @ perm, perm)
    w = np.einsum("bij,bj->bi", perm, omega0)
    perm = np.where((separatrix & (w[:, 0] < 0))[:, None, None], _FLIP_1_2 @ perm, perm)
    w = np.einsum("bij,bj->bi", perm, omega0)
    return order, perm, work_moments, w, about_min, separatrix, stationary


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
        moments, omega0, q0, self._batched = as_bodies(moments, omega0, q0)
        self.moments = moments
        self.omega0 = omega0
        self.q0 = quat.normalize(q0)
        self._setup()

    # ------------------------------------------------------------------ construction
    def _setup(self) -> None:
        order, perm, work_moments, w, about_min, separatrix, stationary = _working_frame(self.moments, self.omega0)
        with np.errstate(divide="ignore", invalid="ignore"):
            c = elliptic_constants(work_moments, w)
        # ω along a stationary direction to all digits, though the gap above is a subnormal > 0:
        # the amplitude about the circulated axis squares to below the floats' range (a3 = 0,
        # e.g. ω = (0, 1, 1e-162) on moments (1, 1, 3)); its motion is the steady spin's to far
        # below round-off, and the elliptic form would divide by that zero amplitude
        stationary = stationary | (~separatrix & (c["c"] == 0))

        self._perm = perm
        self._perm_quat = quat.from_rotation_matrix(perm)
        self.regime = np.where(stationary, "stationary", np.where(separatrix, "separatrix", "circulating"))
        #: index (into the caller's axes) of the axis L circulates; -1 when not circulating
        self.circulated_axis = np.where(stationary | separatrix, -1, np.where(about_min, order[:, 0], order[:, 2]))
        self.energy = energy(self.moments, self.omega0)
        self.angular_momentum_norm = angular_momentum_norm(self.moments, self.omega0)
        self._set_orbit_constants(c, ~stationary, separatrix)
        self._set_groups(c, perm, stationary, separatrix)

    def _set_orbit_constants(self, c: dict, moving: np.ndarray, separatrix: np.ndarray) -> None:
        """The public per-body constants of the orbit (NaN or inf where they do not apply)."""
        nan = np.full(moving.shape, np.nan)
        #: (B, 2): least and greatest angle (rad) between the circulated axis and L over the
        #: motion, where ω3 = a3 dn runs from a3 to a3 k' (``sin² = α/L²`` to ``(α + β)/L²``,
        #: without cancellation); NaN when not circulating
        cone = np.stack(
            (
                np.arctan2(c["j1"] * c["a1"], c["c"]),
                np.arctan2(np.hypot(c["j1"] * c["a1"], np.sqrt(c["beta"])), c["c"] * np.sqrt(c["mc"])),
            ),
            axis=-1,
        )
        self.cone_half_angles = np.where((moving & ~separatrix)[:, None], cone, np.nan)
        self.modulus_squared = np.where(moving, c["m"], nan)
        self.complementary_modulus_squared = np.where(moving, c["mc"], nan)
        self.rate = np.where(moving, c["lam"], nan)
        #: K(k), the complete elliptic integral of the first kind: the quarter period of sn in its
        #: dimensionless argument u = λt + u0 (inf when not moving)
        self.elliptic_k = np.where(moving, c["K"], np.inf)
        #: period of ω(t), 4K/λ (inf when not periodic)
        self.omega_period = np.where(moving & ~separatrix, 4 * c["K"] / c["lam"], np.inf)
        #: time between sign changes of the intermediate-axis component of ω, 2K/λ, s
        self.half_period = self.omega_period / 2

    def _set_groups(self, c: dict, perm: np.ndarray, stationary: np.ndarray, separatrix: np.ndarray) -> None:
        """The bodies of each regime with their (b, 1) constants, the attitude's fixed C included."""
        moving = ~stationary
        q_work0 = quat.multiply(self.q0, quat.conjugate(self._perm_quat))
        self._groups = {}
        for name, mask in (("circulating", moving & ~separatrix), ("separatrix", separatrix)):
            index = np.flatnonzero(mask)
            if index.size:
                columns = {key: value[index, None] for key, value in c.items()}
                columns["perm"] = perm[index]
                columns["p"] = self._perm_quat[index]
                group = Group(index, columns)
                # φ(0) = 0 and C = R_work(0) B(0)ᵀ: evaluate the phase at t = 0 once.
                _, b0, g0 = self._phase(name, group, np.zeros(1))
                columns["G0"] = g0
                columns["c0"] = quat.multiply(q_work0[index], quat.conjugate(b0[:, 0]))
                if name == "circulating":
                    columns.update(uniform_constants(columns))
                self._groups[name] = group
        index = np.flatnonzero(stationary)
        if index.size:
            self._groups["stationary"] = Group(index, {})

    # ------------------------------------------------------------------ evaluation
    @staticmethod
    def _phase(kind: str, group: Group, t: np.ndarray):
        """ω in the working frame, B(t) and the twist integral G(u(t)); shapes (b, n, ·)."""
        c = group.columns
        if kind == "circulating":
            sn, cn, dn, g = circulating_state(c, t)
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
            filling in with the addition theorems (:func:`evaluate_uniform`); it agrees with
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
        if method not in ("auto", "direct"):
            raise ValueError(f"method must be 'auto' or 'direct', got {method!r}")
        n_bodies = self.moments.shape[0]
        omega = np.empty((n_bodies, t.size, 3))
        q = np.empty((n_bodies, t.size, 4))
        if "stationary" in self._groups:
            index = self._groups["stationary"].index
            w = self.omega0[index]
            omega[index] = w[:, None, :]
            q[index] = quat.multiply(self.q0[index][:, None, :], _steady_turn(w, t))
        dt = uniform_step(t) if method == "auto" and "circulating" in self._groups else None
        tasks = self._tasks(t.size, dt)
        self._run(tasks, t, dt, (omega, q), progress, workers)
        if not self._batched:
            return omega[0], q[0]
        return omega, q

    def _tasks(self, n_times: int, dt: float | None) -> list:
        """The chunks of an evaluation, ``(kind, bodies, columns of t, half block)``: uniform-grid
        blocks where ``dt`` is given and the body's steps fit (one kind of twist per chunk),
        direct evaluation (half block 0) for the rest."""
        tasks = []
        for kind in ("circulating", "separatrix"):
            if kind not in self._groups:
                continue
            group = self._groups[kind]
            if kind == "circulating" and dt is not None:
                blocks = block_half_length(group.columns, dt, n_times)
                gauss = group.columns["gauss"][:, 0]
                for kind_rows in ((blocks > 0) & ~gauss, (blocks > 0) & gauss):  # chunks of one kind
                    fast = np.flatnonzero(kind_rows)
                    tasks += uniform_tasks(subgroup(group, fast), blocks[fast], n_times)
                group = subgroup(group, np.flatnonzero(blocks == 0))
                if not group.index.size:
                    continue
            tasks += direct_tasks(kind, group, n_times)
        return tasks

    def _run(self, tasks: list, t: np.ndarray, dt: float | None, out: tuple, progress, workers) -> None:
        """Evaluate ``tasks`` into ``out = (omega, q)`` (B, N, 3) and (B, N, 4)."""

        def evaluate_chunk(kind, sub, t_chunk, block, w_chunk, q_chunk):
            if block and dt is not None:  # blocks are only scheduled on a uniform grid
                evaluate_uniform(sub.columns, t_chunk, dt, block, w_chunk, q_chunk)
            else:
                self._evaluate_group(kind, sub, t_chunk, w_chunk, q_chunk)

        run_tasks(tasks, t, evaluate_chunk, out, progress, workers)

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
