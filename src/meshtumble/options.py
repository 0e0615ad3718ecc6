"""What to simulate: run options checked before any work, and earlier runs' config files.

Import-light (no numpy) so that the command line can show the defaults in ``--help``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from .errors import MeshtumbleError
from .names import AXES, METHODS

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


@dataclass(frozen=True)
class RunOptions:
    """What to simulate. ``omega`` (rad/s, part axes) overrides ``axis``/``spin``/``perturb``."""

    axis: str = "intermediate"
    spin: float = 4.0
    perturb: float = 0.1
    omega: tuple[float, float, float] | None = None
    duration: float = 20.0
    dt: float = 0.001
    method: str = "exact"
    rtol: float = 1e-12

    @property
    def label(self) -> str:
        """The run's name in folder names: the axis, or ``omega`` for an explicit vector."""
        return "omega" if self.omega is not None else self.axis

    @property
    def samples(self) -> int:
        """Output samples from t = 0 to the last multiple of dt not beyond the duration."""
        return int(math.floor(self.duration / self.dt * (1 + 1e-12))) + 1

    def check(self) -> "RunOptions":
        """Refuse impossible options with one line each, before any work is done."""
        if self.method not in METHODS:
            raise MeshtumbleError(f"--method {self.method!r}: choose from {', '.join(METHODS)}")
        if self.omega is None and self.axis not in AXES:
            raise MeshtumbleError(f"--axis {self.axis!r}: choose from {', '.join(AXES)}")
        for name, value in (("--dt", self.dt), ("--duration", self.duration)):
            if not (math.isfinite(value) and value > 0):
                raise MeshtumbleError(f"{name} {value!r}: must be a positive number of seconds")
        if self.dt > self.duration:
            raise MeshtumbleError(f"--dt {self.dt} s is longer than --duration {self.duration} s")
        for name, value in (("--spin", self.spin), ("--perturb", self.perturb), ("--rtol", self.rtol)):
            if not math.isfinite(value):
                raise MeshtumbleError(f"{name} {value!r}: must be finite")
        if self.omega is not None and not all(math.isfinite(w) for w in self.omega):
            raise MeshtumbleError(f"--omega {','.join(map(str, self.omega))}: components must be finite numbers")
        needed = self.samples * BYTES_PER_SAMPLE
        available = available_memory()
        if available is not None and needed > available / 2:
            raise MeshtumbleError(
                f"{self.samples} samples (--duration {self.duration} s at --dt {self.dt} s) need about "
                f"{needed / 1e9:.1f} GB, more than half of the {available / 1e9:.1f} GB free"
            )
        return self


def available_memory() -> int | None:
    """Bytes of memory available to a new allocation (Linux ``MemAvailable``), or None if unknown."""
    try:
        with open("/proc/meminfo", encoding="ascii") as meminfo:
            for line in meminfo:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    return None


#: fields of RunOptions by the type a config file must give them
_NUMBER_FIELDS = ("spin", "perturb", "duration", "dt", "rtol")
_TEXT_FIELDS = ("axis", "method")


@dataclass(frozen=True)
class RunConfig:
    """A ``config.toml`` of an earlier run, checked: what to load and what to simulate.

    ``options`` holds only the :class:`RunOptions` fields the file sets; ``principal_moments``
    are the recorded ones (kg·m², ascending), to tell whether the part still is the same;
    ``symmetry_tol`` the recorded ``--symmetry-tol`` (None in configs older than it).
    """

    part: str
    units: str | None
    segments: int | None
    material: str | None
    density_kg_m3: float
    options: dict
    principal_moments: tuple[float, ...] | None
    symmetry_tol: float | None = None


def _table(data: dict, key: str, path) -> dict:
    value = data.get(key, {})
    if not isinstance(value, dict):
        raise MeshtumbleError(f"{path}: [{key}] must be a table")
    return value


def _typed(table: dict, key: str, kinds, what: str, where: str):
    value = table.get(key)
    if value is not None and (isinstance(value, bool) or not isinstance(value, kinds)):
        raise MeshtumbleError(f"{where} {key} = {value!r}: expected {what}")
    return value


#: RunOptions' defaults by field, for the command line's help
DEFAULTS = {f.name: f.default for f in fields(RunOptions)}


def read_run_config(path) -> RunConfig:
    """Read and check ``config.toml`` as :func:`run_config` writes it; refusals name the file."""
    from .compare import load_reference  # the TOML loader with one-line refusals

    data = load_reference(path)
    part, material, sim = (_table(data, key, path) for key in ("part", "material", "simulation"))
    number = (int, float)
    source = _typed(part, "source", str, "a file name or built-in shape", f"{path}: [part]")
    if source is None:
        raise MeshtumbleError(f"{path}: [part] source is missing")
    density = _typed(material, "density_kg_m3", number, "a density in kg/m³", f"{path}: [material]")
    if density is None:
        raise MeshtumbleError(f"{path}: [material] density_kg_m3 is missing")
    options = {}
    for key in _NUMBER_FIELDS:
        options[key] = _typed(sim, key, number, "a number", f"{path}: [simulation]")
    for key in _TEXT_FIELDS:
        options[key] = _typed(sim, key, str, "a name", f"{path}: [simulation]")
    omega = _typed(sim, "omega", list, "a list wx, wy, wz", f"{path}: [simulation]")
    if omega is not None:
        if len(omega) != 3 or any(isinstance(w, bool) or not isinstance(w, number) for w in omega):
            raise MeshtumbleError(f"{path}: [simulation] omega = {omega!r}: expected three numbers (rad/s)")
        options["omega"] = tuple(float(w) for w in omega)
    mass_properties = _table(data, "mass_properties", path)
    moments = _typed(mass_properties, "principal_moments_kg_m2", list, "three moments",
                     f"{path}: [mass_properties]")
    symmetry_tol = _typed(mass_properties, "symmetry_tolerance", number, "a relative tolerance",
                          f"{path}: [mass_properties]")
    if symmetry_tol is not None:
        try:
            symmetry_tol = check_symmetry_tol(symmetry_tol)
        except MeshtumbleError as exc:
            raise MeshtumbleError(f"{path}: [mass_properties] {exc}") from None
    return RunConfig(
        part=source,
        units=_typed(part, "units", str, "a length unit", f"{path}: [part]"),
        segments=_typed(part, "segments", int, "a whole number", f"{path}: [part]"),
        material=_typed(material, "name", str, "a material name", f"{path}: [material]"),
        density_kg_m3=float(density),
        options={k: (float(v) if k in _NUMBER_FIELDS else v) for k, v in options.items() if v is not None},
        principal_moments=tuple(moments) if moments else None,
        symmetry_tol=symmetry_tol,
    )


def parse_omega(text: str) -> tuple[float, float, float]:
    """``"wx,wy,wz"`` in rad/s; refuses anything but three finite numbers."""
    try:
        values = tuple(float(v) for v in text.split(","))
    except ValueError:
        values = ()
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise MeshtumbleError(f"--omega {text!r}: expected three finite numbers wx,wy,wz in rad/s")
    return values  # type: ignore[return-value]
