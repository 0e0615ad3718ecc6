"""The dynamics methods by name: what each is, which options it takes, what it conserves and how it
runs. Import-light (no numpy, no scipy): the CLI builds ``--method`` and its help from it.

A method runs through its ``runner``, a callable or a ``"module:function"`` path imported only when
the method runs, called as ``runner(name, moments, omega0, t, q0, *, equations, progress,
**options)`` in the principal frame (moments (3,) kg·m², ω0 (3,) rad/s, t (N,) s, q0 (4,) scalar
first) and returning ``(omega (N, 3), q (N, 4))``; the name comes first so that one function can
run a family (:func:`meshtumble.core.integrators.integrate` runs every stepper). ``equations`` are
the equations of motion (:class:`meshtumble.core.integrators.TorqueFree`, or
:class:`meshtumble.core.torques.Torques` with external torques and a damper); each method says
which models (:data:`MODELS`) it supports, and a run whose equations combine models the method
lacks is refused in one line naming the methods that can run it (:func:`methods_for`). Runners
given equations with extra state (the torques' work, impulse, damper rate) return
``(omega, q, extra (N, E))``.

:data:`METHODS` is a :class:`meshtumble.registry.Registry`; its built-in entries, in the order
``--method`` offers them:

- ``exact``: the Jacobi-elliptic solution at the sample times (torque-free only);
- ``splitting``: the Lie-Poisson splitting into exact axis rotations (symplectic);
- ``rk4``: classical Runge-Kutta, fixed step;
- ``dop853``: scipy's adaptive Dormand-Prince 8(5,3);
- ``euler``: the article's explicit Euler loop.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass, field

from ..errors import MeshtumbleError
from ..registry import Registry, named

__all__ = ["CONSERVATION_LEVELS", "METHODS", "MODELS", "Method", "get_method", "methods_for"]

#: the models of the equations of motion (those of :data:`meshtumble.core.torques.MODELS`)
MODELS = ("torque-free", "body-torque", "inertial-torque", "gravity-gradient", "damper")
#: the models the steppers integrate through a torque kick (the splitting: a torque of q and t only)
KICK_MODELS = ("torque-free", "body-torque", "inertial-torque", "gravity-gradient")

#: how well a method keeps a quantity: to round-off; bounded (oscillating, no drift); to the
#: integration tolerance it was given
CONSERVATION_LEVELS = ("round-off", "bounded", "tolerance")
#: the quantities a method may declare it conserves
CONSERVED_QUANTITIES = ("energy", "angular_momentum_norm", "angular_momentum_inertial")


@dataclass(frozen=True)
class Method:
    """One dynamics method.

    Attributes
    ----------
    name : str
        What ``--method`` takes.
    description : str
        One line, for ``--help``.
    runner : callable or str
        How it runs (module docstring); a ``"module:function"`` string is imported on first use.
    fixed_step : bool
        Steps of a fixed length (the ``step`` option, s); the run reports it.
    options : tuple of str
        The options it takes, of ``"step"``, ``"rtol"``, ``"atol"``.
    conserves : tuple of (quantity, level) pairs
        Quantities of :data:`CONSERVED_QUANTITIES` it keeps, each to a level of
        :data:`CONSERVATION_LEVELS`; quantities not listed drift.
    equations : tuple of str
        The models of :data:`MODELS` it can integrate, in any combination (``"torque-free"``
        only by default).
    exact : bool
        It evaluates the exact solution: at any times (unordered, negative), flip times exact.
    max_radians : float or None
        Most radians a run may turn, when the method's work grows with the angle.
    settings : tuple of (keyword, value) pairs
        Fixed keyword arguments for the runner (the splitting's sub-rotation order).
    """

    name: str
    description: str
    runner: Callable | str = field(repr=False)
    fixed_step: bool = False
    options: tuple[str, ...] = ()
    conserves: tuple[tuple[str, str], ...] = ()
    equations: tuple[str, ...] = ("torque-free",)
    exact: bool = False
    max_radians: float | None = None
    settings: tuple[tuple[str, object], ...] = ()

    def conservation(self, quantity: str) -> str | None:
        """The level to which the method keeps ``quantity``, or None when it drifts."""
        return dict(self.conserves).get(quantity)

    def __post_init__(self):
        for quantity, level in self.conserves:
            if quantity not in CONSERVED_QUANTITIES or level not in CONSERVATION_LEVELS:
                raise ValueError(f"method {self.name!r}: cannot conserve {quantity!r} to {level!r}")
        unknown = [model for model in self.equations if model not in MODELS]
        if unknown:
            raise ValueError(f"method {self.name!r}: unknown models {unknown} (known: {', '.join(MODELS)})")

    def supports(self, models) -> bool:
        """Whether it integrates equations combining ``models`` (names of :data:`MODELS`)."""
        return all(model in self.equations for model in models)

    def check_models(self, models) -> None:
        """Refuse, in one line naming the methods that can, equations this method cannot integrate."""
        missing = [model for model in models if model not in self.equations]
        if missing:
            able = methods_for(models)
            use = "use --method " + " or ".join(able) if able else "no method integrates them together"
            raise MeshtumbleError(
                f"--method {self.name}: integrates {', '.join(self.equations)} equations only, "
                f"not {', '.join(missing)}; {use}"
            )

    def run(self, moments, omega0, t, q0, *, equations, progress=None, **options):
        """Run the method with the options it takes (others dropped, ``None`` ones too)."""
        self.check_models(getattr(equations, "models", (equations.name,)))
        runner = self.runner
        if isinstance(runner, str):
            module, _, function = runner.partition(":")
            runner = getattr(importlib.import_module(module), function)
        given = {key: value for key, value in options.items() if key in self.options and value is not None}
        given.update(self.settings)
        return runner(self.name, moments, omega0, t, q0, equations=equations, progress=progress, **given)


#: the methods by name, in the order ``--method`` offers them (``METHODS.register(name, Method(...))``
#: adds one)
METHODS: Registry[Method] = Registry("method", Method, check=named)


def methods_for(models) -> list[str]:
    """The names of the methods that integrate equations combining ``models``, in registry order."""
    return [name for name, method in METHODS.items() if method.supports(models)]


def get_method(name, option: str = "--method") -> Method:
    """The method called ``name``; the one refusal of an unknown name (one line, naming ``option``)."""
    return METHODS.lookup(name, option)


_STEPPERS = "meshtumble.core.integrators:integrate"

METHODS.register(
    "exact",
    Method(
        "exact",
        "the Jacobi-elliptic solution evaluated at the sample times, no stepping",
        "meshtumble.dynamics.exactrun:run_exact",
        conserves=(
            ("energy", "round-off"),
            ("angular_momentum_norm", "round-off"),
            ("angular_momentum_inertial", "round-off"),
        ),
        exact=True,
    ),
)
METHODS.register(
    "splitting",
    Method(
        "splitting",
        "Lie-Poisson splitting into exact axis rotations (2nd order, symplectic)",
        _STEPPERS,
        fixed_step=True,
        options=("step",),
        conserves=(
            ("energy", "bounded"),
            ("angular_momentum_norm", "round-off"),
            ("angular_momentum_inertial", "round-off"),
        ),
        settings=(("order", (0, 1, 2)),),  # min-mid-max-mid-min: z-x-y-x-z in the T-handle's part axes
        equations=KICK_MODELS,  # torques as kicks between free flows (not the damper)
    ),
)
METHODS.register(
    "rk4",
    Method(
        "rk4",
        "classical fixed-step Runge-Kutta (4th order; energy drifts)",
        _STEPPERS,
        True,
        ("step",),
        equations=MODELS,
    ),
)
#: most radians a DOP853 run may turn: its work grows with the angle (measured ~0.8 ms per radian
#: at rtol 1e-12, so about 3 minutes); the exact method costs the same at any spin
MAX_DOP853_RADIANS = 2e5
METHODS.register(
    "dop853",
    Method(
        "dop853",
        "scipy's adaptive 8th-order Dormand-Prince (to --rtol)",
        _STEPPERS,
        options=("rtol", "atol"),
        conserves=(("energy", "tolerance"), ("angular_momentum_norm", "tolerance")),
        max_radians=MAX_DOP853_RADIANS,
        equations=MODELS,
    ),
)
METHODS.register(
    "euler",
    Method(
        "euler",
        "the source article's forward Euler, corrected (1st order; drifts)",
        _STEPPERS,
        True,
        ("step",),
        equations=MODELS,
    ),
)
