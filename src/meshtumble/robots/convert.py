"""A description written in the other format: a URDF as an MJCF, an MJCF as a URDF
(:mod:`.to_mjcf`, :mod:`.to_urdf`), from what was read (:class:`~meshtumble.robots.model.Robot`):
links and their frames, joints (kind, axis, limits, dynamics), geometry (primitives and meshes),
and each link's computed inertial in place of the declared one (the declared one where none was
computed). What the other format cannot hold is named in one note, never dropped unsaid.

Mesh files are referenced by their absolute paths, or copied into ``meshes/`` with
``--copy-meshes``; the new folder is published whole or not at all, never over an old one.
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path

from ..exports.model import safe_name, unique_names
from .audit import LinkAudit
from .carry import MUJOCO_MESHES
from .model import Inertial, Robot


@dataclass(frozen=True)
class ExportedRobot:
    """What an export wrote: the folder, the model file, the copied meshes, the links whose
    inertial was replaced and those kept as declared (with why), and what the written format
    cannot hold (a conversion's notes)."""

    folder: Path
    model: Path
    meshes: tuple[Path, ...]
    replaced: tuple[str, ...]
    kept: tuple[tuple[str, str], ...]
    not_carried: tuple[str, ...] = ()


def written_inertials(rows: list[LinkAudit]) -> tuple[dict[str, Inertial | None], list[str], list[tuple[str, str]]]:
    """{link: the inertial to write} (computed, else the declared one when valid, else None), the
    links replaced and those kept (with why)."""
    chosen: dict[str, Inertial | None] = {}
    replaced, kept = [], []
    for row in rows:
        name, declared = row.link.name, row.link.inertial
        if row.computed is not None and row.built_from != "declared":
            chosen[name] = row.computed
            replaced.append(name)
            continue
        chosen[name] = declared if declared is not None and declared.problem is None else None
        kept.append((name, row.reason or "no geometry"))
    return chosen, replaced, kept


def mesh_file_names(paths: list[Path]) -> dict[Path, str]:
    """{mesh file: the name its copy takes in ``meshes/``} (stems made safe and told apart)."""
    distinct = list(dict.fromkeys(paths))
    return {p: stem + p.suffix.lower() for p, stem in zip(distinct, unique_names([p.stem for p in distinct]))}


def copy_meshes_into(folder: Path, names: dict[Path, str]) -> list[Path]:
    """Copy each mesh file into ``folder/meshes`` under its name; the copies relative to ``folder``."""
    copied = []
    if names:
        (folder / "meshes").mkdir(exist_ok=True)
    for path, name in names.items():
        shutil.copyfile(path, folder / "meshes" / name)
        copied.append(Path("meshes") / name)
    return copied


def convert_description(robot: Robot, rows: list[LinkAudit], fmt: str, out, copy_meshes: bool) -> ExportedRobot:
    """Write ``robot`` as ``fmt`` (the other format) into a new folder ``out/<name>_<fmt>``."""
    from ..exports.xmltext import xml_text
    from ..outputs import RunFolder
    from .to_mjcf import mjcf_document
    from .to_urdf import urdf_document

    inertials, replaced, kept = written_inertials(rows)
    files = [g.mesh for link in robot.links for g in link.geometries if g.kind == "mesh" and g.mesh is not None]
    if fmt == "mjcf":
        files = [p for p in files if p.suffix.lower() in MUJOCO_MESHES]
    names = mesh_file_names([p.resolve() for p in files])
    written = {p: (names[p] if fmt == "mjcf" else f"meshes/{names[p]}") for p in names} if copy_meshes else None
    notes: list[str] = []
    writer = mjcf_document if fmt == "mjcf" else urdf_document
    root = writer(robot, inertials, written or {p: str(p) for p in names}, notes, copy_meshes)
    folder_name = safe_name(f"{robot.name}_{fmt}", "robot")
    model_name = f"{safe_name(robot.name, 'robot')}.{'xml' if fmt == 'mjcf' else 'urdf'}"
    with RunFolder(out, folder_name) as run:
        copies = copy_meshes_into(run.tmp, names) if copy_meshes else []
        (run.tmp / model_name).write_text(xml_text(root), encoding="utf-8")
    folder = run.path
    meshes = tuple(folder / p for p in copies)
    return ExportedRobot(folder, folder / model_name, meshes, tuple(replaced), tuple(kept), tuple(notes))
