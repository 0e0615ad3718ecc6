"""STL: read binary and ASCII (:func:`read_stl`), write binary (:func:`write_binary_stl`).

Binary is read here (float32, memory-mapped); the ASCII dialect's parsers are in
:mod:`meshtumble.readers.stl_ascii`.
"""

from __future__ import annotations

import mmap
import os
from pathlib import Path
from typing import BinaryIO

import numpy as np

from ..errors import MeshtumbleError
from ._common import NOT_TEXT, MeshData, file_size, finish, plural
from .stl_ascii import parse_ascii_stl

#: the 50-byte record of a binary STL triangle
STL_RECORD = np.dtype([("normal", "<f4", (3,)), ("corners", "<f4", (3, 3)), ("attribute", "<u2")])
#: an 80-byte header, then the triangle count (uint32)
_STL_HEADER_BYTES = 84
_TEXT_SAMPLE = 1 << 16


def read_stl(path: str | os.PathLike) -> MeshData:
    """Read a binary or ASCII STL.

    Binary or ASCII is decided by size and content, not by the word ``solid`` (binary headers
    often begin with it): a file of exactly 84 + 50·n bytes for the n of its header is binary;
    otherwise text (no control characters in its first 64 KiB) beginning with ``solid`` or
    holding ``facet`` is ASCII (so is a damaged text with ``facet`` and ``vertex`` keywords,
    to be refused with its line); other text is refused; anything else is binary with a header
    that disagrees with the size.

    Binary (float32, the file's precision; memory-mapped, no record buffer):

    * bytes after the last announced record are ignored, with a warning giving their count;
    * a header count that disagrees with a size that is an exact multiple of records (e.g. 0,
      as some exporters write) gives way to the size, with a warning;
    * a file shorter than its header announces is refused as truncated.

    ASCII (float64: the digits are parsed as written, never rounded to float32): keywords in
    any case, any whitespace and line endings (LF, CRLF, CR), several ``solid`` blocks (one body
    each, named by the block's name), ``endsolid`` optional. Facet normals are not used (nor
    parsed: some exporters write ``1.#IND`` there). Anything malformed is refused with its line
    number.

    Parameters
    ----------
    path : str or path-like
        A binary or ASCII ``.stl`` file.

    Returns
    -------
    MeshData
        ``triangles`` (n, 3, 3) float32 (binary) or float64 (ASCII), file unit; ``unit=None``.
    """
    path = Path(path)
    size = file_size(path)
    try:
        with open(path, "rb") as stream:
            head = stream.read(_STL_HEADER_BYTES)
            count = None
            if size >= _STL_HEADER_BYTES:
                count = int(np.frombuffer(head, dtype="<u4", count=1, offset=80)[0])
                if _STL_HEADER_BYTES + STL_RECORD.itemsize * count == size:
                    corners = _binary_stl_corners(path, stream, count)
                    return finish(path, corners, None, zeros_done=True)
            sample = head + stream.read(_TEXT_SAMPLE - len(head))
            if _is_text(sample) or _damaged_ascii_stl(sample):
                if not _looks_like_ascii_stl(sample):
                    raise MeshtumbleError(f"{path}: not an STL: text without 'solid' or 'facet' keywords")
                stream.seek(0)
                return parse_ascii_stl(path, stream.read())
            if count is None:
                raise MeshtumbleError(f"{path}: too short for an STL ({size} bytes)")
            return _binary_stl_mismatched(path, stream, size, count)
    except OSError as exc:
        raise MeshtumbleError(f"{path}: cannot read: {exc.strerror or exc}") from None


def _is_text(sample: bytes) -> bool:
    """Not empty nor blank, and no control character but tab, LF, VT, FF, CR."""
    return bool(sample.strip()) and NOT_TEXT.search(sample) is None


def _damaged_ascii_stl(sample: bytes) -> bool:
    """Not text, but ASCII STL by its keywords: ``facet`` and three ``vertex`` (one past the
    84 bytes of a binary header), so that the error names the offending line."""
    lowered = sample.lower()
    return b"facet" in lowered and lowered.count(b"vertex") >= 3 and b"vertex" in lowered[84:]


def _looks_like_ascii_stl(sample: bytes) -> bool:
    """Begins with ``solid`` or holds ``facet`` (any case)."""
    lowered = sample.lower()
    return lowered.lstrip().startswith(b"solid") or b"facet" in lowered


def _binary_stl_mismatched(path: Path, stream, size: int, count: int) -> MeshData:
    """A binary STL whose size is not 84 + 50·count: trailing bytes, a wrong count, or truncated."""
    record = STL_RECORD.itemsize
    expected = _STL_HEADER_BYTES + record * count
    available, extra = divmod(size - _STL_HEADER_BYTES, record)
    if size < expected:
        raise MeshtumbleError(
            f"{path}: not a valid STL: truncated: header announces {count} triangles ({expected} "
            f"bytes) but the file has {size}"
        )
    if extra == 0:  # an exact multiple of records: the header's count is wrong
        count, note = available, f"binary STL header says {count} triangles; read {available} from the file size"
    elif count == 0:
        count, note = (
            available,
            (
                f"binary STL header says 0 triangles; read {available} from the file size and "
                f"ignored {plural(extra, 'trailing byte')}"
            ),
        )
    else:
        note = f"ignored {plural(size - expected, 'byte')} after the last of the {count} triangles"
    return finish(path, _binary_stl_corners(path, stream, count), None, warnings_=[note], zeros_done=True)


def _binary_stl_corners(path: Path, stream, count: int) -> np.ndarray:
    """The corners (count, 3, 3) float32 of ``count`` binary records, copied out of a mapping.

    Mapping the file instead of reading it into a 50-byte-record buffer saves that buffer (and
    the page faults of filling it).
    """
    if count == 0:
        return np.empty((0, 3, 3), dtype=np.float32)
    mapping = mmap.mmap(stream.fileno(), 0, access=mmap.ACCESS_READ)
    try:
        try:
            records = np.frombuffer(mapping, dtype=STL_RECORD, count=count, offset=_STL_HEADER_BYTES)
        except ValueError:  # the file shrank since its size was taken
            raise MeshtumbleError(f"{path}: truncated while reading") from None
        corners = np.add(records["corners"], np.float32(0.0))  # a copy; -0.0 -> 0.0
        del records
    finally:
        mapping.close()
    return corners


def write_binary_stl(
    stream: BinaryIO, triangles: np.ndarray, normals: np.ndarray | None = None, header: bytes = b""
) -> None:
    """Write triangles as a binary STL to an open binary stream.

    Parameters
    ----------
    stream : binary file object
    triangles : (n, 3, 3) float array
        Corners, in the unit the file is to be read in (STL carries none); written as float32.
    normals : (n, 3) float array, optional
        Unit facet normals (e.g. :func:`meshtumble.core.mesh.unit_face_normals`); zero when ``None``.
    header : bytes
        The 80-byte header's text (cut at 80 bytes, padded with spaces).
    """
    records = np.zeros(len(triangles), dtype=STL_RECORD)
    records["corners"] = triangles
    if normals is not None:
        records["normal"] = normals
    stream.write(header[:80].ljust(80, b" ") + np.uint32(len(records)).astype("<u4").tobytes())
    records.tofile(stream)
