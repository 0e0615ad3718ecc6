"""Exports: a part's rigid body in the formats other programs open, checked by those programs.

- :mod:`~meshtumble.exports.model`: :class:`RigidBody` (body frame = the part's own frame, the
  inertial block at the centre of mass, each part's mesh) from an analysis;
- :mod:`~meshtumble.exports.mjcf`, :mod:`~meshtumble.exports.urdf`, :mod:`~meshtumble.exports.sdf`:
  the model files (MuJoCo's MJCF, URDF, SDFormat 1.9), each in its own products-of-inertia
  convention, which for all three is the tensor convention (``ixy = −∫ x y dm``);
- :mod:`~meshtumble.exports.xmltext`: exact numbers and comments the XML formats share;
- :mod:`~meshtumble.exports.gltf`: the animated glTF ``tumble.glb`` of a run.

:data:`FORMATS` is the registry of model formats (name → :class:`ExportFormat`);
``FORMATS.register(name, ExportFormat(...))`` adds one (a :class:`meshtumble.registry.Registry`).
The built-in entries: ``mjcf`` (MuJoCo), ``urdf`` and ``sdf`` (SDFormat 1.9, a Gazebo model
folder). :func:`export` writes a folder ``<out>/<name>_<format>/`` with
the model file and its meshes (binary STL, metres) beside it, built under a temporary name and
published whole (never over an existing folder: ``_2``, ``_3``... are added).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import __version__
from ..errors import MeshtumbleError
from ..registry import Registry, named
from .mjcf import mjcf_text, mujoco_problems
from .model import BodyMesh, RigidBody, rigid_body, safe_name, unique_names
from .sdf import CONFIG_FILE, SDF_FILE, model_config_text, sdf_text
from .urdf import urdf_text


@dataclass(frozen=True)
class ExportFormat:
    """One entry of :data:`FORMATS`.

    Attributes
    ----------
    name : str
        ``--format`` value.
    model_file : callable
        ``model_file(body) -> str``: the model file's name in the folder.
    text : callable
        ``text(body, mesh_files, header) -> str``: the model file's content.
    extra : callable or None
        ``extra(body, header) -> dict[str, str]``: further files (name → text) beside it.
    description : str
        One line for listings.
    check : callable or None
        ``check(body) -> (refusals, warnings)``: lists of sentences; a refusal stops the export
        before anything is written (the format's reader could not load it), a warning is reported.
    """

    name: str
    model_file: Callable[[RigidBody], str]
    text: Callable[[RigidBody, list[str], str], str]
    extra: Callable[[RigidBody, str], dict[str, str]] | None = None
    description: str = ""
    check: Callable[[RigidBody], tuple[list[str], list[str]]] | None = None


#: format name -> :class:`ExportFormat`
FORMATS: Registry[ExportFormat] = Registry("export format", ExportFormat, check=named)


def find_format(name: str) -> ExportFormat:
    """The entry of ``name``; a one-line :class:`MeshtumbleError` listing the formats otherwise."""
    try:
        return FORMATS[name]
    except KeyError:
        raise MeshtumbleError(f"--format {name!r}: not an export format (one of {', '.join(FORMATS)})") from None


@dataclass(frozen=True)
class Exported:
    """What :func:`export` wrote.

    Attributes
    ----------
    folder : pathlib.Path
        The published folder.
    model : pathlib.Path
        The model file in it.
    meshes : tuple of pathlib.Path
        The mesh files beside it, one per part.
    body : RigidBody
        What was written.
    warnings : tuple of str
        Sentences for the user (the format's check, the float32 precision of the mesh files).
    """

    folder: Path
    model: Path
    meshes: tuple[Path, ...]
    body: RigidBody = field(repr=False)
    warnings: tuple[str, ...] = ()


def mesh_file(mesh: BodyMesh) -> str:
    """The mesh's file name in the export folder."""
    return f"{mesh.name}.stl"


def header_line(body: RigidBody, fmt: str) -> str:
    """The comment at the top of each model file: who wrote it and what it is."""
    made_of = f" ({body.material})" if body.material else ""
    run = ""
    if body.omega0 is not None:
        omega = ", ".join(repr(float(w)) for w in body.omega0)
        step = f"timestep {body.timestep!r} s, " if body.timestep is not None else ""
        run = f"; a run's start: {step}initial angular velocity ({omega}) rad/s in body axes, centre of mass at rest"
    return f"meshtumble {__version__} export, format {fmt}: {body.label}{made_of}, mass {body.mass!r} kg{run}"


def write_mesh(path: Path, mesh: BodyMesh, header: str) -> None:
    """``mesh`` as a binary STL in metres (float32 corners, unit facet normals)."""
    from ..core.mesh import unit_face_normals
    from ..readers import write_binary_stl

    with open(path, "wb") as stream:
        normals = unit_face_normals(mesh.vertices, mesh.faces)
        write_binary_stl(stream, mesh.triangles, normals, header.encode("ascii", "replace"))


def export_body(body: RigidBody, fmt: str, out: str | Path) -> Exported:
    """Write ``body`` in format ``fmt`` (a key of :data:`FORMATS`) into a new folder under ``out``.

    The folder ``<out>/<body.name>_<fmt>`` (``_2``... if taken) holds the model file and one binary
    STL per mesh (metres, body frame), and is published whole or not at all
    (:class:`meshtumble.outputs.RunFolder`).
    """
    from ..outputs import RunFolder, write_text, writing

    entry = find_format(fmt)
    refusals, warnings = entry.check(body) if entry.check else ([], [])
    if refusals:
        raise MeshtumbleError(f"{body.label}: cannot export as {entry.name}: {'; '.join(refusals)}")
    warnings = [*warnings, *precision_warnings(body)]
    header = header_line(body, entry.name)
    files = [mesh_file(mesh) for mesh in body.meshes]
    model_name = entry.model_file(body)
    with RunFolder(out, f"{body.name}_{entry.name}") as run:
        for mesh, name in zip(body.meshes, files):
            with writing(run.tmp / name):
                write_mesh(run.tmp / name, mesh, f"meshtumble {body.label}: {mesh.label}, units=m")
        write_text(run.tmp / model_name, entry.text(body, files, header))
        for name, text in (entry.extra(body, header) if entry.extra else {}).items():
            write_text(run.tmp / name, text)
    meshes = tuple(run.path / name for name in files)
    return Exported(run.path, run.path / model_name, meshes, body, tuple(warnings))


#: relative precision of the STL's float32 corners (of the part's size) below which it is warned
FLOAT32_PRECISION = 1e-5


def precision_warnings(body: RigidBody) -> list[str]:
    """A warning for each mesh so far from the part's origin, for its size, that its float32 STL
    corners keep less than :data:`FLOAT32_PRECISION` of its size (the body frame is the part's
    own, so the corners are written where they are)."""
    out = []
    for mesh in body.meshes:
        size = float(np.ptp(mesh.vertices, axis=0).max()) if len(mesh.vertices) else 0.0
        distance = float(np.abs(mesh.vertices).max()) if len(mesh.vertices) else 0.0
        lost = float(np.finfo(np.float32).eps) * distance / size if size > 0 else 0.0
        if lost > FLOAT32_PRECISION:
            out.append(
                f"{mesh.name}.stl: the mesh lies {distance:.3g} m from the part's origin, {distance / size:.3g} times "
                f"its size: its float32 corners keep only about {lost:.0e} of its size (the inertia is exact)"
            )
    return out


def mujoco_check(body: RigidBody) -> tuple[list[str], list[str]]:
    """MJCF: what MuJoCo's compiler would refuse is refused."""
    return mujoco_problems(body), []


def urdf_check(body: RigidBody) -> tuple[list[str], list[str]]:
    """URDF: written for any URDF reader; what MuJoCo would refuse is warned."""
    return [], [f"MuJoCo will not load it: {problem}" for problem in mujoco_problems(body)]


def export(analysis, fmt: str, out: str | Path, *, timestep: float | None = None, omega0=None) -> Exported:
    """:func:`export_body` of the :func:`rigid_body` of ``analysis`` (a part or an assembly);
    with a run's ``timestep`` (s) and initial ``omega0`` (rad/s, part axes) the model starts as
    the run did (:attr:`RigidBody.timestep`, :attr:`RigidBody.omega0`)."""
    import dataclasses

    find_format(fmt)  # before any work
    body = rigid_body(analysis)
    if timestep is not None or omega0 is not None:
        omega = None if omega0 is None else np.asarray(omega0, dtype=float)
        body = dataclasses.replace(body, timestep=timestep, omega0=omega)
    return export_body(body, fmt, out)


for _format in (
    ExportFormat("mjcf", lambda body: f"{body.name}.xml", mjcf_text, description="MuJoCo MJCF", check=mujoco_check),
    ExportFormat("urdf", lambda body: f"{body.name}.urdf", urdf_text, description="URDF", check=urdf_check),
    ExportFormat(
        "sdf",
        lambda body: SDF_FILE,
        sdf_text,
        lambda body, header: {CONFIG_FILE: model_config_text(body, header)},
        description="SDFormat 1.9 (Gazebo model folder)",
    ),
):
    FORMATS.register(_format.name, _format)

__all__ = [
    "FORMATS",
    "BodyMesh",
    "ExportFormat",
    "Exported",
    "RigidBody",
    "export",
    "export_body",
    "find_format",
    "rigid_body",
    "safe_name",
    "unique_names",
]
