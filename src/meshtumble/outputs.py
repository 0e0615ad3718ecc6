"""The run folder of a simulation and the article's outputs: config, CSV tables, plots, summary.

A run folder is built under a temporary name inside the output directory and renamed into place
when complete, so a failed or interrupted run leaves nothing behind and an existing folder is
never overwritten.
"""

from __future__ import annotations

import json
import math
import os
import secrets
import shutil
import tempfile
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from datetime import datetime
from pathlib import Path

import numpy as np

from .errors import MeshtumbleError


def check_writable_dir(out: str | os.PathLike, create: bool = False) -> Path:
    """Check that run folders can be made in ``out``; create it (and its parents) if ``create``.

    Without ``create`` nothing is made: a missing ``out`` passes if its nearest existing
    parent is a writable folder, so bad options are refused before any work and leave no trace.
    """
    out = Path(out)
    if create:
        try:
            out.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise MeshtumbleError(f"{out}: cannot create the output folder ({exc.strerror})") from None
    existing = next(p for p in (out, *out.parents) if p.exists() or p == Path(p.anchor) or str(p) == ".")
    if not existing.is_dir():
        raise MeshtumbleError(f"{out}: cannot create the output folder ({existing} is not a folder)")
    if not os.access(existing, os.W_OK | os.X_OK):
        raise MeshtumbleError(f"{out}: output folder is not writable")
    return out


def run_folder_name(part: str, label: str, when: datetime | None = None) -> str:
    """``<part>_<label>_<YYYYmmdd_HHMMSS>``, with characters unsafe in file names replaced."""
    stamp = (when or datetime.now()).strftime("%Y%m%d_%H%M%S")
    safe = "".join(c if c.isalnum() or c in "-._" else "-" for c in f"{part}_{label}").strip("-.")
    return f"{safe}_{stamp}"


class RunFolder:
    """A run folder built under a temporary name and published on success.

    ``with RunFolder(out, name) as run:`` write into ``run.tmp``; after the block ``run.path`` is
    ``out/name`` (or ``out/name_2``, … if taken). On an exception the temporary folder is removed
    and nothing is published.
    """

    def __init__(self, out: str | os.PathLike, name: str):
        self.out = check_writable_dir(out, create=True)
        self.name = name
        self.tmp: Path | None = None
        self.path: Path | None = None

    def __enter__(self) -> "RunFolder":
        self.tmp = Path(tempfile.mkdtemp(prefix=f".{self.name}.", suffix=".tmp", dir=self.out))
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is not None:
            shutil.rmtree(self.tmp, ignore_errors=True)
            return
        self.path = publish(self.tmp, self.out, self.name)


def publish(tmp: Path, out: Path, name: str) -> Path:
    """Rename the finished ``tmp`` folder to ``out/name``, adding ``_2``, ``_3``… if taken."""
    for n in range(1, 10_000):
        final = out / (name if n == 1 else f"{name}_{n}")
        try:
            os.mkdir(final)  # claim the name atomically; the rename then replaces the empty folder
        except FileExistsError:
            continue
        os.replace(tmp, final)
        return final
    raise MeshtumbleError(f"{out}: too many run folders named {name}")


@contextmanager
def atomic_output(path: str | os.PathLike[str], *, overwrite: bool = False) -> Iterator[Path]:
    """Yield a temporary path next to ``path``; publish it as ``path`` if the block succeeds.

    The temporary file keeps the suffix of ``path`` (tools such as ffmpeg choose the format
    from it). Publishing uses a hard link, so an existing ``path`` is never replaced, even
    if it appears while the block runs — unless ``overwrite``, which replaces it atomically.
    On error the temporary file is removed.

    Raises
    ------
    MeshtumbleError
        If ``path`` exists already, its folder does not exist, or the block left no file.
    """
    final = Path(path)
    if final.is_dir():
        raise MeshtumbleError(f"{final}: is a directory")
    if final.exists() and not overwrite:
        raise MeshtumbleError(f"{final}: already exists (refusing to overwrite)")
    if not final.parent.is_dir():
        raise MeshtumbleError(f"{final}: folder {final.parent} does not exist")
    tmp = final.with_name(f".{final.name}.{secrets.token_hex(4)}.part{final.suffix}")
    try:  # O_EXCL: ours alone; mode 0o666 & umask, like any file the user creates
        os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
    except OSError as exc:
        raise MeshtumbleError(f"{final}: cannot write in {final.parent} ({exc.strerror})") from None
    try:
        yield tmp
        if not tmp.is_file() or tmp.stat().st_size == 0:
            raise MeshtumbleError(f"{final}: nothing was written")
        if overwrite:
            os.replace(tmp, final)
            return
        try:
            os.link(tmp, final)
        except FileExistsError:
            raise MeshtumbleError(f"{final}: already exists (refusing to overwrite)") from None
        except OSError:  # a file system without hard links: check, then rename
            if final.exists():
                raise MeshtumbleError(f"{final}: already exists (refusing to overwrite)") from None
            os.replace(tmp, final)
    finally:
        tmp.unlink(missing_ok=True)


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
        return json.dumps(value, ensure_ascii=False)  # a TOML basic string is a JSON string
    if isinstance(value, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_toml_value(v) for v in (value.tolist() if isinstance(value, np.ndarray) else value)) + "]"
    raise TypeError(f"cannot write {type(value).__name__} to TOML")


def to_toml(data: Mapping, header: str = "") -> str:
    """A small TOML writer: scalars and arrays first, then one level of ``[tables]``."""
    lines = [f"# {line}" for line in header.splitlines()]
    tables = {k: v for k, v in data.items() if isinstance(v, Mapping)}
    lines += [f"{k} = {_toml_value(v)}" for k, v in data.items() if k not in tables and v is not None]
    for name, table in tables.items():
        lines += ["", f"[{name}]"] + [f"{k} = {_toml_value(v)}" for k, v in table.items() if v is not None]
    return "\n".join(lines) + "\n"


def write_text(path: Path, text: str) -> Path:
    path.write_text(text, encoding="utf-8")
    return path


def write_csv(path: Path, header: list[str], columns: np.ndarray) -> Path:
    """``columns`` (N, k) as CSV with ``header``, full double precision."""
    np.savetxt(path, columns, delimiter=",", header=",".join(header), comments="", fmt="%.17g")
    return path


def plot_series(path: Path, t_s: np.ndarray, series: np.ndarray, labels: list[str], title: str, ylabel: str) -> Path:
    """A titled line plot of ``series`` (N, k) against time, with units and a legend."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9, 4.5), dpi=120, layout="constrained")
    ax = fig.add_subplot()
    for column, label in zip(np.asarray(series).T, labels):
        ax.plot(t_s, column, label=label, linewidth=1.0)
    ax.set(title=title, xlabel="time t (s)", ylabel=ylabel, xlim=(t_s[0], t_s[-1]))
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right")
    fig.savefig(path)
    return path
