"""ASCII STL: a vectorised parser for what exporters write, a careful one for the rest.

:func:`parse_ascii_stl` tries :func:`_parse_fast` (tokens by numpy, facets of exactly 21 tokens
whose keywords are compared as 8-byte words, numbers by :func:`~meshtumble.readers._text.parse_numbers`;
pieces of about :data:`_PIECE` bytes on several threads) and, when that declines, the token by
token :func:`_parse_careful`, which accepts the same grammar or refuses with the line and cause.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ..errors import MeshtumbleError
from ._common import NOT_TEXT, NUMBER, MeshData, blank_bom, bodies_from_starts, finish, line_of, shown
from ._text import ascii_tokens, folded_keys, key_of, parallel_map, parse_numbers_serial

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
_KEY = {word: key_of(word) for word in _KEYWORDS}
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


class _Slow(Exception):
    """The vectorised ASCII parser declines; the careful one decides (and explains)."""


def parse_ascii_stl(path: Path, data: bytes) -> MeshData:
    """Triangles (n, 3, 3) float64 of ASCII STL text; see :func:`meshtumble.readers.stl.read_stl`."""
    data = blank_bom(data)
    try:
        return _parse_fast(path, data)
    except _Slow:
        return _parse_careful(path, data)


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
    keys = folded_keys(text, starts[candidate], lengths[candidate])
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


def _parse_fast(path: Path, data: bytes) -> MeshData:
    """The vectorised parser. Raises :class:`_Slow` on anything it does not accept, for
    :func:`_parse_careful` to accept or explain.

    The text is cut into pieces of about :data:`_PIECE` bytes just before a ``facet`` keyword,
    parsed by :func:`_parse_piece` on up to :data:`~meshtumble.readers._text.THREADS` threads (every temporary of a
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
    results = parallel_map(lambda ab: _parse_piece(data, *ab), pieces)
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
                f"{path}: malformed ASCII STL at line {line_of(data, offset)}: {text} is not a "
                f"number (for vertex {vertex}'s {axis})"
            )
    values = [result[0] for result in results]
    triangles = np.concatenate(values).reshape(-1, 3, 3) if len(values) > 1 else values[0].reshape(-1, 3, 3)
    return finish(path, triangles, None, body_names, bodies_from_starts(body_starts, total))


def _parse_piece(data: bytes, a: int, b: int):
    """Parse ``data[a:b]``, whole facets and ``solid``/``endsolid`` lines.

    Returns ``None`` if the piece is not plain facets between markers (for the careful parser to
    explain), else ``(coordinates (9m,) float64, markers [(is solid, facet index in the piece,
    name)], m facets, bad)`` where ``bad`` is ``None`` or ``(offset in data, the token as
    shown, vertex 1-3, axis)`` of the first coordinate that is not a number.

    Tokens by numpy (:func:`~meshtumble.readers._text.ascii_tokens`); the few markers (and their names) found among the
    tokens of 5 or 8 characters; between them, facets of exactly 21 tokens, whose 9 keyword
    columns are compared with the keywords as 8-byte words (any case), whose 3 normal tokens are
    skipped and whose 9 vertex numbers go to :func:`~meshtumble.readers._text.parse_numbers_serial`.
    """
    piece = data[a:b]
    starts, ends, is_text = ascii_tokens(piece)
    if not is_text:
        return None
    text = np.frombuffer(piece, dtype=np.uint8)
    count = len(starts)
    # the markers: 'solid' (5 characters) and 'endsolid' (8)
    if count:
        lengths = ends - starts
        first = text[starts] | np.uint8(0x20)
        candidate = np.flatnonzero(((first == ord("s")) & (lengths == 5)) | ((first == ord("e")) & (lengths == 8)))
        keys = folded_keys(text, starts[candidate], lengths[candidate])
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
    values, bad = parse_numbers_serial(piece, vertex_starts, vertex_ends)
    failure = None
    if bad is not None:
        quoted = shown(piece, vertex_starts[bad], vertex_ends[bad])
        failure = (a + int(vertex_starts[bad]), quoted, bad % 9 // 3 + 1, "xyz"[bad % 3])
    return values, markers, facets, failure


def _facet_keywords_match(text: np.ndarray, facet_starts: np.ndarray, facet_ends: np.ndarray) -> bool:
    """Whether the 9 keyword columns of facets (n, 21) of token offsets hold their keywords
    (any case), compared as 8-byte words."""
    n = len(facet_starts)
    for column, word in _FACET_KEYWORD_COLUMNS:
        columns = facet_starts[:, column]
        if not np.array_equal(facet_ends[:, column] - columns, np.broadcast_to(len(word), (n,))):
            return False
        keys = folded_keys(text, columns, len(word))
        if not (keys == np.uint64(_KEY[word])).all():
            return False
    return True


def _parse_careful(path: Path, data: bytes) -> MeshData:  # noqa: C901, PLR0915
    """Token by token (Python), the same grammar as the vectorised parser: accepts what it
    missed, or refuses with the line and the cause."""
    if (bad := NOT_TEXT.search(data)) is not None:
        raise MeshtumbleError(
            f"{path}: malformed ASCII STL: binary byte 0x{data[bad.start()]:02x} at line "
            f"{line_of(data, bad.start())} (is it a truncated binary STL?)"
        )
    starts, ends, _ = ascii_tokens(data)
    classes = _classify(data, starts, ends)
    markers = np.flatnonzero((classes == _SOLID) | (classes == _ENDSOLID)).tolist()
    names = _name_tokens(data, markers, starts, ends)
    name_of = {t for tokens in names.values() for t in tokens}
    codes, starts, ends = classes.tobytes(), starts.tolist(), ends.tolist()  # fast to index
    keyword = {code: word.decode() for word, code in _KEYWORDS.items()}

    def fail(token: int | None, message: str):
        where = f"line {line_of(data, int(starts[token]))}" if token is not None else "end of file"
        raise MeshtumbleError(f"{path}: malformed ASCII STL at {where}: {message}")

    def quoted(token: int) -> str:
        return shown(data, starts[token], ends[token])

    tokens = [t for t in range(len(codes)) if t not in name_of] if name_of else range(len(codes))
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
        if codes[t] != code:
            fail(t, f"expected '{keyword[code]}' {context}, found {quoted(t)}")
        i += 1

    def number(context: str, keep: bool) -> None:
        nonlocal i
        if i >= len(tokens):
            fail(None, f"file ends inside a facet (expected a number {context})")
        t = tokens[i]
        text = data[starts[t] : ends[t]]
        if keep and codes[t] != _OTHER:
            fail(t, f"expected a number {context}, found {quoted(t)}")
        if keep:
            if NUMBER.fullmatch(text) is None:
                fail(t, f"{quoted(t)} is not a number ({context})")
            coordinates.append(float(text))
        i += 1

    while i < len(tokens):
        t = tokens[i]
        code = codes[t]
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
            while i < len(tokens) and codes[tokens[i]] == _VERTEX:
                vertices += 1
                i += 1
                for axis in "xyz":
                    number(f"for vertex {vertices}'s {axis}", keep=vertices <= 3)
            if vertices != 3:
                line = line_of(data, int(starts[facet_token]))
                if i < len(tokens) and codes[tokens[i]] != _ENDLOOP:
                    fail(
                        tokens[i],
                        f"expected 'vertex' or 'endloop' in the facet of line {line}, found {quoted(tokens[i])}",
                    )
                raise MeshtumbleError(
                    f"{path}: malformed ASCII STL: facet with {vertices} vertices at line {line} "
                    f"(only triangles are allowed)"
                )
            expect(_ENDLOOP, "after the third vertex")
            expect(_ENDFACET, "after 'endloop'")
            facets += 1
        else:
            fail(t, f"expected 'solid', 'facet' or 'endsolid', found {quoted(t)}")
    if facets == 0 and not any_marker:
        raise MeshtumbleError(f"{path}: not an STL: text without 'solid' or 'facet'")
    triangles = np.array(coordinates, dtype=np.float64).reshape(-1, 3, 3)
    return finish(path, triangles, None, body_names, bodies_from_starts(body_starts, facets))
