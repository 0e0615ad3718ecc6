"""meshtumble.video: ffmpeg failing (a full disk at the trailer, another reason) is one line naming
tumble.mp4 with ffmpeg's reason, and no truncated video is published."""

from __future__ import annotations

from pathlib import Path

import pytest
from faults import ARTICLE, assert_refused_naming, run


def fake_ffmpeg(tmp_path: Path, message: str, code: int) -> str:
    script = tmp_path / "ffmpeg"
    script.write_text(f"#!/bin/sh\ncat > /dev/null\necho '{message}' >&2\nexit {code}\n")
    script.chmod(0o755)
    return str(script)


def test_a_full_disk_while_ffmpeg_writes_the_video_is_one_line_naming_it(capsys, tmp_path, monkeypatch):
    import imageio_ffmpeg

    # ffmpeg reports a full disk at the trailer and exits 1: imageio-ffmpeg's writer ignored it
    # and a truncated tumble.mp4 was published
    monkeypatch.setattr(
        imageio_ffmpeg,
        "get_ffmpeg_exe",
        lambda: fake_ffmpeg(tmp_path, "[out#0/mp4 @ 0x1] Error writing trailer: No space left on device", 1),
    )
    out = tmp_path / "out"
    code, _, err = run(capsys, *ARTICLE, "--duration", "0.5", "--no-record", "--video", "--out", str(out))
    assert code == 2
    assert_refused_naming(err, out, "tumble.mp4")
    assert not out.exists()


def test_ffmpeg_failing_for_another_reason_gives_its_reason(tmp_path, monkeypatch):
    import imageio_ffmpeg
    import numpy as np

    from meshtumble.errors import MeshtumbleError
    from meshtumble.video import render_video

    monkeypatch.setattr(imageio_ffmpeg, "get_ffmpeg_exe", lambda: fake_ffmpeg(tmp_path, "Unknown encoder: libx264", 1))
    vertices = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float) * 0.01
    faces = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    t = np.linspace(0, 0.2, 11)
    q = np.tile([1.0, 0, 0, 0], (11, 1))
    with pytest.raises(
        MeshtumbleError,
        match=r"a\.mp4: ffmpeg failed: libx264; nothing was kept|"
        r"a\.mp4: ffmpeg failed: Unknown encoder: libx264",
    ):
        render_video(
            tmp_path / "a.mp4", vertices=vertices, faces=faces, t=t, q_part=q, angular_momentum_inertial=[0, 0, 1.0]
        )
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ffmpeg"]
