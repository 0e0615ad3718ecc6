"""What ``config.toml`` holds, built from a run: :func:`run_config` (everything needed to re-run)
and the records it is made of, of a part (:func:`part_record`), its tessellation
(:func:`deflection_record`) and an assembly (:func:`assembly_record`), files named by their
content hash (:func:`file_sha256`). The ``config`` run writer (:mod:`meshtumble.writers`) writes it;
:mod:`meshtumble.config` reads it back.
"""

from __future__ import annotations

import functools
import hashlib
import os
from dataclasses import asdict
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from . import __version__
from .config import TORQUE_FIELDS, torque_table
from .massprops import Analysis
from .requests import is_assembly_file

if TYPE_CHECKING:  # the request's type, named in annotations only: stages do not import options
    from .options import RunOptions


def file_sha256(path: str | os.PathLike) -> str:
    """The sha256 hex digest of a file's content (read in 1 MiB pieces)."""
    path = os.path.abspath(path)
    info = os.stat(path)
    return _sha256(path, info.st_size, info.st_mtime_ns)


@functools.lru_cache(maxsize=8)
def _sha256(path: str, size: int, mtime_ns: int) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for piece in iter(lambda: f.read(1 << 20), b""):
            digest.update(piece)
    return digest.hexdigest()


def part_record(part) -> dict:
    """The ``[part]`` table of a config: a file as its resolved absolute path and content hash
    (so that a re-run from any folder reads the same file, and knows if it changed)."""
    record = {"name": part.name, "units": part.units, "segments": part.segments, **deflection_record(part)}
    if part.source == "built-in":
        return {"source": part.name, **record}
    return {"source": str(Path(part.source).resolve()), "sha256": file_sha256(part.source), **record}


def reading_record(spec) -> dict:
    """The ``[part]`` keys of how the part was read that changed its numbers: ``weld_tol`` (the
    fraction used, the default included) and ``union`` (when asked for); nothing without a spec."""
    if spec is None:
        return {}
    from .core.tolerances import WELD_TOLERANCE

    record: dict = {"weld_tol": WELD_TOLERANCE if spec.weld_tol is None else float(spec.weld_tol)}
    if spec.union:
        record["union"] = True
    if getattr(spec, "surface", None) is not None:
        from .surfacekeys import surface_record

        record.update(surface_record(spec.surface))
    return record


def deflection_record(part) -> dict:
    """The tessellation of a part read from a B-rep (``linear_deflection_m``,
    ``angular_deflection_rad``: what ``--deflection`` gave, or the defaults), so that a re-run
    meshes it alike; empty for a mesh."""
    brep = getattr(part, "brep", None)
    if brep is None:
        return {}
    return {"linear_deflection_m": brep.linear_deflection, "angular_deflection_rad": brep.angular_deflection}


def assembly_record(assembly) -> tuple[dict, dict]:
    """The ``[part]`` and ``[assembly]`` tables of an assembly's config.

    ``[part]`` names the assembly file by resolved path and sha256, like a part file; ``[assembly]``
    records what it held when run: each component's name, material, density (kg/m³), file (resolved;
    else its source as named, e.g. "built-in") and that file's sha256 (empty when it is not a file
    of its own), and the point masses' names
    and masses (kg), so that a re-run can tell whether it still is the same assembly.
    """
    part = {
        "source": str(Path(assembly.source).resolve()),
        "sha256": file_sha256(assembly.source),
        "name": assembly.name,
    }
    if not is_assembly_file(assembly.source):  # a scene file's unit; an assembly TOML states its own
        part["units"] = assembly.units
    components = assembly.components
    # a component's source: its file, "built-in" for a shape, or "<scene file> (object 'name')"
    # for an object of a scene file (whose own hash is the [part] table's)
    files = [str(Path(c.part.source).resolve()) if os.path.isfile(c.part.source) else c.part.source for c in components]
    table = {
        "parts": [c.name for c in components],
        "materials": [c.material.name for c in components],
        "densities_kg_m3": [float(c.material.density) for c in components],
        "files": files,
        "files_sha256": [file_sha256(f) if os.path.isfile(f) else "" for f in files],
        "point_masses": [m.name for m in assembly.point_masses],
        "point_masses_kg": [float(m.mass) for m in assembly.point_masses],
    }
    return part, table


def run_config(
    analysis: Analysis, options: RunOptions, omega0: np.ndarray, default_material=None, material_map=None
) -> dict:
    """Everything needed to re-run (``meshtumble simulate --config config.toml``).

    For an assembly, ``[material]`` is ``default_material`` (the material of its parts that name
    none; omitted when None), never the mix: each part's own material comes from the assembly
    file again, and ``[assembly]`` (:func:`assembly_record`) records what they were. A scene
    file's ``material_map`` (the ``--material-map`` text) is recorded in ``[part]``.
    """
    part, p = analysis.part, analysis.properties
    if analysis.assembly is None:
        tables = {"part": part_record(part), "material": _material_table(analysis.material)}
    else:
        part_table, assembly_table = assembly_record(analysis.assembly)
        part_table["material_map"] = material_map
        part_table.update(deflection_record(part))
        tables = {"part": part_table, "material": _material_table(default_material), "assembly": assembly_table}
    tables["part"] = {**(tables["part"] or {}), **reading_record(analysis.spec)}
    if analysis.robot is not None:  # a link of a robot description: how to read it again
        tables["robot"] = dict(analysis.robot)
    return {
        "meshtumble_version": __version__,
        **tables,
        "mass_properties": {
            "mass_kg": p.mass,
            "centroid_m": p.centroid,
            "principal_moments_kg_m2": p.principal_moments,
            "principal_axes": p.principal_axes,
            "symmetry": analysis.symmetry,
            "symmetry_tolerance": analysis.symmetry_tolerance,
        },
        "simulation": {
            **{k: v for k, v in asdict(options).items() if v is not None and k not in TORQUE_FIELDS},
            **torque_table(options),
            "omega0_part_rad_s": omega0,
            "samples": options.samples,
        },
    }


def _material_table(material) -> dict | None:
    return None if material is None else {"name": material.name, "density_kg_m3": material.density}
