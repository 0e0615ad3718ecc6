"""Write a tumbling run to a Rerun ``.rrd`` file (mesh, attitude, plots and layout in one file).

- :mod:`~meshtumble.recording.write`: :func:`write_recording` (keyword arrays, as the README shows),
  :func:`record_run` (a :class:`meshtumble.record.RunRecord`) and :func:`write_combined_recording`;
- :mod:`~meshtumble.recording.log`: what a run logs (entities below), column-wise;
- :mod:`~meshtumble.recording.layout`: entity paths of a run and the blueprint;
- :mod:`~meshtumble.recording.thin`: the lossless thinning of long runs (polhode, errors, constants);
- :mod:`~meshtumble.recording.stream`: Rerun plumbing (quiet import, ``RERUN=on`` for the file
  sink, in-memory encoding, the bytes published by Python).

The input is checked once, by :class:`meshtumble.record.MotionRecord`.
Everything is sent column-wise: one ``send_columns`` call per quantity, one row per sample,
no decimation of the attitude or of the plotted series. Rerun encodes the recording (footer
included) into memory; the bytes are written by Python to a temporary name in the target folder
and then published under its final name, so a full disk is one error naming the file, never a
hang in Rerun's file sink; an existing file is never overwritten.

Entity layout of :func:`write_recording` (``world`` is Rerun's name for the inertial frame)::

    /world                        view coordinates (right-handed, Z up) and the inertial axes
    /world/body                   attitude (Transform3D quaternion) and omega in part axes
                                  (Scalars, 3 series, rad/s), every sample on ``sim_time``
    /world/body/mesh              the part, static, in the part frame
    /world/body/parts/<name>      an assembly's parts instead of mesh: one mesh each, static, in
                                  the part frame, in its palette color (record.PART_PALETTE by
                                  component order)
    /world/body/point_masses      an assembly's point masses: points at their part-frame
                                  positions, labelled "<name>: <mass> kg"
    /world/body/principal_axes    the three principal axes (arrows)
    /world/body/principal_axes/labels  their moments, beyond the arrows' tips (one run only)
    /world/body/polhode           the tip of omega in the part frame (line strip, static)
    /world/angular_momentum       L in the inertial frame, every sample (fixed for a free body)
    /plots/energy                 kinetic energy (J)
    /plots/momentum               |L| (kg m^2/s)
    /plots/errors                 relative energy and momentum errors (1)
    /plots/errors_log10           the same as log₁₀ |error| (0 at 10⁻¹⁷), what the blueprint plots

A single part's layout has no ``parts`` or ``point_masses``. A combined recording holds the same
entities under ``/world/<run>/`` for each run.

Why omega lives on ``/world/body``: every time-varying entity carries its own 16-byte row id
and 8-byte time per sample (about 2.8 MB per 200k samples after compression), so the angular
velocity shares the attitude's rows. Conserved quantities (energy, |L|, the L arrow) are sent
only where their float32 value changes (see :func:`~meshtumble.recording.log.send_series`):
lossless, a few rows.

Rerun is imported inside the functions so that importing this package stays cheap.
"""

from __future__ import annotations

from .log import vertex_normals
from .stream import APPLICATION_ID, FLUSH_TIMEOUT, TIMELINE, durations_ns, import_rerun
from .thin import MAX_ERROR_ROWS, MAX_POLHODE_POINTS
from .write import record_run, write_combined_recording, write_recording

__all__ = [
    "APPLICATION_ID",
    "FLUSH_TIMEOUT",
    "MAX_ERROR_ROWS",
    "MAX_POLHODE_POINTS",
    "TIMELINE",
    "durations_ns",
    "import_rerun",
    "record_run",
    "vertex_normals",
    "write_combined_recording",
    "write_recording",
]
