"""Mesh files built in a test: the unit cube as a triangle soup, binary and ASCII STL bytes, and
the folder of real files (``tests/data/readers``), shared by the reader and geometry tests."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
from cubes import CUBE_FACES, CUBE_VERTICES

from meshtumble.readers import STL_RECORD

DATA = Path(__file__).resolve().parent / "data" / "readers"

#: the unit cube [0, 1]³ as a soup (12, 3, 3), counter-clockwise seen from outside
CUBE = CUBE_VERTICES[CUBE_FACES]
#: its vertices as OBJ ``v`` lines
OBJ_CUBE = "\n".join(f"v {x:g} {y:g} {z:g}" for x, y, z in CUBE_VERTICES)


def volume(triangles: np.ndarray) -> float:
    """Signed volume enclosed by a triangle soup (n, 3, 3)."""
    t = np.asarray(triangles, dtype=np.float64)
    return float(np.einsum("ij,ij->i", t[:, 0], np.cross(t[:, 1], t[:, 2])).sum() / 6.0)


def binary_stl(
    triangles: np.ndarray, count: int | None = None, header: bytes = b"meshtumble test", trailing: bytes = b""
) -> bytes:
    records = np.zeros(len(triangles), dtype=STL_RECORD)
    records["corners"] = triangles
    n = len(triangles) if count is None else count
    return header.ljust(80, b" ")[:80] + struct.pack("<I", n) + records.tobytes() + trailing


def ascii_stl(
    blocks: list[tuple[str, np.ndarray]],
    fmt: str = "{:.17g}",
    newline: str = "\n",
    indent: str = "  ",
    endsolid: bool = True,
) -> bytes:
    lines = []
    for name, triangles in blocks:
        lines.append(f"solid {name}".rstrip())
        for t in triangles:
            lines.append(f"{indent}facet normal 0 0 1")
            lines.append(f"{indent * 2}outer loop")
            for v in t:
                lines.append(f"{indent * 3}vertex " + " ".join(fmt.format(c) for c in v))
            lines.append(f"{indent * 2}endloop")
            lines.append(f"{indent}endfacet")
        if endsolid:
            lines.append(f"endsolid {name}".rstrip())
    return (newline.join(lines) + newline).encode()


def write(tmp_path: Path, name: str, data: bytes) -> Path:
    path = tmp_path / name
    path.write_bytes(data)
    return path
