"""OFF (ASCII; Princeton's, and Geomview's ``[ST][C][N]OFF`` variants), read without trimesh: the
counts, then the vertices' first three numbers and each face's corners; colors and other values
after them are passed over. 4D, nD and binary OFF are refused."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ._polygons import leading_columns, line_lists, refused


def read_off(path: Path, data: bytes) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(vertices (V, 3), corners (C,), sizes (F,)) of an OFF file's bytes."""
    lines = [line.split(b"#", 1)[0].strip() for line in data.splitlines()]
    lines = [line for line in lines if line]
    if not lines:
        raise refused(path, "OFF", "the file is empty")
    header = re.match(rb"([A-Za-z4]*)OFF(?![A-Za-z])(.*)$", lines[0], re.IGNORECASE)
    if header is None:  # no keyword: the counts come first
        words, lines = lines[0].split(), lines[1:]
    else:
        prefix, words = header.group(1), header.group(2).split()  # "OFF8 6 12": the counts follow at once
        if b"4" in prefix or prefix.endswith(b"n"):  # [ST][C][N][4][n]OFF: 4 and n are other dimensions
            raise refused(path, "OFF", f"{lines[0][:20].decode('latin-1')!r} holds points of another dimension than 3")
        if b"BINARY" in (w.upper() for w in words):
            raise refused(path, "OFF", "binary OFF is not read (write it as text)")
        lines = lines[1:]
        if not words:
            if not lines:
                raise refused(path, "OFF", "no vertex and face counts")
            words, lines = lines[0].split(), lines[1:]
    try:
        n_vertices, n_faces = int(words[0]), int(words[1])
    except (ValueError, IndexError):
        raise refused(
            path, "OFF", f"the counts line {b' '.join(words).decode('latin-1')[:40]!r} is not two whole numbers"
        ) from None
    if n_vertices < 0 or n_faces < 0 or n_vertices + n_faces > len(lines):
        raise refused(
            path, "OFF", f"{n_vertices} vertices and {n_faces} faces announced, {len(lines)} lines of values hold them"
        )
    vertices = leading_columns(path, "OFF", lines[:n_vertices], 3)
    corners, sizes = line_lists(path, "OFF", lines[n_vertices : n_vertices + n_faces])
    return vertices, corners, sizes
