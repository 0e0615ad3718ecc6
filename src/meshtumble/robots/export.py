"""The corrected description: every computed inertial written in place of the declared one,
everything else kept as written (MJCF's ``<include>`` files inlined), in a new folder.

Mesh files are referenced by their absolute paths (a ``package://`` resolved), or copied beside
the model with ``--copy-meshes`` (``meshes/``, the model naming them relatively), so that the
new folder is read the same from anywhere. URDF's inertial is written at the centre of mass in
the link's axes (``rpy="0 0 0"``); MJCF's as ``pos``, ``mass`` and ``fullinertia`` (M11 M22 M33
M12 M13 M23, the tensor's entries). A link whose inertial was not computed keeps its own.
"""

from __future__ import annotations

import copy
import os
import shutil
from pathlib import Path

from ..errors import MeshtumbleError
from ..exports.model import safe_name
from ..exports.xmltext import number, numbers
from .audit import LinkAudit
from .convert import ExportedRobot, convert_description, mesh_file_names
from .model import Robot

#: the formats a description is exported to: its own (everything kept as written) or the other (converted)
FORMATS = ("urdf", "mjcf")


def export_description(robot: Robot, rows: list[LinkAudit], fmt: str, out, copy_meshes: bool = False) -> ExportedRobot:
    """Write the corrected description of ``robot`` into a new folder ``out/<name>_<fmt>``.

    The description's own format keeps everything as written; the other one is a conversion
    (:func:`meshtumble.robots.convert.convert_description`), what it cannot hold named in
    ``not_carried``.

    Raises
    ------
    MeshtumbleError
        For a format that is neither URDF nor MJCF.
    """
    from ..outputs import RunFolder

    if fmt not in FORMATS:
        raise MeshtumbleError(f"--format {fmt!r}: a robot description is exported as {' or '.join(FORMATS)}")
    if fmt != robot.format:
        return convert_description(robot, rows, fmt, out, copy_meshes)
    document = copy.deepcopy(robot.document)
    elements = _elements_by_path(robot, document)
    replaced, kept = [], []
    for row in rows:
        element = elements[row.link.name]
        if row.computed is None or row.built_from == "declared":
            kept.append((row.link.name, row.reason or "no geometry"))
            continue
        (_urdf_inertial if fmt == "urdf" else _mjcf_inertial)(element, row.computed)
        replaced.append(row.link.name)
    if fmt == "mjcf":
        _mjcf_compiler(document, robot.source.parent, copy_meshes)
    name = safe_name(f"{robot.name}_{fmt}", "robot")
    model_name = f"{safe_name(robot.name, 'robot')}.{'urdf' if fmt == 'urdf' else 'xml'}"
    with RunFolder(out, name) as run:
        copies = _mesh_paths(robot, document, run.tmp, copy_meshes, fmt)
        document.write(str(run.tmp / model_name), xml_declaration=True, encoding="utf-8", pretty_print=True)
    folder = run.path
    return ExportedRobot(folder, folder / model_name, tuple(folder / p for p in copies), tuple(replaced), tuple(kept))


def _elements_by_path(robot: Robot, document) -> dict[str, object]:
    """{link name: its element in the copied ``document``} (found by the original's tree path)."""
    original = robot.document
    return {link.name: document.xpath(original.getpath(link.element))[0] for link in robot.links}


def _urdf_inertial(element, computed) -> None:
    from lxml import etree

    for old in element.findall("inertial"):
        element.remove(old)
    inertial = etree.Element("inertial")
    etree.SubElement(inertial, "origin", xyz=numbers(computed.com), rpy="0 0 0")
    etree.SubElement(inertial, "mass", value=number(computed.mass))
    t = computed.inertia
    entries = {"ixx": t[0, 0], "ixy": t[0, 1], "ixz": t[0, 2], "iyy": t[1, 1], "iyz": t[1, 2], "izz": t[2, 2]}
    etree.SubElement(inertial, "inertia", {k: number(v) for k, v in entries.items()})
    _insert(element, 0, inertial)


def _mjcf_inertial(element, computed) -> None:
    from lxml import etree

    for old in element.findall("inertial"):
        element.remove(old)
    t = computed.inertia
    full = (t[0, 0], t[1, 1], t[2, 2], t[0, 1], t[0, 2], t[1, 2])
    inertial = etree.Element(
        "inertial", pos=numbers(computed.com), mass=number(computed.mass), fullinertia=numbers(full)
    )
    at = next((i for i, child in enumerate(element) if child.tag in ("body", "geom", "frame")), len(element))
    _insert(element, at, inertial)


def _insert(element, at: int, child) -> None:
    """``child`` inserted at ``at``, indented as the element's children are."""
    space = element.text if at == 0 else element[at - 1].tail
    child.tail = space if space is not None and not space.strip() else None
    element.insert(at, child)


def _mjcf_compiler(document, base: Path, copy_meshes: bool) -> None:
    """The compiler takes the written inertials (``inertiafromgeom="true"`` would discard them);
    its folders made absolute (the model moves); ``meshdir`` the copies' folder with ``--copy-meshes``."""
    root = document.getroot()
    for compiler in root.iter("compiler"):
        if compiler.get("inertiafromgeom") == "true":
            compiler.set("inertiafromgeom", "auto")
        for key in ("meshdir", "texturedir", "assetdir"):
            if key in compiler.attrib and not os.path.isabs(compiler.get(key)):
                compiler.set(key, str((base / compiler.get(key)).resolve()))
        if "assetdir" in compiler.attrib and "texturedir" not in compiler.attrib:
            compiler.set("texturedir", compiler.get("assetdir"))
    if copy_meshes:
        from lxml import etree

        compiler = root.find("compiler")
        if compiler is None:
            compiler = etree.Element("compiler")
            root.insert(0, compiler)
        compiler.set("meshdir", "meshes")


def _mesh_paths(robot: Robot, document, folder: Path, copy_meshes: bool, fmt: str) -> list[Path]:
    """Point every mesh reference of ``document`` at its file (absolute) or at a copy in
    ``folder/meshes`` (returned, relative to ``folder``)."""
    original = robot.document
    names = mesh_file_names([path for _, _, path in robot.mesh_references if path is not None])
    copied: list[Path] = []
    for element, attribute, path in robot.mesh_references:
        if path is None:
            continue  # unresolved: kept as written (its link kept its declared inertial)
        target = document.xpath(original.getpath(element))[0]
        if not copy_meshes:
            target.set(attribute, str(path.resolve()))
            continue
        relative = Path("meshes") / names[path]
        if relative not in copied:
            (folder / "meshes").mkdir(exist_ok=True)
            shutil.copyfile(path, folder / relative)
            copied.append(relative)
        target.set(attribute, names[path] if fmt == "mjcf" else str(relative))
    return copied
