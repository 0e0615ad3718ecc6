"""Bounds and budgets every stage applies to what it is given: numbers checked with one-line
refusals naming the option (:func:`check_number`, :func:`check_range`, :func:`check_segments`,
:func:`check_symmetry_tol`), the cost estimate of a run or a part and the memory refusal
(:func:`estimate_memory`, :func:`check_memory`, :func:`available_memory`), and numbers written for a
message (:func:`fmt`, :func:`short_repr`).

The stages (readers, geometry, shapes, massprops, dynamics) and the edge (:mod:`meshtumble.options`,
:mod:`meshtumble.config`) share them; nothing here knows about the command line's requests.
Import-light (no numpy).
"""

from __future__ import annotations

import math
import numbers

from .core.tolerances import SYMMETRY_RTOL
from .errors import MeshtumbleError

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

#: --segments of a built-in shape: 3 at least; above 65536 manifold3d merges the extra vertices
#: (the triangle count stops growing) while memory and time keep growing
SEGMENTS_RANGE = (3, 65536)


#: largest |component| of --torque (N·m), J and C of --damper: far beyond any part, finite arithmetic
MAX_TORQUE = 1e12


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


def check_damper(value, text: str | None = None) -> tuple[float, float]:
    """The one check of a damper ``(J, C)``: inner inertia in (0, MAX_TORQUE] kg·m² and damping in
    (0, MAX_TORQUE] N·m·s, refused in one line (``text``: what the user wrote, if parsed from it)."""
    if not isinstance(value, (tuple, list)) or len(value) != 2:
        shown = repr(text) if text is not None else short_repr(value)
        raise MeshtumbleError(f"--damper {shown}: expected J,C: two positive numbers (kg·m², N·m·s)")
    inner = check_range("--damper J", value[0], 0.0, MAX_TORQUE, " kg·m²", open_low=True)
    damping = check_range("--damper C", value[1], 0.0, MAX_TORQUE, " N·m·s", open_low=True)
    return inner, damping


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


def check_symmetry_tol(value: float | None) -> float:
    """``value`` (default :data:`SYMMETRY_RTOL`) if it is a relative tolerance in [0, 0.1]."""
    if value is None:
        return SYMMETRY_RTOL
    if isinstance(value, bool) or not (isinstance(value, (int, float)) and 0 <= value <= 0.1):
        raise MeshtumbleError(f"--symmetry-tol {value!r}: must be a relative tolerance in [0, 0.1]")
    return float(value)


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
