"""Publishing: run folders and files built under a temporary name and renamed into place when complete.

A failed or interrupted run leaves nothing behind and an existing folder or file is never
overwritten. A write that fails (a full disk, a quota) is refused in one line naming the file it
was writing (:func:`writing`).
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from ..errors import MeshtumbleError
from .signals import uninterrupted
from .temporaries import _register, _remove, _unregister, display_path, sweep_stale_temporaries, temporary_name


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
        from .naming import fit_name

        self.name = fit_name(name)  # a 200-character part name still makes a folder
        self.tmp = self.out / temporary_name(self.name)
        self._path: Path | None = None

    @property
    def path(self) -> Path:
        """The published run folder (once the ``with`` block has succeeded)."""
        if self._path is None:
            raise RuntimeError(f"{self.out / self.name}: the run folder is not published")
        return self._path

    def __enter__(self) -> RunFolder:
        sweep_stale_temporaries(self.out)
        tmp = self.tmp
        with uninterrupted():
            try:
                os.mkdir(tmp, 0o700)
            except OSError as exc:
                self._remove_created()
                raise MeshtumbleError(
                    f"{self.out / self.name}: cannot create the run folder ({_reason(exc)})"
                ) from None
            _register(tmp, self.out / self.name)
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            try:
                with uninterrupted():
                    self._path = publish(self.tmp, self.out, self.name)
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
    """Rename the finished ``tmp`` folder to ``out/name``, adding ``_2``, ``_3``… if taken; its mode
    becomes that of any folder the user makes (0o777 less the umask: the 0o700 it was built with
    kept it private only while unfinished)."""
    os.chmod(tmp, 0o777 & ~_umask())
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


def _umask() -> int:
    """The process's umask (read by setting it and setting it back)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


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
