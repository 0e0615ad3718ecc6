"""Equations of motion written as Python source (:class:`RateSource`), so that a fixed-step
stepper can compile them into its own step instead of calling a function four times a step
(:func:`rk4_step`, :mod:`meshtumble.core.integrators`' RK4), and so that the function other methods call is compiled
from the same text (:meth:`RateSource.compile`): one statement of the equations, the same float
operations, hence the same bits, either way.

The source works on plain floats (one body) and on numpy arrays (B,) alike. No I/O.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Callable
from dataclasses import dataclass, field

__all__ = ["QUATERNION_RATES", "RateSource", "reads_time", "rk4_step"]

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


@functools.cache
def rk4_step(size: int, source: tuple | None = None) -> Callable:
    """``make(rates, sqrt, **constants) -> advance(state, t, h)``: one classical RK4 step of a
    state of ``size`` numbers (ω, q, then the extra state), q renormalised, written out term by
    term; ``source`` (a :attr:`~meshtumble.core.rate_source.RateSource.key`) compiles the rates
    into the step, else ``rates(t, *state)`` is called at each stage.

    The same arithmetic, term for term, as the loop over the state it replaces (``x + 0.5 * h * k``
    for the stages, ``x + h / 6 * (p + 2 * r + 2 * s + u)`` for the step; ``0.5 * h`` and ``h / 6``
    formed once, which is the same product), so the same bits; spelt out for each variable instead
    of zipped over tuples, and with the rates inline, the step costs a fraction of the loop's in
    CPython (the damper run of issue 23, 600 000 steps of 15 numbers).
    """
    state, body, rates, names, still = source if source else ((), (), (), (), ())
    moving = [i for i in range(size) if i not in still]
    lines = [
        f"def make(_rates, _sqrt{''.join(', ' + name for name in names)}):",
        # the constants as defaults: fast locals, not closure cells
        f"    def advance(_state, _t, _h, _sqrt=_sqrt{''.join(f', {name}={name}' for name in names)}):",
        f"        {', '.join(f'_x{i}' for i in range(size))}, = _state",
        "        _half = 0.5 * _h",
        "        _sixth = _h / 6",
        "        _t_half = _t + _half",
    ]
    uses_time = reads_time((*body, *rates))
    for slopes, time, weight, previous in (
        ("_p", "_t", None, None),
        ("_r", "_t_half", "_half", "_p"),
        ("_s", "_t_half", "_half", "_r"),
        ("_u", "_t + _h", "_h", "_s"),
    ):
        inputs = [f"_x{i}" if weight is None else f"_x{i} + {weight} * {previous}{i}" for i in range(size)]
        if source is None:
            slopes_all = ", ".join(f"{slopes}{i}" for i in range(size))
            lines.append(f"        {slopes_all}, = _rates({time}, {', '.join(inputs)})")
            continue
        if uses_time:
            lines.append(f"        t = {time}")
        lines.append(f"        {', '.join(state[i] for i in moving)}, = {', '.join(inputs[i] for i in moving)}")
        lines += [f"        {line}" for line in body]
        lines.append(f"        {', '.join(f'{slopes}{i}' for i in moving)}, = {', '.join(rates[i] for i in moving)}")
    step = [f"_x{i} + _sixth * (_p{i} + 2 * _r{i} + 2 * _s{i} + _u{i})" for i in range(size)]
    step = [f"_x{i}" if i in still else term for i, term in enumerate(step)]
    out = [f"_y{i}" for i in range(size)]
    out[3:7] = [f"_y{i} / _norm" for i in range(3, 7)]
    lines += [
        f"        {', '.join(f'_y{i}' for i in range(size))}, = {', '.join(step)}",
        "        _norm = _sqrt(_y3 * _y3 + _y4 * _y4 + _y5 * _y5 + _y6 * _y6)",
        f"        return {', '.join(out)}",
        "    return advance",
    ]
    namespace: dict = {}
    exec(compile("\n".join(lines), f"<rk4 step of {size} numbers>", "exec"), namespace)
    return namespace["make"]
