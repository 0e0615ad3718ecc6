"""Benchmark: the cost per sample of each method with each torque model (python benchmarks/bench_torques.py).

The titanium T-handle (meshed, as ``simulate`` runs it), 4 rad/s about its minimum axis and 0.1
about the others, sampled at 1 ms with one step per sample for the fixed-step methods. Each
method runs each model for ``SPAN`` s; the cost per sample is the best of ``REPEAT`` runs,
printed as a ratio against torque-free RK4 measured in the same run (no absolute timings are
compared with anything). Then the damper run of the issue: the T-handle's minimum-axis spin,
600 s at 1 ms, through :func:`meshtumble.dynamics.simulate` (the whole stage: stepping,
diagnostics, balances), with DOP853 (the default of torqued runs) and RK4.
"""

from __future__ import annotations

import os
import time

import numpy as np

from meshtumble.core import integrators
from meshtumble.core.torques import Torques, orbit_rate
from meshtumble.dynamics import initial_omega, methods, simulate
from meshtumble.geometry import load_part
from meshtumble.massprops import analyze
from meshtumble.materials import find_material

DT, SPAN, REPEAT = 1e-3, 5.0, 3
DAMPER = (2e-6, 2e-6)  # J kg·m², C N·m·s: the tests' damper of the T-handle

#: model name -> its equations (principal frame), for this part
MODELS = {
    "torque-free": integrators.TORQUE_FREE,
    "body-torque": Torques(body=(1e-6, -2e-6, 5e-7)),
    "inertial-torque": Torques(inertial=(0.0, 1e-6, 1e-6)),
    "gravity-gradient": Torques(orbit_rate=orbit_rate(500e3)),
    "damper": Torques(damper_inertia=DAMPER[0], damper_damping=DAMPER[1]),
    "all four": Torques((1e-6, -2e-6, 5e-7), (0.0, 1e-6, 1e-6), orbit_rate(500e3), *DAMPER),
}
STEPPERS = ("splitting", "rk4", "dop853", "euler")


def best_of(function, repeat=REPEAT):
    best = np.inf
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


def main() -> None:
    print(f"machine: {os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f} at start")
    p = analyze(load_part("t-handle"), find_material("titanium")).properties
    moments, axes = p.principal_moments, p.principal_axes
    omega0_part = initial_omega(moments, axes, "min")
    omega0 = axes @ omega0_part
    t = np.arange(int(round(SPAN / DT)) + 1) * DT
    samples = t.size - 1

    def run(method, equations):
        return lambda: integrators.integrate(method, moments, omega0, t, step=DT, equations=equations)

    run("rk4", integrators.TORQUE_FREE)()  # warm-up (imports, caches) before the baseline
    baseline = best_of(run("rk4", integrators.TORQUE_FREE)) / samples
    print(f"titanium T-handle, min-axis spin, {SPAN:g} s at {DT * 1e3:g} ms ({samples} samples), best of {REPEAT}")
    print(f"baseline: torque-free rk4, {baseline * 1e6:.2f} µs per sample (this run)")
    print()
    print(f"  {'model':<18}" + "".join(f"{name:>14}" for name in STEPPERS))
    for label, equations in MODELS.items():
        cells = []
        for name in STEPPERS:
            if not methods.get_method(name).supports(equations.models):
                cells.append(f"{'refused':>14}")
                continue
            cost = best_of(run(name, equations)) / samples
            cells.append(f"{cost / baseline:>13.2f}x")
        print(f"  {label:<18}" + "".join(cells))
    print("  (ratios: cost per sample / torque-free rk4's; 'refused': the method does not integrate the model)")
    print()

    long = np.arange(600001) * DT
    print("the issue's damper run: T-handle, min axis, damper J = 2e-6 kg·m², C = 2e-6 N·m·s, 600 s at 1 ms")
    for name in ("dop853", "rk4"):
        start, cpu = time.perf_counter(), time.process_time()
        sim = simulate(moments, axes, omega0_part, long, method=name, damper=DAMPER)
        wall, cpu = time.perf_counter() - start, time.process_time() - cpu
        summary = sim.summary()
        # the process's CPU time as well: on a loaded machine the wall clock measures the load
        print(
            f"  {name:<7} {wall:6.2f} s wall ({'under' if wall < 5 else 'OVER'} 5 s), {cpu:6.2f} s CPU, "
            f"ends nearest the {sim.final_axis} axis ({sim.final_axis_fraction:.6f} of |ω|), balances: energy "
            f"{summary['max_rel_energy_balance_error']:.1e}, momentum {summary['max_rel_momentum_balance_error']:.1e}"
        )


if __name__ == "__main__":
    main()
