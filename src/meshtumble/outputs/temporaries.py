"""Temporary names: ``.meshtumble-tmp-<host>-<pid>-<random>.<name>``, recognised and swept.

A later run that finds a temporary whose owner process is gone (killed with ``kill -9``, a power
cut) removes it (:func:`sweep_stale_temporaries`); this process's own are registered until they
are published or removed (:func:`remove_own_temporaries`).
"""

from __future__ import annotations

import os
import re
import secrets
import shutil
import socket
from pathlib import Path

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
    removed: list[Path] = []
    try:
        entries = [e for e in os.scandir(os.fspath(folder)) if e.name.startswith(TEMP_PREFIX)]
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
