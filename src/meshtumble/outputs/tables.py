"""Text and CSV files of a run (full double precision); a failed write is refused naming the file."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .publish import writing


def write_text(path: Path, text: str) -> Path:
    """``text`` as UTF-8; a failed write is refused naming ``path``."""
    with writing(path), open(path, "w", encoding="utf-8") as stream:
        stream.write(text)
    return path


def write_csv(path: Path, header: list[str], columns: np.ndarray) -> Path:
    """``columns`` (N, k) as CSV with ``header``, full double precision."""
    with writing(path), open(path, "w", encoding="utf-8", newline="") as stream:
        np.savetxt(stream, columns, delimiter=",", header=",".join(header), comments="", fmt="%.17g")
    return path
