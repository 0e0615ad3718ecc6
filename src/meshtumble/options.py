"""What to simulate: :class:`RunOptions` and the checks every input gets before any work.

Range checks with one-line refusals (:func:`check_range`, :func:`check_segments`,
:func:`check_density`, :func:`check_symmetry_tol`), the run-cost estimate and the memory refusal
(:func:`estimate_memory`, :func:`check_memory`, :func:`available_memory`), and the defaults
(:data:`DEFAULTS`). Reading an earlier run's ``config.toml`` is :mod:`meshtumble.config`.
Import-light (no numpy) so that the command line can show the defaults in ``--help``.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, fields

from .dynamics.methods import get_method
from .errors import MeshtumbleError
from .names import AXES, DOP853_RTOL

#: relative tolerance within which principal moments count as equal (``--symmetry-tol``): above
#: the ~1e-8 a tessellation leaves between the equal moments of a torus, rod or cube, below the
#: 1e-4 the default T-handle mesh is within of its exact solid
SYMMETRY_RTOL = 1e-6


#: ends of unpaired edges closer than this fraction of the part's bounding-box diagonal are welded
#: (``--weld-tol``): far above the ~1e-16 relative noise of exporters that write 0 as ±1e-16, far
#: below any real feature or gap
WELD_TOLERANCE = 1e-10


def check_symmetry_tol(value: float | None) -> float:
    """``value`` (default :data:`SYMMETRY_RTOL`) if it is a relative tolerance in [0, 0.1]."""
    if value is None:
        return SYMMETRY_RTOL
    if isinstance(value, bool) or not (isinstance(value, (int, float)) and 0 <= value <= 0.1):
        raise MeshtumbleError(f"--symmetry-tol {value!r}: must be a relative tolerance in [0, 0.1]")
    return float(value)


#: bytes held per output sample (ω, q, diagnostics, CSV buffers), to refuse runs that cannot fit
BYTES_PER_SAMPLE = 400
#: bytes held per flip time the exact solution lists (the times and their temporaries)
BYTES_PER_FLIP = 32
#: bytes manifold3d and the mesh checks hold per segment of a built-in shape (measured: 0.54 GB at
#: 65536 segments of the T-handle, 2.75 GB at 400000)
BYTES_PER_SEGMENT = 8_500
#: bytes per triangle of a mesh (corners, welding, edges, integrals)
BYTES_PER_TRIANGLE = 600
#: fraction of the available memory (MemAvailable) a run may plan to use
MEMORY_FRACTION = 0.5

#: largest |rate| (rad/s) of --spin, --perturb and --omega: far beyond any physical part (a steel
#: rotor bursts below 1e4 rad/s), so that I·ω², ω·t and the elliptic constants stay finite
MAX_RATE = 1e9
#: --duration and --dt (s): the longest run and shortest step whose arithmetic stays finite
MAX_DURATION, MIN_DT = 1e12, 1e-12
#: --rtol of dop853: below 1e-15 DOP853 cannot step (round-off); above 0.1 it means nothing
RTOL_RANGE = (1e-15, 0.1)
#: --segments of a built-in shape: 3 at least; above 65536 manifold3d merges the extra vertices
#: (the triangle count stops growing) while memory and time keep growing
SEGMENTS_RANGE = (3, 65536)
#: largest number of output samples considered at all, before memory is looked at
MAX_SAMPLES = 10**12
#: largest |component| of --torque (N·m), J and C of --damper: far beyond any part, finite arithmetic
MAX_TORQUE = 1e12
#: --orbit-altitude range, m: above the surface, at most a million km (the Moon is at 0.38)
ORBIT_ALTITUDE_RANGE = (0.0, 1e9)
#: the method a torqued run gets when none is asked for (the exact solution is torque-free only)
TORQUED_METHOD = "dop853"
#: the frames ``--torque`` takes, and the RunOptions field of each
TORQUE_FRAMES = {"body": "torque_body", "inertial": "torque_inertial"}


def fmt(value) -> str:
    """A number for a message: 4 significant digits (never 300 digits of a huge float)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, int) and abs(value) < 10**7:
        return str(value)
    try:
        return f"{value:.4g}"
    except OverflowError:  # an int beyond the floats (--segments 1e400 written out)
        from decimal import Decimal

        return f"{Decimal(value):.4g}"


def short_repr(value) -> str:
    """``repr(value)``, cut to 60 characters for a message."""
    text = fmt(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def check_number(name: str, value, what: str = "a number") -> float:
    """``value`` as a finite float, or a one-line refusal naming ``name`` (bools and text too)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise MeshtumbleError(f"{name} {value!r}: expected {what}")
    try:
        number = float(value)
    except OverflowError:  # an int too large for a float
        raise MeshtumbleError(f"{name} {fmt(value)}: too large") from None
    if not math.isfinite(number):
        raise MeshtumbleError(f"{name} {value!r}: must be finite")
    return number


def check_range(
    name: str, value, low: float | None, high: float | None, unit: str = "", *, open_low: bool = False
) -> float:
    """``value`` as a float if finite and within [low, high] (``(low`` with ``open_low``)."""
    number = check_number(name, value)
    too_low = low is not None and (number <= low if open_low else number < low)
    if too_low or (high is not None and number > high):
        lo = "(" if open_low else "["
        span = (
            f"in {lo}{fmt(low)}, {fmt(high)}]"
            if low is not None and high is not None
            else f"above {fmt(low)}"
            if low is not None
            else f"at most {fmt(high)}"
        )
        raise MeshtumbleError(f"{name} {fmt(number)}{unit}: must be {span}{unit}")
    return number


def check_segments(value, where: str = "--segments") -> int:
    """A built-in shape's ``segments``: a whole number in :data:`SEGMENTS_RANGE`."""
    low, high = SEGMENTS_RANGE
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise MeshtumbleError(f"{where} {short_repr(value)}: expected a whole number of segments")
    value = int(value)
    if not low <= value <= high:
        raise MeshtumbleError(f"{where} {fmt(value)}: must be in [{low}, {high}]")
    check_memory(f"{where} {value}", estimate_memory(segments=value))
    return value


def estimate_memory(*, samples: int = 0, flips: float = 0, segments: int = 0, triangles: int = 0) -> float:
    """Bytes a run needs: its output samples, the flip times the exact solution lists (they grow
    with spin × duration), a built-in shape's segments and a mesh's triangles."""
    return (
        samples * BYTES_PER_SAMPLE
        + flips * BYTES_PER_FLIP
        + segments * BYTES_PER_SEGMENT
        + triangles * BYTES_PER_TRIANGLE
    )


def check_memory(what: str, needed: float) -> None:
    """Refuse ``what`` when ``needed`` bytes exceed :data:`MEMORY_FRACTION` of the available memory."""
    available = available_memory()
    if available is not None and needed > available * MEMORY_FRACTION:
        raise MeshtumbleError(
            f"{what}: needs about {needed / 1e9:.4g} GB, more than {MEMORY_FRACTION:.0%} of the "
            f"{available / 1e9:.4g} GB available"
        )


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

    axis: str = "intermediate"
    spin: float = 4.0
    perturb: float = 0.1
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


def available_memory() -> int | None:
    """Bytes of memory available to a new allocation, or None if unknown: Linux ``MemAvailable``,
    or less when an address-space limit (``ulimit -v``, RLIMIT_AS) leaves less room."""
    available = None
    try:
        with open("/proc/meminfo", encoding="ascii") as meminfo:
            for line in meminfo:
                if line.startswith("MemAvailable:"):
                    available = int(line.split()[1]) * 1024
                    break
    except (OSError, ValueError, IndexError):
        pass
    try:
        import resource

        limit = resource.getrlimit(resource.RLIMIT_AS)[0]
        if limit != resource.RLIM_INFINITY:
            room = max(0, limit - _address_space_used())
            available = room if available is None else min(available, room)
    except (ImportError, OSError, ValueError):
        pass
    return available


def _address_space_used() -> int:
    """Bytes of address space this process already uses (``VmSize``), 0 if unknown."""
    try:
        with open("/proc/self/status", encoding="ascii") as status:
            for line in status:
                if line.startswith("VmSize:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    return 0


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


def check_damper(value, text: str | None = None) -> tuple[float, float]:
    """The one check of a damper ``(J, C)``: inner inertia in (0, MAX_TORQUE] kg·m² and damping in
    (0, MAX_TORQUE] N·m·s, refused in one line (``text``: what the user wrote, if parsed from it)."""
    if not isinstance(value, (tuple, list)) or len(value) != 2:
        shown = repr(text) if text is not None else short_repr(value)
        raise MeshtumbleError(f"--damper {shown}: expected J,C: two positive numbers (kg·m², N·m·s)")
    inner = check_range("--damper J", value[0], 0.0, MAX_TORQUE, " kg·m²", open_low=True)
    damping = check_range("--damper C", value[1], 0.0, MAX_TORQUE, " N·m·s", open_low=True)
    return inner, damping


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
