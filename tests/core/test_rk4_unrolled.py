"""The RK4 step written out term by term (issue 23, twice as fast) is the textbook loop to the bit:
a plain classical RK4 over the state tuple, written here, is the reference."""

from __future__ import annotations

import math

import numpy as np
import pytest

from meshtumble.core import integrators
from meshtumble.core.rate_source import RateSource
from meshtumble.core.torques import Torques, orbit_rate

MOMENTS = (2.1e-5, 7.9e-5, 9.4e-5)
OMEGA0 = (4.0, 0.1, 0.1)


def textbook_rk4(equations, moments, omega0, times):
    """Classical RK4 on (ω, q, extra), q renormalised after each step, one step from each sample
    time to the next (the step the difference of the two, as the stepper takes it)."""
    rates = integrators._state_rates_of(equations, *moments, math)
    state = (*omega0, 1.0, 0.0, 0.0, 0.0, *getattr(equations, "extra_state", ()))
    out, t = [state], 0.0
    for h in np.diff(times).tolist():
        k1 = rates(t, *state)
        k2 = rates(t + 0.5 * h, *[x + 0.5 * h * k for x, k in zip(state, k1)])
        k3 = rates(t + 0.5 * h, *[x + 0.5 * h * k for x, k in zip(state, k2)])
        k4 = rates(t + h, *[x + h * k for x, k in zip(state, k3)])
        y = [x + h / 6 * (p + 2 * r + 2 * s + u) for x, p, r, s, u in zip(state, k1, k2, k3, k4)]
        norm = math.sqrt(y[3] * y[3] + y[4] * y[4] + y[5] * y[5] + y[6] * y[6])
        y[3:7] = [v / norm for v in y[3:7]]
        state = tuple(y)
        t += h
        out.append(state)
    return np.array(out)


@pytest.mark.parametrize(
    "equations",
    [
        integrators.TORQUE_FREE,
        Torques(damper_inertia=2e-6, damper_damping=2e-6),
        Torques((1e-6, -2e-6, 5e-7), (0.0, 1e-6, 1e-6), orbit_rate(500e3), 2e-6, 2e-6),
        Torques(body=(1e-6, 0.0, 0.0)),
    ],
    ids=lambda e: e.name,
)
def test_rk4_is_the_textbook_loop_to_the_bit(equations):
    steps, h = 2000, 1e-3
    t = np.arange(steps + 1) * h
    result = integrators.rk4(MOMENTS, OMEGA0, t, step=h, equations=equations)
    got = np.concatenate([np.atleast_2d(part.T).T if part.ndim == 1 else part for part in result], axis=1)
    expected = textbook_rk4(equations, MOMENTS, OMEGA0, t)
    assert got.shape == expected.shape
    np.testing.assert_array_equal(got, expected)


def test_rk4_on_many_bodies_is_each_body_alone():
    """The batched path (numpy arrays (B,) through the same written-out step) is each body's own run."""
    moments = np.array([MOMENTS, (1.0, 2.0, 3.0)])
    omega0 = np.array([OMEGA0, (0.1, 2.0, 0.1)])
    t = np.arange(301) * 1e-3
    equations = Torques(damper_inertia=2e-6, damper_damping=2e-6)
    omega, q, extra = integrators.rk4(moments, omega0, t, equations=equations)
    for body in range(2):
        alone = textbook_rk4(equations, moments[body], omega0[body], t)
        np.testing.assert_array_equal(np.concatenate([omega[body], q[body], extra[body]], axis=1), alone)


def random_states(size, count=200):
    rng = np.random.default_rng(23)
    states = rng.normal(size=(count, size))
    states[:, 3:7] /= np.linalg.norm(states[:, 3:7], axis=1, keepdims=True)
    return states.tolist()


@pytest.mark.parametrize(
    "equations",
    [
        Torques(damper_inertia=2e-6, damper_damping=2e-6),
        Torques((1e-6, -2e-6, 5e-7), (0.0, 1e-6, 1e-6), orbit_rate(500e3), 2e-6, 2e-6),
    ],
    ids=lambda e: e.name,
)
def test_the_damper_source_is_its_angular_acceleration_to_the_bit(equations):
    """The source the RK4 step inlines (Torques.rate_source, compiled) against the damper's
    equations written out separately (Torques.angular_acceleration, with q' composed by the
    integrators): the same numbers to the bit at random states, but for the numbers the source
    says are still (the damper alone: work and impulse), which are ±0 in both."""
    source = equations.rate_source(*MOMENTS, math)
    compiled = source.compile()
    composed = integrators._state_rates(equations.angular_acceleration(*MOMENTS, math), extra=True)
    moving = [i for i in range(len(source.state)) if i not in source.still]
    for state in random_states(len(source.state)):
        got, expected = np.array(compiled(0.7, *state)), np.array(composed(0.7, *state))
        assert got[moving].tobytes() == expected[moving].tobytes()
        assert np.all(got[list(source.still)] == 0.0) and np.all(expected[list(source.still)] == 0.0)
    assert source.still == ((10, 12, 13, 14) if equations.models == ("damper",) else ())


def test_a_rate_source_refuses_what_would_clash_with_the_step():
    with pytest.raises(ValueError, match="underscore"):
        RateSource(("w1",), ("_x0 = w1",), ("_x0",))
    with pytest.raises(ValueError, match="2 rates for a state of 1"):
        RateSource(("w1",), (), ("w1", "w1"))
    assert RateSource(("w1",), (), ("k * w1",), {"k": 2.0}).compile()(0.0, 3.0) == (6.0,)
    assert not RateSource(("w1",), (), ("w1",)).uses_time and RateSource(("w1",), (), ("t",)).uses_time
