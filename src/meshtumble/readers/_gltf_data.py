"""The data of a glTF 2.0 file, read with json, struct and numpy alone: the GLB container, the
buffers (the GLB's BIN chunk, a file beside the ``.gltf``, a ``data:`` URI), and accessors
through their buffer views, every count and offset checked against the bytes there are before
anything is allocated."""

from __future__ import annotations

import base64
import binascii
import json
import os
import stat
import struct
from dataclasses import dataclass
from pathlib import Path
from urllib.parse import unquote

import numpy as np

from ..errors import MeshtumbleError
from ..limits import check_memory

#: componentType -> little-endian numpy dtype (glTF 2.0, 3.6.2.2)
COMPONENT_TYPES = {5120: "<i1", 5121: "<u1", 5122: "<i2", 5123: "<u2", 5125: "<u4", 5126: "<f4"}
#: accessor type -> number of components
ACCESSOR_WIDTHS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
_GLB_MAGIC, _JSON_CHUNK, _BIN_CHUNK = b"glTF", b"JSON", b"BIN\0"


#: peak memory of a mesh read and checked, per byte of a buffer a .gltf names beside it (as
#: meshtumble.geometry.load's per byte of a mesh file)
BUFFER_BYTES_PER_BYTE = 6


def refused(path: Path, cause: str) -> MeshtumbleError:
    """``"<path>: cannot read as GLB: <cause>"`` (GLTF for a ``.gltf``), the words trimesh's reading gave."""
    kind = "GLB" if path.suffix.lower() == ".glb" else "GLTF"
    return MeshtumbleError(f"{path}: cannot read as {kind}: {cause}")


@dataclass(frozen=True)
class Document:
    """A glTF file's JSON and its buffers' bytes.

    Attributes
    ----------
    path : Path
        The file (for refusals, and the folder its buffers' URIs are relative to).
    json : dict
        The glTF JSON.
    buffers : tuple of bytes
        ``buffers[i]`` is the whole of the JSON's buffer ``i``.
    """

    path: Path
    json: dict
    buffers: tuple[bytes, ...]

    def items(self, key: str) -> list:
        """The JSON's top-level array ``key`` (empty when absent); anything else refused."""
        value = self.json.get(key, [])
        if not isinstance(value, list):
            raise refused(self.path, f"'{key}' is not an array")
        return value

    def item(self, key: str, index: object, what: str) -> dict:
        """Entry ``index`` of the array ``key``, an object; ``what`` names the reference in a refusal."""
        entries = self.items(key)
        if not isinstance(index, int) or isinstance(index, bool) or not 0 <= index < len(entries):
            raise refused(self.path, f"{what} refers to {key}[{index!r}], which does not exist ({len(entries)} {key})")
        entry = entries[index]
        if not isinstance(entry, dict):
            raise refused(self.path, f"{key}[{index}] is not an object")
        return entry


def parse(path: Path, data: bytes) -> tuple[dict, list[bytes]]:
    """The JSON object of a ``.glb`` or ``.gltf`` file's bytes (told apart by the GLB magic), and
    the GLB's BIN chunks (none for a ``.gltf``)."""
    if data[:4] == _GLB_MAGIC:
        text, chunks = _glb_chunks(path, data)
    else:
        text, chunks = data, []
    try:
        document = json.loads(text)
    except (ValueError, RecursionError) as exc:  # UnicodeDecodeError is a ValueError
        cause = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise refused(path, f"its JSON is not valid: {cause}") from None
    if not isinstance(document, dict):
        raise refused(path, "its JSON is not an object")
    _check_version(path, document)
    return document, chunks


def with_buffers(path: Path, document: dict, chunks: list[bytes]) -> Document:
    """The :class:`Document` of a parsed JSON: every buffer's bytes, read at once (a buffer
    without a ``uri`` is the GLB's next BIN chunk)."""
    entries = document.get("buffers", [])
    if not isinstance(entries, list):
        raise refused(path, "'buffers' is not an array")
    buffers, chunks = [], list(chunks)
    for index, entry in enumerate(entries):
        uri = entry.get("uri") if isinstance(entry, dict) else None
        if uri is None:
            if not chunks:
                raise refused(path, f"buffer {index} has no uri and no BIN chunk holds it")
            buffers.append(chunks.pop(0))
        elif not isinstance(uri, str):
            raise refused(path, f"buffer {index}'s uri is not a string")
        else:
            buffers.append(_uri_bytes(path, uri))
    return Document(path, document, tuple(buffers))


def _glb_chunks(path: Path, data: bytes) -> tuple[bytes, list[bytes]]:
    """The JSON chunk and the BIN chunks of a GLB file (12-byte header, then 8-byte chunk headers)."""
    if len(data) < 20:
        raise refused(path, f"{len(data)} bytes, too short for a GLB header and its JSON chunk")
    version, length = struct.unpack_from("<II", data, 4)
    if version != 2:
        raise refused(path, f"GLB version {version}: only version 2 (glTF 2.0) is read")
    if length > len(data):
        raise refused(path, f"the header says {length} bytes, the file has {len(data)} (truncated?)")
    text, binary, offset = None, [], 12
    while offset + 8 <= length:
        size, kind = struct.unpack_from("<I4s", data, offset)
        if offset + 8 + size > length:
            raise refused(path, f"a chunk of {size} bytes at byte {offset} runs past the file's {length} bytes")
        chunk = data[offset + 8 : offset + 8 + size]
        if text is None and kind != _JSON_CHUNK:
            raise refused(path, f"its first chunk is {kind!r}, not the JSON chunk")
        if text is None:
            text = chunk
        elif kind == _BIN_CHUNK:
            binary.append(chunk)
        offset += 8 + size  # chunks of other types are passed over, as the specification says
    if text is None:
        raise refused(path, "no JSON chunk")
    return text, binary


def _check_version(path: Path, document: dict) -> None:
    """Refuse glTF 1.0 (another format under the same name)."""
    asset = document.get("asset", {})
    version = asset.get("version", "2.0") if isinstance(asset, dict) else "2.0"
    try:
        major = int(version.split(".", 1)[0]) if isinstance(version, str) else int(float(version))
    except (ValueError, TypeError, OverflowError):
        raise refused(path, f"asset version {version!r} is not a version number") from None
    if major < 2:
        raise refused(path, f"glTF {version} is not read, only glTF 2.0")


def _uri_bytes(path: Path, uri: str) -> bytes:
    """The bytes a buffer's ``uri`` names: a ``data:`` URI (base64), or a file in the folder of
    ``path`` (or under it). An absolute path, a URL or a path leaving that folder is refused,
    never followed."""
    if uri.startswith("data:"):
        head, comma, payload = uri.partition(",")
        if not comma or not head.endswith(";base64"):
            raise refused(path, f"a data: URI that is not base64 ({head[:40]!r})")
        try:
            return base64.b64decode(payload)
        except (binascii.Error, ValueError):
            raise refused(path, "a data: URI whose base64 is malformed") from None
    name = uri.strip()
    if os.path.isabs(name) or os.path.isabs(unquote(name)) or "://" in name or name.startswith("\\"):
        raise refused(path, f"the buffer uri {uri!r} is not a file beside it (absolute paths, URLs are not followed)")
    folder = path.resolve().parent
    for candidate in dict.fromkeys((name, unquote(name))):
        target = (folder / candidate).resolve()
        if not target.is_relative_to(folder):
            raise refused(path, f"the buffer uri {uri!r} leaves the file's folder, which is not followed")
        try:
            info = os.stat(target)
        except OSError:
            continue
        if not stat.S_ISREG(info.st_mode):
            raise refused(path, f"the file {uri!r} it refers to is not a regular file")
        # the check of the .gltf's own size before reading does not see its buffers: each is
        # checked here as a mesh file of its size would be, before it is read
        check_memory(f"{path} (its buffer {uri!r})", BUFFER_BYTES_PER_BYTE * info.st_size)
        try:
            return target.read_bytes()
        except OSError as exc:
            raise refused(path, f"the file {uri!r} it refers to cannot be read: {exc.strerror or exc}") from None
    raise refused(path, f"the file {uri!r} it refers to is missing")


def _count(document: Document, value: object, what: str) -> int:
    """A non-negative whole number of the JSON, or a refusal naming ``what``."""
    if not isinstance(value, int) or isinstance(value, bool) or value < 0:
        raise refused(document.path, f"{what} is {value!r}, not a non-negative whole number")
    return value


def accessor(document: Document, index: object, what: str, types: dict[int, str], shape: str) -> np.ndarray:
    """The values (count, width) of accessor ``index``, whose componentType must be a key of
    ``types`` (a name for refusals) and type ``shape``; every byte it reads is checked to be in its
    buffer view, and the view in its buffer, before any array is made."""
    path = document.path
    entry = document.item("accessors", index, what)
    kind = entry.get("componentType")
    if kind not in types:
        named = ", ".join(f"{code} ({name})" for code, name in types.items())
        raise refused(path, f"{what} (accessor {index}) has componentType {kind!r}; only {named} are read")
    if entry.get("type") != shape:
        raise refused(path, f"{what} (accessor {index}) has type {entry.get('type')!r}, not {shape!r}")
    if "sparse" in entry:
        raise refused(path, f"{what} (accessor {index}) is sparse, which meshtumble does not read")
    if "bufferView" not in entry:
        raise refused(path, f"{what} (accessor {index}) has no bufferView (its values would all be zero)")
    count = _count(document, entry.get("count"), f"accessor {index}'s count")
    dtype, width = np.dtype(COMPONENT_TYPES[kind]), ACCESSOR_WIDTHS[shape]
    buffer, start, available, stride = _view(document, entry["bufferView"], f"accessor {index}")
    start_in_view = _count(document, entry.get("byteOffset", 0), f"accessor {index}'s byteOffset")
    element = dtype.itemsize * width
    stride = stride or element
    needed = start_in_view + (count - 1) * stride + element if count else start_in_view
    if needed > available:
        raise refused(
            path,
            f"{what} (accessor {index}) needs {needed} bytes of bufferView {entry['bufferView']}, "
            f"which holds {available}",
        )
    values = np.ndarray((count, width), dtype, buffer, start + start_in_view, (stride, dtype.itemsize))
    return values.copy()


def _view(document: Document, index: object, what: str) -> tuple[bytes, int, int, int | None]:
    """(buffer bytes, start, length, byteStride or None) of buffer view ``index``, checked to lie in its buffer."""
    path = document.path
    view = document.item("bufferViews", index, what)
    buffer_index = view.get("buffer")
    buffers = document.buffers
    if not isinstance(buffer_index, int) or isinstance(buffer_index, bool) or not 0 <= buffer_index < len(buffers):
        raise refused(path, f"bufferView {index} refers to buffer {buffer_index!r}, which does not exist")
    start = _count(document, view.get("byteOffset", 0), f"bufferView {index}'s byteOffset")
    length = _count(document, view.get("byteLength"), f"bufferView {index}'s byteLength")
    buffer = buffers[buffer_index]
    if start + length > len(buffer):
        raise refused(
            path,
            f"bufferView {index} runs past the end of buffer {buffer_index} ({start + length} > {len(buffer)} bytes)",
        )
    stride = view.get("byteStride")
    if stride is not None and (_count(document, stride, f"bufferView {index}'s byteStride") == 0):
        raise refused(path, f"bufferView {index}'s byteStride is 0")
    return buffer, start, length, stride
