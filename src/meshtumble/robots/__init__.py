"""Robot descriptions in: a URDF's or an MJCF's links audited against their geometry, corrected,
exported, one of them tumbled.

:func:`load_robot` reads a description (:mod:`.urdf`, :mod:`.mjcf`), :func:`audit_description` measures every
link (:mod:`.audit`), :mod:`.report` prints the table and the JSON, :mod:`.export` writes the
corrected description.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

from ..errors import MeshtumbleError
from .model import Geometry, Inertial, Link, Robot
from .source import parse_package_paths, root_tag

__all__ = ["Geometry", "Inertial", "Link", "Robot", "is_description", "load_robot", "parse_package_paths"]

#: root element -> reader (a registry: a new format is one more entry)
FORMATS = {"robot": "urdf", "mujoco": "mjcf"}


def description_format(path: str | os.PathLike) -> str | None:
    """``"urdf"`` for a ``.urdf`` file (or an ``.xml`` whose root is ``<robot>``), ``"mjcf"`` for an
    ``.xml`` whose root is ``<mujoco>``; None for anything else (a part file)."""
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix not in (".urdf", ".xml") or not p.is_file():
        return None
    tag = root_tag(p)
    if suffix == ".urdf":
        return "urdf"
    return FORMATS.get(tag or "")


def is_description(path: str | os.PathLike) -> bool:
    """Whether ``path`` is a robot description (:func:`description_format`)."""
    return description_format(path) is not None


def load_robot(path: str | os.PathLike, packages: Mapping[str, Path] | None = None) -> Robot:
    """The :class:`Robot` of a URDF or MJCF file; ``packages`` resolve ``package://NAME/``."""
    p = Path(path)
    kind = description_format(p)
    if kind is None:
        raise MeshtumbleError(f"{p}: not a robot description (a .urdf, or an .xml whose root is <robot> or <mujoco>)")
    if kind == "urdf":
        from .urdf import read_urdf

        return read_urdf(p, packages or {})
    from .mjcf import read_mjcf

    return read_mjcf(p, packages or {})


def audit_description(
    path: str | os.PathLike,
    *,
    packages: Mapping[str, Path] | None = None,
    geometry: str | None = None,
    rule=None,
    mesh_options: dict | None = None,
    keep_triangles: bool = False,
):
    """Read a description and audit every link: ``(robot, rows, cache)``.

    Parameters
    ----------
    path : path
        A URDF or MJCF file.
    packages : mapping, optional
        ``{NAME: folder}`` for ``package://NAME/`` (``--package-path``; ``ROS_PACKAGE_PATH`` after it).
    geometry : {"visual", "collision"} or None
        Which geometry gives each link's inertial (None: URDF's visuals, every geom MuJoCo weighs in an MJCF).
    rule : MassRule, optional
        Where masses come from (default: each link's declared mass).
    mesh_options : dict, optional
        Passed to :func:`meshtumble.geometry.load_part` for every mesh (``weld_tol``, ``union``, ...).
    keep_triangles : bool
        Keep each mesh's triangles (to record a tumbling link).

    Returns
    -------
    (Robot, list of LinkAudit, MeshCache)
    """
    from .audit import MassRule, audit_robot
    from .measure import MeshCache

    robot = load_robot(path, packages)
    cache = MeshCache(options=dict(mesh_options or {}), keep_triangles=keep_triangles)
    rows = audit_robot(robot, geometry, rule or MassRule(), cache)
    return robot, rows, cache
