"""``meshtumble replay``: open a recording in the Rerun viewer (native, or web on loopback), or
export it with the web viewer as a folder to host (``--export-html DIR``).

The work is done by :mod:`meshtumble.replay` (finding and checking the ``.rrd``, starting and
supervising the viewer) and :mod:`meshtumble.webexport`; this module only reads the command line.
"""

from __future__ import annotations

import shlex
import sys
from pathlib import Path

from ..errors import MeshtumbleError
from ..replay import (
    STOPPED_BY_CTRL_C,
    has_display,
    rerun_executable,
    resolve_target,
    serve_web,
    supervise,
    validate_recording,
)

HELP = "open a recording (FILE.rrd, or a folder's: a run's tumble.rrd, a sweep's polhodes.rrd) in the Rerun viewer"


def add_args(parser) -> None:
    parser.add_argument(
        "target", metavar="FILE.rrd|FOLDER", help="a recording, or a folder holding one (a run's, a sweep's)"
    )
    parser.add_argument(
        "--web",
        action="store_true",
        help="serve the web viewer on 127.0.0.1 (works without a display); Ctrl-C stops it",
    )
    parser.add_argument("--port", type=int, default=9090, metavar="P", help="web viewer HTTP port (default 9090)")
    parser.add_argument(
        "--export-html",
        metavar="DIR",
        help="write a new folder DIR with the web viewer, the recording and an index.html opening it, "
        "for any static file server (e.g. python -m http.server --bind 127.0.0.1 -d DIR)",
    )


def run(args) -> int:
    recording = validate_recording(resolve_target(Path(args.target)))
    if args.export_html is not None:
        if not args.export_html.strip():
            raise MeshtumbleError(f"--export-html {args.export_html!r}: give the name of a new folder")
        if args.web:
            raise MeshtumbleError("--export-html and --web: choose one (serve the exported folder instead)")
        from ..webexport import export_html

        folder = export_html(recording, Path(args.export_html))
        serve = f"python -m http.server --bind 127.0.0.1 -d {shlex.quote(str(folder))}"
        print(f"meshtumble: web viewer and {recording.name} in {folder}/ (serve it: {serve})")
        return 0
    if args.web:
        code = serve_web(recording, web_port=args.port, announce=_announce)
    elif not has_display():
        print(
            "meshtumble: no display (neither DISPLAY nor WAYLAND_DISPLAY is set); "
            "use --web to serve the viewer on http://127.0.0.1",
            file=sys.stderr,
        )
        return 2
    else:
        code = supervise([rerun_executable(), str(recording)])
    if code == STOPPED_BY_CTRL_C:
        print("meshtumble: viewer stopped", file=sys.stderr)
    return code


def _announce(url: str) -> None:
    print(f"meshtumble: web viewer at {url} (Ctrl-C stops)", flush=True)
