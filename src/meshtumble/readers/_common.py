"""What every reader shares: :class:`MeshData`, the regular-file check, and the small helpers that
give each reader's result its invariants and each refusal its one line."""

from __future__ import annotations

import dataclasses
import os
import re
import stat
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..core.brep import BrepSummary
from ..core.mesh import placed_corners
from ..errors import MeshtumbleError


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
    body_transforms : tuple of (4, 4) float64 arrays
        The placement of each body in the file (3MF build-item transforms, glTF nodes' global
        transforms), acting on column vectors, translation in the file's unit; already applied to
        ``triangles``. Empty when the format places nothing (OBJ, STL) or there are no bodies.
    warnings : tuple of str
        Sentences for the user about what was read past or repaired.
    brep : tuple of BrepSummary
        For a B-rep file (STEP, IGES, BREP): the exact integrals of each body (of the whole file
        when it has no bodies), in the file's unit, and how they and the triangles were made;
        empty for a mesh file.
    body_colors : tuple of (tuple of 3 float or None)
        An RGB color in [0, 1] for each body, where the file gives one (STEP, IGES); else empty.
    instances : (k, 4, 4) float64 array or None
        When given, the file is ``k`` rigid copies of ``triangles`` (then the product's, unplaced):
        body ``i`` is ``triangles`` at ``instances[i]`` (= ``body_transforms[i]``), and
        ``body_of_triangle`` is None. Only a reader asked for it (``instances=True``) returns
        this form; :func:`expanded` gives the whole soup.
    """

    triangles: np.ndarray
    unit: str | None
    body_names: tuple[str, ...] = ()
    body_of_triangle: np.ndarray | None = None
    warnings: tuple[str, ...] = ()
    body_transforms: tuple[np.ndarray, ...] = ()
    brep: tuple[BrepSummary, ...] = ()
    body_colors: tuple[tuple[float, float, float] | None, ...] = ()
    instances: np.ndarray | None = None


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


def finish(
    path: Path,
    triangles: np.ndarray,
    unit: str | None,
    names: list[str] | tuple[str, ...] = (),
    body: np.ndarray | None = None,
    warnings_: list[str] | tuple[str, ...] = (),
    *,
    zeros_done: bool = False,
    transforms: list[np.ndarray] | tuple[np.ndarray, ...] = (),
) -> MeshData:
    """A :class:`MeshData` with the invariants every reader promises (contiguous, no -0.0).

    Bodies are kept only when there are two or more of them; ``body`` (n,) indexes ``names``
    (and ``transforms``, one (4, 4) per name, when given). Names of bodies without a triangle are
    dropped (and ``body`` renumbered).
    """
    dtype = np.float32 if triangles.dtype == np.float32 else np.float64
    triangles = np.ascontiguousarray(triangles, dtype=dtype).reshape(-1, 3, 3)
    if not zeros_done:
        np.add(triangles, 0.0, out=triangles)  # -0.0 -> 0.0
    names = tuple(names)
    transforms = tuple(np.asarray(t, dtype=np.float64) for t in transforms)
    if body is not None and len(names) > 0:
        body = np.asarray(body, dtype=np.int64)
        used = np.unique(body)
        if len(used) != len(names):
            remap = np.full(len(names), -1, dtype=np.int64)
            remap[used] = np.arange(len(used))
            body = remap[body]
            names = tuple(names[i] for i in used)
            transforms = tuple(transforms[i] for i in used) if transforms else ()
    if body is None or len(names) < 2:
        names, body, transforms = (), None, ()
    return MeshData(triangles, unit, names, body, tuple(warnings_), transforms)


def finish_pieces(
    path: Path,
    pieces: list[np.ndarray],
    unit: str | None,
    names: list[str],
    warnings_: list[str],
    piece_body: list[int] | None = None,
    transforms: list[np.ndarray] | tuple[np.ndarray, ...] = (),
) -> MeshData:
    """:func:`finish` of triangle corners given as pieces (n_i, 3, 3), piece ``i`` in body
    ``piece_body[i]`` (default: body ``i``) of ``names`` (placed by ``transforms``, one per name)."""
    if not pieces:
        return finish(path, np.empty((0, 3, 3)), unit, warnings_=warnings_)
    bodies = range(len(pieces)) if piece_body is None else piece_body
    body = np.concatenate([np.full(len(p), b, dtype=np.int64) for p, b in zip(pieces, bodies)])
    return finish(path, np.concatenate(pieces), unit, names, body, warnings_, transforms=transforms)


def expanded(path: Path, data: MeshData) -> MeshData:
    """``data`` with its :attr:`~MeshData.instances` placed: the whole soup, one body per copy
    (``data`` itself when it has none)."""
    if data.instances is None:
        return data
    pieces = [placed_corners(data.triangles, placement) for placement in data.instances]
    whole = finish_pieces(
        path, pieces, data.unit, list(data.body_names), list(data.warnings), transforms=data.body_transforms
    )
    return dataclasses.replace(whole, brep=data.brep, body_colors=data.body_colors)


def bodies_from_starts(starts: list[int], total: int) -> np.ndarray | None:
    """Body (n,) int64 of each of ``total`` triangles when body ``i`` begins at triangle
    ``starts[i]``; ``None`` for fewer than two bodies."""
    if len(starts) < 2:
        return None
    return np.repeat(np.arange(len(starts)), np.diff(np.append(starts, total)))


def check_indices(path: Path, faces: np.ndarray, n_vertices: int, what: str = "triangle") -> None:
    """Refuse ``faces`` (F, 3) integer whose vertex indices are not all in ``[0, n_vertices)``:
    ``"<path>: malformed <format>: <what> vertex index <i> out of range (<n> vertices)"``."""
    if len(faces) == 0:
        return
    low, high = int(faces.min()), int(faces.max())
    if low >= 0 and high < n_vertices:
        return
    bad = low if low < 0 else high
    count = int(np.count_nonzero((faces < 0) | (faces >= n_vertices)))
    raise MeshtumbleError(
        f"{path}: malformed {path.suffix.lstrip('.').upper() or 'mesh'} file: {what} vertex index {bad} "
        f"out of range ({plural(n_vertices, 'vertex', 'vertices')}; {plural(count, 'index', 'indices')} out of range)"
    )


def place(path: Path, vertices: np.ndarray, faces: np.ndarray, linear: np.ndarray, offset: np.ndarray) -> np.ndarray:
    """Corners (F, 3, 3) float64 of ``faces`` (F, 3) of ``vertices`` (V, 3) moved to
    ``vertices @ linear + offset`` (``linear`` (3, 3) acting on row vectors); a ``linear`` that
    mirrors (negative determinant) reverses the winding, so the triangles still face out.
    Indices out of range are refused (:func:`check_indices`), naming ``path``."""
    check_indices(path, faces, len(vertices))
    if np.array_equal(linear, np.eye(3)) and not np.any(offset):
        placed = vertices
    else:
        with np.errstate(invalid="ignore", over="ignore"):  # non-finite corners: refused later
            placed = vertices @ linear + offset
    if np.linalg.det(linear) < 0:
        faces = faces[:, [0, 2, 1]]
    return placed[faces]


def file_size(path: Path) -> int:
    """The size of ``path`` in bytes, or a one-line refusal."""
    try:
        return path.stat().st_size
    except OSError as exc:
        raise MeshtumbleError(f"{path}: cannot read: {exc.strerror or exc}") from None


def read_bytes(path: Path) -> bytes:
    """The bytes of ``path``, or a one-line refusal."""
    try:
        return path.read_bytes()
    except OSError as exc:
        raise MeshtumbleError(f"{path}: cannot read: {exc.strerror or exc}") from None


#: a UTF-8 byte-order mark
BOM = b"\xef\xbb\xbf"


def blank_bom(data: bytes) -> bytes:
    """``data`` with a leading UTF-8 byte-order mark blanked (offsets, lines unchanged)."""
    return b"   " + data[3:] if data.startswith(BOM) else data


def fromstring(text: bytes | str, dtype) -> np.ndarray | None:
    """Whitespace-separated numbers of ``text`` as a (k,) array of ``dtype``; ``None`` if numpy
    finds anything that is not one (it would warn and stop)."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            return np.fromstring(text, dtype=dtype, sep=" ")
    except (ValueError, DeprecationWarning):
        return None


#: control characters that never appear in a text file (tab, LF, VT, FF, CR do)
NOT_TEXT = re.compile(rb"[\x00-\x08\x0e-\x1f\x7f]")

#: what a number is in a text mesh file (strtod alone would take ``1_000`` too)
NUMBER = re.compile(rb"[+-]?(?:\d+\.?\d*|\.\d+)(?:e[+-]?\d+)?|[+-]?(?:nan|inf|infinity)", re.I)


def shown(data: bytes, start, end) -> str:
    """The token ``data[start:end]`` as quoted in a refusal (cut at 40 characters)."""
    text = data[int(start) : int(end)].decode("utf-8", "replace")
    return repr(text if len(text) <= 40 else text[:37] + "...")


def line_of(data: bytes, offset: int) -> int:
    """1-based line number of byte ``offset`` (LF, CRLF or lone-CR line endings)."""
    head = data[:offset]
    return head.count(b"\n") + 1 if b"\n" in data else head.count(b"\r") + 1


def first_line(exc: BaseException) -> str:
    """The first line of an exception's message (its type's name if it has none)."""
    text = str(exc).strip()
    return text.splitlines()[0] if text else type(exc).__name__


def plural(count: int, word: str, plural: str | None = None) -> str:
    """``"1 face"``, ``"2 faces"``."""
    return f"{count} {word if count == 1 else (plural or word + 's')}"
