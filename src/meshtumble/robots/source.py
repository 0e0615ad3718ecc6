"""Reading a description's XML safely, its numbers, and where its mesh files are.

The XML parser resolves no entity, loads no DTD and reaches no network (a description is data
from elsewhere: no billion laughs, no external entity). ``package://NAME/path`` is resolved from
``--package-path NAME=DIR`` first, then from ``ROS_PACKAGE_PATH`` (a folder named NAME in, or
at, one of its entries); ``file://`` and plain paths are taken relative to the description.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from ..errors import MeshtumbleError

#: largest description file read (bytes): far above any real URDF or MJCF (a few MB at most)
MAX_DESCRIPTION_BYTES = 64 * 1024 * 1024


def parse_xml(path: Path):
    """The lxml tree of ``path``, or a one-line refusal naming it."""
    from lxml import etree

    try:
        size = os.stat(path).st_size
    except OSError as exc:
        raise MeshtumbleError(f"{path}: cannot read ({exc.strerror})") from None
    if size > MAX_DESCRIPTION_BYTES:
        raise MeshtumbleError(f"{path}: {size} bytes, more than a robot description of {MAX_DESCRIPTION_BYTES}")
    parser = etree.XMLParser(
        resolve_entities=False, no_network=True, load_dtd=False, dtd_validation=False, huge_tree=False
    )
    try:
        return etree.parse(str(path), parser)
    except (etree.XMLSyntaxError, OSError) as exc:
        raise MeshtumbleError(f"{path}: not well-formed XML ({str(exc).splitlines()[0]})") from None


def root_tag(path: Path) -> str | None:
    """The root element's tag of an XML file (``robot``, ``mujoco``), None if it is not XML."""
    from lxml import etree

    try:
        for _, element in etree.iterparse(str(path), events=("start",), resolve_entities=False, no_network=True):
            return str(element.tag)
    except (etree.XMLSyntaxError, OSError, ValueError):
        return None
    return None


def floats(text: str | None, count: int | None, where: str, default=None) -> np.ndarray:
    """The numbers of an attribute (space-separated), ``count`` of them (any if None).

    Raises
    ------
    MeshtumbleError
        ``<where>: expected N numbers, got '<text>'`` (NaN and infinity are read: the caller
        judges them).
    """
    if text is None:
        if default is None:
            raise MeshtumbleError(f"{where}: missing")
        return np.asarray(default, dtype=float)
    try:
        values = np.array([float(v) for v in text.split()], dtype=float)
    except ValueError:
        raise MeshtumbleError(f"{where}: expected numbers, got {text[:60]!r}") from None
    if count is not None and len(values) != count:
        raise MeshtumbleError(f"{where}: expected {count} numbers, got {text[:60]!r}")
    return values


def finite(values: np.ndarray, where: str) -> np.ndarray:
    """``values`` if all finite, else a one-line refusal naming ``where``."""
    if not np.all(np.isfinite(values)):
        raise MeshtumbleError(f"{where}: NaN or infinity in {' '.join(repr(float(v)) for v in values)}")
    return values


def parse_package_paths(entries: list[str] | tuple[str, ...] | None) -> dict[str, Path]:
    """``--package-path NAME=DIR`` (repeatable) as {NAME: DIR}; a one-line refusal for a bad entry."""
    found: dict[str, Path] = {}
    for entry in entries or ():
        name, equals, folder = entry.partition("=")
        if not equals or not name.strip() or not folder.strip():
            raise MeshtumbleError(f"--package-path {entry!r}: expected NAME=DIR, e.g. ur_description=./ur_description")
        if not os.path.isdir(folder):
            raise MeshtumbleError(f"--package-path {entry!r}: {folder} is not a folder")
        found[name.strip()] = Path(folder)
    return found


def package_folder(name: str, packages: Mapping[str, Path]) -> Path | None:
    """The folder of ROS package ``name``: ``packages`` first, then each ``ROS_PACKAGE_PATH``
    entry that is named ``name`` or holds a folder of that name."""
    if name in packages:
        return Path(packages[name])
    for entry in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep):
        if not entry:
            continue
        root = Path(entry)
        if root.name == name and root.is_dir():
            return root
        if (root / name).is_dir():
            return root / name
    return None


def resolve_mesh(written: str, base: Path, packages: Mapping[str, Path]) -> tuple[Path | None, str | None]:
    """(the mesh file, None) or (None, why not) for a mesh file name as a description writes it.

    ``base`` is the folder relative paths start from (the description's, or MJCF's meshdir).
    """
    text = written.strip()
    if not text:
        return None, "empty mesh file name"
    if text.startswith("package://"):
        name, _, rest = text[len("package://") :].partition("/")
        folder = package_folder(name, packages)
        if folder is None:
            return None, (
                f"{text}: package {name!r} not found (give --package-path {name}=DIR or set ROS_PACKAGE_PATH)"
            )
        path = folder / rest
    elif text.startswith("file://"):
        path = Path(text[len("file://") :])
    elif "://" in text:
        return None, f"{text}: only package:// and file:// addresses are read"
    else:
        path = Path(text) if os.path.isabs(text) else base / text
    if path.is_dir():
        return None, f"{text}: a folder, not a mesh file"
    if not path.is_file():
        return None, f"{text}: no such mesh file ({path})"
    return path, None


def nan_free(mass: float, com: np.ndarray, inertia: np.ndarray) -> str | None:
    """Why a declared inertial's numbers cannot be one (NaN, infinity, mass not positive), or None."""
    if not all(math.isfinite(v) for v in (mass, *com, *inertia.ravel())):
        return "NaN or infinity in the declared inertial"
    if not mass > 0:
        return f"declared mass {mass!r} kg is not positive"
    return None
