"""What to simulate: :class:`RunOptions`, the command line's typed request of a run, and the checks
it gets before any work (its bounds, :func:`check_density`, the parsers of ``--omega``,
``--torque``, ``--damper``), the defaults (:data:`DEFAULTS`) and the study's options.

The checks shared with the stages (numbers, segments, the memory budget) are
:mod:`meshtumble.limits`; the core's default tolerances are :mod:`meshtumble.core.tolerances`.
Nothing but the command line and the request builders (:mod:`meshtumble.config`) imports this
module. Reading an earlier run's ``config.toml`` is :mod:`meshtumble.config`.
Import-light (no numpy) so that the command line can show the defaults in ``--help``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from .core.tolerances import DOP853_RTOL
from .dynamics.methods import get_method
from .errors import MeshtumbleError
from .limits import MAX_TORQUE, check_damper, check_memory, check_range, estimate_memory, fmt, short_repr
from .names import AXES, DEFAULT_AXIS, DEFAULT_PERTURB, DEFAULT_SPIN

#: largest |rate| (rad/s) of --spin, --perturb and --omega: far beyond any physical part (a steel
#: rotor bursts below 1e4 rad/s), so that I·ω², ω·t and the elliptic constants stay finite
MAX_RATE = 1e9
#: --duration and --dt (s): the longest run and shortest step whose arithmetic stays finite
MAX_DURATION, MIN_DT = 1e12, 1e-12
#: --rtol of dop853: below 1e-15 DOP853 cannot step (round-off); above 0.1 it means nothing
RTOL_RANGE = (1e-15, 0.1)
#: largest number of output samples considered at all, before memory is looked at
MAX_SAMPLES = 10**12
#: --orbit-altitude range, m: above the surface, at most a million km (the Moon is at 0.38)
ORBIT_ALTITUDE_RANGE = (0.0, 1e9)
#: the method a torqued run gets when none is asked for (the exact solution is torque-free only)
TORQUED_METHOD = "dop853"
#: the frames ``--torque`` takes, and the RunOptions field of each
TORQUE_FRAMES = {"body": "torque_body", "inertial": "torque_inertial"}


def check_density(value) -> float:
    """A density in kg/m³: finite and positive (the mass check in massprops catches the rest)."""
    return check_range("--density", value, 0.0, None, " kg/m³", open_low=True)


@dataclass(frozen=True)
class RunOptions:
    """What to simulate. ``omega`` (rad/s, part axes) overrides ``axis``/``spin``/``perturb``.

    Torques and a damper (None: none; :mod:`meshtumble.core.torques`): ``torque_body`` (N·m, part
    axes), ``torque_inertial`` (N·m, inertial frame), ``orbit_altitude`` (m, a circular Earth
    orbit's gravity gradient), ``damper`` (J kg·m², C N·m·s: a spherical nutation damper).
    """

    axis: str = DEFAULT_AXIS
    spin: float = DEFAULT_SPIN
    perturb: float = DEFAULT_PERTURB
    omega: tuple[float, float, float] | None = None
    duration: float = 20.0
    dt: float = 0.001
    method: str = "exact"
    rtol: float = DOP853_RTOL
    torque_body: tuple[float, float, float] | None = None
    torque_inertial: tuple[float, float, float] | None = None
    orbit_altitude: float | None = None
    damper: tuple[float, float] | None = None

    @property
    def models(self) -> tuple[str, ...]:
        """The models of :data:`meshtumble.dynamics.methods.MODELS` the run's equations combine."""
        acting = [
            name
            for name, on in (
                ("body-torque", self.torque_body is not None and any(self.torque_body)),
                ("inertial-torque", self.torque_inertial is not None and any(self.torque_inertial)),
                ("gravity-gradient", self.orbit_altitude is not None),
                ("damper", self.damper is not None),
            )
            if on
        ]
        return tuple(acting) or ("torque-free",)

    @property
    def label(self) -> str:
        """The run's name in folder names: the axis, or ``omega`` for an explicit vector."""
        return "omega" if self.omega is not None else self.axis

    @property
    def samples(self) -> int:
        """Output samples from t = 0 to the last multiple of dt not beyond the duration."""
        return int(math.floor(self.duration / self.dt * (1 + 1e-12))) + 1

    def check(self) -> RunOptions:
        """Refuse impossible options with one line each, before any work is done.

        The same checks whether the values come from the command line or a ``--config``
        (:func:`read_run_config` reads them into these fields)."""
        get_method(self.method)  # the dynamics registry's one refusal of an unknown name
        self._check_torques()
        get_method(self.method).check_models(self.models)  # exact: torque-free only, in one line
        if self.omega is None and (not isinstance(self.axis, str) or self.axis not in AXES):
            raise MeshtumbleError(f"--axis {self.axis!r}: choose from {', '.join(AXES)}")
        dt = check_range("--dt", self.dt, 0.0, None, " s", open_low=True)
        duration = check_range("--duration", self.duration, 0.0, MAX_DURATION, " s", open_low=True)
        if dt < MIN_DT:
            raise MeshtumbleError(f"--dt {fmt(dt)} s: must be at least {fmt(MIN_DT)} s")
        if dt > duration:
            raise MeshtumbleError(f"--dt {fmt(dt)} s is longer than --duration {fmt(duration)} s")
        for name, value in (("--spin", self.spin), ("--perturb", self.perturb)):
            check_range(name, value, -MAX_RATE, MAX_RATE, " rad/s")
        check_range("--rtol", self.rtol, RTOL_RANGE[0], RTOL_RANGE[1])
        if self.omega is not None:
            if not isinstance(self.omega, (tuple, list)) or len(self.omega) != 3:
                raise MeshtumbleError(f"--omega {self.omega!r}: expected three numbers wx,wy,wz in rad/s")
            for w in self.omega:
                check_range("--omega component", w, -MAX_RATE, MAX_RATE, " rad/s")
        ratio = duration / dt
        if not ratio <= MAX_SAMPLES:
            raise MeshtumbleError(
                f"--duration {fmt(duration)} s at --dt {fmt(dt)} s: {fmt(ratio)} samples, "
                f"more than the {fmt(MAX_SAMPLES)} considered"
            )
        samples = self.samples
        # a torqued run holds about as much again per sample (extra state, torque, damper rate, balances)
        held = samples * (1 if self.models == ("torque-free",) else 2)
        check_memory(
            f"{samples} samples (--duration {fmt(duration)} s at --dt {fmt(dt)} s)", estimate_memory(samples=held)
        )
        return self

    def _check_torques(self) -> None:
        for frame, name in TORQUE_FRAMES.items():
            value = getattr(self, name)
            if value is None:
                continue
            if not isinstance(value, (tuple, list)) or len(value) != 3:
                raise MeshtumbleError(f"--torque {frame}:{short_repr(value)}: expected three numbers TX,TY,TZ in N·m")
            for component in value:
                check_range(f"--torque {frame} component", component, -MAX_TORQUE, MAX_TORQUE, " N·m")
        if self.orbit_altitude is not None:
            low, high = ORBIT_ALTITUDE_RANGE
            check_range("--orbit-altitude", self.orbit_altitude, low, high, " m", open_low=True)
        if self.damper is not None:
            check_damper(self.damper)


#: RunOptions' defaults by field, for the command line's help
DEFAULTS = {f.name: f.default for f in fields(RunOptions)}


def parse_omega(text: str) -> tuple[float, float, float]:
    """``"wx,wy,wz"`` in rad/s; refuses anything but three finite numbers."""
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        values = []
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise MeshtumbleError(f"--omega {text!r}: expected three finite numbers wx,wy,wz in rad/s")
    return values[0], values[1], values[2]


def parse_torque(text: str) -> tuple[str, tuple[float, float, float]]:
    """``"body:TX,TY,TZ"`` or ``"inertial:TX,TY,TZ"`` (N·m) as (frame, vector); one-line refusals."""
    frame, colon, rest = str(text).partition(":")
    frame = frame.strip().lower()
    if not colon or frame not in TORQUE_FRAMES:
        raise MeshtumbleError(
            f"--torque {text!r}: expected FRAME:TX,TY,TZ with FRAME one of {', '.join(TORQUE_FRAMES)} (N·m)"
        )
    try:
        values = [float(v) for v in rest.split(",")]
    except ValueError:
        values = []
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise MeshtumbleError(f"--torque {text!r}: expected three finite numbers TX,TY,TZ after {frame}: (N·m)")
    return frame, (values[0], values[1], values[2])


def parse_damper(text: str) -> tuple[float, float]:
    """``"J,C"``: the damper's inner inertia (kg·m²) and damping (N·m·s), by :func:`check_damper`."""
    try:
        values = [float(v) for v in str(text).split(",")]
    except ValueError:
        raise MeshtumbleError(f"--damper {text!r}: expected J,C: two positive numbers (kg·m², N·m·s)") from None
    return check_damper(values, text)


def study_options(given: dict | None = None, axes: tuple[str, ...] | None = None) -> dict[str, RunOptions]:
    """The checked :class:`RunOptions` of each run of the article's study, by spin axis.

    Parameters
    ----------
    given : dict, optional
        RunOptions fields other than ``axis`` and ``omega`` (rad/s, s), the same for every run.
    axes : tuple of str, optional
        The spin axes, in order; default :data:`meshtumble.requests.STUDY_AXES`.
    """
    from .requests import STUDY_AXES

    return {axis: RunOptions(**{**(given or {}), "axis": axis}).check() for axis in axes or STUDY_AXES}
