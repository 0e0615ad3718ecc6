"""Equations of motion written as Python source (:class:`RateSource`), so that a fixed-step
stepper can compile them into its own step instead of calling a function four times a step
(:mod:`meshtumble.core.integrators`' RK4), and so that the function other methods call is compiled
from the same text (:meth:`RateSource.compile`): one statement of the equations, the same float
operations, hence the same bits, either way.

The source works on plain floats (one body) and on numpy arrays (B,) alike. No I/O.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Callable
from dataclasses import dataclass, field

__all__ = ["QUATERNION_RATES", "RateSource", "reads_time"]

#: ``q' = ½ Ξ(q) ω`` (docs/euler.md §2, the article's matrix with its row-2 typo fixed: §4), for
#: q = (a, b, c, d) and ω = (w1, w2, w3)
QUATERNION_RATES = (
    # = 0.5 * (-b * w1 - c * w2 - d * w3) and 0.5 * (-c * w1 + b * w2 + a * w3) to the bit
    # (round-to-nearest is symmetric, and sums commute), with no negation to pay for
    "-0.5 * (b * w1 + c * w2 + d * w3)",
    "0.5 * (a * w1 - d * w2 + c * w3)",
    "0.5 * (d * w1 + a * w2 - b * w3)",
    "0.5 * (b * w2 - c * w1 + a * w3)",
)

_NAME = re.compile(r"\b[A-Za-z_]\w*\b")


def reads_time(texts) -> bool:
    """Whether any of the source ``texts`` reads the time ``t``."""
    return any("t" in _NAME.findall(text) for text in texts)


@dataclass(frozen=True, eq=False)
class RateSource:
    """The whole state's rates as Python source.

    Attributes
    ----------
    state : tuple of str
        Names of the state's numbers in order (ω, q, then any extra state).
    body : tuple of str
        Statements computing intermediates from the state and the time ``t`` (s).
    rates : tuple of str
        One expression per number of the state: its rate.
    constants : dict
        Values of the other names the source uses (moments, coefficients, functions).
    still : tuple of int
        Numbers whose rate is ±0 at every finite state: from their start at 0.0 they stay 0.0
        exactly (``0.0 + ±0 = 0.0``), so a stepper may carry them unchanged.

    No name of the source may start with an underscore (the steppers' generated names do).
    """

    state: tuple[str, ...]
    body: tuple[str, ...]
    rates: tuple[str, ...]
    constants: dict = field(default_factory=dict)
    still: tuple[int, ...] = ()

    def __post_init__(self):
        if len(self.rates) != len(self.state):
            raise ValueError(f"{len(self.rates)} rates for a state of {len(self.state)} numbers")
        names = set(self.state) | set(self.constants)
        for text in (*self.body, *self.rates):
            names |= set(_NAME.findall(text))
        if any(name.startswith("_") for name in names):
            raise ValueError("a rate source's names may not start with an underscore")

    @property
    def uses_time(self) -> bool:
        """Whether the source reads ``t``."""
        return reads_time((*self.body, *self.rates))

    @property
    def key(self) -> tuple:
        """What the compiled code depends on (not the constants' values)."""
        return (self.state, self.body, self.rates, tuple(self.constants), self.still)

    def compile(self) -> Callable:
        """``rates(t, *state) -> tuple``: the source as one function (for any method)."""
        return _compiled(self.key)(**self.constants)


@functools.cache
def _compiled(key: tuple) -> Callable:
    state, body, rates, names, _still = key
    source = "\n".join(
        [
            f"def make({', '.join(names)}):",
            f"    def rates(t, {', '.join(state)}):",
            *(f"        {line}" for line in body),
            f"        return {', '.join(rates)},",
            "    return rates",
        ]
    )
    namespace: dict = {}
    exec(compile(source, f"<rates of {len(state)} numbers>", "exec"), namespace)
    return namespace["make"]
