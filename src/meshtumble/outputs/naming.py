"""Names of run folders: ``<part>_<label>_<YYYYmmdd_HHMMSS>``."""

from __future__ import annotations

from datetime import datetime


def run_folder_name(part: str, label: str, when: datetime | None = None) -> str:
    """``<part>_<label>_<YYYYmmdd_HHMMSS>``, with characters unsafe in file names replaced."""
    stamp = (when or datetime.now()).strftime("%Y%m%d_%H%M%S")
    safe = "".join(c if c.isalnum() or c in "-._" else "-" for c in f"{part}_{label}").strip("-.")
    return f"{safe}_{stamp}"


#: most bytes of a run or export folder's name (UTF-8): file systems allow 255, the temporary
#: name it is built under adds its own prefix and suffix
NAME_BYTES = 200
#: characters kept at the end of a name cut to :data:`NAME_BYTES` (its time stamp or format)
KEPT_TAIL = 24


def fit_name(name: str, limit: int = NAME_BYTES) -> str:
    """``name`` cut to at most ``limit`` bytes of UTF-8, its head shortened (never within a
    character) and its last :data:`KEPT_TAIL` characters kept; unchanged when it fits."""
    if len(name.encode("utf-8")) <= limit:
        return name
    tail = name[-KEPT_TAIL:]
    room = limit - len(tail.encode("utf-8"))
    head = name[:-KEPT_TAIL].encode("utf-8")[:room].decode("utf-8", errors="ignore")
    return head + tail
