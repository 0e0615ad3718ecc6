"""What a conversion to the other format can carry, and the one line that names what it cannot."""

from __future__ import annotations

from collections import Counter

from .model import Robot

#: the mesh files MuJoCo's compiler reads (its other formats need plugins)
MUJOCO_MESHES = (".stl", ".obj", ".msh")


def counted(items: list[tuple[int, str]]) -> list[str]:
    """``["3 actuators", ...]`` of the (count, noun) pairs that are not zero; the noun's first
    word takes the plural ``s`` (``"world-body element (a floor)"`` -> ``"2 world-body elements (a floor)"``)."""
    out = []
    for n, noun in items:
        if n:
            head, space, rest = noun.partition(" (")
            out.append(f"{n} {head}{'' if n == 1 else 's'}{space and ' ('}{rest}")
    return out


def not_carried_line(robot: Robot, fmt: str, items: list[str]) -> str | None:
    """The one line that names what the conversion to ``fmt`` cannot hold, each item once with
    how often it occurs (None: nothing)."""
    if not items:
        return None
    tally = Counter(items)
    shown = [text if n == 1 else f"{text} (×{n})" for text, n in tally.items()]
    return f"{robot.source.name} as {fmt.upper()}: not carried: {'; '.join(shown)}"
