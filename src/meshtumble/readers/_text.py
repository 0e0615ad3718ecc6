"""Vectorised reading of text mesh files (ASCII STL, OBJ): tokens, 8-byte keys, numbers.

:func:`ascii_tokens` finds the whitespace-separated tokens of a text by numpy, in 1 MiB chunks
and on up to :data:`THREADS` threads; :func:`folded_keys` compares tokens with keywords as
8-byte words (any case); :func:`parse_numbers` turns tokens into float64, correctly rounded
(Clinger's fast path by columns, numpy's ``strtod`` for the rest).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from ._common import NUMBER

_CHUNK = 1 << 20
#: threads for the text parsers' big steps (numpy releases the GIL in its loops)
THREADS = max(1, min(4, os.cpu_count() or 1))
_PARALLEL_MIN = 1 << 18
_NUMBER_BLOCK = 1 << 17
#: masks keeping the first k bytes of an 8-byte word (k = 0 .. 8)
_LENGTH_MASKS = np.array([(1 << (8 * k)) - 1 for k in range(8)] + [(1 << 64) - 1], dtype=np.uint64)
#: OR-ed into an 8-byte word of letters: ASCII lower case
_LOWER = np.uint64(0x2020202020202020)


def parallel_map(function: Callable, items: Sequence, parallel: bool = True) -> list:
    """``[function(item) for item in items]``, on up to :data:`THREADS` threads when
    ``parallel`` and there are several items (numpy releases the GIL in its loops)."""
    if parallel and THREADS > 1 and len(items) > 1:
        with ThreadPoolExecutor(max_workers=min(THREADS, len(items))) as pool:
            return list(pool.map(function, items))
    return [function(item) for item in items]


def key_of(word: bytes) -> int:
    """A keyword (up to 8 bytes, lower case) as the little-endian 8-byte word :func:`folded_keys`
    gives its tokens."""
    return int.from_bytes(word.ljust(8, b"\0"), "little")


def ascii_tokens(data: bytes) -> tuple[np.ndarray, np.ndarray, bool]:
    """Start and end offsets (T,) int64 of the whitespace-separated tokens of ``data``, and
    whether it is text (no control character but tab, LF, VT, FF, CR).

    Worked through in 1 MiB chunks, so no temporary is as large as the file (in a fresh process
    the page faults of file-sized temporaries cost more than the arithmetic), by up to
    :data:`THREADS` threads.
    """
    text = np.frombuffer(data, dtype=np.uint8)
    chunks = list(range(0, len(text), _CHUNK))
    if len(text) >= 4 * _CHUNK:
        cuts = np.linspace(0, len(chunks), THREADS + 1).astype(int).tolist()
        pieces = [chunks[a:b] for a, b in zip(cuts[:-1], cuts[1:]) if b > a]
        results = parallel_map(lambda piece: _token_edges(text, piece), pieces)
    else:
        results = [_token_edges(text, chunks)]
    edges = [found for found_list, _ in results for found in found_list]
    is_text = all(flag for _, flag in results)
    if len(text) and text[-1] > 32:
        edges.append(np.array([len(text)]))
    flat = np.concatenate(edges).astype(np.int64, copy=False) if edges else np.empty(0, dtype=np.int64)
    return flat[0::2], flat[1::2], is_text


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


def words(text: np.ndarray, offsets: np.ndarray) -> np.ndarray:
    """The 8 bytes at each offset (k,) as little-endian uint64, zero past the end of text.

    Gathered as unaligned 8-byte words (a strided view of the buffer).
    """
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


def window_keys(text: np.ndarray, starts: np.ndarray, width: int) -> np.ndarray:
    """Bytes ``text[s : s + width]`` of each start (k, width) uint8, zero past the end of text.

    Gathered as :func:`words`, one 1-D gather a word (faster than a 2-D fancy index), ``width``
    rounded up to a multiple of 8 and cut back.
    """
    count = -(-width // 8)
    packed = np.empty((len(starts), count), dtype="<u8")
    for word in range(count):
        packed[:, word] = words(text, starts + 8 * word)
    out = packed.view(np.uint8)
    return out[:, :width] if 8 * count != width else out


def folded_keys(text: np.ndarray, starts: np.ndarray, lengths) -> np.ndarray:
    """The tokens at ``starts`` (k,) of ``lengths`` (k,) or one length (at most 8) as 8-byte words
    in lower case (for letters), to compare with :func:`key_of` of a keyword."""
    keys = words(text, starts) | _LOWER
    keys &= _LENGTH_MASKS[lengths]
    return keys


def parse_numbers(data: bytes, starts: np.ndarray, ends: np.ndarray) -> tuple[np.ndarray, int | None]:
    """:func:`parse_numbers_serial` on blocks of :data:`_NUMBER_BLOCK` tokens (small enough for
    every temporary to stay in cache), on up to :data:`THREADS` threads."""
    k = len(starts)
    if k <= _NUMBER_BLOCK:
        return parse_numbers_serial(data, starts, ends)
    cuts = list(range(0, k, _NUMBER_BLOCK)) + [k]
    blocks = list(zip(cuts[:-1], cuts[1:]))
    parts = parallel_map(
        lambda ab: parse_numbers_serial(data, starts[ab[0] : ab[1]], ends[ab[0] : ab[1]]),
        blocks,
        parallel=k >= _PARALLEL_MIN,
    )
    for (a, _), (_, bad) in zip(blocks, parts):
        if bad is not None:
            return np.empty(0), a + bad
    return np.concatenate([values for values, _ in parts]), None


#: exact powers of ten (10**22 is the largest exactly representable in float64)
_POW10 = np.array([10.0**k for k in range(23)])
_MAX_WIDTH = 31


def parse_numbers_serial(data: bytes, starts: np.ndarray, ends: np.ndarray) -> tuple[np.ndarray, int | None]:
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
        chars = window_keys(text, starts[rows], length)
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


def _exponent(exponent_chars: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
    """Which rows (k,) of exponent characters (k, w) are an exponent (optional sign, 1–4
    digits), and their values (k,) int64 (``None`` when the width cannot be one)."""
    k, width = exponent_chars.shape
    if width == 0 or width > 5:
        return np.zeros(k, dtype=bool), None
    sign = exponent_chars[:, 0]
    signed = (sign == 43) | (sign == 45)
    digits = exponent_chars - np.uint8(48)
    digits[:, 0][signed] = 0
    ok = np.ones(k, dtype=bool)
    if (digits >= 10).any():  # a flat test first: a row-wise one is slow on short rows
        ok &= (digits < 10).all(axis=1)
    if width == 1:
        ok &= ~signed
    exponent = np.zeros(k, dtype=np.int64)
    for column in range(width):
        exponent *= 10
        exponent += digits[:, column]
    np.negative(exponent, out=exponent, where=sign == 45)
    return ok, exponent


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
    ok = np.ones(k, dtype=bool)
    if dot >= 0:
        ok &= chars[:, dot] == 46
    if e_at >= 0:
        ok &= (chars[:, e_at] | np.uint8(0x20)) == ord("e")
        exponent_ok, exponent = _exponent(chars[:, e_at + 1 :])
        if exponent is None:
            return np.empty(k), none, none
        ok &= exponent_ok
    digits = chars[:, columns]
    digits -= np.uint8(48)
    if (digits >= 10).any():
        ok &= (digits < 10).all(axis=1)
    # more than 15 digits (float64's repr writes up to 17): the layout is still checked, and the
    # rows that have it are numbers, but not exact by the fast path (for strtod)
    if len(columns) > 15:
        return np.empty(k), ok, none
    mantissa = digits[:, 0].astype(np.float64)
    for column in range(1, len(columns)):  # below 10**15 < 2**53: exact
        mantissa *= 10.0
        mantissa += digits[:, column]
    shift = -(end_mantissa - dot - 1 if dot >= 0 else 0)
    if e_at >= 0:
        assert exponent is not None  # read with the layout's 'e' above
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
        return np.empty(k), ok, none
    if negative:
        np.negative(numbers, out=numbers)
    return numbers, ok, exact


def _parse_strtod(data: bytes, starts, ends, values: np.ndarray, rows: np.ndarray) -> int | None:
    """Parse the tokens ``rows`` with numpy's ``strtod`` into ``values``; the first row (index
    into ``values``) that is not a number, or ``None``."""
    tokens = [data[a:b] for a, b in zip(starts.tolist(), ends.tolist())]
    match = NUMBER.fullmatch  # what a number is (strtod alone would take 1_000 too)
    for row, token in zip(rows.tolist(), tokens):
        if match(token) is None:
            return row
    values[rows] = np.array(tokens, dtype=np.bytes_).astype(np.float64)
    return None
