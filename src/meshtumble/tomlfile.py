"""TOML in and out: the one reader (bounded, one-line refusals naming the file) and a small writer.

Configs (``config.toml`` of a run), comparison files (Inventor's iProperties values) and the
built-in shapes' reference values are all read by :func:`read_toml`; run configs are written by
:func:`to_toml`.
"""

from __future__ import annotations

import json
import math
import os
import tomllib
from collections.abc import Mapping
from importlib.resources import as_file
from importlib.resources.abc import Traversable
from pathlib import Path

import numpy as np

from .errors import MeshtumbleError

#: largest config or comparison file read (bytes); checked before reading
MAX_TOML_BYTES = 1_000_000


def read_toml(path: str | os.PathLike | Traversable) -> dict:
    """Parse the TOML file (a path, or package data as an :mod:`importlib.resources` Traversable);
    refusals name the file."""
    if not isinstance(path, (str, os.PathLike)):  # package data, e.g. SHAPES[name].reference
        with as_file(path) as real:
            return read_toml(real)
    path = Path(path)
    from .readers import check_regular_file  # a FIFO, device, socket, directory or loop refused

    check_regular_file(path, "TOML file", MAX_TOML_BYTES)
    try:
        # O_NONBLOCK: should the path have become a FIFO since the check, the open cannot block
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
        with open(fd, "rb") as f:
            raw = f.read(MAX_TOML_BYTES + 1)
    except FileNotFoundError:
        raise MeshtumbleError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise MeshtumbleError(f"{path}: is a directory, not a TOML file") from None
    except OSError as exc:
        raise MeshtumbleError(f"{path}: cannot read: {exc.strerror or exc}") from None
    if len(raw) > MAX_TOML_BYTES:
        raise MeshtumbleError(f"{path}: larger than the {MAX_TOML_BYTES / 1e6:.4g} MB a TOML file may be")
    if raw.startswith(b"\xef\xbb\xbf"):  # a UTF-8 byte-order mark (Windows editors write one): not TOML's
        raw = raw[3:]
    try:
        return tomllib.loads(raw.decode("utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise MeshtumbleError(f"{path}: not valid TOML ({str(exc).splitlines()[0][:120]})") from None


def _toml_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        value = float(value)
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        # a TOML basic string is a JSON string, except that TOML forbids DEL (U+007F) unescaped
        return json.dumps(value, ensure_ascii=False).replace("\x7f", "\\u007f")
    if isinstance(value, (list, tuple, np.ndarray)):
        return (
            "[" + ", ".join(_toml_value(v) for v in (value.tolist() if isinstance(value, np.ndarray) else value)) + "]"
        )
    raise TypeError(f"cannot write {type(value).__name__} to TOML")


def to_toml(data: Mapping, header: str = "") -> str:
    """A small TOML writer: scalars and arrays first, then one level of ``[tables]``."""
    lines = [f"# {line}" for line in header.splitlines()]
    tables = {k: v for k, v in data.items() if isinstance(v, Mapping)}
    lines += [f"{k} = {_toml_value(v)}" for k, v in data.items() if k not in tables and v is not None]
    for name, table in tables.items():
        lines += ["", f"[{name}]"] + [f"{k} = {_toml_value(v)}" for k, v in table.items() if v is not None]
    return "\n".join(lines) + "\n"
