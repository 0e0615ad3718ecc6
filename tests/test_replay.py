"""meshtumble.replay: finding and checking a recording, the viewer's binary, environment and command."""

from __future__ import annotations

import os
import socket
import sys
from pathlib import Path

import pytest
from rrdfiles import tetrahedron_recording

from meshtumble.errors import MeshtumbleError
from meshtumble.replay import (
    free_port,
    has_display,
    port_is_free,
    rerun_env,
    rerun_executable,
    resolve_target,
    serve_web,
    validate_recording,
    web_command,
    web_url,
)
from meshtumble.writers import RECORDING_FILE


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    return tetrahedron_recording(tmp_path_factory.mktemp("run") / RECORDING_FILE, "replay-stage-test", n=20, spin=0.0)


def test_resolve_target_takes_a_file_or_a_run_folders_recording(recording, tmp_path):
    assert resolve_target(recording) == recording
    assert resolve_target(recording.parent) == recording.parent / "tumble.rrd"
    with pytest.raises(MeshtumbleError, match=r"the folder holds no recording \(\.rrd\)"):
        resolve_target(tmp_path)


def test_validate_recording_accepts_a_complete_one(recording):
    assert validate_recording(recording) == recording


@pytest.mark.parametrize(
    "content, reason",
    [(b"", "not a valid Rerun recording|holds no recording|incomplete"),
     (b"not a recording\n", "not a valid Rerun recording|incomplete"),
     ("truncated", "incomplete Rerun recording|not a valid Rerun recording")],
    ids=["empty", "text", "truncated"],
)  # fmt: skip
def test_validate_recording_refuses_in_one_line(recording, tmp_path, content, reason):
    path = tmp_path / "bad.rrd"
    path.write_bytes(recording.read_bytes()[: recording.stat().st_size // 2] if content == "truncated" else content)
    with pytest.raises(MeshtumbleError, match=reason) as caught:
        validate_recording(path)
    assert str(path) in str(caught.value) and "\n" not in str(caught.value)


def test_validate_recording_refuses_a_missing_file(tmp_path):
    with pytest.raises(MeshtumbleError, match="no such file"):
        validate_recording(tmp_path / "nope.rrd")


def test_has_display_reads_x11_and_wayland(monkeypatch):
    for name in ("DISPLAY", "WAYLAND_DISPLAY", "WAYLAND_SOCKET"):
        monkeypatch.delenv(name, raising=False)
    assert not has_display()
    monkeypatch.setenv("WAYLAND_DISPLAY", "wayland-0")
    assert has_display()


def test_rerun_executable_is_the_native_binary():
    path = Path(rerun_executable())
    assert path.is_file() and os.access(path, os.X_OK)
    with open(path, "rb") as f:
        assert f.read(2) != b"#!"  # not the Python wrapper script, whose pid is not the viewer's


def test_rerun_env_turns_analytics_off(monkeypatch):
    monkeypatch.delenv("CI", raising=False)
    monkeypatch.setenv("FORCE_RERUN_ANALYTICS", "1")
    monkeypatch.delenv("RUST_LOG", raising=False)
    env = rerun_env()
    assert env["CI"] == "1" and "FORCE_RERUN_ANALYTICS" not in env and env["RUST_LOG"] == "warn"
    assert os.environ["FORCE_RERUN_ANALYTICS"] == "1"  # ours is untouched
    monkeypatch.setenv("CI", "true")
    monkeypatch.setenv("RUST_LOG", "debug")
    assert rerun_env()["CI"] == "true" and rerun_env()["RUST_LOG"] == "debug"


def test_web_command_binds_loopback_only(recording):
    command = web_command(recording, web_port=9191, grpc_port=9876)
    assert command[0] == rerun_executable() and command[-1] == str(recording)
    assert command[command.index("--bind") + 1] == "127.0.0.1"
    assert command[command.index("--web-viewer-port") + 1] == "9191"
    assert command[command.index("--port") + 1] == "9876"


def test_free_port_is_free_and_a_bound_one_is_not():
    port = free_port()
    assert 0 < port < 65536 and port_is_free(port)
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        assert not port_is_free(busy.getsockname()[1])


@pytest.mark.parametrize("port", [0, 65536, -1])
def test_serve_web_refuses_a_port_out_of_range(recording, port):
    with pytest.raises(MeshtumbleError, match=rf"--port {port}: not a TCP port"):
        serve_web(recording, web_port=port)


def test_the_stage_does_not_import_the_command_line():
    import subprocess

    code = "import sys, meshtumble.replay; sys.exit(any(m.startswith('meshtumble.cli') for m in sys.modules))"
    assert subprocess.run([sys.executable, "-c", code]).returncode == 0


def test_web_url_points_the_viewer_at_the_loopback_proxy():
    assert web_url(9090, 9876) == "http://127.0.0.1:9090/?url=rerun%2Bhttp%3A%2F%2F127.0.0.1%3A9876%2Fproxy"
