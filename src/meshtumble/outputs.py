"""The run folder of a simulation and the article's outputs: config, CSV tables, plots, summary.

A run folder is built under a temporary name inside the output directory and renamed into place
when complete, so a failed or interrupted run leaves nothing behind and an existing folder is
never overwritten.

Temporary folders and files are named ``.meshtumble-tmp-<host>-<pid>-<random>.<name>``: a later
run that finds one whose owner process is gone (killed with ``kill -9``, a power cut) removes it
(:func:`sweep_stale_temporaries`). A write that fails (a full disk, a quota) is refused in one
line naming the file it was writing (:func:`writing`). :func:`handle_signals` turns SIGINT,
SIGTERM and SIGHUP into :class:`Interrupted` so that every ``with`` block cleans up on the way
out; :func:`uninterrupted` defers them over a step that must not be cut in two (publishing).
"""

from __future__ import annotations

import os
import re
import secrets
import shutil
import signal
import socket
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from datetime import datetime
from pathlib import Path

import numpy as np

from .errors import MeshtumbleError

# --------------------------------------------------------------------------------------------
# Signals: SIGINT, SIGTERM and SIGHUP unwind like Ctrl-C, so every ``with`` block cleans up
# --------------------------------------------------------------------------------------------

#: the signals that stop a run cleanly (exit code 128 + signal number)
STOP_SIGNALS = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, name))


class Interrupted(KeyboardInterrupt):
    """Raised in the main thread by SIGINT, SIGTERM or SIGHUP under :func:`handle_signals`.

    A ``KeyboardInterrupt``, so code that cleans up on Ctrl-C cleans up on ``kill`` too;
    ``signum`` says which signal (the exit code is ``128 + signum``).
    """

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum

    @property
    def name(self) -> str:
        return signal.Signals(self.signum).name


_signals = {"depth": 0, "pending": None, "stopping": False}


def _on_stop_signal(signum, frame) -> None:
    if _signals["stopping"]:  # already unwinding: let the clean-up finish
        return
    if _signals["depth"]:  # inside uninterrupted(): raise when it ends
        _signals["pending"] = signum
        return
    _signals["stopping"] = True
    raise Interrupted(signum)


@contextmanager
def handle_signals() -> Iterator[None]:
    """While the block runs, SIGINT, SIGTERM and SIGHUP raise :class:`Interrupted` (main thread only).

    The first signal raises; later ones are ignored while the program unwinds. The previous
    handlers are restored afterwards, and any temporary folder or file of this process still
    registered is removed (:func:`remove_own_temporaries`).
    """
    installed = {}
    if threading.current_thread() is threading.main_thread():
        for signum in STOP_SIGNALS:
            try:
                installed[signum] = signal.signal(signum, _on_stop_signal)
            except (OSError, ValueError):  # pragma: no cover - a signal this platform refuses
                pass
    saved = dict(_signals)
    _signals.update(depth=0, pending=None, stopping=False)
    try:
        yield
    finally:
        _signals["stopping"] = True  # a signal now must not cut the clean-up short
        try:
            remove_own_temporaries()
        finally:
            for signum, previous in installed.items():
                signal.signal(signum, previous)
            _signals.update(saved)


@contextmanager
def uninterrupted() -> Iterator[None]:
    """Defer a stop signal until the block ends (then it raises :class:`Interrupted`)."""
    _signals["depth"] += 1
    try:
        yield
    finally:
        _signals["depth"] -= 1
        pending = _signals["pending"]
        if not _signals["depth"] and pending is not None and not _signals["stopping"]:
            _signals["pending"] = None
            _signals["stopping"] = True
            raise Interrupted(pending)


# --------------------------------------------------------------------------------------------
# Temporary names: recognised, and removed by a later run once their owner process is gone
# --------------------------------------------------------------------------------------------

TEMP_PREFIX = ".meshtumble-tmp-"
_HOST = re.sub(r"[^A-Za-z0-9]", "", socket.gethostname())[:16] or "host"
_TEMP_NAME = re.compile(
    r"^\.meshtumble-tmp-(?P<host>[A-Za-z0-9]{1,16})-(?P<pid>\d{1,10})-(?P<token>[0-9a-f]{8})(?:\.|$)"
)

#: this process's temporary folders and files not yet published or removed -> the path they stand for
_own_temporaries: dict[Path, Path] = {}


def temporary_name(name: str) -> str:
    """``.meshtumble-tmp-<host>-<pid>-<random>.<name>`` (``name`` keeps the file's suffix)."""
    return f"{TEMP_PREFIX}{_HOST}-{os.getpid()}-{secrets.token_hex(4)}.{name}"


def _register(tmp: Path, stands_for: Path) -> None:
    _own_temporaries[tmp] = stands_for


def _unregister(tmp: Path) -> None:
    _own_temporaries.pop(tmp, None)


def _remove(path: Path) -> None:
    try:
        if path.is_dir() and not path.is_symlink():
            shutil.rmtree(path, ignore_errors=True)
        else:
            path.unlink(missing_ok=True)
    except OSError:
        pass


def remove_own_temporaries() -> None:
    """Remove every temporary folder and file this process made and has not published."""
    for tmp in list(_own_temporaries):
        _remove(tmp)
        _unregister(tmp)


def display_path(path: str | os.PathLike) -> Path:
    """The path a temporary file stands for: ``out/<run>/omega.csv``, not its hidden temporary name."""
    path = Path(path)
    for tmp, final in _own_temporaries.items():
        if path == tmp:
            return final
        try:
            return final / path.relative_to(tmp)
        except ValueError:
            continue
    return path


def _process_start_time(pid: int) -> float | None:
    """When process ``pid`` started (Unix time), from /proc; None where unknown."""
    try:
        with open(f"/proc/{pid}/stat", "rb") as stat:
            fields = stat.read().rsplit(b")", 1)[1].split()
        with open("/proc/stat", "rb") as stat:
            boot = next(float(line.split()[1]) for line in stat if line.startswith(b"btime"))
        return boot + int(fields[19]) / os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError, IndexError, StopIteration):
        return None


def owner_is_gone(name: str, mtime: float) -> bool:
    """Whether the temporary ``name`` (last modified at ``mtime``) belongs to a process that is gone.

    Only names made on this host are judged (a process elsewhere cannot be seen): the owner is
    gone if no process has its pid, or if the process that has it now started after the
    temporary was last modified (the pid was reused).
    """
    match = _TEMP_NAME.match(name)
    if not match or match["host"] != _HOST:
        return False
    pid = int(match["pid"])
    if pid == os.getpid():
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except (PermissionError, OverflowError, OSError):
        return False
    started = _process_start_time(pid)
    return started is not None and started > mtime + 2.0


def sweep_stale_temporaries(folder: str | os.PathLike) -> list[Path]:
    """Remove the temporaries in ``folder`` whose owner process is gone; returns what was removed."""
    removed = []
    try:
        entries = [e for e in os.scandir(folder) if e.name.startswith(TEMP_PREFIX)]
    except OSError:
        return removed
    for entry in entries:
        try:
            mtime = entry.stat(follow_symlinks=False).st_mtime
        except OSError:
            continue
        if owner_is_gone(entry.name, mtime):
            _remove(Path(entry.path))
            removed.append(Path(entry.path))
    return removed


# --------------------------------------------------------------------------------------------
# Writing
# --------------------------------------------------------------------------------------------


def _reason(exc: OSError, path: str | os.PathLike | None = None) -> str:
    """Why ``exc`` happened, in words; a short write without an errno (numpy's ``tofile``:
    "4092 requested and 326 written") on a full file system is called what it is."""
    if exc.strerror:
        return exc.strerror
    if path is not None:
        try:
            if shutil.disk_usage(Path(path).parent).free == 0:
                return f"{os.strerror(28)} ({exc})"
        except OSError:
            pass
    return str(exc) or type(exc).__name__


@contextmanager
def writing(path: str | os.PathLike) -> Iterator[None]:
    """Turn an ``OSError`` raised while writing ``path`` into a one-line refusal naming it."""
    try:
        yield
    except OSError as exc:
        raise MeshtumbleError(f"{display_path(path)}: {_reason(exc, path)}; nothing was kept") from None


def check_writable_dir(out: str | os.PathLike, create: bool = False, option: str = "--out") -> Path:
    """Check that run folders can be made in ``out``; create it (and its parents) if ``create``.

    Without ``create`` nothing is made: a missing ``out`` passes if its nearest existing
    parent is a writable folder, so bad options are refused before any work and leave no trace.
    An empty ``out`` is refused (``option`` names it in the message).
    """
    if not str(out).strip():
        raise MeshtumbleError(f"{option} {str(out)!r}: empty folder name (e.g. {option} outputs)")
    if "\0" in str(out):
        raise MeshtumbleError(f"{option}: the folder name contains a NUL character")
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
        missing = [p for p in (Path(out), *Path(out).parents) if not p.exists()]
        self.out = check_writable_dir(out, create=True)
        self._created = missing  # folders made for this run: removed again if it fails
        self.name = name
        self.tmp: Path | None = None
        self.path: Path | None = None

    def __enter__(self) -> RunFolder:
        sweep_stale_temporaries(self.out)
        tmp = self.out / temporary_name(self.name)
        with uninterrupted():
            try:
                os.mkdir(tmp, 0o700)
            except OSError as exc:
                self._remove_created()
                raise MeshtumbleError(
                    f"{self.out / self.name}: cannot create the run folder ({_reason(exc)})"
                ) from None
            _register(tmp, self.out / self.name)
        self.tmp = tmp
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            try:
                with uninterrupted():
                    self.path = publish(self.tmp, self.out, self.name)
                    _unregister(self.tmp)
            except OSError as error:
                self._discard()
                raise MeshtumbleError(
                    f"{self.out / self.name}: cannot publish the run folder ({_reason(error)}); nothing was kept"
                ) from None
            except BaseException:
                self._discard()
                raise
            return
        name = display_path(exc.filename) if isinstance(exc, OSError) and exc.filename else self.out / self.name
        self._discard()
        if isinstance(exc, OSError):  # a write that was not wrapped in writing(): name its file
            raise MeshtumbleError(f"{name}: {_reason(exc)}; nothing was kept") from None

    def _discard(self) -> None:
        with uninterrupted():
            _remove(self.tmp)
            _unregister(self.tmp)
            self._remove_created()

    def _remove_created(self) -> None:
        for folder in self._created:  # deepest first; only if still empty
            try:
                folder.rmdir()
            except OSError:
                break


def publish(tmp: Path, out: Path, name: str) -> Path:
    """Rename the finished ``tmp`` folder to ``out/name``, adding ``_2``, ``_3``… if taken."""
    for n in range(1, 10_000):
        final = out / (name if n == 1 else f"{name}_{n}")
        try:
            os.mkdir(final)  # claim the name atomically; the rename then replaces the empty folder
        except FileExistsError:
            continue
        try:
            os.replace(tmp, final)
        except OSError:
            os.rmdir(final)
            raise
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
    if not str(path).strip():
        raise MeshtumbleError(f"{str(path)!r}: empty file name")
    final = Path(path)
    if final.is_dir():
        raise MeshtumbleError(f"{final}: is a directory")
    if final.exists() and not overwrite:
        raise MeshtumbleError(f"{final}: already exists (refusing to overwrite)")
    if not final.parent.is_dir():
        raise MeshtumbleError(f"{final}: folder {final.parent} does not exist")
    shown = display_path(final)
    sweep_stale_temporaries(final.parent)
    tmp = final.with_name(temporary_name(final.name))
    with uninterrupted():
        try:  # O_EXCL: ours alone; mode 0o666 & umask, like any file the user creates
            os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
        except OSError as exc:
            raise MeshtumbleError(f"{shown}: cannot write in {display_path(final.parent)} ({exc.strerror})") from None
        _register(tmp, final)
    try:
        with writing(final):
            yield tmp
        if not tmp.is_file() or tmp.stat().st_size == 0:
            raise MeshtumbleError(f"{shown}: nothing was written")
        with uninterrupted(), writing(final):
            if overwrite:
                os.replace(tmp, final)
                return
            try:
                os.link(tmp, final)
            except FileExistsError:
                raise MeshtumbleError(f"{shown}: already exists (refusing to overwrite)") from None
            except OSError:  # a file system without hard links: check, then rename
                if final.exists():
                    raise MeshtumbleError(f"{shown}: already exists (refusing to overwrite)") from None
                os.replace(tmp, final)
    finally:
        with uninterrupted():
            tmp.unlink(missing_ok=True)
            _unregister(tmp)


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


def plot_series(path: Path, t: np.ndarray, series: np.ndarray, labels: list[str], title: str, ylabel: str) -> Path:
    """A titled line plot of ``series`` (N, k) against time, with units and a legend."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9, 4.5), dpi=120, layout="constrained")
    ax = fig.add_subplot()
    for column, label in zip(np.asarray(series).T, labels):
        ax.plot(t, column, label=label, linewidth=1.0)
    ax.set(title=title, xlabel="time t (s)", ylabel=ylabel, xlim=(t[0], t[-1]))
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right")
    with writing(path):
        fig.savefig(path)
    return path
