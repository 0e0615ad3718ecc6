"""The ``meshtumble`` command line: a thin layer over the stages.

One module per subcommand, each with ``HELP``, ``add_args(parser)`` and ``run(args) -> int``.
Heavy libraries (trimesh, scipy, matplotlib, rerun) are imported inside ``run`` so that
``meshtumble --help`` stays fast.
"""

from __future__ import annotations

import argparse
import importlib
import json
import sys

from .. import __version__
from ..errors import MeshtumbleError

#: subcommand name -> module under meshtumble.cli
SUBCOMMANDS = {
    "analyze": "analyze",
    "simulate": "simulate",
    "tumble": "tumble",
    "replay": "replay",
    "shape": "shape",
    "materials": "materials",
}


def _load(name: str):
    return importlib.import_module(f"{__name__}.{SUBCOMMANDS[name]}")


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line (``meshtumble: error: ...``) and exit 2."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    """The full argument parser (imports each subcommand module, which are all light)."""
    parser = _Parser(
        prog="meshtumble",
        description="From a CAD part to its mass properties and its torque-free tumbling.",
    )
    parser.add_argument("--version", action="version", version=f"meshtumble {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in SUBCOMMANDS:
        try:
            module = _load(name)
        except ModuleNotFoundError as exc:  # a subcommand not built yet
            if exc.name != f"{__name__}.{SUBCOMMANDS[name]}":
                raise
            continue
        p = sub.add_parser(name, help=module.HELP, description=module.HELP)
        module.add_args(p)
        p.set_defaults(_run=module.run)
    return parser


def _refuse(exc: Exception, as_json: bool) -> int:
    """Print a refusal in one line (JSON with ``--json``); exit code 2.

    An ``OSError`` (disk full, permission denied…) that reaches here is reported as
    ``<file>: <reason>``; the stages have already removed anything half-written.
    """
    if isinstance(exc, OSError):
        message = f"{exc.filename}: {exc.strerror}" if exc.filename and exc.strerror else f"cannot write: {exc}"
    else:
        message = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
    if as_json:
        print(json.dumps({"error": message}))
    else:
        print(f"meshtumble: error: {message}", file=sys.stderr)
    return 2


def main(argv: list[str] | None = None) -> int:
    """Run the command line with ``argv`` (default ``sys.argv[1:]``); return the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version, or a usage error already printed in one line
        return int(exc.code or 0)
    if not hasattr(args, "_run"):
        parser.print_help()
        return 2
    try:
        return int(args._run(args) or 0)
    except (MeshtumbleError, OSError) as exc:
        return _refuse(exc, getattr(args, "json", False))
    except KeyboardInterrupt:
        print("meshtumble: interrupted", file=sys.stderr)
        return 130
