"""A batch: the mass properties of many files, each a row of the results table, on Dask.

Each file is analyzed by :func:`analyze_file` on a worker (``massprops.analyze_part``, the stage
``meshtumble analyze`` calls; small files a few to a task, :func:`file_groups`), which never
raises: a refusal (:class:`MeshtumbleError`) is a row with ``status = "refused"`` and the one-line
reason, any other exception ``"failed"`` with its type.
A worker that dies (a crash in a reader's C code, out of memory) has its task re-run elsewhere
(Dask's ``retries`` and the scheduler's allowed failures); a file that kills every worker it
meets is a ``"failed"`` row naming that (a group whose worker died is split, each file tried
alone, so that its other files are not blamed). Nothing ends the batch but the user.

Rows are checkpointed (the whole table rewritten atomically) at most every
:data:`CHECKPOINT_SECONDS` and when the batch ends or is interrupted; a rerun with the same
``--out`` keeps the rows there and analyses only files whose content hash (sha256) is not already
in the table under their path (``failed`` rows are tried again: a crash may not recur). A file
whose content is already in the table (or earlier in this batch) under another path is not
analyzed again: its row is the other's, with its own ``file`` and ``part`` and ``duplicate_of``
naming the file analyzed. Assembly TOMLs are never treated as
copies (their relative file references make the same text mean different parts).
"""

from __future__ import annotations

import json
import os
import time
import uuid
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from ..errors import MeshtumbleError
from ..requests import Deflection, PartSpec, SurfaceMethod, is_assembly_file
from ..surfacekeys import surface_record
from .files import expand_paths, sha256
from .table import check_out, flatten, read_own_table, write_table

__all__ = [
    "CHECKPOINT_SECONDS",
    "BatchOptions",
    "BatchSummary",
    "analyze_file",
    "analyze_group",
    "file_groups",
    "run_batch",
]

#: longest time between two writes of the table while a batch runs, s
CHECKPOINT_SECONDS = 5.0
#: most bytes and files of one task: small files share a task (Dask costs a few ms per task; a
#: 1 MB binary STL, 20k triangles, takes ~0.1 s to analyze)
GROUP_BYTES = 1 << 20
GROUP_FILES = 16


@dataclass(frozen=True)
class BatchOptions:
    """What every file of a batch is analyzed with (``--material``, ``--density``, ``--units``,
    ``--weld-tol``, ``--union``, ``--material-map``, ``--deflection``, the last for its B-rep
    files only, ``--hull``/``--shell``/``--fill-holes`` as ``surface``, and ``--strict``: a file whose
    surfaces cross or whose bodies or solids overlap is a ``refused`` row); recorded in each row's
    ``options`` (JSON) so that a resumed batch is the same.
    The options left at their defaults are not written, so that a table made before an option
    existed is resumed alike."""

    material: str | None = None
    density: str | None = None
    units: str | None = None
    weld_tol: float | None = None
    union: bool = False
    material_map: str | None = None
    deflection: Deflection | None = None
    geometry: str | None = None
    surface: SurfaceMethod | None = None
    package_path: tuple[str, ...] | None = None
    strict: bool = False

    def to_json(self) -> str:
        settings: dict = {"material": self.material, "density": self.density, "units": self.units}
        settings["weld_tol"] = self.weld_tol
        if self.union:
            settings["union"] = True
        if self.surface is not None:
            settings.update(surface_record(self.surface))
        if self.strict:
            settings["strict"] = True
        if self.material_map is not None:
            settings["material_map"] = self.material_map
        if self.deflection is not None:
            settings["deflection"] = [self.deflection.linear, self.deflection.angular]
        robots = {"geometry": self.geometry, "package_path": self.package_path}  # recorded only when given
        settings.update({k: v for k, v in robots.items() if v is not None})
        return json.dumps(settings, sort_keys=True)

    def spec(self, path: str) -> PartSpec:
        """The :class:`~meshtumble.requests.PartSpec` of one file (a deflection for a B-rep file only)."""
        from ..cad import CAD_FORMATS

        brep = Path(path).suffix.lower() in CAD_FORMATS
        return PartSpec(
            source=path,
            units=self.units,
            weld_tol=self.weld_tol,
            union=self.union,
            material_map=self.material_map,
            deflection=self.deflection if brep else None,
            surface=self.surface,
            strict=self.strict,
        )


@dataclass(frozen=True)
class BatchSummary:
    """What a batch did: counts of the rows by status (this batch's and the kept ones'), the files
    analyzed now, those kept from the table, the copies, the wall time (s) and the table."""

    ok: int
    refused: int
    failed: int
    analyzed: int
    kept: int
    copies: int
    seconds: float
    out: str

    def to_dict(self) -> dict:
        """What ``batch --json`` prints: the counts, the seconds and the table (its absolute path)."""
        return {
            "ok": self.ok,
            "refused": self.refused,
            "failed": self.failed,
            "analyzed": self.analyzed,
            "kept": self.kept,
            "copies": self.copies,
            "seconds": self.seconds,
            "table": str(Path(self.out).resolve()),
        }

    def line(self) -> str:
        extra = [f"{self.kept} already in the table"] if self.kept else []
        extra += [f"{self.copies} {'copy' if self.copies == 1 else 'copies'} of another file"] if self.copies else []
        more = f" ({', '.join(extra)})" if extra else ""
        return (
            f"batch: {self.ok} ok, {self.refused} refused, {self.failed} failed; {self.analyzed} analyzed "
            f"in {self.seconds:.1f} s{more} -> {self.out}"
        )


def analyze_file(path: str, options: BatchOptions) -> dict:
    """One file's row: ``status``, ``error``, ``seconds`` and the flattened ``analyze --json`` keys.

    Runs on a worker; never raises (module docstring).
    """
    start = time.perf_counter()
    row: dict = {"file": path}
    try:
        import warnings

        from ..robots import is_description

        if is_description(path):
            from ..robots.report import batch_row

            return {**row, **batch_row(path, options), "seconds": time.perf_counter() - start}

        from ..massprops import analyze_part
        from ..materials import resolve_material

        material = None
        if options.material is not None or options.density is not None:
            material = resolve_material(options.material, options.density)
        before = sha256(path)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # what matters is in the row (mesh.warnings)
            analysis = analyze_part(options.spec(path), material)
        if sha256(path) != before:
            raise MeshtumbleError(f"{path}: changed while it was analyzed (run the batch again)")
        row.update(status="ok", error=None, sha256=before, **flatten(analysis.to_dict()))
    except MeshtumbleError as exc:
        row.update(status="refused", error=_first_line(exc))
    except Exception as exc:  # a bug or a library's own error: the file's row says so, the batch goes on
        row.update(status="failed", error=f"{type(exc).__name__}: {_first_line(exc)}")
    row["seconds"] = time.perf_counter() - start
    return row


def _first_line(exc: BaseException) -> str:
    text = str(exc)
    return text.splitlines()[0] if text else type(exc).__name__


def _copy_row(row: dict, path: str) -> dict:
    """The row of ``path``, a copy of the file of ``row``: the same values under its own name."""
    original = row["file"]
    copy = dict(row)
    copy["file"] = path
    if row.get("part") == Path(original).stem:
        copy["part"] = Path(path).stem
    if isinstance(row.get("error"), str):
        copy["error"] = row["error"].replace(original, path)
    copy["duplicate_of"] = row.get("duplicate_of") or original
    copy["seconds"] = 0.0
    return copy


def _copy_key(path: str, digest: str | None) -> tuple[str, str] | None:
    """Files with the same key have the same content and are read alike (the same suffix); None
    for a file never taken as a copy (unreadable, or an assembly TOML)."""
    suffix = Path(path).suffix.lower()
    return None if digest is None or is_assembly_file(path) or suffix in (".urdf", ".xml") else (digest, suffix)


Progress = Callable[[int, int, float], None]


def run_batch(
    paths: list[str],
    options: BatchOptions,
    out: str,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: Progress | None = None,
    analyze: Callable[[str, BatchOptions], dict] = analyze_file,
) -> BatchSummary:
    """Analyze the files of ``paths`` into the table ``out`` (module docstring).

    Parameters
    ----------
    paths : list of str
        Files, folders, globs (:func:`~meshtumble.batch.files.expand_paths`).
    options : BatchOptions
    out : str
        ``.parquet`` or ``.csv``; an existing table is resumed (same options only).
    workers : int, optional
        Processes of the local cluster (default: one per CPU); ignored with ``scheduler``.
    scheduler : str, optional
        Address of an existing Dask scheduler (``tcp://HOST:PORT``).
    progress : callable(done, total, elapsed_s), optional
        Called after each file analyzed.
    analyze : callable(path, options) -> dict
        The task (default :func:`analyze_file`); importable by the workers.

    Raises
    ------
    MeshtumbleError
        Bad ``paths``, ``out`` or options, a table made with other options, an unreachable
        scheduler: before any work.
    """
    start = time.perf_counter()
    check_out(out)
    if options.material is not None or options.density is not None:
        from ..materials import resolve_material

        resolve_material(options.material, options.density)  # refused here, not in every row
    files = _without_description_meshes(expand_paths(paths), options)
    plain = [f for f in files if not _own_materials(f)]
    if options.material is None and options.density is None and plain and options.material_map is None:
        raise MeshtumbleError(
            f"{plain[0]}: no material: give --material NAME or --density VALUE (only an assembly TOML or a robot "
            "description may name its own masses; see meshtumble batch --help)"
        )
    existing = read_own_table(out)
    settings = options.to_json()
    other = {r.get("options") for r in existing} - {settings}
    if other:
        raise MeshtumbleError(
            f"--out {out}: holds rows made with other options ({sorted(map(str, other))[0]}; now {settings}): "
            f"use another --out"
        )
    batch_id = uuid.uuid4().hex[:12]
    digests = {f: sha256(f) for f in files}
    # a failed row (a crash, a worker that died) may not fail again: only ok and refused rows are kept
    kept = {
        r["file"]: r
        for r in existing
        if (r.get("file"), r.get("sha256")) in digests.items() and r.get("status") in ("ok", "refused")
    }
    known = {
        key: r
        for r in existing
        if (key := _copy_key(str(r.get("file")), r.get("sha256")))
        and not r.get("duplicate_of")
        and r.get("status") in ("ok", "refused")
    }
    new_rows: dict[str, dict] = {}
    to_analyze: list[str] = []
    waiting: dict[tuple[str, str], list[str]] = {}  # copies of a file analyzed in this batch
    for f in files:
        if f in kept:
            continue
        key = _copy_key(f, digests[f])
        if key is not None and key in known:
            new_rows[f] = _copy_row(known[key], f)
        elif key is not None and key in waiting:
            waiting[key].append(f)
        else:
            to_analyze.append(f)
            if key is not None:
                waiting[key] = []
    # rows of other files in the table (not named now) are kept as they are
    named = set(files)
    previous = [r for r in existing if r.get("file") not in named or r.get("file") in kept]

    def table_rows() -> list[dict]:
        return previous + [r for f in files if f in new_rows for r in per_link(new_rows[f])]

    def finish(row: dict) -> None:
        path = row["file"]
        # the hash of what was analyzed (the worker's), else of the file as listed
        row.update(sha256=row.get("sha256") or digests[path], options=settings, batch=batch_id)
        new_rows[path] = row
        key = _copy_key(path, digests[path])
        for copy in waiting.get(key, []) if key is not None else []:
            new_rows[copy] = _copy_row(row, copy)

    for row in new_rows.values():
        row.update(options=settings, batch=batch_id)
        row["sha256"] = digests[row["file"]]
    analyzed = 0
    try:
        if to_analyze:
            analyzed = _run_tasks(to_analyze, options, analyze, finish, workers, scheduler, progress, out, table_rows)
    finally:
        from ..outputs import uninterrupted

        with uninterrupted():  # interrupted or not, what is done is kept
            if new_rows:  # nothing done (refused before any work): nothing written
                write_table(table_rows(), out)
    rows = table_rows()
    counts = {s: sum(r.get("status") == s for r in rows if r.get("file") in named) for s in ("ok", "refused", "failed")}
    return BatchSummary(
        counts["ok"],
        counts["refused"],
        counts["failed"],
        analyzed,
        len(kept),
        sum(1 for f in files if f in new_rows and new_rows[f].get("duplicate_of")),
        time.perf_counter() - start,
        out,
    )


def _without_description_meshes(files: list[str], options: BatchOptions) -> list[str]:
    """``files`` less the mesh files that a robot description among them uses (they are its links'
    geometry, each a row of its own table, not parts of their own)."""
    from ..robots import is_description, load_robot, parse_package_paths

    used: set[str] = set()
    for path in files:
        if is_description(path):
            try:
                robot = load_robot(path, parse_package_paths(options.package_path))
            except MeshtumbleError:
                continue  # its row says why
            used.update(os.path.realpath(p) for _, _, p in robot.mesh_references if p is not None)
    return [f for f in files if os.path.realpath(f) not in used]


def _own_materials(path: str) -> bool:
    """An assembly TOML or a robot description: its masses need no --material."""
    from ..robots import is_description

    return is_assembly_file(path) or is_description(path)


def per_link(row: dict) -> list[dict]:
    """A robot description's row as one row per link (the file's columns repeated, ``link`` and the
    link's own after them); any other row as it is."""
    links = row.get("links")
    if not isinstance(links, list):
        return [row]
    base = {k: v for k, v in row.items() if k != "links"}
    return [{**base, **link} for link in links] or [{**base, "status": "refused", "error": "no links"}]


def analyze_group(paths: list[str], options: BatchOptions, analyze: Callable[[str, BatchOptions], dict]) -> list[dict]:
    """The rows of ``paths``, one task (a few small files share one: Dask's few ms per task is then
    paid once); runs on a worker."""
    return [analyze(path, options) for path in paths]


def file_groups(files: list[str], workers: int) -> list[list[str]]:
    """``files`` in consecutive groups of at most :data:`GROUP_BYTES` (a file larger is alone) and at
    most one eighth of a worker's share, so that every worker gets several tasks to balance."""
    most = max(1, min(GROUP_FILES, len(files) // (8 * max(workers, 1))))
    groups: list[list[str]] = []
    size = 0
    for path in files:
        try:
            length = os.path.getsize(path)
        except OSError:
            length = 0
        if not groups or len(groups[-1]) >= most or size + length > GROUP_BYTES:
            groups.append([])
            size = 0
        groups[-1].append(path)
        size += length
    return groups


def _run_tasks(files, options, analyze, finish, workers, scheduler, progress, out, table_rows) -> int:
    """Submit the files in groups, collect their rows as they complete (checkpointing the table); the
    count done. A group whose worker died every time is split: each of its files is tried alone, so
    that only a file that kills its worker is a ``failed`` row."""
    from ..outputs import uninterrupted
    from .cluster import RETRIES, dask_client

    started = time.perf_counter()
    last_write = started
    done = 0
    with dask_client(workers, scheduler) as client:
        from distributed import as_completed

        groups = file_groups(files, sum(client.nthreads().values()))
        futures = [client.submit(analyze_group, g, options, analyze, retries=RETRIES, pure=False) for g in groups]
        paths_of = {f.key: g for f, g in zip(futures, groups)}
        pending = as_completed(futures)
        try:
            for future in pending:
                paths = paths_of.pop(future.key)
                try:
                    rows = future.result()
                except Exception as exc:  # the task's worker died every time (KilledWorker)
                    future.release()
                    if len(paths) > 1:  # one of them may be the culprit: each alone
                        for path in paths:
                            alone = client.submit(analyze_group, [path], options, analyze, retries=RETRIES, pure=False)
                            paths_of[alone.key] = [path]
                            futures.append(alone)
                            pending.add(alone)
                        continue
                    name = type(exc).__name__
                    why = f"the worker analyzing it died {RETRIES + 1} times" if name == "KilledWorker" else exc
                    rows = [{"file": paths[0], "status": "failed", "error": f"{name}: {why}"}]
                for row in rows:
                    finish(row)
                done += len(rows)
                future.release()
                now = time.perf_counter()
                if progress is not None:
                    progress(done, len(files), now - started)
                if now - last_write > CHECKPOINT_SECONDS and done < len(files):
                    with uninterrupted():
                        write_table(table_rows(), out)
                    last_write = time.perf_counter()
        finally:
            client.cancel([f for f in futures if not f.done()])
    return done
