"""Mesh readers, registered by file suffix: a file to its triangle corners, in the file's unit.

:func:`read_mesh` picks the reader of a path's suffix (case-insensitive) from :data:`READERS`;
:func:`register` adds one. Every reader returns a :class:`MeshData` and refuses a file it cannot
read with a one-line :class:`~meshtumble.errors.MeshtumbleError` ``"<path>: <cause>"``; no
third-party warning, log line or traceback reaches the terminal.

========== ===================================================================================
suffix     reader
========== ===================================================================================
``.stl``   :func:`read_stl`: binary (float32, memory-mapped) or ASCII (float64, vectorised),
           told apart by size and content; ASCII ``solid`` blocks are bodies
``.obj``   :func:`read_obj`: native, vectorised; relative (negative) indices, ``v/vt/vn``
           forms, polygons fan-triangulated, ``o``/``g`` names as bodies
``.3mf``   :func:`read_3mf`: native; ``<model unit>``, build-item and component transforms,
           object names as bodies; zip bombs refused before anything is decompressed
``.glb``   :func:`read_gltf`: through trimesh; metres; node transforms applied; node names
``.gltf``  as bodies; non-triangle primitives ignored with a warning
``.ply``   :func:`read_ply_off`: through trimesh (``process=False``); no unit
``.off``
========== ===================================================================================
"""

from __future__ import annotations

import contextlib
import logging
import mmap
import os
import re
import stat
import struct
import warnings
import zipfile
from collections.abc import Callable, Iterable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import MeshtumbleError

__all__ = [
    "READERS",
    "STL_RECORD",
    "MeshData",
    "check_regular_file",
    "read_3mf",
    "read_gltf",
    "read_mesh",
    "read_obj",
    "read_ply_off",
    "read_stl",
    "register",
]


@dataclass(frozen=True)
class MeshData:
    """What a mesh file holds: its triangle corners in its own unit, and what it says of them.

    Attributes
    ----------
    triangles : (n, 3, 3) float32 or float64 array, file unit
        Corners of each triangle, in the order the file gives them (its winding kept).
        float32 for binary STL (the file's own precision), float64 otherwise. C-contiguous;
        ``-0.0`` is turned into ``0.0`` (so equal points have equal bits).
    unit : str or None
        Length unit the file *declares* (a key of :data:`meshtumble.units.LENGTH_M`): 3MF's
        ``<model unit>``, ``"m"`` for glTF; ``None`` when the format carries none.
    body_names : tuple of str
        Names of the solids/objects when the file has several (ASCII STL ``solid`` blocks, OBJ
        ``o``/``g`` groups, 3MF build objects, glTF nodes); empty otherwise.
    body_of_triangle : (n,) int64 array or None
        Index into ``body_names`` of each triangle; ``None`` when ``body_names`` is empty.
    warnings : tuple of str
        Sentences for the user about what was read past or repaired.
    """

    triangles: np.ndarray
    unit: str | None
    body_names: tuple[str, ...] = ()
    body_of_triangle: np.ndarray | None = None
    warnings: tuple[str, ...] = ()


#: suffix (lower case, with its dot) -> reader
READERS: dict[str, Callable[[Path], MeshData]] = {}


def register(suffixes: str | Iterable[str], reader: Callable[[Path], MeshData]) -> None:
    """Make ``reader`` the reader of ``suffixes`` (``".stl"`` or ``["glb", ".GLTF"]``).

    Parameters
    ----------
    suffixes : str or iterable of str
        File suffixes, with or without the dot, any case; a later registration replaces an
        earlier one.
    reader : callable
        ``reader(path: Path) -> MeshData``; refuses what it cannot read with a
        :class:`~meshtumble.errors.MeshtumbleError` ``"<path>: <cause>"``.
    """
    if isinstance(suffixes, str):
        suffixes = [suffixes]
    for suffix in suffixes:
        suffix = suffix.strip().lower()
        if not suffix.lstrip("."):
            raise ValueError("an empty suffix cannot be registered")
        READERS[suffix if suffix.startswith(".") else "." + suffix] = reader


def read_mesh(path: str | os.PathLike) -> MeshData:
    """Read a mesh file with the reader registered for its suffix (case-insensitive).

    Parameters
    ----------
    path : str or path-like

    Returns
    -------
    MeshData
        Triangles (n, 3, 3) in the file's unit, the unit it declares, its bodies, warnings.

    Raises
    ------
    MeshtumbleError
        ``"<path>: <cause>"``: no such file, a directory, an unknown suffix (the known ones are
        listed), or whatever the reader refuses.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    reader = READERS.get(suffix)
    check_regular_file(path, "mesh file")  # before anything opens it: a FIFO would block
    if reader is None:
        known = ", ".join(sorted(READERS))
        raise MeshtumbleError(f"{path}: unknown mesh format {suffix or '(no extension)'!r} (known: {known})")
    return reader(path)


#: what :func:`check_regular_file` calls a file of each kind that is not a regular file
_KINDS = (
    (stat.S_ISDIR, "a directory"),
    (stat.S_ISFIFO, "a FIFO"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
)


def check_regular_file(path: str | os.PathLike, what: str = "file", max_bytes: int | None = None) -> int:
    """The size of ``path`` if it is a regular file (through symbolic links), else a refusal.

    Checked with :func:`os.stat` before anything opens the file, so that a FIFO (which would
    block the open), a device (``/dev/zero`` never ends), a socket, a directory or a loop of
    symbolic links is refused at once, in words that say which. ``max_bytes``: refuse a larger
    file (e.g. a config) before reading it.
    """
    try:
        info = os.stat(path)
    except FileNotFoundError:
        reason = "a broken symbolic link" if os.path.islink(path) else "no such file"
        raise MeshtumbleError(f"{path}: {reason}") from None
    except OSError as exc:  # ELOOP: too many levels of symbolic links; EACCES; ENAMETOOLONG
        raise MeshtumbleError(f"{path}: {(exc.strerror or str(exc)).lower()}") from None
    if not stat.S_ISREG(info.st_mode):
        kind = next((name for test, name in _KINDS if test(info.st_mode)), "not a regular file")
        raise MeshtumbleError(f"{path}: is {kind}, not a regular {what}")
    if max_bytes is not None and info.st_size > max_bytes:
        raise MeshtumbleError(
            f"{path}: {info.st_size / 1e6:.4g} MB, larger than the {max_bytes / 1e6:.4g} MB a {what} may be"
        )
    return info.st_size


# ------------------------------------------------------------------------------------------
# shared helpers


def _finish(
    path: Path,
    triangles: np.ndarray,
    unit: str | None,
    names: list[str] | tuple[str, ...] = (),
    body: np.ndarray | None = None,
    warnings_: list[str] | tuple[str, ...] = (),
    *,
    zeros_done: bool = False,
) -> MeshData:
    """A :class:`MeshData` with the invariants every reader promises (contiguous, no -0.0).

    Bodies are kept only when there are two or more of them; ``body`` (n,) indexes ``names``.
    Names of bodies without a triangle are dropped (and ``body`` renumbered).
    """
    dtype = np.float32 if triangles.dtype == np.float32 else np.float64
    triangles = np.ascontiguousarray(triangles, dtype=dtype).reshape(-1, 3, 3)
    if not zeros_done:
        triangles += dtype(0.0)  # -0.0 -> 0.0
    names = tuple(names)
    if body is not None and len(names) > 0:
        body = np.asarray(body, dtype=np.int64)
        used = np.unique(body)
        if len(used) != len(names):
            remap = np.full(len(names), -1, dtype=np.int64)
            remap[used] = np.arange(len(used))
            body = remap[body]
            names = tuple(names[i] for i in used)
    if body is None or len(names) < 2:
        names, body = (), None
    return MeshData(triangles, unit, names, body, tuple(warnings_))


def _file_size(path: Path) -> int:
    try:
        return path.stat().st_size
    except OSError as exc:
        raise MeshtumbleError(f"{path}: cannot read: {exc.strerror or exc}") from None


def _read_bytes(path: Path) -> bytes:
    try:
        return path.read_bytes()
    except OSError as exc:
        raise MeshtumbleError(f"{path}: cannot read: {exc.strerror or exc}") from None


@contextlib.contextmanager
def _quiet():
    """Silence Python warnings and trimesh's logger (restored afterwards)."""
    logger = logging.getLogger("trimesh")
    level, propagate = logger.level, logger.propagate
    logger.setLevel(logging.CRITICAL + 1)
    logger.propagate = False
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            with np.errstate(all="ignore"):
                yield
    finally:
        logger.setLevel(level)
        logger.propagate = propagate


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip()
    return text.splitlines()[0] if text else type(exc).__name__


def _plural(count: int, word: str, plural: str | None = None) -> str:
    return f"{count} {word if count == 1 else (plural or word + 's')}"


# ------------------------------------------------------------------------------------------
# STL

#: the 50-byte record of a binary STL triangle
STL_RECORD = np.dtype([("normal", "<f4", (3,)), ("corners", "<f4", (3, 3)), ("attribute", "<u2")])
_STL_HEADER_BYTES = 84
_TEXT_SAMPLE = 1 << 16
#: control characters that never appear in a text file (tab, LF, VT, FF, CR do)
_NOT_TEXT = re.compile(rb"[\x00-\x08\x0e-\x1f\x7f]")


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

    Returns
    -------
    MeshData
        ``triangles`` (n, 3, 3) float32 (binary) or float64 (ASCII), file unit; ``unit=None``.
    """
    path = Path(path)
    size = _file_size(path)
    try:
        with open(path, "rb") as stream:
            head = stream.read(_STL_HEADER_BYTES)
            count = None
            if size >= _STL_HEADER_BYTES:
                count = int(np.frombuffer(head, dtype="<u4", count=1, offset=80)[0])
                if _STL_HEADER_BYTES + STL_RECORD.itemsize * count == size:
                    corners = _binary_stl_corners(path, stream, count)
                    return _finish(path, corners, None, zeros_done=True)
            sample = head + stream.read(_TEXT_SAMPLE - len(head))
            if _is_text(sample) or _damaged_ascii_stl(sample):
                if not _looks_like_ascii_stl(sample):
                    raise MeshtumbleError(f"{path}: not an STL: text without 'solid' or 'facet' keywords")
                stream.seek(0)
                return _parse_ascii_stl(path, stream.read())
            if count is None:
                raise MeshtumbleError(f"{path}: too short for an STL ({size} bytes)")
            return _binary_stl_mismatched(path, stream, size, count)
    except OSError as exc:
        raise MeshtumbleError(f"{path}: cannot read: {exc.strerror or exc}") from None


def _is_text(sample: bytes) -> bool:
    """Not empty nor blank, and no control character but tab, LF, VT, FF, CR."""
    return bool(sample.strip()) and _NOT_TEXT.search(sample) is None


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
        note = f"binary STL header says {count} triangles; read {available} from the file size"
        return _finish(path, _binary_stl_corners(path, stream, available), None, warnings_=[note], zeros_done=True)
    if count == 0:
        note = (
            f"binary STL header says 0 triangles; read {available} from the file size and "
            f"ignored {_plural(extra, 'trailing byte')}"
        )
        return _finish(path, _binary_stl_corners(path, stream, available), None, warnings_=[note], zeros_done=True)
    trailing = size - expected
    note = f"ignored {_plural(trailing, 'byte')} after the last of the {count} triangles"
    return _finish(path, _binary_stl_corners(path, stream, count), None, warnings_=[note], zeros_done=True)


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


# ---- ASCII STL

# token classes
_OTHER, _SOLID, _ENDSOLID, _FACET, _NORMAL, _OUTER, _LOOP, _VERTEX, _ENDLOOP, _ENDFACET = range(10)
_KEYWORDS = {
    b"solid": _SOLID,
    b"endsolid": _ENDSOLID,
    b"facet": _FACET,
    b"normal": _NORMAL,
    b"outer": _OUTER,
    b"loop": _LOOP,
    b"vertex": _VERTEX,
    b"endloop": _ENDLOOP,
    b"endfacet": _ENDFACET,
}
_KEY = {word: int.from_bytes(word.ljust(8, b"\0"), "little") for word in _KEYWORDS}
_KEYWORD_KEYS = {_KEY[word]: code for word, code in _KEYWORDS.items()}
#: the 21 tokens of a facet
_FACET_PATTERN = np.array(
    [_FACET, _NORMAL, _OTHER, _OTHER, _OTHER, _OUTER, _LOOP]
    + [_VERTEX, _OTHER, _OTHER, _OTHER] * 3
    + [_ENDLOOP, _ENDFACET],
    dtype=np.uint8,
)
_FACET_TOKENS = len(_FACET_PATTERN)
#: (column, keyword) of the 9 keywords of a facet
_FACET_KEYWORD_COLUMNS = [
    (column, word)
    for column, code in enumerate(_FACET_PATTERN.tolist())
    if code != _OTHER
    for word, c in _KEYWORDS.items()
    if c == code
]
_VERTEX_COLUMNS = np.array([8, 9, 10, 12, 13, 14, 16, 17, 18])
_LENGTH_MASKS = np.array([(1 << (8 * k)) - 1 for k in range(8)] + [(1 << 64) - 1], dtype=np.uint64)


class _Slow(Exception):
    """The vectorised ASCII parser declines; the careful one decides (and explains)."""


_BOM = b"\xef\xbb\xbf"


def _parse_ascii_stl(path: Path, data: bytes) -> MeshData:
    """Triangles (n, 3, 3) float64 of ASCII STL text; see :func:`read_stl`."""
    if data.startswith(_BOM):  # a UTF-8 byte-order mark: blanked (offsets, lines unchanged)
        data = b"   " + data[3:]
    try:
        return _parse_ascii_stl_fast(path, data)
    except _Slow:
        return _parse_ascii_stl_careful(path, data)


_CHUNK = 1 << 20
#: threads for the ASCII parser's big steps (numpy releases the GIL in its loops)
_THREADS = max(1, min(4, os.cpu_count() or 1))
_PARALLEL_MIN = 1 << 18
_NUMBER_BLOCK = 1 << 17


def _ascii_tokens(data: bytes) -> tuple[np.ndarray, np.ndarray, bool]:
    """Start and end offsets (T,) int64 of the whitespace-separated tokens of ``data``, and
    whether it is text (no control character but tab, LF, VT, FF, CR).

    Worked through in 1 MiB chunks, so no temporary is as large as the file (in a fresh process
    the page faults of file-sized temporaries cost more than the arithmetic), by up to
    :data:`_THREADS` threads.
    """
    text = np.frombuffer(data, dtype=np.uint8)
    chunks = list(range(0, len(text), _CHUNK))
    if _THREADS > 1 and len(text) >= 4 * _CHUNK:
        cuts = np.linspace(0, len(chunks), _THREADS + 1).astype(int).tolist()
        pieces = [chunks[a:b] for a, b in zip(cuts[:-1], cuts[1:]) if b > a]
        with ThreadPoolExecutor(max_workers=len(pieces)) as pool:
            results = list(pool.map(lambda piece: _token_edges(text, piece), pieces))
    else:
        results = [_token_edges(text, chunks)]
    edges = [found for found_list, _ in results for found in found_list]
    is_text = all(flag for _, flag in results)
    if len(text) and text[-1] > 32:
        edges.append(np.array([len(text)]))
    edges = np.concatenate(edges) if edges else np.empty(0, dtype=np.int64)
    edges = edges.astype(np.int64, copy=False)
    return edges[0::2], edges[1::2], is_text


def _token_edges(text: np.ndarray, chunks: list[int]) -> tuple[list[np.ndarray], bool]:
    """Offsets where text turns from blank to not blank or back, in the chunks starting at
    ``chunks`` (consecutive); whether they hold text only."""
    edges = []
    is_text = True
    previous = True if not chunks or chunks[0] == 0 else bool(text[chunks[0] - 1] <= 32)
    for a in chunks:
        chunk = text[a : a + _CHUNK]
        blank = chunk <= 32
        if is_text:  # no byte 0-8, 14-31 or 127
            control = np.subtract(chunk, 14, dtype=np.uint8) < 18
            control |= chunk < 9
            is_text = not (control.any() or (chunk == 127).any())
        found = (blank[1:] != blank[:-1]).nonzero()[0] + (a + 1)
        if blank[0] != previous:
            found = np.concatenate([[a], found])
        edges.append(found)
        previous = bool(blank[-1])
    return edges, is_text


def _window_keys(text: np.ndarray, starts: np.ndarray, width: int) -> np.ndarray:
    """Bytes ``text[s : s + width]`` of each start (k, width) uint8, zero past the end of text.

    Gathered as unaligned 8-byte words (a strided view of the buffer), ``width`` rounded up to a
    multiple of 8 and cut back.
    """
    words = -(-width // 8)
    span = 8 * words
    out = np.zeros((len(starts), span), dtype=np.uint8)
    inner = starts <= len(text) - span
    if len(text) >= span:
        view = np.ndarray(shape=(len(text) - 7,), dtype="<u8", buffer=text, strides=(1,))
        packed = out.view("<u8")
        every = inner.all()
        for word in range(words):  # one 1-D gather a word: faster than a 2-D fancy index
            if every:
                packed[:, word] = view[starts + 8 * word]
            else:
                packed[inner, word] = view[starts[inner] + 8 * word]
    for row in np.flatnonzero(~inner).tolist():
        piece = text[starts[row] : starts[row] + span]
        out[row, : len(piece)] = piece
    return out[:, :width] if span != width else out


def _classify(data: bytes, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """Token class (T,) uint8 of each token: a keyword's code (any case), or ``_OTHER``."""
    classes = np.zeros(len(starts), dtype=np.uint8)
    if len(starts) == 0:
        return classes
    text = np.frombuffer(data, dtype=np.uint8)
    lengths = ends - starts
    first = text[starts] | np.uint8(0x20)  # ASCII letters folded to lower case
    candidate = np.flatnonzero((first >= ord("a")) & (first <= ord("z")) & (lengths >= 4) & (lengths <= 8))
    if len(candidate) == 0:
        return classes
    keys = _window_keys(text, starts[candidate], 8).view("<u8")[:, 0]
    keys |= np.uint64(0x2020202020202020)  # lower case (a keyword's bytes are all letters)
    keys &= _LENGTH_MASKS[lengths[candidate]]
    for key, code in _KEYWORD_KEYS.items():
        classes[candidate[keys == np.uint64(key)]] = code
    return classes


def _name_tokens(data: bytes, markers: list[int], starts: np.ndarray, ends: np.ndarray) -> dict[int, list[int]]:
    """For each ``solid``/``endsolid`` token (``markers``, sorted), the tokens of its name: the
    rest of its line, up to a ``facet``, ``solid`` or ``endsolid`` keyword."""
    names: dict[int, list[int]] = {}
    marker_set = set(markers)
    count = len(starts)
    for marker in markers:
        tokens = []
        j = marker + 1
        while j < count and j not in marker_set:
            gap = data[ends[j - 1] : starts[j]]
            if b"\n" in gap or b"\r" in gap or data[starts[j] : ends[j]].lower() == b"facet":
                break
            tokens.append(j)
            j += 1
        names[marker] = tokens
    return names


def _name_text(data: bytes, starts, ends, tokens: list[int]) -> str:
    return " ".join(data[starts[t] : ends[t]].decode("utf-8", "replace") for t in tokens)


#: the ASCII STL parser works through pieces of about this many bytes, cut before a 'facet'
_PIECE = 1 << 20
_FACET_START = re.compile(rb"(?<=\s)facet(?=\s)", re.IGNORECASE)


def _parse_ascii_stl_fast(path: Path, data: bytes) -> MeshData:
    """The vectorised parser. Raises :class:`_Slow` on anything it does not accept, for
    :func:`_parse_ascii_stl_careful` to accept or explain.

    The text is cut into pieces of about :data:`_PIECE` bytes just before a ``facet`` keyword,
    parsed by :func:`_parse_piece` on up to :data:`_THREADS` threads (every temporary of a
    piece stays in cache); the ``solid``/``endsolid`` blocks are then checked across pieces.
    """
    bounds = [0]
    while bounds[-1] + _PIECE < len(data):
        found = _FACET_START.search(data, bounds[-1] + _PIECE)
        if found is None:
            break
        bounds.append(found.start())
    bounds.append(len(data))
    pieces = list(zip(bounds[:-1], bounds[1:]))
    if len(pieces) > 1 and _THREADS > 1:
        with ThreadPoolExecutor(max_workers=_THREADS) as pool:
            results = list(pool.map(lambda ab: _parse_piece(data, *ab), pieces))
    else:
        results = [_parse_piece(data, a, b) for a, b in pieces]
    if any(result is None for result in results):
        raise _Slow
    # the blocks, across pieces: 'solid' opens one (endsolid optional), no facet outside one
    body_names: list[str] = []
    body_starts: list[int] = []
    total = 0
    inside, previous_end, any_marker = False, 0, False
    for _, markers, facets, _ in results:
        for is_solid, facet, name in markers:
            facet += total
            any_marker = True
            if is_solid:
                if not inside and facet != previous_end:
                    raise _Slow  # facets outside a block
                body_names.append(name)
                body_starts.append(facet)
                inside = True
            elif not inside:
                raise _Slow  # 'endsolid' without 'solid'
            else:
                inside, previous_end = False, facet
        total += facets
    if any_marker and not inside and previous_end != total:
        raise _Slow  # facets after the last 'endsolid'
    if not any_marker and total == 0:
        raise _Slow  # neither facets nor solids: not an STL
    for _, _, _, bad in results:
        if bad is not None:
            offset, text, vertex, axis = bad
            raise MeshtumbleError(
                f"{path}: malformed ASCII STL at line {_line_of(data, offset)}: {text} is not a "
                f"number (for vertex {vertex}'s {axis})"
            )
    values = [result[0] for result in results]
    triangles = np.concatenate(values).reshape(-1, 3, 3) if len(values) > 1 else values[0].reshape(-1, 3, 3)
    body = None
    if len(body_starts) > 1:
        counts = np.diff(np.append(body_starts, total))
        body = np.repeat(np.arange(len(body_starts)), counts)
    return _finish(path, triangles, None, body_names, body)


def _parse_piece(data: bytes, a: int, b: int):
    """Parse ``data[a:b]``, whole facets and ``solid``/``endsolid`` lines.

    Returns ``None`` if the piece is not plain facets between markers (for the careful parser to
    explain), else ``(coordinates (9m,) float64, markers [(is solid, facet index in the piece,
    name)], m facets, bad)`` where ``bad`` is ``None`` or ``(offset in data, the token as
    shown, vertex 1-3, axis)`` of the first coordinate that is not a number.

    Tokens by numpy (:func:`_ascii_tokens`); the few markers (and their names) found among the
    tokens of 5 or 8 characters; between them, facets of exactly 21 tokens, whose 9 keyword
    columns are compared with the keywords as 8-byte words (any case), whose 3 normal tokens are
    skipped and whose 9 vertex numbers go to :func:`_parse_numbers_serial`.
    """
    piece = data[a:b]
    starts, ends, is_text = _ascii_tokens(piece)
    if not is_text:
        return None
    text = np.frombuffer(piece, dtype=np.uint8)
    count = len(starts)
    # the markers: 'solid' (5 characters) and 'endsolid' (8)
    if count:
        lengths = ends - starts
        first = text[starts] | np.uint8(0x20)
        candidate = np.flatnonzero(((first == ord("s")) & (lengths == 5)) | ((first == ord("e")) & (lengths == 8)))
        keys = _words(text, starts[candidate]) | np.uint64(0x2020202020202020)
        keys &= _LENGTH_MASKS[lengths[candidate]]
        solid = keys == np.uint64(_KEY[b"solid"])
        endsolid = keys == np.uint64(_KEY[b"endsolid"])
        marker_tokens = candidate[solid | endsolid].tolist()
        is_solid = set(candidate[solid].tolist())
    else:
        marker_tokens, is_solid = [], set()
    names = _name_tokens(piece, marker_tokens, starts, ends)
    # facet tokens: before the first marker, and between a marker (and its name) and the next
    ranges: list[tuple[int, int]] = []
    markers = []
    facets = 0
    after = 0
    for marker in [*marker_tokens, count]:
        if marker > after:
            if (marker - after) % _FACET_TOKENS:
                return None
            ranges.append((after, marker))
            facets += (marker - after) // _FACET_TOKENS
        if marker == count:
            break
        markers.append((marker in is_solid, facets, _name_text(piece, starts, ends, names[marker])))
        after = (names[marker][-1] + 1) if names[marker] else marker + 1
    if len(ranges) == 1:
        r0, r1 = ranges[0]
        facet_starts = starts[r0:r1].reshape(-1, _FACET_TOKENS)
        facet_ends = ends[r0:r1].reshape(-1, _FACET_TOKENS)
    else:
        facet_starts = np.concatenate([starts[r0:r1] for r0, r1 in ranges] or [starts[:0]])
        facet_ends = np.concatenate([ends[r0:r1] for r0, r1 in ranges] or [ends[:0]])
        facet_starts = facet_starts.reshape(-1, _FACET_TOKENS)
        facet_ends = facet_ends.reshape(-1, _FACET_TOKENS)
    if not _facet_keywords_match(text, facet_starts, facet_ends):
        return None
    vertex_starts = facet_starts[:, _VERTEX_COLUMNS].ravel()
    vertex_ends = facet_ends[:, _VERTEX_COLUMNS].ravel()
    values, bad = _parse_numbers_serial(piece, vertex_starts, vertex_ends)
    if bad is not None:
        shown = _shown(piece, vertex_starts[bad], vertex_ends[bad])
        bad = (a + int(vertex_starts[bad]), shown, bad % 9 // 3 + 1, "xyz"[bad % 3])
    return values, markers, facets, bad


def _facet_keywords_match(text: np.ndarray, facet_starts: np.ndarray, facet_ends: np.ndarray) -> bool:
    """Whether the 9 keyword columns of facets (n, 21) of token offsets hold their keywords
    (any case), compared as 8-byte words."""
    n = len(facet_starts)
    for column, word in _FACET_KEYWORD_COLUMNS:
        columns = facet_starts[:, column]
        if not np.array_equal(facet_ends[:, column] - columns, np.broadcast_to(len(word), (n,))):
            return False
        keys = _words(text, columns) | np.uint64(0x2020202020202020)
        keys &= _LENGTH_MASKS[len(word)]
        if not (keys == np.uint64(_KEY[word])).all():
            return False
    return True


def _words(text: np.ndarray, offsets: np.ndarray) -> np.ndarray:
    """The 8 bytes at each offset (k,) as little-endian uint64, zero past the end of text."""
    if len(text) < 8:
        padded = np.zeros(8, dtype=np.uint8)
        padded[: len(text)] = text
        return np.array(
            [int.from_bytes(padded[o:].tobytes()[:8].ljust(8, b"\0"), "little") for o in offsets.tolist()],
            dtype=np.uint64,
        )
    view = np.ndarray(shape=(len(text) - 7,), dtype="<u8", buffer=text, strides=(1,))
    inner = offsets <= len(text) - 8
    if inner.all():
        return view[offsets]
    out = np.zeros(len(offsets), dtype=np.uint64)
    out[inner] = view[offsets[inner]]
    for row in np.flatnonzero(~inner).tolist():
        out[row] = int.from_bytes(text[offsets[row] :].tobytes().ljust(8, b"\0"), "little")
    return out


#: exact powers of ten (10**22 is the largest exactly representable in float64)
_POW10 = np.array([10.0**k for k in range(23)])
_MAX_WIDTH = 31


def _parse_numbers(data: bytes, starts: np.ndarray, ends: np.ndarray) -> tuple[np.ndarray, int | None]:
    """:func:`_parse_numbers_serial` on blocks of :data:`_NUMBER_BLOCK` tokens (small enough for
    every temporary to stay in cache), on up to :data:`_THREADS` threads (numpy releases the GIL
    in its loops)."""
    k = len(starts)
    if k <= _NUMBER_BLOCK:
        return _parse_numbers_serial(data, starts, ends)
    cuts = list(range(0, k, _NUMBER_BLOCK)) + [k]
    blocks = list(zip(cuts[:-1], cuts[1:]))

    def parse(block):
        a, b = block
        return _parse_numbers_serial(data, starts[a:b], ends[a:b])

    if _THREADS > 1 and k >= _PARALLEL_MIN:
        with ThreadPoolExecutor(max_workers=_THREADS) as pool:
            parts = list(pool.map(parse, blocks))
    else:
        parts = [parse(block) for block in blocks]
    for (a, _), (_, bad) in zip(blocks, parts):
        if bad is not None:
            return np.empty(0), a + bad
    return np.concatenate([values for values, _ in parts]), None


def _parse_numbers_serial(data: bytes, starts: np.ndarray, ends: np.ndarray) -> tuple[np.ndarray, int | None]:
    """The tokens ``data[starts[i]:ends[i]]`` as float64 (k,), correctly rounded, and the index
    of the first token that is not a number (``None`` if all are).

    Tokens are grouped by length and leading ``-``; within a group, by layout (where the ``.``
    and the ``e`` are), taken from one row and checked on all, so that the digits of a layout
    sit in fixed columns: the mantissa is built column by column (an integer below 2**53,
    exact), then scaled by one exact power of ten — one correctly rounded operation on exact
    operands (Clinger's fast path), the same double as ``strtod`` gives. Anything else (more
    than 15 digits, shifts past ±22, ``+1``, ``nan``, ``inf``, garbage) goes to numpy's
    string-to-float conversion (``strtod``), and what that refuses is not a number.
    """
    k = len(starts)
    values = np.empty(k, dtype=np.float64)
    if k == 0:
        return values, None
    text = np.frombuffer(data, dtype=np.uint8)
    lengths = ends - starts
    key = (2 * lengths + (text[starts] == 45)).astype(np.uint16)
    key[lengths > _MAX_WIDTH] = 0  # to strtod
    order = np.argsort(key, kind="stable")  # a radix sort for 16-bit keys
    sorted_keys = key[order]
    bounds = np.concatenate([[0], np.flatnonzero(np.diff(sorted_keys)) + 1, [k]]).tolist()
    leftovers = []
    for a, b in zip(bounds[:-1], bounds[1:]):
        rows = order[a:b]
        length, negative = divmod(int(sorted_keys[a]), 2)
        if length == 0:
            leftovers.append(rows)
            continue
        chars = _window_keys(text, starts[rows], length)
        pending = np.arange(len(rows))
        for _ in range(16):
            if len(pending) == 0:
                break
            group = chars[pending] if len(pending) != len(rows) else chars
            numbers, matched, exact = _parse_layout(group, negative)
            if matched.all() and exact.all():
                values[rows[pending]] = numbers
                pending = pending[:0]
                break
            done = matched & exact
            values[rows[pending[done]]] = numbers[done]
            inexact = matched & ~exact  # e.g. 17 digits, 1e-30: numbers of the layout, for strtod
            if inexact.any():
                # already checked to be numbers by their layout: numpy's conversion (correctly
                # rounded, as strtod) straight from the fixed-width characters, no token list
                width = np.ascontiguousarray(group[inexact]).view(f"S{length}").ravel()
                values[rows[pending[inexact]]] = width.astype(np.float64)
            if not matched[0]:  # the row the layout was taken from does not fit it: strtod
                leftovers.append(rows[pending[:1]])
                matched[0] = True
            pending = pending[~matched]
        leftovers.append(rows[pending])
    if leftovers:
        rows = np.sort(np.concatenate(leftovers))
        if len(rows):
            bad = _parse_strtod(data, starts[rows], ends[rows], values, rows)
            if bad is not None:
                return values, bad
    return values, None


def _exponent_ok(exponent_chars: np.ndarray) -> np.ndarray:
    """Rows (k,) of exponent characters (k, w) that are an exponent: optional sign, 1–4 digits."""
    k, width = exponent_chars.shape
    if width == 0 or width > 5:
        return np.zeros(k, dtype=bool)
    sign = exponent_chars[:, 0]
    signed = (sign == 43) | (sign == 45)
    digits = exponent_chars - np.uint8(48)
    digits[:, 0][signed] = 0
    ok = (digits < 10).all(axis=1)
    if width == 1:
        ok &= ~signed
    return ok


def _parse_layout(chars: np.ndarray, negative: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Numbers (k,) float64 of the rows of ``chars`` (k, length) uint8 that have the layout of
    the first row; which rows (k,) bool have it; which of those (k,) bool are exact (Clinger's
    fast path applies: the others are for ``strtod``)."""
    k, length = chars.shape
    sample = chars[0].tobytes().lower()
    dot = sample.find(b".")
    e_at = sample.find(b"e")
    end_mantissa = e_at if e_at >= 0 else length
    none = np.zeros(k, dtype=bool)
    if dot > end_mantissa:
        return np.empty(k), none, none
    columns = [j for j in range(negative, end_mantissa) if j != dot]
    if not columns:
        return np.empty(k), none, none
    # more than 15 digits (float64's repr writes up to 17): the layout is still checked, and the
    # rows that have it are numbers, but not exact by the fast path (for strtod)
    long_mantissa = len(columns) > 15
    ok = np.ones(k, dtype=bool)
    if dot >= 0:
        ok &= chars[:, dot] == 46
    if e_at >= 0:
        ok &= (chars[:, e_at] | np.uint8(0x20)) == ord("e")
    digits = chars[:, columns]
    digits -= np.uint8(48)
    if (digits >= 10).any():
        ok &= (digits < 10).all(axis=1)
    if long_mantissa:
        if e_at >= 0:
            ok &= _exponent_ok(chars[:, e_at + 1 :])
        return np.empty(k), ok, np.zeros(k, dtype=bool)
    mantissa = digits[:, 0].astype(np.float64)
    for column in range(1, len(columns)):  # below 10**15 < 2**53: exact
        mantissa *= 10.0
        mantissa += digits[:, column]
    shift = -(end_mantissa - dot - 1 if dot >= 0 else 0)
    if e_at >= 0:
        exponent_chars = chars[:, e_at + 1 :]
        if exponent_chars.shape[1] == 0 or exponent_chars.shape[1] > 5:
            return np.empty(k), none, none
        sign = exponent_chars[:, 0]
        signed = (sign == 43) | (sign == 45)
        exponent_digits = exponent_chars - np.uint8(48)
        exponent_digits[:, 0][signed] = 0
        if (exponent_digits >= 10).any():
            ok &= (exponent_digits < 10).all(axis=1)
        if exponent_chars.shape[1] == 1:
            ok &= ~signed
        exponent = np.zeros(k, dtype=np.int64)
        for column in range(exponent_digits.shape[1]):
            exponent *= 10
            exponent += exponent_digits[:, column]
        np.negative(exponent, out=exponent, where=sign == 45)
        exponent += shift
        magnitude = np.abs(exponent)
        exact = magnitude <= 22
        scale = _POW10[np.minimum(magnitude, 22)]
        numbers = np.multiply(mantissa, scale, out=mantissa, where=exponent >= 0)
        np.divide(mantissa, scale, out=numbers, where=exponent < 0)
    elif shift >= -22:
        numbers = mantissa / _POW10[-shift] if shift else mantissa
        exact = np.ones(k, dtype=bool)
    else:
        return np.empty(k), ok, np.zeros(k, dtype=bool)
    if negative:
        np.negative(numbers, out=numbers)
    return numbers, ok, exact


def _parse_strtod(data: bytes, starts, ends, values: np.ndarray, rows: np.ndarray) -> int | None:
    """Parse the tokens ``rows`` with numpy's ``strtod`` into ``values``; the first row (index
    into ``values``) that is not a number, or ``None``."""
    tokens = [data[a:b] for a, b in zip(starts.tolist(), ends.tolist())]
    match = _NUMBER.fullmatch  # what a number is (strtod alone would take 1_000 too)
    for row, token in zip(rows.tolist(), tokens):
        if match(token) is None:
            return row
    values[rows] = np.array(tokens, dtype=np.bytes_).astype(np.float64)
    return None


_NUMBER = re.compile(rb"[+-]?(?:\d+\.?\d*|\.\d+)(?:e[+-]?\d+)?|[+-]?(?:nan|inf|infinity)", re.I)


def _parse_ascii_stl_careful(path: Path, data: bytes) -> MeshData:
    """Token by token (Python), the same grammar as the vectorised parser: accepts what it
    missed, or refuses with the line and the cause."""
    if (bad := _NOT_TEXT.search(data)) is not None:
        raise MeshtumbleError(
            f"{path}: malformed ASCII STL: binary byte 0x{data[bad.start()]:02x} at line "
            f"{_line_of(data, bad.start())} (is it a truncated binary STL?)"
        )
    starts, ends, _ = _ascii_tokens(data)
    classes = _classify(data, starts, ends)
    markers = np.flatnonzero((classes == _SOLID) | (classes == _ENDSOLID)).tolist()
    names = _name_tokens(data, markers, starts, ends)
    name_of = {t for tokens in names.values() for t in tokens}
    classes, starts, ends = classes.tobytes(), starts.tolist(), ends.tolist()  # fast to index
    keyword = {code: word.decode() for word, code in _KEYWORDS.items()}

    def fail(token: int | None, message: str):
        where = f"line {_line_of(data, int(starts[token]))}" if token is not None else "end of file"
        raise MeshtumbleError(f"{path}: malformed ASCII STL at {where}: {message}")

    def shown(token: int) -> str:
        text = data[starts[token] : ends[token]].decode("utf-8", "replace")
        return repr(text if len(text) <= 40 else text[:37] + "...")

    tokens = [t for t in range(len(classes)) if t not in name_of] if name_of else range(len(classes))
    coordinates: list[float] = []
    body_names: list[str] = []
    body_starts: list[int] = []
    facets = 0
    inside = False
    any_marker = bool(names)
    i = 0

    def expect(code: int, context: str) -> None:
        nonlocal i
        if i >= len(tokens):
            fail(None, f"file ends inside a facet (expected '{keyword[code]}' {context})")
        t = tokens[i]
        if classes[t] != code:
            fail(t, f"expected '{keyword[code]}' {context}, found {shown(t)}")
        i += 1

    def number(context: str, keep: bool) -> None:
        nonlocal i
        if i >= len(tokens):
            fail(None, f"file ends inside a facet (expected a number {context})")
        t = tokens[i]
        text = data[starts[t] : ends[t]]
        if keep and classes[t] != _OTHER:
            fail(t, f"expected a number {context}, found {shown(t)}")
        if keep:
            if _NUMBER.fullmatch(text) is None:
                fail(t, f"{shown(t)} is not a number ({context})")
            coordinates.append(float(text))
        i += 1

    while i < len(tokens):
        t = tokens[i]
        code = classes[t]
        if code == _SOLID:
            body_names.append(_name_text(data, starts, ends, names[t]))
            body_starts.append(facets)
            inside = True
            i += 1
        elif code == _ENDSOLID:
            if not inside:
                fail(t, "'endsolid' without a 'solid' before it")
            inside = False
            i += 1
        elif code == _FACET:
            if any_marker and not inside:
                fail(t, "facet outside a 'solid' ... 'endsolid' block")
            facet_token = t
            i += 1
            expect(_NORMAL, "after 'facet'")
            for axis in "xyz":  # any token: normals are not used (nor parsed)
                number(f"for the normal's {axis}", keep=False)
            expect(_OUTER, "after the facet normal")
            expect(_LOOP, "after 'outer'")
            vertices = 0
            while i < len(tokens) and classes[tokens[i]] == _VERTEX:
                vertices += 1
                i += 1
                for axis in "xyz":
                    number(f"for vertex {vertices}'s {axis}", keep=vertices <= 3)
            if vertices != 3:
                line = _line_of(data, int(starts[facet_token]))
                if i < len(tokens) and classes[tokens[i]] != _ENDLOOP:
                    fail(
                        tokens[i],
                        f"expected 'vertex' or 'endloop' in the facet of line {line}, found {shown(tokens[i])}",
                    )
                raise MeshtumbleError(
                    f"{path}: malformed ASCII STL: facet with {vertices} vertices at line {line} "
                    f"(only triangles are allowed)"
                )
            expect(_ENDLOOP, "after the third vertex")
            expect(_ENDFACET, "after 'endloop'")
            facets += 1
        else:
            fail(t, f"expected 'solid', 'facet' or 'endsolid', found {shown(t)}")
    if facets == 0 and not any_marker:
        raise MeshtumbleError(f"{path}: not an STL: text without 'solid' or 'facet'")
    triangles = np.array(coordinates, dtype=np.float64).reshape(-1, 3, 3)
    body = None
    if len(body_starts) > 1:
        body = np.repeat(np.arange(len(body_starts)), np.diff(np.append(body_starts, facets)))
    return _finish(path, triangles, None, body_names, body)


def _line_of(data: bytes, offset: int) -> int:
    """1-based line number of byte ``offset`` (LF, CRLF or lone-CR line endings)."""
    head = data[:offset]
    return head.count(b"\n") + 1 if b"\n" in data else head.count(b"\r") + 1


# ------------------------------------------------------------------------------------------
# OBJ


def read_obj(path: str | os.PathLike) -> MeshData:
    """Read a Wavefront OBJ: ``v`` and ``f`` statements, natively and vectorised (trimesh
    resolves relative indices against the final vertex count, not the count at the face, and so
    gets ``f -3 -2 -1`` wrong when vertices follow).

    * ``v x y z [w]`` (extra values such as vertex colours ignored), float64;
    * ``f`` with ``i``, ``i/t``, ``i//n`` or ``i/t/n`` corners, 1-based, or negative: relative
      to the vertices read so far (``-1`` the last one);
    * polygons fan-triangulated (``a b c d`` gives ``a b c``, ``a c d``), winding kept;
    * ``o`` and ``g`` name the bodies that follow (the same name again continues its body);
    * a line ending in ``\\`` continues on the next; faces of fewer than 3 corners are
      ignored, with a warning;
    * other statements (``vt``, ``vn``, ``usemtl``, ``s``, ``l``, ``p``, ...) ignored.

    Parameters
    ----------
    path : str or path-like

    Returns
    -------
    MeshData
        ``triangles`` (n, 3, 3) float64, file unit; ``unit=None``; bodies from ``o``/``g``.
    """
    path = Path(path)
    data = _read_bytes(path)
    if b"\0" in data:
        raise MeshtumbleError(f"{path}: not an OBJ: binary data")
    if data.startswith(_BOM):  # a UTF-8 byte-order mark: blanked (offsets, lines unchanged)
        data = b"   " + data[3:]
    if b"#" in data:  # comments, whole lines or after a statement ("f 1 2 3 # lid"): blanked
        data = _OBJ_COMMENT.sub(lambda m: b" " * len(m.group()), data)
    if b"\\" in data:  # line continuations: line by line
        parsed = _obj_by_lines(path, data)
    else:
        parsed = _obj_by_tokens(path, data)
    return _obj_assemble(path, *parsed)


#: an OBJ comment: from ``#`` to the end of its line
_OBJ_COMMENT = re.compile(rb"#[^\r\n]*")


def _obj_by_tokens(path: Path, data: bytes):
    """The vectorised OBJ parser: tokens by numpy (:func:`_ascii_tokens`), statements by the
    first token of each line, coordinates and indices by :func:`_parse_numbers`."""
    text = np.frombuffer(data, dtype=np.uint8)
    starts, ends, is_text = _ascii_tokens(data)
    if not is_text:
        raise MeshtumbleError(f"{path}: not an OBJ: binary data")
    newline = 10 if b"\n" in data or b"\r" not in data else 13  # old Mac files: CR only
    breaks = np.flatnonzero(text == newline)
    line_of = np.searchsorted(breaks, starts)  # 0-based line of each token
    count = len(starts)
    if count == 0:
        return (
            np.empty((0, 3)),
            np.empty(0, np.int64),
            np.empty(0, np.int64),
            np.empty(0, np.int64),
            np.empty(0, np.int64),
            np.empty(0, np.int64),
            [],
            0,
        )
    is_first = np.empty(count, dtype=bool)
    is_first[0] = True
    np.not_equal(line_of[1:], line_of[:-1], out=is_first[1:])
    firsts = np.flatnonzero(is_first)
    per_line = np.diff(np.append(firsts, count))
    one = (ends[firsts] - starts[firsts]) == 1
    head = text[starts[firsts]]
    vertex = one & (head == ord("v"))
    face = one & (head == ord("f"))
    group = one & ((head == ord("o")) | (head == ord("g"))) & (per_line > 1)
    # vertices: the 3 tokens after 'v'
    v_first, v_count = firsts[vertex], per_line[vertex]
    if (v_count < 4).any():
        at = int(np.flatnonzero(v_count < 4)[0])
        raise MeshtumbleError(
            f"{path}: malformed OBJ at line {int(line_of[v_first[at]]) + 1}: a "
            f"vertex with {int(v_count[at]) - 1} coordinates"
        )
    coordinate = (v_first[:, None] + np.arange(1, 4)).ravel()
    values, bad = _parse_numbers(data, starts[coordinate], ends[coordinate])
    if bad is not None:
        token = int(coordinate[bad])
        raise MeshtumbleError(
            f"{path}: malformed OBJ at line {int(line_of[token]) + 1}: "
            f"{_shown(data, starts[token], ends[token])} is not a number"
        )
    vertices = values.reshape(-1, 3)
    # faces: the corner tokens after 'f'; their vertex index is what comes before any '/'
    f_first, f_count = firsts[face], per_line[face] - 1
    short = f_count < 3
    short_faces = int(np.count_nonzero(short))
    f_first, sizes = f_first[~short], f_count[~short].astype(np.int64)
    face_line = line_of[f_first]
    offsets = np.cumsum(sizes) - sizes
    corner = np.repeat(f_first + 1 - offsets, sizes) + np.arange(int(sizes.sum()))
    indices = _obj_corner_indices(path, data, text, starts[corner], ends[corner], line_of[corner])
    # vertices before each face (for relative indices); the body of each face
    vertex_lines = line_of[v_first]
    face_base = np.searchsorted(vertex_lines, face_line)
    g_first = firsts[group]
    bodies: dict[str, int] = {}
    group_body = []
    face_group = np.searchsorted(line_of[g_first], face_line) - 1  # -1: before any o/g
    if (face_group < 0).any():
        bodies[""] = 0
    for first, n in zip(g_first.tolist(), per_line[group].tolist()):
        name = " ".join(data[starts[t] : ends[t]].decode("utf-8", "replace") for t in range(first + 1, first + n))
        group_body.append(bodies.setdefault(name, len(bodies)))
    lookup = np.array(group_body + [bodies.get("", -1)], dtype=np.int64)
    face_body = lookup[face_group]  # index -1: the last entry, the unnamed body
    names = [name for name, _ in sorted(bodies.items(), key=lambda item: item[1])]
    return vertices, indices, sizes, face_line + 1, face_base, face_body, names, short_faces


def _shown(data: bytes, start, end) -> str:
    text = data[int(start) : int(end)].decode("utf-8", "replace")
    return repr(text if len(text) <= 40 else text[:37] + "...")


def _obj_corner_indices(path, data, text, starts, ends, lines) -> np.ndarray:
    """The vertex index (k,) int64 of each face corner token ``i``, ``i/t``, ``i//n``, ``i/t/n``."""
    if len(starts) == 0:
        return np.empty(0, dtype=np.int64)
    width = int(min((ends - starts).max(), 24))
    chars = _window_keys(text, starts, width)
    chars[np.arange(width) >= (ends - starts)[:, None]] = 0
    slash = chars == ord("/")
    has = slash.any(axis=1)
    stop = np.where(has, starts + slash.argmax(axis=1), ends)
    digit = (chars >= ord("0")) & (chars <= ord("9"))
    sign = (chars[:, 0] == ord("-")) | (chars[:, 0] == ord("+"))
    inside = np.arange(width) < (stop - starts)[:, None]
    ok = (digit | ~inside).all(axis=1) | (sign & (digit | ~inside)[:, 1:].all(axis=1))
    ok &= (stop - starts) > sign  # at least one digit
    values, bad = _parse_numbers(data, starts, stop) if ok.all() else (None, int(np.flatnonzero(~ok)[0]))
    if bad is not None:
        raise MeshtumbleError(
            f"{path}: malformed OBJ at line {int(lines[bad]) + 1}: face corner "
            f"{_shown(data, starts[bad], ends[bad])} is not a vertex index"
        )
    return values.astype(np.int64)


def _obj_by_lines(path: Path, data: bytes):
    """The line-by-line OBJ parser (Python), for files with line continuations."""
    vertex_lines: list[bytes] = []
    vertex_numbers: list[int] = []
    face_tokens: list[bytes] = []
    face_sizes: list[int] = []
    face_lines: list[int] = []
    face_base: list[int] = []
    face_body: list[int] = []
    bodies: dict[str, int] = {}
    body = -1
    short_faces = 0
    for number, line in _obj_lines(data):
        line = line.lstrip()
        head = line[:2]
        if head == b"v " or head == b"v\t":
            vertex_lines.append(line)
            vertex_numbers.append(number)
        elif head == b"f " or head == b"f\t":
            corners = line.split()[1:]
            if len(corners) < 3:  # no area: nothing to integrate (trimesh skips them too)
                short_faces += 1
                continue
            face_tokens.extend(corners)
            face_sizes.append(len(corners))
            face_lines.append(number)
            face_base.append(len(vertex_lines))
            if body < 0:
                body = bodies.setdefault("", len(bodies))
            face_body.append(body)
        elif head in (b"o ", b"g ", b"o\t", b"g\t"):
            name = " ".join(line[2:].decode("utf-8", "replace").split())
            if name:
                body = bodies.setdefault(name, len(bodies))
    vertices = _obj_vertices(path, vertex_lines, vertex_numbers)
    sizes = np.array(face_sizes, dtype=np.int64)
    indices = _obj_indices(path, face_tokens, sizes, face_lines) if face_sizes else np.empty(0, np.int64)
    names = [name for name, _ in sorted(bodies.items(), key=lambda item: item[1])]
    return (
        vertices,
        indices,
        sizes,
        np.array(face_lines, dtype=np.int64),
        np.array(face_base, dtype=np.int64),
        np.array(face_body, dtype=np.int64),
        names,
        short_faces,
    )


def _obj_assemble(path, vertices, indices, sizes, face_lines, face_base, face_body, names, short_faces):
    """Resolve (relative) indices, fan-triangulate, and gather the corners (n, 3, 3) float64."""
    notes = [f"ignored {_plural(short_faces, 'face')} of fewer than 3 corners"] if short_faces else []
    if len(sizes) == 0:
        return _finish(path, np.empty((0, 3, 3)), None, warnings_=notes)
    base = np.repeat(face_base, sizes)
    resolved = np.where(indices < 0, base + indices, indices - 1)
    bad = (indices == 0) | (resolved < 0) | (resolved >= len(vertices))
    if bad.any():
        at = int(np.flatnonzero(bad)[0])
        face = int(np.searchsorted(np.cumsum(sizes), at, side="right"))
        raise MeshtumbleError(
            f"{path}: malformed OBJ at line {int(face_lines[face])}: vertex index {int(indices[at])} "
            f"out of range ({int(face_base[face])} vertices defined before this face, "
            f"{len(vertices)} in all)"
        )
    # fan triangulation: polygon (c0 .. ck-1) -> (c0, ci, ci+1) for i = 1 .. k-2
    per_face = sizes - 2
    first = np.cumsum(sizes) - sizes
    if (per_face == 1).all():
        corners = resolved.reshape(-1, 3)
    else:
        face_of = np.repeat(np.arange(len(sizes)), per_face)
        step = np.arange(int(per_face.sum())) - np.repeat(np.cumsum(per_face) - per_face, per_face) + 1
        a = first[face_of]
        corners = np.stack([resolved[a], resolved[a + step], resolved[a + step + 1]], axis=1)
    body_of = np.repeat(face_body, per_face)
    return _finish(path, vertices[corners], None, names, body_of, notes)


def _obj_lines(data: bytes):
    """(1-based line number, line) of OBJ text; a line ending in a backslash continues on the
    next (numbered by its first line)."""
    lines = data.splitlines()
    if b"\\" not in data:
        yield from enumerate(lines, 1)
        return
    pending, first = b"", 0
    for number, line in enumerate(lines, 1):
        stripped = line.rstrip()
        if stripped.endswith(b"\\"):
            if not pending:
                first = number
            pending += stripped[:-1] + b" "
            continue
        if pending:
            yield first, pending + line
            pending = b""
        else:
            yield number, line
    if pending:
        yield first, pending


def _obj_vertices(path: Path, lines: list[bytes], numbers: list[int]) -> np.ndarray:
    """(V, 3) float64 coordinates of ``v`` lines (their first three numbers)."""
    if not lines:
        return np.empty((0, 3))
    text = b"\n".join(line[2:] for line in lines)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            flat = np.fromstring(text, dtype=np.float64, sep=" ")
    except (ValueError, DeprecationWarning):
        flat = None
    if flat is not None and len(flat) == 3 * len(lines):
        return flat.reshape(-1, 3)
    rows = []
    for line, number in zip(lines, numbers):  # extra values (w, colours) or a bad number
        parts = line.split()[1:4]
        if len(parts) < 3:
            raise MeshtumbleError(f"{path}: malformed OBJ at line {number}: a vertex with {len(parts)} coordinates")
        rows.append(parts)
    try:
        return np.array(rows, dtype=np.bytes_).astype(np.float64)
    except ValueError:
        for parts, number in zip(rows, numbers):
            for part in parts:
                if _NUMBER.fullmatch(part) is None:
                    raise MeshtumbleError(
                        f"{path}: malformed OBJ at line {number}: {part.decode('utf-8', 'replace')!r} is not a number"
                    ) from None
        raise


def _obj_indices(path: Path, tokens: list[bytes], sizes: np.ndarray, lines: list[int]) -> np.ndarray:
    """Vertex index (k,) int64 of each face corner token (``i``, ``i/t``, ``i//n``, ``i/t/n``)."""
    joined = b" ".join(tokens)
    if b"/" in joined:
        joined = re.sub(rb"/\S*", b"", joined)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            indices = np.fromstring(joined, dtype=np.int64, sep=" ")
    except (ValueError, DeprecationWarning):
        indices = None
    if indices is not None and len(indices) == len(tokens):
        return indices
    ends = np.cumsum(sizes)
    for at, token in enumerate(tokens):
        head = token.split(b"/", 1)[0]
        if re.fullmatch(rb"[+-]?\d+", head) is None:
            face = int(np.searchsorted(ends, at, side="right"))
            raise MeshtumbleError(
                f"{path}: malformed OBJ at line {lines[face]}: face corner "
                f"{token.decode('utf-8', 'replace')!r} is not a vertex index"
            )
    raise MeshtumbleError(f"{path}: malformed OBJ: unreadable face indices")


# ------------------------------------------------------------------------------------------
# 3MF

#: 3MF ``<model unit>`` -> a key of :data:`meshtumble.units.LENGTH_M`
THREEMF_UNITS = {"micron": "um", "millimeter": "mm", "centimeter": "cm", "inch": "in", "foot": "ft", "meter": "m"}
#: refused before anything is decompressed: more than this in all (declared sizes) ...
ZIP_MAX_BYTES = 2 << 30
#: ... or a member that expands more than this many times
ZIP_MAX_RATIO = 1000
#: bytes of memory reading a 3MF takes per byte its members expand to (the XML text, its parse)
ZIP_MEMORY_FACTOR = 3
_MAX_DEPTH = 32
_MODEL_RELATIONSHIP = "http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"
_PRODUCTION_PATH = "{http://schemas.microsoft.com/3dmanufacturing/production/2015/06}path"


def read_3mf(path: str | os.PathLike) -> MeshData:
    """Read a 3MF package (core specification; production-extension ``p:path`` components).

    * ``unit`` of ``<model>`` (micron, millimeter, centimeter, inch, foot, meter; millimeter
      when absent, by the specification) is :attr:`MeshData.unit`;
    * each ``<build><item>`` places its object with the item's ``transform``; components are
      placed by theirs, composed (3MF's row-vector 3×4 matrices); a transform that mirrors
      (negative determinant) has its triangles' winding reversed, so they still face out;
    * one body per build item, named by its object's ``name`` (else ``"object <id>"``); items
      whose object is not of type ``model`` (supports, surfaces, other) are left out, with a
      warning;
    * a zip bomb is refused before anything is decompressed: members whose declared
      uncompressed sizes add up to more than :data:`ZIP_MAX_BYTES`, or one that expands more
      than :data:`ZIP_MAX_RATIO` times (and reading never goes past a declared size).

    Parameters
    ----------
    path : str or path-like

    Returns
    -------
    MeshData
        ``triangles`` (n, 3, 3) float64 in the model's unit; ``unit`` from ``<model unit>``.
    """
    path = Path(path)
    try:
        archive = zipfile.ZipFile(path)
    except (zipfile.BadZipFile, OSError, EOFError, ValueError) as exc:
        raise MeshtumbleError(f"{path}: not a 3MF (zip) package: {_first_line(exc)}") from None
    with archive:
        _refuse_zip_bomb(path, archive)
        try:
            return _read_3mf_package(path, archive)
        except MeshtumbleError:
            raise
        except Exception as exc:  # zlib, XML and zip errors of a damaged package
            raise MeshtumbleError(f"{path}: cannot read as 3MF: {_first_line(exc)}") from None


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
    from .options import check_memory  # and within the memory there is (before inflating)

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
    pieces, names, bodies = [], [], []
    ignored: dict[str, int] = {}
    for part, object_id, transform in items:
        body = len(names)
        found = _object(path, archive, members, parts, part, object_id)
        if found.kind != "model":  # support, solidsupport, surface, other
            ignored[found.kind] = ignored.get(found.kind, 0) + 1
            continue
        names.append(found.name or f"object {object_id}")
        for corners in _place(path, archive, members, parts, part, object_id, transform, 0):
            pieces.append(corners)
            bodies.append(np.full(len(corners), body, dtype=np.int64))
    notes = [
        f"ignored {_plural(count, 'build item')} of type {kind!r} (not part of the solid)"
        for kind, count in sorted(ignored.items())
    ]
    if not pieces:
        return _finish(path, np.empty((0, 3, 3)), unit, warnings_=notes)
    return _finish(path, np.concatenate(pieces), unit, names, np.concatenate(bodies), notes)


def _xml_parser():
    from lxml import etree

    return etree.XMLParser(resolve_entities=False, no_network=True, huge_tree=True)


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
    ``<model unit>`` and the build items ``[(part, object id, (4, 4) transform)]``."""
    from lxml import etree

    objects: dict[str, _Object3MF] = {}
    parts[part] = objects
    unit = None
    items = []
    with archive.open(members[part]) as stream:
        context = etree.iterparse(
            stream, events=("start", "end"), resolve_entities=False, no_network=True, huge_tree=True
        )
        for event, element in context:
            tag = element.tag.rsplit("}", 1)[-1]
            if event == "start":
                if tag == "model":
                    unit = element.get("unit")
                continue
            if tag == "object":
                object_id = element.get("id")
                found = _Object3MF(element.get("name"), (element.get("type") or "model").lower())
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
                element.clear()
            elif tag == "item" and build:
                item_part = (element.get(_PRODUCTION_PATH) or "").strip("/").lower() or part
                items.append((item_part, element.get("objectid"), _transform(path, element.get("transform"))))
    return unit, items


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
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            xyz = np.fromstring(coordinates, dtype=np.float64, sep=" ") if coordinates else np.empty(0)
            faces = np.fromstring(corners, dtype=np.int64, sep=" ") if corners else np.empty(0, np.int64)
    except (ValueError, DeprecationWarning):
        raise MeshtumbleError(f"{path}: malformed 3MF mesh: a coordinate or index is not a number") from None
    xyz, faces = xyz.reshape(-1, 3), faces.reshape(-1, 3)
    if len(faces) and (faces.min() < 0 or faces.max() >= len(xyz)):
        raise MeshtumbleError(f"{path}: malformed 3MF mesh: triangle vertex index out of range ({len(xyz)} vertices)")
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
    if found.vertices is not None and len(found.faces):
        placed = found.vertices @ transform[:3, :3] + transform[3, :3]
        faces = found.faces
        if np.linalg.det(transform[:3, :3]) < 0:
            faces = faces[:, [0, 2, 1]]
        yield placed[faces]
    for child_part, child_id, child_transform in found.components or ():
        yield from _place(path, archive, members, parts, child_part, child_id, child_transform @ transform, depth + 1)


# ------------------------------------------------------------------------------------------
# glTF / GLB, PLY, OFF: through trimesh

_GLTF_TRIANGLE_MODES = (4, 5)  # TRIANGLES, TRIANGLE_STRIP (trimesh reads both)
_GLTF_MODE_NAMES = {0: "points", 1: "lines", 2: "line loop", 3: "line strip", 6: "triangle fan"}


def read_gltf(path: str | os.PathLike) -> MeshData:
    """Read a glTF 2.0 file (``.glb`` binary or ``.gltf`` with its buffers) through trimesh.

    * ``unit`` is ``"m"``: glTF lengths are metres by the specification;
    * every node's global transform (translation, rotation, scale, matrix) is applied; a
      transform that mirrors reverses the winding (as the specification says), so triangles
      still face out;
    * one body per node that holds a mesh, named by the node (trimesh makes names unique);
    * primitives that are not triangles (points, lines, fans) are ignored, with a warning.

    Parameters
    ----------
    path : str or path-like

    Returns
    -------
    MeshData
        ``triangles`` (n, 3, 3) float64, metres.
    """
    path = Path(path)
    skipped = _gltf_skipped_primitives(path)
    pieces, names, warnings_ = _scene_triangles(path, path.suffix.lower().lstrip("."))
    if skipped:
        kinds = ", ".join(f"{count} {kind}" for kind, count in sorted(skipped.items()))
        warnings_.append(
            f"ignored {_plural(sum(skipped.values()), 'primitive')} that "
            f"{'is' if sum(skipped.values()) == 1 else 'are'} not triangles ({kinds})"
        )
    return _pieces(path, pieces, names, "m", warnings_)


def read_ply_off(path: str | os.PathLike) -> MeshData:
    """Read a PLY (ASCII or binary) or OFF file through trimesh (``process=False``: the file's
    vertices and faces as they are; polygons triangulated by trimesh).

    Parameters
    ----------
    path : str or path-like

    Returns
    -------
    MeshData
        ``triangles`` (n, 3, 3) float64, file unit; ``unit=None``.
    """
    path = Path(path)
    pieces, names, warnings_ = _scene_triangles(path, path.suffix.lower().lstrip("."))
    return _pieces(path, pieces, names, None, warnings_)


def _pieces(path, pieces, names, unit, warnings_) -> MeshData:
    if not pieces:
        return _finish(path, np.empty((0, 3, 3)), unit, warnings_=warnings_)
    body = np.concatenate([np.full(len(p), i, dtype=np.int64) for i, p in enumerate(pieces)])
    return _finish(path, np.concatenate(pieces), unit, names, body, warnings_)


def _import_trimesh():
    """trimesh, imported quietly (it logs at import time)."""
    with _quiet():
        import trimesh
    return trimesh


def _load_trimesh(path: Path, file_type: str):
    trimesh = _import_trimesh()
    with _quiet():
        try:
            return trimesh.load(str(path), file_type=file_type, process=False)
        except FileNotFoundError as exc:  # a .gltf's buffer or image file
            missing = exc.filename or (exc.args[0] if exc.args else "?")
            raise MeshtumbleError(
                f"{path}: cannot read as {file_type.upper()}: the file {missing!r} it refers to is missing"
            ) from None
        except Exception as exc:  # a third-party parser: any failure means "cannot read this file"
            raise MeshtumbleError(f"{path}: cannot read as {file_type.upper()}: {_first_line(exc)}") from None


def _scene_triangles(path: Path, file_type: str):
    """Triangle corners (n_i, 3, 3) float64 per mesh node of what trimesh loads, each placed by
    its node's global transform; the node names; warnings (geometry that is not triangles)."""
    trimesh = _import_trimesh()

    loaded = _load_trimesh(path, file_type)
    warnings_: list[str] = []
    if isinstance(loaded, trimesh.Trimesh):
        return [_corners(loaded, np.eye(4))], [path.stem], warnings_
    if not isinstance(loaded, trimesh.Scene):
        return [], [], [f"no triangles: trimesh read a {type(loaded).__name__}"]
    pieces, names = [], []
    other = 0
    for node in loaded.graph.nodes_geometry:
        transform, geometry = loaded.graph[node]
        mesh = loaded.geometry.get(geometry)
        if not isinstance(mesh, trimesh.Trimesh):
            other += 1
            continue
        if len(mesh.faces) == 0:
            continue
        pieces.append(_corners(mesh, np.asarray(transform, dtype=np.float64)))
        names.append(str(node))
    if other and file_type not in ("glb", "gltf"):  # glTF counts its own, by primitive
        warnings_.append(f"ignored {_plural(other, 'node')} that hold no triangles")
    return pieces, names, warnings_


def _corners(mesh, transform: np.ndarray) -> np.ndarray:
    """(F, 3, 3) float64 corners of a trimesh mesh placed by a (4, 4) column-vector transform;
    winding reversed if the transform mirrors."""
    vertices = np.asarray(mesh.vertices, dtype=np.float64)
    faces = np.asarray(mesh.faces, dtype=np.int64)
    if not np.array_equal(transform, np.eye(4)):
        with np.errstate(invalid="ignore", over="ignore"):  # non-finite corners: refused later
            vertices = vertices @ transform[:3, :3].T + transform[:3, 3]
        if np.linalg.det(transform[:3, :3]) < 0:
            faces = faces[:, [0, 2, 1]]
    return vertices[faces]


#: glTF extensions that compress mesh data, which trimesh (and so meshtumble) does not decode
_GLTF_COMPRESSION = frozenset({"KHR_draco_mesh_compression", "EXT_meshopt_compression"})


def _gltf_skipped_primitives(path: Path) -> dict[str, int]:
    """Primitives of a glTF's meshes that are not triangles, counted by kind (from its JSON).

    Refuses a file whose meshes are compressed (:data:`_GLTF_COMPRESSION`): read without
    decoding, they would give empty or wrong triangles."""
    import json

    try:
        with open(path, "rb") as stream:
            head = stream.read(20)
            if head[:4] == b"glTF" and len(head) == 20:
                length, kind = struct.unpack("<I4s", head[12:20])
                if kind != b"JSON":
                    return {}
                document = json.loads(stream.read(length))
            elif head[:4] == b"glTF":
                return {}
            else:
                document = json.loads(head + stream.read())
    except (OSError, ValueError, RecursionError):
        return {}  # trimesh will say what is wrong
    used = document.get("extensionsUsed", []) if isinstance(document, dict) else []
    compressed = sorted(_GLTF_COMPRESSION & set(used if isinstance(used, list) else []))
    if compressed:
        raise MeshtumbleError(
            f"{path}: its meshes are compressed ({', '.join(compressed)}), which "
            f"meshtumble cannot decode; export the glTF without mesh compression"
        )
    skipped: dict[str, int] = {}
    meshes = document.get("meshes", []) if isinstance(document, dict) else []
    for mesh in meshes if isinstance(meshes, list) else []:
        for primitive in mesh.get("primitives", []) if isinstance(mesh, dict) else []:
            mode = primitive.get("mode", 4) if isinstance(primitive, dict) else 4
            if mode not in _GLTF_TRIANGLE_MODES:
                kind = _GLTF_MODE_NAMES.get(mode, f"mode {mode}")
                skipped[kind] = skipped.get(kind, 0) + 1
    return skipped


register(".stl", read_stl)
register(".obj", read_obj)
register(".3mf", read_3mf)
register([".glb", ".gltf"], read_gltf)
register([".ply", ".off"], read_ply_off)
