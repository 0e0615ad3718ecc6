"""The web viewer as a static folder: Rerun's web viewer files, a recording and an ``index.html`` opening it.

The files come from the ``rerun`` binary of the rerun-sdk wheel (its own web server, started
on loopback for as long as they take to read), never from the network. The page is the
viewer's own, made to open the recording beside it and to talk to its own server only
(:func:`viewer_page`). ``meshtumble replay RUN --export-html DIR`` (:mod:`meshtumble.cli.replay`)
is the command line; nothing here prints.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import time
from pathlib import Path

from .errors import MeshtumbleError
from .outputs.signals import parent_death_signal
from .replay import _stop, free_port, rerun_env, rerun_executable

#: the web viewer's files as the rerun binary serves them: its page, its script and WebAssembly
#: module, its icons
VIEWER_FILES = ("index.html", "re_viewer.js", "re_viewer_bg.wasm", "favicon.ico", "apple-touch-icon.png")

#: what the exported page may load: its own server only (the viewer's update check on GitHub and its
#: analytics are refused by the browser, as are web fonts); the viewer needs inline scripts, styles
#: and WebAssembly compilation
CONTENT_SECURITY_POLICY = (
    "default-src 'self'; script-src 'self' 'unsafe-inline' 'wasm-unsafe-eval'; style-src 'self' 'unsafe-inline'; "
    "img-src 'self' data: blob:; font-src 'self' data:; connect-src 'self'; worker-src 'self' blob:"
)

#: longest wait for the rerun binary's web server to answer, s
VIEWER_START_TIMEOUT = 60.0

_VIEWER_SCRIPT = '<script src="re_viewer.js"></script>'
_WEB_FONTS = re.compile(r"<link\b[^>]*\bhttps://fonts\.(?:googleapis|gstatic)\.com[^>]*>\s*", re.IGNORECASE)


def viewer_files(*, timeout: float = VIEWER_START_TIMEOUT) -> dict[str, bytes]:
    """The web viewer's files (:data:`VIEWER_FILES`), read from the rerun binary's own web server.

    The binary (:func:`rerun_executable`) serves them on a free loopback port, without a
    recording, for as long as they take to read; it is stopped before this returns.

    Raises
    ------
    MeshtumbleError
        The binary exits or does not answer within ``timeout`` seconds, or a file is missing.
    """
    import urllib.error
    import urllib.request

    web_port = free_port()
    grpc_port = free_port()
    while grpc_port == web_port:
        grpc_port = free_port()
    command = [
        rerun_executable(), "--serve-web", "--bind", "127.0.0.1",
        "--web-viewer-port", str(web_port), "--port", str(grpc_port),
    ]  # fmt: skip
    base = f"http://127.0.0.1:{web_port}/"
    no_proxy = urllib.request.build_opener(urllib.request.ProxyHandler({}))  # loopback, whatever *_proxy says
    child = subprocess.Popen(
        command,
        env=rerun_env(),
        stdin=subprocess.DEVNULL,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        preexec_fn=parent_death_signal(signal.SIGTERM),
    )
    try:
        deadline = time.monotonic() + timeout
        while True:
            if child.poll() is not None:
                raise MeshtumbleError(f"rerun web viewer server exited with code {child.returncode}")
            try:
                with no_proxy.open(base, timeout=5) as answer:
                    files = {"index.html": answer.read()}
                break
            except (urllib.error.URLError, OSError):
                if time.monotonic() > deadline:
                    raise MeshtumbleError(
                        f"rerun web viewer server did not answer on {base} in {timeout:.0f} s"
                    ) from None
                time.sleep(0.1)
        for name in VIEWER_FILES[1:]:
            try:
                with no_proxy.open(base + name, timeout=timeout) as answer:
                    files[name] = answer.read()
            except (urllib.error.URLError, OSError) as exc:
                raise MeshtumbleError(f"rerun web viewer server: cannot read {name} ({exc})") from None
    finally:
        _stop(child)
    return files


def viewer_page(index_html: str, recording_name: str) -> str:
    """The viewer's ``index.html`` made to open ``recording_name`` beside it, talking to its own server only.

    Three changes, nothing removed from the viewer's own code: a script, run before the
    viewer's, adds ``?url=<recording beside the page>&persist=0`` to the address when it names no
    ``url`` (the viewer reads its options from the address; ``persist=0``: the recording's own layout,
    not one a previous visit left in the browser); the Content-Security-Policy
    :data:`CONTENT_SECURITY_POLICY`; the links to Google's web fonts dropped (the viewer draws its own).

    Raises
    ------
    MeshtumbleError
        The page is not the one this was written for (no single ``re_viewer.js`` script, no ``<head>``).
    """
    if index_html.count(_VIEWER_SCRIPT) != 1 or index_html.count("<head>") != 1:
        raise MeshtumbleError(
            "rerun web viewer: its index.html is not the one meshtumble knows (rerun-sdk 0.41); cannot export"
        )
    opener = (
        "<script>\n"
        "      // meshtumble: open the recording beside this page unless the address names one (?url=...)\n"
        "      (function () {\n"
        "        var query = new URLSearchParams(window.location.search);\n"
        '        if (query.has("url")) return;\n'
        f"        var name = encodeURIComponent({json.dumps(recording_name)});\n"
        '        query.set("url", new URL(name, window.location.href).href);\n'
        '        if (!query.has("persist")) query.set("persist", "0");\n'
        '        history.replaceState(null, "", window.location.pathname + "?" + query + window.location.hash);\n'
        "      })();\n"
        "    </script>\n    "
    )
    policy = f'<head>\n    <meta http-equiv="Content-Security-Policy" content="{CONTENT_SECURITY_POLICY}" />'
    page = index_html.replace("<head>", policy, 1).replace(_VIEWER_SCRIPT, opener + _VIEWER_SCRIPT, 1)
    return _WEB_FONTS.sub("", page)


def export_html(recording: Path, folder: Path, *, files: dict[str, bytes] | None = None) -> Path:
    """Write ``folder``: the web viewer's files, a copy of ``recording`` and an ``index.html`` that opens it.

    Any static file server can host the folder (``python -m http.server -d FOLDER``); the page
    needs HTTP (a ``file://`` page cannot fetch the recording). The folder is built under a
    temporary name beside it and renamed into place when complete: a failure or an interruption
    leaves nothing, and an existing ``folder`` is never overwritten.

    Parameters
    ----------
    recording : Path
        A checked recording (:func:`validate_recording`).
    folder : Path
        The new folder; its parent must exist.
    files : dict, optional
        The viewer's files (:func:`viewer_files`, read from the rerun binary when not given).

    Returns
    -------
    Path
        ``folder``.

    Raises
    ------
    MeshtumbleError
        ``folder`` exists, its parent is not a writable folder, the viewer's files cannot be read,
        or a write fails (named).
    """
    from .outputs import uninterrupted, writing
    from .outputs.temporaries import _register, _remove, _unregister, sweep_stale_temporaries, temporary_name

    folder = Path(folder)
    if not str(folder).strip():
        raise MeshtumbleError(f"--export-html {str(folder)!r}: empty folder name")
    if folder.exists() or folder.is_symlink():
        raise MeshtumbleError(f"--export-html {folder}: already exists (refusing to overwrite)")
    parent = folder.parent
    if not parent.is_dir():
        raise MeshtumbleError(f"--export-html {folder}: folder {parent} does not exist")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise MeshtumbleError(f"--export-html {folder}: folder {parent} is not writable")
    if files is None:
        files = viewer_files()
    page = viewer_page(files["index.html"].decode("utf-8"), recording.name)

    sweep_stale_temporaries(parent)
    tmp = parent / temporary_name(folder.name)
    with uninterrupted():
        try:
            os.mkdir(tmp, 0o755)  # a folder to be served: readable by the server's user
        except OSError as exc:
            raise MeshtumbleError(f"--export-html {folder}: cannot create it ({exc.strerror})") from None
        _register(tmp, folder)
    try:
        for name, data in {**files, "index.html": page.encode("utf-8")}.items():
            with writing(tmp / name), open(tmp / name, "wb") as out:
                out.write(data)
        with writing(tmp / recording.name):
            shutil.copyfile(recording, tmp / recording.name)
        with uninterrupted(), writing(folder):
            for name in os.listdir(tmp):
                with open(tmp / name, "rb") as written:
                    os.fsync(written.fileno())  # a full disk shows here, not after publishing
            try:
                os.mkdir(folder)  # claim the name atomically; the rename then replaces the empty folder
            except FileExistsError:
                raise MeshtumbleError(f"--export-html {folder}: already exists (refusing to overwrite)") from None
            try:
                os.replace(tmp, folder)
            except OSError:
                os.rmdir(folder)
                raise
    finally:
        with uninterrupted():
            if tmp.exists():
                _remove(tmp)
            _unregister(tmp)
    return folder
