"""Assemblies: several placed parts, each of its own material, and point masses, as one rigid body.

- :mod:`.model`: :class:`Assembly`, :class:`Component`, :class:`PointMass` — what the loaders
  produce and the mass-properties stage consumes (SI, assembly coordinates);
- the loaders (an assembly TOML; a scene file with named objects and ``--material-map``) return
  an :class:`Assembly`.
"""

from .model import Assembly, Component, PointMass

__all__ = ["Assembly", "Component", "PointMass"]
