"""Wavefront OBJ: a vectorised parser (:func:`_by_tokens`) and a line by line one for files with
line continuations (:func:`_by_lines`); both give the same :class:`_Parsed` statements, which
:func:`_assemble` turns into triangles (relative indices resolved, polygons fan-triangulated,
``o`` objects, else ``g`` groups, as bodies)."""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ..errors import MeshtumbleError
from ._common import NUMBER, MeshData, blank_bom, finish, fromstring, plural, read_bytes, shown
from ._polygons import fan
from ._text import ascii_tokens, parse_numbers, window_keys


def read_obj(path: str | os.PathLike) -> MeshData:
    """Read a Wavefront OBJ: ``v`` and ``f`` statements, natively and vectorised (trimesh
    resolves relative indices against the final vertex count, not the count at the face, and so
    gets ``f -3 -2 -1`` wrong when vertices follow).

    * ``v x y z [w]`` (extra values such as vertex colors ignored), float64;
    * ``f`` with ``i``, ``i/t``, ``i//n`` or ``i/t/n`` corners, 1-based, or negative: relative
      to the vertices read so far (``-1`` the last one);
    * polygons fan-triangulated (``a b c d`` gives ``a b c``, ``a c d``), winding kept;
    * ``o`` names the body that follows (the same name again continues its body); ``g`` groups
      inside objects belong to their object (exporters write one per material), and are bodies
      only in a file with no ``o`` at all;
    * a line ending in ``\\`` continues on the next; faces of fewer than 3 corners are
      ignored, with a warning;
    * other statements (``vt``, ``vn``, ``usemtl``, ``s``, ``l``, ``p``, ...) ignored.

    Parameters
    ----------
    path : str or path-like
        A Wavefront ``.obj`` text file (materials and textures are not read).

    Returns
    -------
    MeshData
        ``triangles`` (n, 3, 3) float64, file unit; ``unit=None``; bodies from ``o`` (else ``g``).
    """
    path = Path(path)
    data = read_bytes(path)
    if b"\0" in data:
        raise MeshtumbleError(f"{path}: not an OBJ: binary data")
    data = blank_bom(data)
    if b"#" in data:  # comments, whole lines or after a statement ("f 1 2 3 # lid"): blanked
        data = _OBJ_COMMENT.sub(lambda m: b" " * len(m.group()), data)
    if b"\\" in data:  # line continuations: line by line
        parsed = _by_lines(path, data)
    else:
        parsed = _by_tokens(path, data)
    return _assemble(path, parsed)


#: an OBJ comment: from ``#`` to the end of its line
_OBJ_COMMENT = re.compile(rb"#[^\r\n]*")


class _Parsed(NamedTuple):
    """The statements of an OBJ file that make triangles."""

    vertices: np.ndarray  #: (V, 3) float64
    indices: np.ndarray  #: (k,) int64, each face's corners as written (1-based or negative)
    sizes: np.ndarray  #: (F,) int64 corners of each face (3 or more)
    face_lines: np.ndarray  #: (F,) int64 1-based line of each face
    face_base: np.ndarray  #: (F,) int64 vertices defined before each face
    face_body: np.ndarray  #: (F,) int64 index into ``names``
    names: list[str]
    short_faces: int  #: faces of fewer than 3 corners, left out


def _by_tokens(path: Path, data: bytes) -> _Parsed:
    """The vectorised OBJ parser: tokens by numpy (:func:`~meshtumble.readers._text.ascii_tokens`),
    statements by the first token of each line, coordinates and indices by
    :func:`~meshtumble.readers._text.parse_numbers`."""
    text = np.frombuffer(data, dtype=np.uint8)
    starts, ends, is_text = ascii_tokens(data)
    if not is_text:
        raise MeshtumbleError(f"{path}: not an OBJ: binary data")
    newline = 10 if b"\n" in data or b"\r" not in data else 13  # old Mac files: CR only
    breaks = np.flatnonzero(text == newline)
    line_of = np.searchsorted(breaks, starts)  # 0-based line of each token
    count = len(starts)
    if count == 0:
        none = np.empty(0, np.int64)
        return _Parsed(np.empty((0, 3)), none, none, none, none, none, [], 0)
    is_first = np.empty(count, dtype=bool)
    is_first[0] = True
    np.not_equal(line_of[1:], line_of[:-1], out=is_first[1:])
    firsts = np.flatnonzero(is_first)
    per_line = np.diff(np.append(firsts, count))
    one = (ends[firsts] - starts[firsts]) == 1
    head = text[starts[firsts]]
    vertex = one & (head == ord("v"))
    face = one & (head == ord("f"))
    named = per_line > 1
    objects = one & (head == ord("o")) & named
    # bodies are the o objects; g groups (an exporter's material groups) are bodies only in a file without any
    group = objects if objects.any() else one & (head == ord("g")) & named
    # vertices: the 3 tokens after 'v'
    v_first, v_count = firsts[vertex], per_line[vertex]
    if (v_count < 4).any():
        at = int(np.flatnonzero(v_count < 4)[0])
        raise MeshtumbleError(
            f"{path}: malformed OBJ at line {int(line_of[v_first[at]]) + 1}: a "
            f"vertex with {int(v_count[at]) - 1} coordinates"
        )
    coordinate = (v_first[:, None] + np.arange(1, 4)).ravel()
    values, bad = parse_numbers(data, starts[coordinate], ends[coordinate])
    if bad is not None:
        token = int(coordinate[bad])
        raise MeshtumbleError(
            f"{path}: malformed OBJ at line {int(line_of[token]) + 1}: "
            f"{shown(data, starts[token], ends[token])} is not a number"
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
    indices = _corner_indices(path, data, text, starts[corner], ends[corner], line_of[corner])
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
    return _Parsed(vertices, indices, sizes, face_line + 1, face_base, face_body, list(bodies), short_faces)


def _corner_indices(path, data, text, starts, ends, lines) -> np.ndarray:
    """The vertex index (k,) int64 of each face corner token ``i``, ``i/t``, ``i//n``, ``i/t/n``."""
    if len(starts) == 0:
        return np.empty(0, dtype=np.int64)
    width = int(min((ends - starts).max(), 24))
    chars = window_keys(text, starts, width)
    chars[np.arange(width) >= (ends - starts)[:, None]] = 0
    slash = chars == ord("/")
    has = slash.any(axis=1)
    stop = np.where(has, starts + slash.argmax(axis=1), ends)
    digit = (chars >= ord("0")) & (chars <= ord("9"))
    sign = (chars[:, 0] == ord("-")) | (chars[:, 0] == ord("+"))
    inside = np.arange(width) < (stop - starts)[:, None]
    ok = (digit | ~inside).all(axis=1) | (sign & (digit | ~inside)[:, 1:].all(axis=1))
    ok &= (stop - starts) > sign  # at least one digit
    values, bad = parse_numbers(data, starts, stop) if ok.all() else (None, int(np.flatnonzero(~ok)[0]))
    if values is None or bad is not None:
        raise MeshtumbleError(
            f"{path}: malformed OBJ at line {int(lines[bad]) + 1}: face corner "
            f"{shown(data, starts[bad], ends[bad])} is not a vertex index"
        )
    return values.astype(np.int64)


def _by_lines(path: Path, data: bytes) -> _Parsed:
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
    statements = [(number, line.lstrip()) for number, line in _lines(data)]
    starts_body = (b"o ", b"o\t") if any(_names_object(line) for _, line in statements) else (b"g ", b"g\t")
    for number, line in statements:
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
        elif head in starts_body:
            name = " ".join(line[2:].decode("utf-8", "replace").split())
            if name:
                body = bodies.setdefault(name, len(bodies))
    vertices = _vertices(path, vertex_lines, vertex_numbers)
    sizes = np.array(face_sizes, dtype=np.int64)
    indices = _indices(path, face_tokens, sizes, face_lines) if face_sizes else np.empty(0, np.int64)
    lines, base, body_of = (np.array(values, dtype=np.int64) for values in (face_lines, face_base, face_body))
    return _Parsed(vertices, indices, sizes, lines, base, body_of, list(bodies), short_faces)


def _names_object(line: bytes) -> bool:
    """Whether ``line`` (indentation stripped) is an ``o`` statement with a name."""
    return line[:2] in (b"o ", b"o\t") and bool(line[2:].split())


def _assemble(path: Path, parsed: _Parsed) -> MeshData:
    """Resolve (relative) indices, fan-triangulate, and gather the corners (n, 3, 3) float64."""
    vertices, indices, sizes, face_lines, face_base, face_body, names, short_faces = parsed
    notes = [f"ignored {plural(short_faces, 'face')} of fewer than 3 corners"] if short_faces else []
    if len(sizes) == 0:
        return finish(path, np.empty((0, 3, 3)), None, warnings_=notes)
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
    corners = fan(resolved, sizes)
    body_of = np.repeat(face_body, sizes - 2)
    return finish(path, vertices[corners], None, names, body_of, notes)


def _lines(data: bytes):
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


def _vertices(path: Path, lines: list[bytes], numbers: list[int]) -> np.ndarray:
    """(V, 3) float64 coordinates of ``v`` lines (their first three numbers)."""
    if not lines:
        return np.empty((0, 3))
    text = b"\n".join(line[2:] for line in lines)
    flat = fromstring(text, np.float64)
    if flat is not None and len(flat) == 3 * len(lines):
        return flat.reshape(-1, 3)
    rows = []
    for line, number in zip(lines, numbers):  # extra values (w, colors) or a bad number
        parts = line.split()[1:4]
        if len(parts) < 3:
            raise MeshtumbleError(f"{path}: malformed OBJ at line {number}: a vertex with {len(parts)} coordinates")
        rows.append(parts)
    try:
        return np.array(rows, dtype=np.bytes_).astype(np.float64)
    except ValueError:
        for parts, number in zip(rows, numbers):
            for part in parts:
                if NUMBER.fullmatch(part) is None:
                    raise MeshtumbleError(
                        f"{path}: malformed OBJ at line {number}: {part.decode('utf-8', 'replace')!r} is not a number"
                    ) from None
        raise


def _indices(path: Path, tokens: list[bytes], sizes: np.ndarray, lines: list[int]) -> np.ndarray:
    """Vertex index (k,) int64 of each face corner token (``i``, ``i/t``, ``i//n``, ``i/t/n``)."""
    joined = b" ".join(tokens)
    if b"/" in joined:
        joined = re.sub(rb"/\S*", b"", joined)
    indices = fromstring(joined, np.int64)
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
