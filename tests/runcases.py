"""Test helpers for the run stages (meshtumble.runs, meshtumble.study): the article's part, short
runs, a writer that fails, the keys of summary.json."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from functools import cache

from meshtumble.errors import MeshtumbleError
from meshtumble.options import RunOptions
from meshtumble.writers import WRITERS, Writer

#: what summary.json holds (the keys the CLI's --json, the study table and users' scripts read)
SUMMARY_KEYS = [
    "method", "principal_moments_kg_m2", "omega0_rad_s", "energy_J", "angular_momentum_kg_m2_s", "symmetry",
    "nearest_axis", "stable", "flip_interval_s", "flips", "precession_rate_rad_s", "encircled_axis",
    "separatrix_margin", "polhode_period_s", "cone_half_angle_rad", "cone_half_angle_min_rad", "max_rel_energy_error",
    "max_rel_momentum_error", "max_momentum_angle_rad", "samples", "duration_s", "dt_s", "wall_s",
]  # fmt: skip


@cache
def titanium_t_handle():
    """The analysis of the built-in T-handle in titanium (computed once per session)."""
    from meshtumble.geometry import load_part
    from meshtumble.massprops import analyze
    from meshtumble.materials import find_material

    return analyze(load_part("t-handle"), find_material("titanium"))


def short(axis="intermediate", **kwargs):
    """Checked options of a 50 ms run about ``axis``."""
    return RunOptions(axis=axis, duration=0.05, **kwargs).check()


@contextmanager
def failing_writer() -> Iterator:
    """Yield ``register(fail_on=1)``: it registers a writer ``broken`` that fails on its
    ``fail_on``-th call (1-based) and returns the list of the calls' run names; unregistered after."""
    calls: list[str] = []

    def register(fail_on=1):
        def write(record, output):
            calls.append(output.name)
            if len(calls) == fail_on:
                raise MeshtumbleError(f"{output.name}/broken.bin: No space left on device; nothing was kept")
            (output.folder / "broken.bin").write_bytes(b"ok")

        WRITERS.register("broken", Writer("broken", ("broken.bin",), write))
        return calls

    try:
        yield register
    finally:
        if "broken" in WRITERS:
            WRITERS.unregister("broken")
