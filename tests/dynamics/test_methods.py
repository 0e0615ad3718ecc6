"""The method registry: every method runs the article's intermediate-axis case and keeps what it
declares it conserves (against the exact solution); one refusal of an unknown name; a registered
method is run by simulate; the registry is import-light."""

import subprocess
import sys

import numpy as np
import pytest
from torquefree import PRINCIPAL_AXES as AXES
from torquefree import PRINCIPAL_MOMENTS as MOMENTS

from meshtumble import dynamics
from meshtumble.core import integrators
from meshtumble.dynamics import methods
from meshtumble.errors import MeshtumbleError

T = np.arange(0, 20001) * 1e-3  # the article's 20 s at 1 ms


@pytest.fixture(scope="module")
def exact():
    return dynamics.simulate(MOMENTS, AXES, dynamics.initial_omega(MOMENTS, AXES, "x"), T)


def conserved_errors(sim, exact):
    """Relative error of each conserved quantity against the exact run, per sample."""
    l_scale = np.linalg.norm(exact.angular_momentum_inertial[0])
    return {
        "energy": np.abs(sim.energy / exact.energy - 1),
        "angular_momentum_norm": np.abs(sim.angular_momentum_norm / exact.angular_momentum_norm - 1),
        "angular_momentum_inertial": np.linalg.norm(
            sim.angular_momentum_inertial - exact.angular_momentum_inertial, axis=-1
        )
        / l_scale,
    }


@pytest.mark.parametrize("name", sorted(methods.METHODS))
def test_each_method_keeps_what_it_declares(name, exact):
    method = methods.get_method(name)
    sim = dynamics.simulate(MOMENTS, AXES, dynamics.initial_omega(MOMENTS, AXES, "x"), T, method=name, step=1e-3)
    assert sim.method == name and sim.nearest_axis == "intermediate" and not sim.stable
    assert (sim.step is not None) == method.fixed_step
    np.testing.assert_allclose(sim.flip_times[:5], exact.flip_times[:5], atol=0.05)  # it tumbles alike
    quarter = T.size // 4
    for quantity, error in conserved_errors(sim, exact).items():
        level = method.conservation(quantity)
        if level == "round-off":
            assert error.max() < 1e-12, quantity
        elif level == "tolerance":  # DOP853 at its default rtol 1e-12
            assert error.max() < 1e3 * integrators.DOP853_RTOL, quantity
        elif level == "bounded":  # oscillates without drifting: the last quarter no worse than the first
            assert error.max() < 1e-4 and error[-quarter:].max() < 1.5 * error[:quarter].max(), quantity
        else:
            assert level is None


def test_the_declarations_are_the_documented_ones():
    assert methods.get_method("exact").conserves == tuple(
        (q, "round-off") for q in ("energy", "angular_momentum_norm", "angular_momentum_inertial")
    )
    splitting = methods.get_method("splitting")
    assert splitting.conservation("angular_momentum_norm") == "round-off"
    assert splitting.conservation("energy") == "bounded"
    assert methods.get_method("rk4").conserves == () == methods.get_method("euler").conserves
    assert methods.get_method("dop853").options == ("rtol", "atol")
    assert all(m.options == ("step",) for m in methods.METHODS.values() if m.fixed_step)
    assert all(m.description and "\n" not in m.description for m in methods.METHODS.values())
    with pytest.raises(ValueError, match="cannot conserve"):
        methods.Method("bad", "x", "m:f", conserves=(("energy", "mostly"),))


def test_an_unknown_name_gets_the_one_line_message():
    message = "--method 'leapfrog': choose from exact, splitting, rk4, dop853, euler"
    with pytest.raises(MeshtumbleError) as caught:
        methods.get_method("leapfrog")
    assert str(caught.value) == message
    with pytest.raises(MeshtumbleError, match=r"^--integrator 3: choose from exact"):
        methods.get_method(3, option="--integrator")
    with pytest.raises(MeshtumbleError) as caught:
        dynamics.simulate(MOMENTS, AXES, [1.0, 0, 0], T[:10], method="leapfrog")
    assert str(caught.value) == message


def test_a_registered_method_is_run_by_simulate(request, exact):
    calls = []
    request.addfinalizer(lambda: methods.METHODS.unregister("midpoint"))  # the registry as it was

    def midpoint(name, moments, omega0, t, q0, *, equations, progress, step=None):
        calls.append((name, step, equations.name))
        return integrators.rk4(moments, omega0, t, q0, step=step, progress=progress, equations=equations)

    entry = methods.Method("midpoint", "a test method", midpoint, True, ("step",))
    method = methods.METHODS.register("midpoint", entry)
    assert methods.get_method("midpoint") is method
    assert list(methods.METHODS)[-1] == "midpoint" and dynamics.METHODS is methods.METHODS
    sim = dynamics.simulate(MOMENTS, AXES, exact.omega_part[0], T, method="midpoint", step=5e-4, rtol=1e-3)
    assert calls == [("midpoint", 5e-4, "torque-free")]  # rtol is not among its options
    assert sim.method == "midpoint" and sim.step == 5e-4
    assert np.abs(sim.omega_part - exact.omega_part).max() < 1e-8


def test_a_method_refuses_equations_it_does_not_integrate():
    class Damped:
        name = "damped"

    with pytest.raises(MeshtumbleError, match="--method exact: integrates torque-free equations only"):
        methods.get_method("exact").run(MOMENTS, [1.0, 0, 0], T[:3], None, equations=Damped())


def test_the_registry_imports_neither_numpy_nor_scipy():
    code = (
        "import sys, meshtumble.dynamics.methods, meshtumble.names\n"
        "print(sorted({'numpy', 'scipy'} & set(sys.modules)), tuple(meshtumble.dynamics.methods.METHODS))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[] ('exact', 'splitting', 'rk4', 'dop853', 'euler')"
