"""Benchmark: the exact solution against the article's loop and DOP853 (python benchmarks/bench_dynamics.py).

The article's intermediate-axis case (T-handle, printed moments, 4 rad/s about x, 0.1 about y and
z), 20 s at 1 ms. Times are wall-clock on this machine in this run; ratios are against the
article loop measured in the same run.
"""

from __future__ import annotations

import operator
import os
import time

import numpy as np

from meshtumble import dynamics
from meshtumble.core import integrators, rigidbody

MOMENTS = np.array([0.299, 0.408, 0.116]) * 1e-4  # kg·m², part axes = principal axes
OMEGA0 = [4.0, 0.1, 0.1]
DT, END = 1e-3, 20.0


# --- a faithful re-implementation of the article's simulation loop (its prose, its style) -----
def t_handle_derivs(x, inertia):
    """The article's re-written Euler equations (as printed in the second form, correct)."""
    i1, i2, i3 = inertia
    return np.array([(i2 - i3) / i1 * x[1] * x[2], (i3 - i1) / i2 * x[2] * x[0], (i1 - i2) / i3 * x[0] * x[1]])


def forward_euler(f, x, dt, inertia):
    a = f(x, inertia)
    b = np.array(list(map(operator.mul, a, [dt] * len(a))))  # "multiplied elementwise"
    return x + b


def quaternion_rates(q, w):
    """½ Ξ(q) ω with the article's row-2 typo corrected (docs/euler.md §2 and §4)."""
    xi = np.array([[-q[1], -q[2], -q[3]], [q[0], -q[3], q[2]], [q[3], q[0], -q[1]], [-q[2], q[1], q[0]]])
    return 0.5 * xi.dot(w)


def rotation_sim(inertia, omega0, dt, end):
    wx, wy, wz = [], [], []
    q0, q1, q2, q3 = [], [], [], []
    q = np.array([1.0, 0.0, 0.0, 0.0])
    times = np.arange(0, end, dt)
    x = np.array(omega0, dtype=float)
    for _ in times:
        x = forward_euler(t_handle_derivs, x, dt, inertia)
        wx.append(x[0])
        wy.append(x[1])
        wz.append(x[2])
        q = q + dt * quaternion_rates(q, x)
        q0.append(q[0])
        q1.append(q[1])
        q2.append(q[2])
        q3.append(q[3])
    return times, np.array([wx, wy, wz]).T, np.array([q0, q1, q2, q3]).T


REPEAT = 3


def timed(function, repeat=1):
    best, result = np.inf, None
    for _ in range(repeat):
        start = time.perf_counter()
        result = function()
        best = min(best, time.perf_counter() - start)
    return best, result


#: nearly symmetric bodies (issue 19): relative gaps 1e-12 and 1e-6 on either pair, spun
#: generically and in the plane of the nearly equal moments (the Gauss-transformed twist, on the
#: uniform grid through its own addition theorem: uniform_grid.gauss_phase)
NEARLY_SYMMETRIC = {
    "gap 1e-12 low, generic": ((1.0, 1.0 + 1e-12, 3.0), (1.0, 2.0, 3.0)),
    "gap 1e-6 high, generic": ((1.0, 3.0 - 3e-6, 3.0), (1.0, 2.0, 3.0)),
    "gap 1e-16 low, in plane": ((0.1, 0.10000000000000002, 1.0), (1.0, 1.0, 0.0)),
    "gap 1e-6 high, in plane": ((1.0, 3.0 - 3e-6, 3.0), (0.0, 2.0, 3.0)),
}


def nearly_symmetric(t: np.ndarray, article_per_sample: float) -> None:
    """Each nearly symmetric body: µs per sample, the ratio to the article loop's, and |Δq|, |Δω|
    against DOP853 at rtol 2.5e-14 (the exact solution is the more accurate)."""
    print(f"{'nearly symmetric':<26}{'µs/sample':>10}{'vs article':>12}{'max |Δω|/|ω0|':>16}{'max |Δq|':>10}")
    for name, (moments, omega0) in NEARLY_SYMMETRIC.items():
        # best of more runs than the rest: each is short, and the machine's load is not
        seconds, (omega, q) = timed(lambda m=moments, w=omega0: rigidbody.exact_solution(m, w, t), 3 * REPEAT)
        ref_omega, ref_q = integrators.dop853(np.array(moments), np.array(omega0), t, rtol=2.5e-14, atol=1e-16)
        per = seconds / t.size
        print(
            f"{name:<26}{per * 1e6:>10.3f}{article_per_sample / per:>11.1f}×"
            f"{np.abs(omega - ref_omega).max() / np.linalg.norm(omega0):>16.1e}{np.abs(q - ref_q).max():>10.1e}"
        )


def main() -> None:
    n = int(round(END / DT))
    t = np.arange(1, n + 1) * DT  # the article's samples are taken after each step
    print(f"machine: {os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f} at start")
    print(f"intermediate-axis T-handle, {END:g} s at {DT * 1e3:g} ms: {n} samples")

    # every contender timed the same way: best of REPEAT
    article_s, (_, article_omega, _) = timed(lambda: rotation_sim(MOMENTS, OMEGA0, DT, END), REPEAT)
    exact_s, (exact_omega, _) = timed(lambda: rigidbody.exact_solution(MOMENTS, OMEGA0, t), REPEAT)
    dop_s, (dop_omega, _) = timed(lambda: integrators.dop853(MOMENTS, OMEGA0, t), REPEAT)  # default rtol
    # An independent check of the exact solution's accuracy: DOP853 at its tightest.
    ref_omega, _ = integrators.dop853(MOMENTS, OMEGA0, t, rtol=2.5e-14, atol=1e-16)

    rows = [
        ("article loop (Euler)", article_s, np.abs(article_omega - exact_omega).max()),
        ("exact", exact_s, np.abs(ref_omega - exact_omega).max()),
        (f"dop853 rtol {integrators.DOP853_RTOL:g}", dop_s, np.abs(dop_omega - exact_omega).max()),
    ]
    print(f"{'method':<22}{'µs/sample':>12}{'speed-up':>12}{'max |Δω| rad/s':>18}")
    for name, seconds, error in rows:
        note = "  (vs DOP853 rtol 2.5e-14)" if name == "exact" else "  (vs exact)"
        print(f"{name:<22}{seconds / n * 1e6:>12.3f}{article_s / seconds:>11.1f}×{error:>18.2e}{note}")
    # The uniform-grid path (addition theorems between exact anchors) against the per-sample
    # direct evaluation of the same formulas, on the same times.
    solution = rigidbody.TorqueFreeSolution(MOMENTS, OMEGA0)
    direct_s, (direct_omega, direct_q) = timed(lambda: solution.evaluate(t, method="direct"), REPEAT)
    _, exact_q = rigidbody.exact_solution(MOMENTS, OMEGA0, t)
    print(
        f"{'exact, direct path':<22}{direct_s / n * 1e6:>12.3f}{article_s / direct_s:>11.1f}×"
        f"{np.abs(direct_omega - exact_omega).max():>18.2e}  (vs exact; max |Δq| "
        f"{np.abs(direct_q - exact_q).max():.1e})"
    )
    # The dynamics stage: every registered method through simulate() (registry dispatch, the
    # diagnostics and the torque-free analysis included), principal frame ascending z < x < y.
    frame = (MOMENTS[[2, 0, 1]], np.eye(3)[[2, 0, 1]])
    for name in dynamics.METHODS:
        stage_s, sim = timed(lambda name=name: dynamics.simulate(*frame, OMEGA0, t, method=name), REPEAT)
        print(
            f"{'simulate ' + name:<22}{stage_s / n * 1e6:>12.3f}{article_s / stage_s:>11.1f}×"
            f"{np.abs(sim.omega_part - exact_omega).max():>18.2e}  (vs exact)"
        )
    speedup = article_s / exact_s
    print(f"goal exact ≥ 50× faster than the article loop: {'met' if speedup >= 50 else 'MISSED'} ({speedup:.0f}×)")
    nearly_symmetric(t, article_s / n)
    # the verdict (encircled axis, margin, cone, flips) alone, against the run it belongs to
    from meshtumble.dynamics.analysis import analyze

    principal = exact_omega @ frame[1].T
    verdict_s, _ = timed(
        lambda: analyze(frame[0], frame[1] @ OMEGA0, "asymmetric", None, solution, t, principal, True), REPEAT
    )
    print(f"the verdict: {verdict_s * 1e3:.3f} ms, {verdict_s / exact_s:.2%} of the exact run's evaluation")

    t_long = np.linspace(0.0, 1e4, 10**6)
    long_s, _ = timed(lambda: rigidbody.exact_solution(MOMENTS, OMEGA0, t_long), REPEAT)
    print(f"exact, 1e6 samples over 1e4 s: {long_s:.3f} s (goal < 1 s: {'met' if long_s < 1 else 'MISSED'})")

    rng = np.random.default_rng(0)
    omega0 = np.array(OMEGA0) + 0.05 * rng.normal(size=(10**4, 3))
    t_many = np.linspace(0.0, 20.0, 10**3)
    # The first call also pays for the process's first touch of the 560 MB of results (page
    # faults, ~1 s on this VM; later calls reuse the pages): both are printed.
    first_s, _ = timed(lambda: rigidbody.exact_solution(MOMENTS, omega0, t_many))
    many_s, _ = timed(lambda: rigidbody.exact_solution(MOMENTS, omega0, t_many), REPEAT)
    print(
        f"exact, 1e4 initial conditions x 1e3 samples: {many_s:.3f} s best of {REPEAT}, "
        f"{first_s:.3f} s first call (goal < 2 s: {'met' if many_s < 2 else 'MISSED'})"
    )
    print(f"load average {os.getloadavg()[0]:.2f} at the end")


if __name__ == "__main__":
    main()
