"""The ``meshtumble`` command line: a thin layer over the stages.

One module per subcommand, each with ``HELP``, ``add_args(parser)`` and ``run(args) -> int``.
Heavy libraries (trimesh, scipy, matplotlib, rerun) are imported inside ``run`` so that
``meshtumble --help`` stays fast.

:func:`main` runs a subcommand so that it fails in one line: a refusal or a failed write is
``meshtumble: error: ...`` with exit code 2; SIGINT, SIGTERM and SIGHUP remove what the run had
half-written and exit with 128 + the signal number; a closed pipe on standard output
(``meshtumble materials --json | head -1``) ends quietly with 141 (128 + SIGPIPE), as a command
killed by SIGPIPE does; warnings of the libraries underneath (matplotlib, numpy, trimesh...)
are not shown (``python -W`` or ``PYTHONWARNINGS`` brings them back).
"""

from __future__ import annotations

import argparse
import errno
import importlib
import json
import logging
import os
import re
import signal
import sys
import warnings
from contextlib import contextmanager

from .. import __version__
from ..errors import MeshtumbleError

#: subcommand name -> module under meshtumble.cli
SUBCOMMANDS = {
    "analyze": "analyze",
    "simulate": "simulate",
    "tumble": "tumble",
    "replay": "replay",
    "shape": "shape",
    "export": "export",
    "batch": "batch",
    "sweep": "sweep",
    "materials": "materials",
}


def _load(name: str):
    return importlib.import_module(f"{__name__}.{SUBCOMMANDS[name]}")


#: whether the command line being parsed asked for ``--json`` (its argument errors are JSON too)
_JSON_ASKED = {"value": False}


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line (``meshtumble: error: ...``) and exit 2, also
    as ``{"error": ...}`` on standard output when ``--json`` was asked for; a value that starts
    with a minus and a digit (``--about -1,0,0``, ``--omega -.5,0,0``) is a value, not an option."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = re.compile(r"^-\.?\d")

    def error(self, message: str):
        line = f"{_one_line(message)} (see {self.prog} --help)"
        if _JSON_ASKED["value"]:
            print(json.dumps({"error": line}), flush=True)
        self.exit(2, f"{self.prog}: error: {line}\n")


def build_parser() -> argparse.ArgumentParser:
    """The full argument parser (imports each subcommand module, which are all light)."""
    parser = _Parser(
        prog="meshtumble",
        description="From a CAD part (mesh or STEP) to its mass properties and its tumbling, torque-free or driven.",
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
    """Print a refusal in one line on stderr (and as JSON on stdout with ``--json``); exit code 2.

    An ``OSError`` (disk full, permission denied…) that reaches here is reported as
    ``<file>: <reason>``; the stages have already removed anything half-written.
    """
    if isinstance(exc, OSError):
        if exc.filename and exc.strerror:
            message = f"{exc.filename}: {exc.strerror}"
        elif _stdout_failed(exc):
            message = f"standard output: cannot write ({exc.strerror or exc})"
            as_json = False  # the JSON would go where the error is
        else:
            message = f"cannot write: {exc}"
    else:
        message = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
    message = _one_line(message)
    if as_json:  # for the program reading stdout; the one line on stderr is for the person
        try:
            print(json.dumps({"error": message}), flush=True)
        except OSError:
            pass
    print(f"meshtumble: error: {message}", file=sys.stderr)
    return 2


def _one_line(text: str) -> str:
    """``text`` with line breaks shown as ``\\n`` (an argument may hold one)."""
    return text.replace("\r", "\\r").replace("\n", "\\n")


def _stdout_failed(exc: OSError) -> bool:
    """Whether ``exc`` (no file name) came from printing: raised in a ``meshtumble.cli`` module
    itself (files are written by the stages, which name them), or standard output still fails."""
    tb = exc.__traceback__
    while tb is not None and tb.tb_next is not None:
        tb = tb.tb_next
    printed = tb is not None and os.path.dirname(tb.tb_frame.f_code.co_filename) == os.path.dirname(__file__)
    try:
        _flush_stdout()
    except OSError as again:
        printed = printed or again.errno == exc.errno
    if printed:
        _drop_stdout()
    return printed


def _drop_stdout() -> None:
    """Point standard output at /dev/null, so that the interpreter's last flush cannot fail."""
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):  # replaced (pytest's capture) or closed
        return
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, fd)
        os.close(devnull)
    except OSError:
        pass


#: exit code of a command whose reader closed the pipe (128 + SIGPIPE)
BROKEN_PIPE_EXIT = 128 + 13


@contextmanager
def _quiet_libraries():
    """No warning of the libraries underneath reaches the terminal (unless ``-W`` asks for them),
    and their log records have a handler that drops them (no ``lastResort`` on stderr)."""
    root = logging.getLogger()
    handler = logging.NullHandler()
    root.addHandler(handler)
    try:
        with warnings.catch_warnings():
            if not sys.warnoptions:
                warnings.simplefilter("ignore")
            _show_own_warnings()
            yield
    finally:
        root.removeHandler(handler)


def _show_own_warnings() -> None:
    """meshtumble's own warnings (:class:`~meshtumble.errors.MeshtumbleWarning`) as
    ``meshtumble: warning: <message>``, each message once (inside ``catch_warnings``, which puts
    the filters and ``showwarning`` back)."""
    from ..errors import MeshtumbleWarning

    shown, seen = warnings.showwarning, set()

    def show(message, category, filename, lineno, file=None, line=None):
        if not issubclass(category, MeshtumbleWarning):
            shown(message, category, filename, lineno, file, line)
        elif str(message) not in seen:  # a study's three runs of one part: said once
            seen.add(str(message))
            print(f"meshtumble: warning: {message}", file=sys.stderr)

    warnings.filterwarnings("always", category=MeshtumbleWarning)
    warnings.showwarning = show


def main(argv: list[str] | None = None) -> int:
    """Run the command line with ``argv`` (default ``sys.argv[1:]``); return the exit code.

    The arguments are parsed before the stop signals are handled (:mod:`meshtumble.outputs`
    imports numpy), so that ``--help``, ``--version`` and usage errors stay fast.
    """
    try:
        with _quiet_libraries():
            try:
                args = _parse(argv)
            except KeyboardInterrupt:  # Ctrl-C while parsing: nothing was written
                print("meshtumble: interrupted", file=sys.stderr)
                return 128 + signal.SIGINT
            if isinstance(args, int):
                return args
            from ..outputs import handle_signals

            with handle_signals():
                try:
                    return _run(args)
                except BaseException as exc:  # SIGINT, SIGTERM or SIGHUP: already cleaned up
                    interrupt = _interrupt_in(exc)
                    if interrupt is None:
                        raise
                    signum = getattr(interrupt, "signum", signal.SIGINT)
                    what = "interrupted" if signum == signal.SIGINT else f"stopped by {signal.Signals(signum).name}"
                    print(f"meshtumble: {what}", file=sys.stderr)
                    return 128 + signum
    except BrokenPipeError:  # the reader of our output has gone (| head): stop quietly
        _drop_stdout()
        return BROKEN_PIPE_EXIT


def _interrupt_in(exc: BaseException) -> KeyboardInterrupt | None:
    """The stop signal's ``KeyboardInterrupt`` behind ``exc``, if any: a signal that lands while
    a C extension is imported comes out as ``ImportError: initialization failed`` caused by it."""
    seen = set()
    link: BaseException | None = exc
    while link is not None and id(link) not in seen:
        if isinstance(link, KeyboardInterrupt):
            return link
        seen.add(id(link))
        link = link.__cause__ or link.__context__
    return None


def _parse(argv: list[str] | None) -> argparse.Namespace | int:
    """The parsed arguments, or the exit code when there is nothing to run (``--help``,
    ``--version``, a usage error already printed in one line, no command)."""
    parser = build_parser()
    _JSON_ASKED["value"] = "--json" in (sys.argv[1:] if argv is None else argv)
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version, or a usage error already printed in one line
        _flush_stdout()
        return int(exc.code or 0)
    if not hasattr(args, "_run"):
        print(
            f"meshtumble: error: no command given: one of {', '.join(SUBCOMMANDS)} (see meshtumble --help)",
            file=sys.stderr,
        )
        return 2
    return args


def _run(args: argparse.Namespace) -> int:
    """Run the subcommand ``args`` asks for; refusals and failed writes become one line, exit 2."""
    try:
        code = int(args._run(args) or 0)
    except BrokenPipeError:
        raise
    except OSError as exc:
        if exc.errno == errno.EPIPE:
            raise BrokenPipeError(*exc.args) from None
        return _refuse(exc, getattr(args, "json", False))
    except MeshtumbleError as exc:
        return _refuse(exc, getattr(args, "json", False))
    try:  # here, not at exit, so that a failed write is reported
        _flush_stdout()
    except BrokenPipeError:
        raise
    except OSError as exc:
        if exc.errno == errno.EPIPE:
            raise BrokenPipeError(*exc.args) from None
        _drop_stdout()
        print(f"meshtumble: error: standard output: cannot write ({exc.strerror or exc})", file=sys.stderr)
        return 2
    return code


def _flush_stdout() -> None:
    if sys.stdout is not None:
        sys.stdout.flush()
