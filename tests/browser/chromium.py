"""Headless Chromium driven over the DevTools protocol on a pipe (``--remote-debugging-pipe``).

No Python dependency: Chromium reads commands on its file descriptor 3 and writes replies and
events on 4, each a JSON object ended by a NUL byte. The flags are those known to work on this
kind of machine without a GPU or a network: software WebGL (SwiftShader through ANGLE), WebGPU
off, no background connections, a fresh profile. Chromium runs in a session of its own and every
process of it is stopped on :meth:`Chromium.close` (the renderer and GPU processes included).
"""

from __future__ import annotations

import base64
import io
import json
import os
import shutil
import signal
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

#: where Debian's package puts it (``chromium``); ``MESHTUMBLE_CHROMIUM`` names another
CANDIDATES = ("chromium", "chromium-browser", "google-chrome")

FLAGS = (
    "--headless",
    "--no-sandbox",  # as root, in a container
    "--disable-gpu",
    "--use-angle=swiftshader",  # WebGL 2 on the CPU
    "--enable-unsafe-swiftshader",
    "--disable-features=WebGPU",  # the viewer falls back to WebGL
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-default-apps",
    "--disable-extensions",
    "--mute-audio",
    "--hide-scrollbars",
    # nothing but loopback resolves: the pages under test must work without the network
    "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1",
)


def find_chromium() -> str | None:
    """The Chromium executable (``MESHTUMBLE_CHROMIUM`` or the first of :data:`CANDIDATES` on the PATH)."""
    named = os.environ.get("MESHTUMBLE_CHROMIUM")
    if named:
        return named if shutil.which(named) else None
    for name in CANDIDATES:
        found = shutil.which(name)
        if found:
            return found
    return None


class ChromiumError(RuntimeError):
    """Chromium closed its pipe, answered with an error or did not answer in time."""


class Chromium:
    """One headless Chromium with one page of ``width`` × ``height`` CSS pixels (device scale 1)."""

    def __init__(self, executable: str, *, width: int = 1600, height: int = 1000, timeout: float = 60.0):
        self.timeout = timeout
        self.width, self.height = width, height
        self.profile = Path(tempfile.mkdtemp(prefix="meshtumble-chromium-"))
        self.log_path = self.profile / "chromium.log"
        ours_read, theirs_write = os.pipe()
        theirs_read, ours_write = os.pipe()

        def on_fds_3_and_4():  # in the child, before exec: its commands on 3, its replies on 4
            read, write = os.dup(theirs_read), os.dup(theirs_write)  # above 4, so dup2 clears CLOEXEC
            os.dup2(read, 3)
            os.dup2(write, 4)

        command = [
            executable,
            *FLAGS,
            f"--user-data-dir={self.profile}",
            "--remote-debugging-pipe",
            f"--window-size={width},{height}",
            "about:blank",
        ]
        home = self.profile / "home"  # crashpad and fontconfig write under $HOME: not the user's
        home.mkdir()
        env = {**os.environ, "HOME": str(home), "XDG_CONFIG_HOME": str(home / ".config")}
        env["XDG_CACHE_HOME"] = str(home / ".cache")
        with open(self.log_path, "wb") as log:
            self.process = subprocess.Popen(
                command,
                env=env,
                stdin=subprocess.DEVNULL,
                stdout=log,
                stderr=log,
                preexec_fn=on_fds_3_and_4,
                close_fds=False,
                start_new_session=True,  # its own process group: close() stops every process of it
            )
        os.close(theirs_read)
        os.close(theirs_write)
        self._read_fd, self._write_fd = ours_read, ours_write
        self._buffer = b""
        self._next_id = 0
        self.events: list[dict] = []
        self.session = None
        try:
            target = self.call("Target.createTarget", url="about:blank")["targetId"]
            self.session = self.call("Target.attachToTarget", targetId=target, flatten=True)["sessionId"]
            for domain in ("Page", "Runtime", "Network", "Log"):
                self.call(f"{domain}.enable", session=True)
            self.call(
                "Emulation.setDeviceMetricsOverride",
                session=True,
                width=width,
                height=height,
                deviceScaleFactor=1,
                mobile=False,
            )
            self.call(  # the viewer follows the page's color scheme: fixed, so its colors are known
                "Emulation.setEmulatedMedia",
                session=True,
                features=[{"name": "prefers-color-scheme", "value": "light"}],
            )
        except BaseException:
            self.close()
            raise

    # -- the protocol --------------------------------------------------------------------------

    def call(self, method: str, *, session: bool = False, **params) -> dict:
        """Send one command (to the page's session with ``session=True``) and return its result."""
        self._next_id += 1
        message: dict = {"id": self._next_id, "method": method, "params": params}
        if session:
            message["sessionId"] = self.session
        os.write(self._write_fd, json.dumps(message).encode() + b"\0")
        deadline = time.monotonic() + self.timeout
        while True:
            reply = self._receive(deadline)
            if reply.get("id") == self._next_id:
                if "error" in reply:
                    raise ChromiumError(f"{method}: {reply['error']}")
                return reply.get("result", {})
            self.events.append(reply)

    def _receive(self, deadline: float) -> dict:
        import select

        while b"\0" not in self._buffer:
            left = deadline - time.monotonic()
            if left <= 0 or not select.select([self._read_fd], [], [], left)[0]:
                raise ChromiumError(
                    f"no answer from Chromium in {self.timeout:.0f} s; its log ends:\n{self.log_tail()}"
                )
            chunk = os.read(self._read_fd, 1 << 20)
            if not chunk:
                raise ChromiumError(
                    f"Chromium closed its pipe (exit code {self.process.poll()}); its log ends:\n{self.log_tail()}"
                )
            self._buffer += chunk
        message, self._buffer = self._buffer.split(b"\0", 1)
        return json.loads(message)

    # -- the page ------------------------------------------------------------------------------

    def navigate(self, url: str) -> None:
        """Open ``url`` and return once its document has loaded (the page's ``load`` event): a
        screenshot taken before that may find the old page detached (issue 19)."""
        since = len(self.events)
        result = self.call("Page.navigate", session=True, url=url)
        if result.get("errorText"):
            raise ChromiumError(f"{url}: {result['errorText']}")
        self.wait_for_event("Page.loadEventFired", since)

    def wait_for_event(self, method: str, since: int = 0) -> dict:
        """The first event ``method`` at or after index ``since`` of :attr:`events`, waiting for it
        (up to the timeout)."""
        deadline = time.monotonic() + self.timeout
        while True:
            for event in self.events[since:]:
                if event.get("method") == method:
                    return event
            since = len(self.events)
            self.events.append(self._receive(deadline))

    def evaluate(self, expression: str):
        """The value of a JavaScript expression in the page."""
        result = self.call("Runtime.evaluate", session=True, expression=expression, returnByValue=True)
        return result.get("result", {}).get("value")

    def screenshot(self) -> np.ndarray:
        """The page as an (height, width, 3) uint8 RGB array."""
        from PIL import Image

        data = self.call("Page.captureScreenshot", session=True, format="png")["data"]
        with Image.open(io.BytesIO(base64.b64decode(data))) as image:
            return np.asarray(image.convert("RGB"))

    def requests(self) -> dict[str, tuple[str, str | None]]:
        """Every request the page made so far: its id -> (URL, why it failed or None)."""
        made: dict[str, tuple[str, str | None]] = {}
        for event in self.events:
            params = event.get("params", {})
            if event.get("method") == "Network.requestWillBeSent":
                made[params["requestId"]] = (params["request"]["url"], None)
            elif event.get("method") == "Network.loadingFailed" and params.get("requestId") in made:
                reason = params.get("blockedReason") or params.get("errorText") or "failed"
                made[params["requestId"]] = (made[params["requestId"]][0], reason)
        return made

    def console(self, *levels: str) -> list[str]:
        """The page's console messages of the given levels (``error``, ``warning``…) and its uncaught exceptions."""
        lines = []
        for event in self.events:
            if event.get("method") == "Runtime.consoleAPICalled" and event["params"]["type"] in levels:
                args = event["params"]["args"]
                lines.append(" ".join(str(a.get("value", a.get("description", ""))) for a in args))
            elif event.get("method") == "Runtime.exceptionThrown":
                lines.append(str(event["params"]["exceptionDetails"].get("exception", {}).get("description")))
        return lines

    def browser_log(self) -> list[str]:
        """What the browser itself logged about the page (``Log.entryAdded``: refusals by its
        Content-Security-Policy, failed loads...)."""
        return [event["params"]["entry"]["text"] for event in self.events if event.get("method") == "Log.entryAdded"]

    # -- the end -------------------------------------------------------------------------------

    def close(self) -> None:
        """Stop Chromium and every process it started; remove its profile."""
        if self.process.poll() is None:
            try:
                os.write(self._write_fd, json.dumps({"id": 0, "method": "Browser.close"}).encode() + b"\0")
                self.process.wait(timeout=10)
            except (OSError, subprocess.TimeoutExpired):
                pass
        stop_group(self.process)
        for fd in (self._read_fd, self._write_fd):
            try:
                os.close(fd)
            except OSError:
                pass
        shutil.rmtree(self.profile, ignore_errors=True)

    def log_tail(self, lines: int = 20) -> str:
        """The last lines Chromium wrote on its standard output and error."""
        try:
            return "\n".join(self.log_path.read_text(errors="replace").splitlines()[-lines:])
        except OSError:
            return "(no log)"

    def __enter__(self) -> Chromium:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def stop_group(process: subprocess.Popen, grace: float = 5.0) -> None:
    """Stop ``process`` and every process of its group (it was started with ``start_new_session``)."""
    for sig, wait in ((signal.SIGTERM, grace), (signal.SIGKILL, grace)):
        try:
            os.killpg(process.pid, sig)
        except ProcessLookupError:
            break
        deadline = time.monotonic() + wait
        while time.monotonic() < deadline and group_alive(process.pid):
            process.poll()
            time.sleep(0.05)
        if not group_alive(process.pid):
            break
    if process.poll() is None:
        process.wait(timeout=grace)


def group_alive(pgid: int) -> bool:
    """Whether a process of group ``pgid`` is still running (zombies excluded)."""
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[2]) == pgid and fields[0] != "Z":  # fields: state, ppid, pgrp, ...
            return True
    return False
