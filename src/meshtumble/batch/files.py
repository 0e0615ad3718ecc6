"""The files of a batch: PATH... (files, folders, globs) expanded into the files meshtumble reads.

A folder is walked recursively for the suffixes of :data:`meshtumble.readers.READERS`, assembly
TOMLs (``.toml``) and robot descriptions (``.urdf``, an MJCF ``.xml``); a glob (``*``, ``?``, ``[``,
``**`` recursive) is expanded likewise; a file named explicitly is taken whatever its suffix (its
reader then refuses it in its row, if it must).
The same file reached twice (``a.stl a.stl``, a folder and a glob inside it) is listed once;
two files of the same content are both listed (:func:`sha256` tells them apart from copies).
"""

from __future__ import annotations

import fnmatch
import hashlib
import os
from pathlib import Path

from ..errors import MeshtumbleError

__all__ = ["GLOB_CHARACTERS", "expand_paths", "glob_files", "readable_suffixes", "sha256"]

#: characters that make an argument a glob
GLOB_CHARACTERS = frozenset("*?[")


def readable_suffixes() -> frozenset[str]:
    """Suffixes (lower case, with the dot) of the files a folder or a glob contributes: every
    reader's (:data:`meshtumble.readers.READERS`) and the assembly TOML's."""
    from ..readers import READERS

    return frozenset(READERS) | {".toml", ".urdf", ".xml"}


def _readable(path: str, suffixes: frozenset[str]) -> bool:
    """Whether a folder's or a glob's file is one to analyze: of ``suffixes``, and an ``.xml`` only
    if it is a robot description (an MJCF, or a URDF written as .xml)."""
    suffix = Path(path).suffix.lower()
    if suffix != ".xml":
        return suffix in suffixes
    from ..robots import is_description

    return is_description(path)


def expand_paths(paths: list[str]) -> list[str]:
    """The files of ``paths``, in the order given (a folder's and a glob's files sorted by path).

    Raises
    ------
    MeshtumbleError
        When a path names nothing (no such file or folder), a glob or a folder yields no file
        meshtumble reads, or nothing at all is left: one line naming the argument.
    """
    suffixes = readable_suffixes()
    found: dict[str, str] = {}  # real path -> the path as the user wrote it (first seen)

    def add(path: str) -> None:
        found.setdefault(os.path.realpath(path), path)

    for text in paths:
        if not text:
            raise MeshtumbleError("an empty PATH was given")
        if os.path.isdir(text):
            files = _walk(text, suffixes)
            what = "folder"
        elif os.path.lexists(text):
            add(text)
            continue
        elif GLOB_CHARACTERS & set(text):
            files = sorted(p for p in glob_files(text) if _readable(p, suffixes))
            what = "glob"
        else:
            raise MeshtumbleError(f"{text}: no such file or folder")
        if not files:
            raise MeshtumbleError(f"{text}: the {what} holds no file meshtumble reads ({', '.join(sorted(suffixes))})")
        for path in files:
            add(path)
    if not found:
        raise MeshtumbleError("no file to analyze")
    return list(found.values())


def _walk(folder: str, suffixes: frozenset[str]) -> list[str]:
    """The files under ``folder`` (recursively, links to folders not followed) of ``suffixes``, sorted."""
    out = []
    for root, dirs, files in os.walk(folder):
        dirs.sort()
        out += [os.path.join(root, f) for f in files if _readable(os.path.join(root, f), suffixes)]
    return sorted(out)


def glob_files(pattern: str) -> list[str]:
    """The files ``pattern`` matches (``*``, ``?``, ``[...]`` within a name, ``**`` any folders),
    links to folders not followed (a link to ``.`` would make ``**`` loop): the folder before
    the first wildcard is walked as :func:`_walk` walks one; a name starting with ``.`` is matched
    only by a part that starts with ``.``, as :mod:`glob` does."""
    parts = pattern.split(os.sep)
    first = next(i for i, part in enumerate(parts) if GLOB_CHARACTERS & set(part))
    root = os.sep.join(parts[:first]) or (os.sep if pattern.startswith(os.sep) else "")
    wanted = [part for part in parts[first:] if part]
    out = []
    for folder, dirs, names in os.walk(root or os.curdir):
        dirs.sort()
        for name in names:
            path = os.path.join(folder, name)
            relative = os.path.relpath(path, root or os.curdir).split(os.sep)
            if _matches(wanted, relative) and os.path.isfile(path):
                out.append(path if root else os.path.relpath(path))
    return sorted(out)


def _matches(patterns: list[str], names: list[str]) -> bool:
    """Whether the path parts ``names`` match the pattern parts (``**``: zero or more folders)."""
    if not patterns:
        return not names
    if patterns[0] == "**":
        if _matches(patterns[1:], names):
            return True
        return bool(names) and not names[0].startswith(".") and _matches(patterns, names[1:])
    if not names or (names[0].startswith(".") and not patterns[0].startswith(".")):
        return False
    return fnmatch.fnmatchcase(names[0], patterns[0]) and _matches(patterns[1:], names[1:])


def sha256(path: str | os.PathLike) -> str | None:
    """The sha256 hex digest of a file's content (read in 1 MiB pieces); None if it cannot be read
    (the file's row then says why, from its reader)."""
    digest = hashlib.sha256()
    try:
        with open(path, "rb") as f:
            for piece in iter(lambda: f.read(1 << 20), b""):
                digest.update(piece)
    except OSError:
        return None
    return digest.hexdigest()
