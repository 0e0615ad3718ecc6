"""Names of run folders: ``<part>_<label>_<YYYYmmdd_HHMMSS>``."""

from __future__ import annotations

from datetime import datetime


def run_folder_name(part: str, label: str, when: datetime | None = None) -> str:
    """``<part>_<label>_<YYYYmmdd_HHMMSS>``, with characters unsafe in file names replaced."""
    stamp = (when or datetime.now()).strftime("%Y%m%d_%H%M%S")
    safe = "".join(c if c.isalnum() or c in "-._" else "-" for c in f"{part}_{label}").strip("-.")
    return f"{safe}_{stamp}"
