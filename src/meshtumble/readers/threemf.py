"""3MF: the core specification's model parts, build items and components (with the production
extension's ``p:path``), read natively with lxml; zip bombs refused before anything inflates."""

from __future__ import annotations

import os
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import MeshtumbleError
from ._common import MeshData, check_indices, finish_pieces, first_line, fromstring, place, plural

#: 3MF ``<model unit>`` -> a key of :data:`meshtumble.units.LENGTH_M`
THREEMF_UNITS = {"micron": "um", "millimeter": "mm", "centimeter": "cm", "inch": "in", "foot": "ft", "meter": "m"}
#: refused before anything is decompressed: more than this in all (declared sizes) ...
ZIP_MAX_BYTES = 2 << 30
#: ... or a member that expands more than this many times
ZIP_MAX_RATIO = 1000
#: bytes of memory reading a 3MF takes per byte its members expand to (the XML text, its parse)
ZIP_MEMORY_FACTOR = 3
#: the object types of the 3MF core specification (case-sensitive, as its schema)
OBJECT_TYPES = ("model", "solidsupport", "support", "surface", "other")
_MAX_DEPTH = 32
#: how lxml parses a package's XML: no entity expansion (billion laughs), no network, no size limit
_XML_SAFETY = {"resolve_entities": False, "no_network": True, "huge_tree": True}
_MODEL_RELATIONSHIP = "http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"
_PRODUCTION_PATH = "{http://schemas.microsoft.com/3dmanufacturing/production/2015/06}path"


def read_3mf(path: str | os.PathLike) -> MeshData:
    """Read a 3MF package (core specification; production-extension ``p:path`` components).

    * ``unit`` of ``<model>`` (micron, millimeter, centimeter, inch, foot, meter; millimeter
      when absent, by the specification) is :attr:`MeshData.unit`;
    * each ``<build><item>`` places its object with the item's ``transform``; components are
      placed by theirs, composed (3MF's row-vector 3×4 matrices); a transform that mirrors
      (negative determinant) has its triangles' winding reversed, so they still face out;
    * one body per build item, named by the item's ``partnumber``, else its object's ``name``,
      else the name of the one object it is made of (a wrapper with a single component), else
      ``"object <id>"``; its transform is :attr:`MeshData.body_transforms`' entry; items
      whose object is a support or a surface are left out, with a warning; one whose object
      is of type ``other``, and an object of a type the specification does not know, are
      refused (the conformance suite's MUSTFAIL cases);
    * a zip bomb is refused before anything is decompressed: members whose declared
      uncompressed sizes add up to more than :data:`ZIP_MAX_BYTES`, or one that expands more
      than :data:`ZIP_MAX_RATIO` times (and reading never goes past a declared size).

    Parameters
    ----------
    path : str or path-like
        A ``.3mf`` package (a zip archive).

    Returns
    -------
    MeshData
        ``triangles`` (n, 3, 3) float64 in the model's unit; ``unit`` from ``<model unit>``.
    """
    path = Path(path)
    try:
        archive = zipfile.ZipFile(path)
    except (zipfile.BadZipFile, OSError, EOFError, ValueError, NotImplementedError) as exc:  # (a zip version)
        raise MeshtumbleError(f"{path}: not a 3MF (zip) package: {first_line(exc)}") from None
    with archive:
        _refuse_zip_bomb(path, archive)
        try:
            return _read_3mf_package(path, archive)
        except MeshtumbleError:
            raise
        except Exception as exc:  # zlib, XML and zip errors of a damaged package
            raise MeshtumbleError(f"{path}: cannot read as 3MF: {first_line(exc)}") from None


def _refuse_zip_bomb(path: Path, archive: zipfile.ZipFile) -> None:
    """Refuse, from the central directory alone, a package that would expand too far."""
    total = 0
    for info in archive.infolist():
        total += info.file_size
        if info.file_size > ZIP_MAX_RATIO * max(info.compress_size, 1):
            raise MeshtumbleError(
                f"{path}: refused: zip member {info.filename!r} would expand "
                f"{info.file_size / max(info.compress_size, 1):.0f} times ({info.compress_size} to "
                f"{info.file_size} bytes; a zip bomb?)"
            )
    if total > ZIP_MAX_BYTES:
        raise MeshtumbleError(
            f"{path}: refused: the zip members would expand to {total / 2**30:.1f} GiB "
            f"(more than {ZIP_MAX_BYTES / 2**30:.0f} GiB; a zip bomb?)"
        )
    from ..limits import check_memory  # and within the memory there is (before inflating)

    check_memory(f"{path}: zip members expanding to {total / 1e9:.4g} GB", total * ZIP_MEMORY_FACTOR)


@dataclass
class _Object3MF:
    name: str | None
    kind: str = "model"
    vertices: np.ndarray | None = None  # (V, 3) float64
    faces: np.ndarray | None = None  # (F, 3) int64
    components: list | None = None  # [(part, object id, (4, 4) transform)]


def _read_3mf_package(path: Path, archive: zipfile.ZipFile) -> MeshData:
    from lxml import etree

    members = {info.filename.lower().lstrip("/"): info.filename for info in archive.infolist()}
    root = "3d/3dmodel.model"
    if "_rels/.rels" in members:
        rels = etree.fromstring(archive.read(members["_rels/.rels"]), _xml_parser())
        for rel in rels.iter("{*}Relationship"):
            if rel.get("Type") == _MODEL_RELATIONSHIP and rel.get("Target"):
                root = rel.get("Target").strip("/").lower()
                break
    if root not in members:
        raise MeshtumbleError(f"{path}: not a 3MF package: no model part {root!r}")
    parts: dict[str, dict[str, _Object3MF]] = {}
    unit_attribute, items = _parse_model_part(path, archive, members, root, parts, build=True)
    unit = THREEMF_UNITS.get((unit_attribute or "millimeter").strip().lower())
    if unit is None:
        raise MeshtumbleError(
            f"{path}: unknown 3MF unit {unit_attribute!r} (the specification allows {', '.join(THREEMF_UNITS)})"
        )
    pieces: list[np.ndarray] = []
    names: list[str] = []
    bodies: list[int] = []
    transforms: list[np.ndarray] = []
    ignored: dict[str, int] = {}
    for part, object_id, transform, partnumber in items:
        body = len(names)
        found = _object(path, archive, members, parts, part, object_id)
        if found.kind == "other":
            raise MeshtumbleError(
                f"{path}: malformed 3MF: build item refers to object {object_id!r} of type 'other' "
                f"(the specification forbids building it)"
            )
        if found.kind != "model":  # support, solidsupport, surface
            ignored[found.kind] = ignored.get(found.kind, 0) + 1
            continue
        names.append(partnumber or _object_name(path, archive, members, parts, found) or f"object {object_id}")
        transforms.append(transform.T)  # row-vector [x y z 1] @ M -> column vectors
        for corners in _place(path, archive, members, parts, part, object_id, transform, 0):
            pieces.append(corners)
            bodies.append(body)
    notes = [
        f"ignored {plural(count, 'build item')} of type {kind!r} (not part of the solid)"
        for kind, count in sorted(ignored.items())
    ]
    return finish_pieces(path, pieces, unit, names, notes, bodies, transforms)


def _object_name(path, archive, members, parts, found: _Object3MF) -> str | None:
    """An object's ``name``, else that of the one object it wraps (a single component, as slicers
    write a named mesh inside an unnamed build object), else None."""
    if found.name:
        return found.name
    if found.vertices is None and found.components and len(found.components) == 1:
        part, object_id, _ = found.components[0]
        return _object(path, archive, members, parts, part, object_id).name or None
    return None


def _xml_parser():
    from lxml import etree

    return etree.XMLParser(**_XML_SAFETY)


def _transform(path: Path, text: str | None) -> np.ndarray:
    """A 3MF transform attribute (12 numbers, row-vector convention) as a (4, 4) matrix acting on
    row vectors: ``[x y z 1] @ M``."""
    matrix = np.eye(4)
    if text is None:
        return matrix
    try:
        values = [float(v) for v in text.split()]
    except ValueError:
        values = []
    if len(values) != 12 or not np.isfinite(values).all():
        raise MeshtumbleError(f"{path}: malformed 3MF transform {text!r} (12 numbers expected)")
    matrix[:, :3] = np.array(values).reshape(4, 3)
    return matrix


def _parse_model_part(path, archive, members, part, parts, build=False):
    """Read the objects of model part ``part`` into ``parts[part]``; with ``build``, return the
    ``<model unit>`` and the build items ``[(part, object id, (4, 4) transform, partnumber)]``."""
    from lxml import etree

    objects: dict[str, _Object3MF] = {}
    parts[part] = objects
    unit = None
    items = []
    with archive.open(members[part]) as stream:
        # "end" events only: with "start" events too, lxml keeps proxies of the started elements
        # alive, which makes clearing an object slow (below)
        for _event, element in etree.iterparse(stream, events=("end",), **_XML_SAFETY):
            tag = element.tag.rsplit("}", 1)[-1]
            if tag == "model" and element.getparent() is None:  # the root, which ends last
                unit = element.get("unit")
            elif tag == "object":
                object_id = element.get("id")
                found = _Object3MF(element.get("name"), _object_type(path, element, object_id))
                mesh = element.find("{*}mesh")
                if mesh is not None:
                    found.vertices, found.faces = _read_3mf_mesh(path, mesh)
                components = element.find("{*}components")
                if components is not None:
                    found.components = [
                        (
                            (c.get(_PRODUCTION_PATH) or "").strip("/").lower() or part,
                            c.get("objectid"),
                            _transform(path, c.get("transform")),
                        )
                        for c in components.iter("{*}component")
                    ]
                objects[object_id] = found
                # no proxy of a child may outlive the clear: lxml would move its subtree to a
                # document of its own first (20 s for an object of 100k triangles instead of 0.2 s)
                del mesh, components
                element.clear()
            elif tag == "item" and build:
                item_part = (element.get(_PRODUCTION_PATH) or "").strip("/").lower() or part
                transform = _transform(path, element.get("transform"))
                items.append((item_part, element.get("objectid"), transform, element.get("partnumber")))
    return unit, items


def _object_type(path: Path, element, object_id: str | None) -> str:
    """An ``<object>``'s ``type`` (``model`` when absent); one outside :data:`OBJECT_TYPES` is refused."""
    kind = element.get("type")
    if kind is None:
        return "model"
    if kind not in OBJECT_TYPES:
        raise MeshtumbleError(
            f"{path}: malformed 3MF: object {object_id!r} has type {kind!r} (the specification allows "
            f"{', '.join(OBJECT_TYPES)})"
        )
    return kind


def _read_3mf_mesh(path: Path, mesh) -> tuple[np.ndarray, np.ndarray]:
    """(V, 3) float64 vertices and (F, 3) int64 faces of a ``<mesh>`` element."""
    vertices = mesh.find("{*}vertices")
    triangles = mesh.find("{*}triangles")
    try:
        coordinates = " ".join(
            f"{v.attrib['x']} {v.attrib['y']} {v.attrib['z']}"
            for v in (vertices.iter("{*}vertex") if vertices is not None else ())
        )
        corners = " ".join(
            f"{t.attrib['v1']} {t.attrib['v2']} {t.attrib['v3']}"
            for t in (triangles.iter("{*}triangle") if triangles is not None else ())
        )
    except KeyError as exc:
        raise MeshtumbleError(f"{path}: malformed 3MF mesh: a vertex or triangle without {exc.args[0]!r}") from None
    xyz = fromstring(coordinates, np.float64) if coordinates else np.empty(0)
    faces = fromstring(corners, np.int64) if corners else np.empty(0, np.int64)
    if xyz is None or faces is None:
        raise MeshtumbleError(f"{path}: malformed 3MF mesh: a coordinate or index is not a number")
    xyz, faces = xyz.reshape(-1, 3), faces.reshape(-1, 3)
    check_indices(path, faces, len(xyz))
    return xyz, faces


def _object(path, archive, members, parts, part, object_id) -> _Object3MF:
    if part not in parts:
        if part not in members:
            raise MeshtumbleError(f"{path}: 3MF component refers to a missing part {part!r}")
        _parse_model_part(path, archive, members, part, parts)
    found = parts[part].get(object_id)
    if found is None:
        raise MeshtumbleError(f"{path}: 3MF refers to object {object_id!r}, not defined in {part!r}")
    return found


def _place(path, archive, members, parts, part, object_id, transform, depth):
    """Triangle corners (n, 3, 3) float64 of an object and its components, placed by
    ``transform`` (4, 4), one array per mesh."""
    if depth > _MAX_DEPTH:
        raise MeshtumbleError(f"{path}: 3MF components nest deeper than {_MAX_DEPTH} (a cycle?)")
    found = _object(path, archive, members, parts, part, object_id)
    if found.vertices is not None and found.faces is not None and len(found.faces):
        yield place(path, found.vertices, found.faces, transform[:3, :3], transform[3, :3])
    for child_part, child_id, child_transform in found.components or ():
        yield from _place(path, archive, members, parts, child_part, child_id, child_transform @ transform, depth + 1)
