"""Tasks of the batch tests that run in the worker processes (sent to them with ``Client.upload_file``)."""

from __future__ import annotations

import os
from pathlib import Path

from meshtumble.batch.run import BatchOptions, analyze_file


def counting(path: str, options: BatchOptions) -> dict:
    """analyze_file, logging each call (one line per file analyzed) in ``analyzed.log`` beside the file."""
    with open(Path(path).parent / "analyzed.log", "a") as f:
        f.write(os.path.basename(path) + "\n")
    return analyze_file(path, options)


def dies_once(path: str, options: BatchOptions) -> dict:
    """Kill the worker process the first time a file is seen; a 'doomed' file kills it every time."""
    marker = Path(path).with_suffix(".seen")
    if "doomed" in path or not marker.exists():
        marker.touch()
        os._exit(1)
    return analyze_file(path, options)


def kills_for_doomed(path: str, options: BatchOptions) -> dict:
    """Kill the worker process on every file named 'doomed'; analyze the others."""
    if "doomed" in path:
        os._exit(1)
    return analyze_file(path, options)
