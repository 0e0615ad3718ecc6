"""Replaying a recording: find and check a ``.rrd``, start the Rerun viewer, supervise it.

The viewer is the ``rerun`` binary shipped in the rerun-sdk wheel, started as a child
process (never ``rr.spawn``, which blocks and drops data without a display). Rerun's
analytics are off for the child (``CI=1``, which the binary honours without writing its
analytics config under the home folder). :mod:`meshtumble.webexport` writes the recording with
the web viewer's files as a folder to host. ``meshtumble replay`` (:mod:`meshtumble.cli.replay`)
is the command line over these functions; nothing here prints.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import warnings
from collections.abc import Callable
from pathlib import Path
from urllib.parse import quote

from .errors import MeshtumbleError


def resolve_target(target: Path) -> Path:
    """The ``.rrd`` file named by ``target``: the file itself, or the recording a folder holds:
    a run folder's :data:`meshtumble.writers.RECORDING_FILE` (``tumble.rrd``), else the folder's
    one ``.rrd`` file (a sweep's ``polhodes.rrd``, a study's combined recording); a folder of
    several names them."""
    if not target.is_dir():
        return target
    from .writers import RECORDING_FILE  # here: the writers import numpy, too heavy for --help

    if (target / RECORDING_FILE).is_file():
        return target / RECORDING_FILE
    found = sorted(p for p in target.iterdir() if p.suffix.lower() == ".rrd" and p.is_file())
    if len(found) == 1:
        return found[0]
    if not found:
        raise MeshtumbleError(f"{target}: the folder holds no recording (.rrd)")
    names = ", ".join(p.name for p in found[:5]) + (", ..." if len(found) > 5 else "")
    raise MeshtumbleError(f"{target}: the folder holds {len(found)} recordings ({names}): name one")


def validate_recording(path: Path) -> Path:
    """Refuse, in one line, a path that is not a complete Rerun recording; return it otherwise.

    Cheap: reads the header and the footer's manifest, not the data. A file without a footer
    (truncated, or still being written) is refused.
    """
    from .recording import import_rerun

    import_rerun()
    from rerun.chunk import RrdReader

    if not path.is_file():
        raise MeshtumbleError(f"{path}: no such file")
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            reader = RrdReader(path)
            recordings = reader.recordings()
            if recordings:
                reader.store()  # needs the footer's manifest
    except (RuntimeError, ValueError, OSError) as exc:
        reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise MeshtumbleError(f"{path}: not a valid Rerun recording ({reason})") from None
    if any("no footer" in str(w.message) for w in caught):
        raise MeshtumbleError(f"{path}: incomplete Rerun recording (no footer; truncated?)")
    if not recordings:
        raise MeshtumbleError(f"{path}: Rerun file holds no recording")
    return path


def has_display() -> bool:
    """Whether a native window can be opened (X11 or Wayland)."""
    return any(os.environ.get(name) for name in ("DISPLAY", "WAYLAND_DISPLAY", "WAYLAND_SOCKET"))


def rerun_executable() -> str:
    """Path of the ``rerun`` binary shipped in rerun-sdk.

    The native binary inside the ``rerun_cli`` package is preferred over the ``rerun`` script
    next to ``sys.executable``: that script is a Python wrapper, and ending it by its pid
    would leave the viewer running.
    """
    candidates = []
    try:
        import rerun_cli  # type: ignore[import-untyped]

        candidates.append(Path(rerun_cli.__file__).parent / "rerun")
    except ImportError:
        pass
    candidates.append(Path(sys.executable).parent / "rerun")
    for candidate in candidates:
        if candidate.is_file() and os.access(candidate, os.X_OK):
            return str(candidate)
    raise MeshtumbleError("rerun viewer binary not found (is rerun-sdk installed?)")


def rerun_env() -> dict[str, str]:
    """Environment for the rerun binary: ours, with its analytics disabled."""
    env = dict(os.environ)
    env["CI"] = env.get("CI") or "1"  # re_analytics stays off (and writes nothing) on CI
    env.pop("FORCE_RERUN_ANALYTICS", None)
    env.setdefault("RUST_LOG", "warn")  # the viewer's start-up INFO lines only repeat our URL
    return env


def free_port(host: str = "127.0.0.1") -> int:
    """A TCP port free on ``host`` right now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind((host, 0))
        return sock.getsockname()[1]


def port_is_free(port: int, host: str = "127.0.0.1") -> bool:
    """Whether ``port`` on ``host`` can be bound right now (checked before starting the viewer)."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        try:
            sock.bind((host, port))
        except OSError:
            return False
    return True


def web_command(recording: Path, *, web_port: int, grpc_port: int) -> list[str]:
    """Command line serving ``recording`` to the web viewer, on loopback only."""
    return [
        rerun_executable(),
        "--serve-web",
        "--bind",
        "127.0.0.1",
        "--web-viewer-port",
        str(web_port),
        "--port",
        str(grpc_port),
        str(recording),
    ]


def web_url(web_port: int, grpc_port: int) -> str:
    """The address at which the web viewer on ``web_port`` shows the recording served on ``grpc_port``."""
    proxy = quote(f"rerun+http://127.0.0.1:{grpc_port}/proxy", safe="")
    return f"http://127.0.0.1:{web_port}/?url={proxy}"


def serve_web(recording: Path, *, web_port: int, announce: Callable[[str], None] | None = None) -> int:
    """Serve ``recording`` on http://127.0.0.1:web_port until interrupted.

    Parameters
    ----------
    recording : Path
        A checked recording (:func:`validate_recording`).
    web_port : int
        The web viewer's HTTP port on 127.0.0.1 (its gRPC port is any free one).
    announce : callable, optional
        Called with the viewer's address (:func:`web_url`) once the ports are known, before the
        viewer starts.

    Returns
    -------
    int
        The exit code of :func:`supervise`.

    Raises
    ------
    MeshtumbleError
        ``web_port`` is not a TCP port or is already in use (before anything starts).
    """
    if not 0 < web_port < 65536:
        raise MeshtumbleError(f"--port {web_port}: not a TCP port (1-65535)")
    if not port_is_free(web_port):
        raise MeshtumbleError(f"--port {web_port}: already in use on 127.0.0.1; choose another --port")
    grpc_port = free_port()
    while grpc_port == web_port:
        grpc_port = free_port()
    if announce is not None:
        announce(web_url(web_port, grpc_port))
    return supervise(web_command(recording, web_port=web_port, grpc_port=grpc_port))


#: what :func:`supervise` returns when Ctrl-C stopped the viewer (128 + SIGINT)
STOPPED_BY_CTRL_C = 128 + signal.SIGINT


def supervise(command: list[str]) -> int:
    """Run ``command`` (the viewer) until it ends or we are interrupted.

    The child is always stopped before we return; on Linux it is also told to stop if this
    process dies abruptly.

    Returns
    -------
    int
        0 when the viewer ended by itself or SIGTERM stopped it, :data:`STOPPED_BY_CTRL_C` after
        Ctrl-C.

    Raises
    ------
    MeshtumbleError
        The viewer exited with a non-zero code.
    """
    stopped_by = {}

    def on_sigterm(signum, frame):
        stopped_by["signal"] = signum
        raise KeyboardInterrupt

    from .outputs.signals import parent_death_signal

    previous = None
    if _in_main_thread():
        previous = signal.signal(signal.SIGTERM, on_sigterm)
    try:
        child = subprocess.Popen(command, env=rerun_env(), preexec_fn=parent_death_signal(signal.SIGTERM))
        try:
            code = child.wait()
        except KeyboardInterrupt:
            _stop(child)
            return 0 if stopped_by.get("signal") == signal.SIGTERM else STOPPED_BY_CTRL_C
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
    if code != 0:
        raise MeshtumbleError(f"rerun viewer exited with code {code}")
    return 0


def _stop(child: subprocess.Popen, grace: float = 5.0) -> None:
    if child.poll() is None:
        child.terminate()
    try:
        child.wait(timeout=grace)
    except subprocess.TimeoutExpired:
        child.kill()
        child.wait()


def _in_main_thread() -> bool:
    import threading

    return threading.current_thread() is threading.main_thread()
