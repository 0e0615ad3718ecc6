"""Tests run without a display or GPU: force matplotlib's file-only backend.

Hypothesis profiles (issue 19): ``ci``, the default (and whenever ``CI`` is set), draws the same
examples on every machine (``derandomize``) with no deadline, so that a result never depends on
the machine's speed or on a random draw; ``dev`` draws ten times as many fresh random examples,
for a developer hunting new cases on purpose: ``HYPOTHESIS_PROFILE=dev pytest -q tests/core``.
Every example found that way is kept as an explicit ``@example``.
"""

import os

from hypothesis import HealthCheck, settings

os.environ.setdefault("MPLBACKEND", "Agg")

settings.register_profile(
    "ci",
    derandomize=True,
    deadline=None,
    database=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile(
    "dev",
    max_examples=1000,
    deadline=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile("ci" if os.environ.get("CI") else os.environ.get("HYPOTHESIS_PROFILE", "ci"))
