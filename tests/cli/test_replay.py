"""``meshtumble replay``: refusals in one line, no-display message, the loopback web viewer."""

from __future__ import annotations

import signal
import subprocess
import sys
import time
import urllib.error
import urllib.request

import pytest
from rrdfiles import tetrahedron_recording

from meshtumble.cli import main
from meshtumble.replay import free_port

STARTUP_LIMIT_S = 60  # generous: a noisy 2-core machine


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    return tetrahedron_recording(tmp_path_factory.mktemp("run") / "tumble.rrd", "replay-test", n=50, spin=2.0)


@pytest.fixture
def no_display(monkeypatch):
    for name in ("DISPLAY", "WAYLAND_DISPLAY", "WAYLAND_SOCKET"):
        monkeypatch.delenv(name, raising=False)


def one_line(text: str) -> str:
    lines = text.strip().splitlines()
    assert len(lines) == 1, text
    return lines[0]


def test_without_display_says_so_and_suggests_web(recording, no_display, capsys):
    assert main(["replay", str(recording)]) == 2
    message = one_line(capsys.readouterr().err)
    assert "display" in message and "--web" in message


def test_run_folder_opens_its_tumble_rrd(recording, no_display, capsys):
    assert main(["replay", str(recording.parent)]) == 2  # got as far as the display check
    assert "--web" in one_line(capsys.readouterr().err)


@pytest.mark.parametrize(
    "content",
    [b"", b"not a recording\n", bytes(range(256)) * 8, "truncated"],
    ids=["empty", "text", "garbage", "truncated"],
)
def test_invalid_file_is_refused_in_one_line(tmp_path, recording, capsys, content):
    path = tmp_path / "bad.rrd"
    if content == "truncated":
        content = recording.read_bytes()[: recording.stat().st_size // 2]
    path.write_bytes(content)
    assert main(["replay", "--web", str(path)]) == 2
    message = one_line(capsys.readouterr().err)
    assert message.startswith("meshtumble: error:") and str(path) in message


def test_missing_file_and_empty_folder_are_refused(tmp_path, capsys):
    assert main(["replay", str(tmp_path / "nope.rrd")]) == 2
    assert "no such file" in one_line(capsys.readouterr().err)
    assert main(["replay", str(tmp_path)]) == 2
    assert "the folder holds no recording (.rrd)" in one_line(capsys.readouterr().err)


def wait_for_http(url: str, process: subprocess.Popen, limit_s: float) -> int:
    deadline = time.monotonic() + limit_s
    while time.monotonic() < deadline:
        if process.poll() is not None:
            pytest.fail(f"replay exited early with code {process.returncode}")
        try:
            with urllib.request.urlopen(url, timeout=2) as response:
                return response.status
        except (urllib.error.URLError, ConnectionError, TimeoutError):
            time.sleep(0.2)
    pytest.fail(f"{url} did not answer within {limit_s} s")


def is_serving(url: str) -> bool:
    try:
        with urllib.request.urlopen(url, timeout=2):
            return True
    except (urllib.error.URLError, ConnectionError, TimeoutError):
        return False


@pytest.mark.parametrize("stop_signal, expected_codes", [
    (signal.SIGTERM, {0}),
    (signal.SIGINT, {130}),
])  # fmt: skip
def test_web_viewer_answers_on_loopback_then_stops(recording, stop_signal, expected_codes):
    port = free_port()
    url = f"http://127.0.0.1:{port}/"
    process = subprocess.Popen(
        [sys.executable, "-m", "meshtumble", "replay", "--web", "--port", str(port),
         str(recording)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )  # fmt: skip
    try:
        assert wait_for_http(url, process, STARTUP_LIMIT_S) == 200
    finally:
        process.send_signal(stop_signal)  # by its pid
        try:
            out, err = process.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            process.kill()
            process.communicate()
            pytest.fail("replay did not stop")
    assert process.returncode in expected_codes, err
    assert f"http://127.0.0.1:{port}/" in out
    assert "Traceback" not in err
    assert not is_serving(url)  # the viewer child went with it


def test_web_port_in_use_is_refused_before_starting(recording, capsys):
    import socket

    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        code = main(["replay", str(recording), "--web", "--port", str(port)])
    out, err = capsys.readouterr()
    assert code == 2 and out == ""  # no URL printed for a viewer that cannot start
    assert len(err.strip().splitlines()) == 1 and f"--port {port}: already in use" in err
