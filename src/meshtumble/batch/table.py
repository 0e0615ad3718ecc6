"""The results table of a batch: flattened rows, written to ``.parquet`` or ``.csv`` by suffix.

Flattening (:func:`flatten`), one rule throughout: nested objects become columns joined by
``.`` (``material.density_kg_m3``, ``mesh.triangles``); a list of numbers (of any nesting) becomes
one column per element, its indices joined by ``.`` (``centroid_m.0``,
``inertia_centroid_kg_m2.0.1`` = Ixy); any other list (``mesh.warnings``, an assembly's ``parts``)
is one column of JSON text. A key whose value is null in one file and an object in another
(``tessellation_error``) keeps both forms. :func:`unflatten` undoes it.

The table is written whole, atomically (:func:`meshtumble.outputs.atomic_output`, replacing the
previous one in one rename): an interrupted write leaves the previous table intact. Columns
are the union of the rows' keys, the batch's own (``file``, ``status``, ``error``, ``seconds``,
``sha256``...) first.
"""

from __future__ import annotations

import csv
import json
import math
import os
from pathlib import Path

from ..errors import MeshtumbleError

__all__ = [
    "FORMATS",
    "LEADING",
    "SEPARATOR",
    "check_out",
    "flatten",
    "read_own_table",
    "read_table",
    "unflatten",
    "write_table",
]

#: joins the keys of nested objects and the indices of lists of numbers
SEPARATOR = "."
#: table suffix -> format
FORMATS = {".parquet": "parquet", ".csv": "csv"}
#: columns first in every table, in this order
LEADING = ("file", "status", "error", "seconds", "sha256", "duplicate_of", "options", "batch")


def check_out(out: str | os.PathLike) -> str:
    """The table format of ``out`` by its suffix; refused in one line naming ``--out``."""
    suffix = Path(out).suffix.lower()
    if suffix not in FORMATS:
        raise MeshtumbleError(f"--out {out}: unknown table format {suffix or '(no suffix)'!r} (use .parquet or .csv)")
    if Path(out).is_dir():
        raise MeshtumbleError(f"--out {out}: is a folder")
    parent = Path(out).parent
    if not parent.is_dir():
        raise MeshtumbleError(f"--out {out}: folder {parent} does not exist")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise MeshtumbleError(f"--out {out}: folder {parent} is not writable")
    return FORMATS[suffix]


def _numeric_list(value) -> bool:
    if isinstance(value, list):
        return bool(value) and all(_numeric_list(v) for v in value)
    return isinstance(value, int | float) and not isinstance(value, bool)


def flatten(obj: dict, prefix: str = "") -> dict:
    """``obj`` (an ``analyze --json`` object) as one flat row (module docstring)."""
    row: dict = {}
    for key, value in obj.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            row.update(flatten(value, name + SEPARATOR))
        elif isinstance(value, list) and _numeric_list(value):
            for i, item in enumerate(value):
                if isinstance(item, list):
                    row.update(flatten({str(i): item}, name + SEPARATOR))
                else:
                    row[f"{name}{SEPARATOR}{i}"] = item
        elif isinstance(value, list):
            row[name] = json.dumps(value)
        else:
            row[name] = value
    return row


def unflatten(row: dict) -> dict:
    """The nested object of a row made by :func:`flatten` (numbered keys back into lists; JSON
    text of lists back into lists; null cells dropped)."""
    out: dict = {}
    for name, value in row.items():
        if value is None or (isinstance(value, float) and math.isnan(value)):
            continue
        if isinstance(value, str) and value.startswith("["):
            try:
                value = json.loads(value)
            except ValueError:
                pass
        keys = name.split(SEPARATOR)
        node = out
        for key in keys[:-1]:
            node = node.setdefault(key, {})
        node[keys[-1]] = value
    return _lists(out)


def _lists(node):
    if not isinstance(node, dict):
        return node
    node = {k: _lists(v) for k, v in node.items()}
    if node and all(k.isdigit() for k in node):
        return [node[str(i)] for i in range(len(node))]
    return node


def columns_of(rows: list[dict]) -> list[str]:
    """The union of the rows' keys: :data:`LEADING` first, then in the order first seen."""
    seen = dict.fromkeys(c for c in LEADING if any(c in r for r in rows))
    for row in rows:
        seen.update(dict.fromkeys(row))
    return list(seen)


def write_table(rows: list[dict], out: str | os.PathLike) -> None:
    """Write ``rows`` to ``out`` (``.parquet`` or ``.csv``), replacing it atomically."""
    from ..outputs import atomic_output

    fmt = check_out(out)
    columns = columns_of(rows)
    with atomic_output(out, overwrite=True) as tmp:
        if fmt == "parquet":
            _write_parquet(rows, columns, tmp)
        else:
            _write_csv(rows, columns, tmp)


def _write_parquet(rows: list[dict], columns: list[str], path: Path) -> None:
    import pyarrow as pa
    import pyarrow.parquet as pq

    arrays = {}
    for column in columns:
        values = [row.get(column) for row in rows]
        try:
            arrays[column] = pa.array(values)
        except (pa.ArrowInvalid, pa.ArrowTypeError):  # mixed kinds across files: text for all
            arrays[column] = pa.array([None if v is None else json.dumps(v) for v in values], pa.string())
    pq.write_table(pa.table(arrays), path)


def _write_csv(rows: list[dict], columns: list[str], path: Path) -> None:
    with open(path, "w", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, fieldnames=columns, restval="")
        writer.writeheader()
        for row in rows:
            writer.writerow({k: ("" if v is None else v) for k, v in row.items()})


def read_table(out: str | os.PathLike) -> list[dict]:
    """The rows of an existing table (``[]`` if there is none). A CSV's cells come back as text
    (empty: None), a Parquet table's with their types; either is written back unchanged.

    Raises
    ------
    MeshtumbleError
        When ``out`` exists but is not a table of that format (it is not overwritten).
    """
    fmt = check_out(out)
    if not os.path.exists(out):
        return []
    try:
        if fmt == "parquet":
            import pyarrow.parquet as pq

            return pq.read_table(out).to_pylist()
        with open(out, newline="", encoding="utf-8") as f:
            return [{k: (v if v != "" else None) for k, v in row.items()} for row in csv.DictReader(f)]
    except Exception as exc:  # pyarrow raises its own types on a damaged file
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise MeshtumbleError(f"--out {out}: exists but cannot be read as a {fmt} table ({first})") from None


def read_own_table(out: str | os.PathLike) -> list[dict]:
    """The rows of the batch table ``out`` to resume (``[]`` if there is none), refused in one
    line when ``out`` exists and is not a table a batch wrote (:func:`check_ours`)."""
    rows = read_table(out)
    if os.path.exists(out):
        check_ours(out, rows)
    return rows


#: the columns every table a batch writes has, by which a table is known to be meshtumble's
OWN_COLUMNS = ("file", "status", "sha256", "options", "batch")


def check_ours(out: str | os.PathLike, rows: list[dict]) -> None:
    """Refuse a file that is not a batch's table (empty, a header alone, other columns, rows
    without the options they were made with): it is never overwritten."""
    columns = set().union(*rows) if rows else set()
    missing = [c for c in OWN_COLUMNS if c not in columns]
    if missing or not rows or any(not isinstance(r.get("options"), str) for r in rows):
        why = (
            f"no {', '.join(map(repr, missing))} column"
            if missing
            else "no rows"
            if not rows
            else "rows without options"
        )
        raise MeshtumbleError(
            f"--out {out}: exists and is not a meshtumble batch table ({why}); it is not overwritten: "
            "use another --out (see meshtumble batch --help)"
        )
