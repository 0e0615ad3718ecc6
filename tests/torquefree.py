"""The torque-free test cases shared by the core's and the dynamics' tests: the article's T-handle
moments and runs, and an independent DOP853 reference written out here (not the package's)."""

import numpy as np
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from meshtumble.core import rigidbody as rb

KG_CM2 = 1e-4
#: converged T-handle moments (docs/mass-properties.md §5), kg·m², part axes x, y, z
T_HANDLE = np.array([0.2994311, 0.4084842, 0.1155443]) * KG_CM2
#: the article's printed (rounded) moments; docs/stability.md §3's 3.857445 s is computed from these
T_HANDLE_PRINTED = np.array([0.299, 0.408, 0.116]) * KG_CM2
ARTICLE_RUNS = {"x": [4.0, 0.1, 0.1], "y": [0.1, 4.0, 0.1], "z": [0.1, 0.1, 4.0]}


def reference(moments, omega0, t, q0=(1.0, 0.0, 0.0, 0.0), rtol=1e-13):
    """DOP853 on Euler's equations and q' = ½ Ξ(q) ω, written out here independently."""
    i1, i2, i3 = moments

    def rhs(_, y):
        w1, w2, w3, a, b, c, d = y
        return [
            (i2 - i3) / i1 * w2 * w3,
            (i3 - i1) / i2 * w3 * w1,
            (i1 - i2) / i3 * w1 * w2,
            0.5 * (-b * w1 - c * w2 - d * w3),
            0.5 * (a * w1 - d * w2 + c * w3),
            0.5 * (d * w1 + a * w2 - b * w3),
            0.5 * (-c * w1 + b * w2 + a * w3),
        ]

    sol = solve_ivp(rhs, (0.0, t[-1]), [*omega0, *q0], method="DOP853", t_eval=t, rtol=rtol, atol=1e-15)
    assert sol.success
    return sol.y[:3].T, sol.y[3:].T


def assert_matches_reference(moments, omega0, t, omega_tol, q_tol, q0=None):
    omega, q = rb.exact_solution(moments, omega0, t, q0=q0)
    assert np.all(np.isfinite(omega)) and np.all(np.isfinite(q))
    ref_omega, ref_q = reference(moments, omega0, t, q0=(1, 0, 0, 0) if q0 is None else q0)
    scale = max(np.linalg.norm(omega0), 1e-300)
    assert np.abs(omega - ref_omega).max() <= omega_tol * scale
    assert np.abs(q - ref_q).max() <= q_tol


# I1 (I2 − I1) ω1² = I3 (I3 − I2) ω3² exactly in floating point: 1·4·9 = 9·4·1.
SEPARATRIX = ((1.0, 5.0, 9.0), (3.0, 0.5, 1.0))


@st.composite
def bodies(draw):
    moments = np.array([draw(st.floats(0.1, 3.0)) for _ in range(3)])
    omega0 = np.array([draw(st.floats(-3.0, 3.0)) for _ in range(3)])
    return moments, omega0


#: the T-handle's principal frame in the dynamics' convention (ascending z < x < y; rows e_z, e_x,
#: e_y, right-handed) with the article's printed moments, kg·m²
PRINCIPAL_MOMENTS = T_HANDLE_PRINTED[[2, 0, 1]]
PRINCIPAL_AXES = np.eye(3)[[2, 0, 1]]
#: a torus-like body: I1 = I2 but for 1e-8 of tessellation noise, I3 the symmetry axis, kg·m²
TORUS = np.array([1.0, 1.0 + 1e-8, 1.94]) * 1e-5
#: a rod-like body: I2 = I3 but for the noise, I1 the symmetry axis
ROD = np.array([2e-8, 8.2e-6, 8.2e-6 * (1 + 3e-8)])
