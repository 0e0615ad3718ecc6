"""Assemblies: several placed parts, each of its own material, and point masses, as one rigid body.

- :mod:`.model`: :class:`Assembly`, :class:`Component`, :class:`PointMass` — what the loaders
  produce and the mass-properties stage consumes (SI, assembly coordinates);
- :mod:`.spec`: the assembly TOML read and every key checked, nothing loaded yet;
- :mod:`.loading`: :func:`load`, the dispatch (an assembly TOML, a scene file with a material map,
  else None for one part), and :func:`load_toml` (parts loaded once each, placed ``p -> R p + t``);
- :mod:`.scene`: a scene file's named objects (3MF, glTF, OBJ, ASCII STL) as components;
- :mod:`.materials_map`: ``--material-map`` (glob patterns on names, first match wins).
"""

from .loading import is_assembly_file, load, load_toml, place_part
from .materials_map import MaterialMap, match_material, parse_material_map
from .model import Assembly, Component, PointMass
from .spec import MAX_ENTRIES, parse_mass, read_assembly_toml

__all__ = [
    "MAX_ENTRIES",
    "Assembly",
    "Component",
    "MaterialMap",
    "PointMass",
    "is_assembly_file",
    "load",
    "load_toml",
    "match_material",
    "parse_mass",
    "parse_material_map",
    "place_part",
    "read_assembly_toml",
]
