"""Run folders and the files in them, published whole or not at all.

- :mod:`~meshtumble.outputs.publish`: :class:`RunFolder` and :func:`atomic_output` (built under a
  temporary name, renamed into place when complete), :func:`writing` (a failed write is one line
  naming the file), :func:`check_writable_dir`;
- :mod:`~meshtumble.outputs.temporaries`: the temporary names, and the sweep of those whose owner
  process is gone;
- :mod:`~meshtumble.outputs.signals`: SIGINT, SIGTERM and SIGHUP raise :class:`Interrupted`
  (:func:`handle_signals`), deferred over a step that must not be cut (:func:`uninterrupted`);
- :mod:`~meshtumble.outputs.naming`: run folder names;
- :mod:`~meshtumble.outputs.tables` and :mod:`~meshtumble.outputs.plots`: CSV and text files, plots;
- :mod:`~meshtumble.outputs.drawing`: the drawing scale and color the recording and the video share.

The TOML writer is :mod:`meshtumble.tomlfile`; what a run writes is :data:`meshtumble.writers.WRITERS`.
"""

from __future__ import annotations

from .drawing import PART_COLOR, part_radius
from .naming import run_folder_name
from .plots import plot_series
from .publish import RunFolder, atomic_output, check_writable_dir, publish, writing
from .signals import STOP_SIGNALS, Interrupted, handle_signals, uninterrupted
from .tables import write_csv, write_text
from .temporaries import (
    TEMP_PREFIX,
    display_path,
    owner_is_gone,
    remove_own_temporaries,
    sweep_stale_temporaries,
    temporary_name,
)

__all__ = [
    "PART_COLOR",
    "STOP_SIGNALS",
    "TEMP_PREFIX",
    "Interrupted",
    "RunFolder",
    "atomic_output",
    "check_writable_dir",
    "display_path",
    "handle_signals",
    "owner_is_gone",
    "part_radius",
    "plot_series",
    "publish",
    "remove_own_temporaries",
    "run_folder_name",
    "sweep_stale_temporaries",
    "temporary_name",
    "uninterrupted",
    "write_csv",
    "write_text",
    "writing",
]
