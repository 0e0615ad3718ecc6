"""Render the tumbling part to an MP4 (``tumble.mp4``): matplotlib Agg + imageio-ffmpeg, no display.

Frames are taken at exact frame times ``t[0] + k / fps`` for every ``k`` with the time not
after ``t[-1]``, so a clip of duration ``D`` has ``floor(D * fps) + 1`` frames (both ends
included when ``D * fps`` is whole). The attitude at a frame time is the slerp between the two
samples around it (or comes from a callable, see :func:`render_video`). Faces are shaded by
Lambert's law from a light fixed in the inertial frame. Meshes with more than ``max_triangles``
triangles are decimated for rendering (vertex clustering), which only changes the picture.

:func:`render_run` takes a :class:`meshtumble.record.RunRecord` (checked once, when it was made);
:func:`render_video` takes keyword arrays, checked by the same functions of :mod:`meshtumble.record`.
matplotlib and imageio-ffmpeg are imported inside the functions.
"""

from __future__ import annotations

import errno
import os
import subprocess
import tempfile
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from fractions import Fraction
from pathlib import Path

import numpy as np

from .core import quaternion as quat
from .outputs import atomic_output
from .outputs.drawing import PART_COLOR
from .record import MotionRecord, checked_array, checked_mesh, checked_times
from .videoframes import FrameRenderer


def render_video(
    path: str | os.PathLike[str],
    *,
    vertices,
    faces,
    t,
    q_part,
    angular_momentum_inertial,
    fps: float = 24,
    size: tuple[int, int] = (640, 480),
    max_triangles: int = 3000,
    attitude: Callable[[np.ndarray], np.ndarray] | None = None,
) -> Path:
    """Write an MP4 of the part tumbling, with the inertial axes and the angular momentum.

    Parameters
    ----------
    path : path-like
        The ``.mp4`` to create; it must not exist (written to a temporary name, then renamed).
    vertices : (V, 3) float, m
        Mesh vertices in the part frame (centroid at the origin).
    faces : (F, 3) int
        Triangles (outward winding gives the right shading).
    t : (N,) float, s
        Sample times, non-decreasing.
    q_part : (N, 4) float
        Attitude at the samples, part frame to inertial frame, scalar first.
    angular_momentum_inertial : (N, 3) or (3,) float, kg m^2/s
        Angular momentum in the inertial frame (drawn scaled to the part's size).
    fps : float
        Frames per second of the video.
    size : (int, int)
        Frame width and height in pixels; both even (H.264, yuv420p).
    max_triangles : int
        Above this many triangles the mesh is decimated for rendering.
    attitude : callable, optional
        ``attitude(frame_times) -> (K, 4)`` part-to-inertial quaternions (w, x, y, z) at
        exactly the frame times (s); when given, it replaces the slerp of ``q_part``.

    Returns
    -------
    pathlib.Path
        ``path``, once complete.
    """
    width, height = _checked_settings(fps, size)
    vertices, faces = checked_mesh(vertices, faces)
    t = checked_times(t)
    q_part = checked_array(q_part, "q_part", (len(t), 4), np.float64)
    momentum = np.asarray(angular_momentum_inertial, dtype=np.float64)
    if momentum.ndim == 1:
        momentum = np.broadcast_to(momentum, (len(t), 3))
    momentum = checked_array(momentum, "angular_momentum_inertial", (len(t), 3), np.float64)
    return _render(path, vertices, faces, t, q_part, momentum, fps, (width, height), max_triangles, attitude)


def render_run(
    path: str | os.PathLike[str],
    record: MotionRecord,
    *,
    fps: float = 24,
    size: tuple[int, int] = (640, 480),
    max_triangles: int = 3000,
    caption: str | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> Path:
    """Write the MP4 of a run whose arrays are checked already (a :class:`meshtumble.record.RunRecord`).

    ``fps``, ``size`` and ``max_triangles`` as in :func:`render_video`.
    An assembly's parts are drawn in their own colors (:meth:`~meshtumble.record.MotionRecord.face_colors`).
    ``caption`` (e.g. part, material and axis) is written at the top, the time and ω (part axes,
    interpolated linearly between samples) at the bottom; ``progress(frames_done, frames)`` is
    called after each frame.
    """
    r = record
    frame = _checked_settings(fps, size)
    momentum = r.angular_momentum_inertial
    colors = r.face_colors()
    return _render(
        path, r.vertices, r.faces, r.t, r.q_part, momentum, fps, frame, max_triangles, face_colors=colors,
        caption=caption, omega=r.omega_part, progress=progress,
    )  # fmt: skip


def _checked_settings(fps: float, size: tuple[int, int]) -> tuple[int, int]:
    """``(width, height)`` of the frames; ``ValueError`` for an odd or empty size or a rate <= 0."""
    width, height = (int(s) for s in size)
    if width <= 0 or height <= 0 or width % 2 or height % 2:
        raise ValueError(f"size: width and height must be positive and even, got {size}")
    if fps <= 0:
        raise ValueError(f"fps: must be positive, got {fps}")
    return width, height


def _render(
    path, vertices, faces, t, q_part, momentum, fps, frame, max_triangles, attitude=None, face_colors=None,
    caption=None, omega=None, progress=None,
) -> Path:  # fmt: skip
    """Render checked arrays (see :func:`render_video`) at ``fps`` in frames of ``frame`` (width, height);
    ``face_colors`` (F, 3) uint8, one per face, or None for the part color; ``caption``, ``omega``
    (N, 3) rad/s and ``progress`` as :func:`render_run`'s."""
    width, height = frame
    frame_times = sample_frame_times(t[0], t[-1], fps)
    q_frames = attitude(frame_times) if attitude is not None else slerp(t, q_part, frame_times)
    q_frames = np.asarray(q_frames, dtype=np.float64).reshape(len(frame_times), 4)
    momentum_frames = np.column_stack([np.interp(frame_times, t, momentum[:, axis]) for axis in range(3)])
    omega_frames = None if omega is None else np.column_stack([np.interp(frame_times, t, w) for w in omega.T])
    vertices, faces, kept = decimated(vertices, faces, max_triangles)
    base = np.asarray(PART_COLOR) if face_colors is None else np.asarray(face_colors, dtype=float)[kept] / 255.0

    renderer = FrameRenderer(
        vertices, faces, base, width, height, momentum_size=float(np.linalg.norm(momentum_frames[0])), caption=caption
    )
    frames = _frames(renderer, frame_times, q_frames, momentum_frames, omega_frames=omega_frames, progress=progress)
    with atomic_output(path) as tmp, _ffmpeg_writer(tmp, path, width, height, fps) as send:
        _send_on_two_cores(frames, len(frame_times), (height, width, 3), send)
    return Path(path)


#: frames below which a video is rendered in one process
TWO_PROCESS_FRAMES = 24


def _send_on_two_cores(frames: Callable[[int, int], Iterator[np.ndarray]], total: int, shape, send) -> None:
    """``send`` every frame of ``frames(start, stop)`` in order, the second half rendered in a
    forked child (:mod:`meshtumble.outputs.beside`) into a temporary file while this process
    renders and sends the first; one process for a short video or with other threads alive."""
    import threading

    from .outputs.beside import beside

    half = total // 2 if total >= TWO_PROCESS_FRAMES and threading.active_count() == 1 else total
    with tempfile.TemporaryFile() as later:

        def render_later() -> None:
            for frame in frames(half, total):
                later.write(np.ascontiguousarray(frame, dtype=np.uint8).tobytes())
            later.flush()  # the child leaves by os._exit, which flushes nothing

        with beside(render_later, enabled=half < total):
            for frame in frames(0, half):
                send(frame)
        if half < total:
            later.seek(0)
            size = int(np.prod(shape))
            for _ in range(total - half):
                send(np.frombuffer(later.read(size), dtype=np.uint8).reshape(shape))


#: longest wait for ffmpeg to finish the file once the last frame is sent, s
FFMPEG_TIMEOUT = 120.0


@contextmanager
def _ffmpeg_writer(tmp: Path, shown, width: int, height: int, fps: float):
    """Yield ``send(frame)`` feeding RGB frames to an ffmpeg child that writes H.264 to ``tmp``.

    ffmpeg's exit status is checked (imageio-ffmpeg's writer ignores it: a full disk while
    writing the trailer left a truncated file that looked complete), its error message becomes
    an ``OSError`` naming ``shown``, and the child is always stopped before this returns, also
    on Ctrl-C or SIGTERM (it runs in a session of its own so a terminal's Ctrl-C reaches us only).
    """
    import imageio_ffmpeg

    command = [
        imageio_ffmpeg.get_ffmpeg_exe(),
        "-y",
        "-hide_banner",
        "-f",
        "rawvideo",
        "-vcodec",
        "rawvideo",
        "-s",
        f"{width}x{height}",
        "-pix_fmt",
        "rgb24",
        "-r",
        str(Fraction(fps).limit_denominator()),
        "-i",
        "-",
        "-an",
        "-vcodec",
        "libx264",
        "-pix_fmt",
        "yuv420p",
        "-crf",
        "25",
        "-v",
        "error",
        str(tmp),
    ]
    with tempfile.TemporaryFile() as log:
        child = subprocess.Popen(
            command, stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=log, start_new_session=True
        )
        stdin = child.stdin
        assert stdin is not None  # stdin=PIPE
        try:

            def send(frame: np.ndarray) -> None:
                try:
                    stdin.write(np.ascontiguousarray(frame, dtype=np.uint8).tobytes())
                except BrokenPipeError:  # ffmpeg stopped early: its own message says why
                    child.wait(timeout=FFMPEG_TIMEOUT)
                    _raise_ffmpeg_error(child, log, shown)

            yield send
            stdin.close()
            try:
                child.wait(timeout=FFMPEG_TIMEOUT)
            except subprocess.TimeoutExpired:
                raise OSError(errno.ETIMEDOUT, f"ffmpeg did not finish within {FFMPEG_TIMEOUT:g} s") from None
            if child.returncode != 0:
                _raise_ffmpeg_error(child, log, shown)
        finally:
            if child.poll() is None:
                child.kill()
                child.wait()
            if child.stdin and not child.stdin.closed:
                try:
                    child.stdin.close()
                except OSError:
                    pass


def _raise_ffmpeg_error(child: subprocess.Popen, log, shown) -> None:
    """Raise an ``OSError`` with ffmpeg's last error line (``No space left on device``...)."""
    log.seek(0)
    lines = [line.strip() for line in log.read().decode("utf-8", "replace").splitlines() if line.strip()]
    reasons = [line.rsplit(": ", 1)[-1] for line in lines]
    if any("No space left on device" in line for line in lines):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(shown))
    reason = reasons[-1] if reasons else f"ffmpeg exited with code {child.returncode}"
    raise OSError(errno.EIO, f"ffmpeg failed: {reason}", str(shown))


def sample_frame_times(start: float, end: float, fps: float) -> np.ndarray:
    """``start + k / fps`` for ``k = 0 .. floor((end - start) * fps)`` (s).

    A relative tolerance of 1e-9 keeps a frame that falls on ``end`` up to rounding.
    """
    count = int(np.floor((end - start) * fps * (1 + 1e-9) + 1e-9)) + 1
    return start + np.arange(count) / fps


def slerp(t: np.ndarray, q_part: np.ndarray, at: np.ndarray) -> np.ndarray:
    """Unit quaternions at times ``at`` by slerp between the two samples around each time.

    Parameters
    ----------
    t : (N,) float, s
        Increasing sample times.
    q_part : (N, 4) float
        Samples (any sign; the shorter arc is taken).
    at : (K,) float, s
        Times within ``[t[0], t[-1]]`` (clamped otherwise).

    Returns
    -------
    (K, 4) float
    """
    q = q_part / np.linalg.norm(q_part, axis=1, keepdims=True)
    if len(t) == 1:
        return np.repeat(q, len(at), axis=0)
    at = np.clip(at, t[0], t[-1])
    i = np.clip(np.searchsorted(t, at, side="right") - 1, 0, len(t) - 2)
    span = t[i + 1] - t[i]
    u = np.divide(at - t[i], span, out=np.zeros_like(at), where=span > 0)
    return quat.slerp(q[i], q[i + 1], u)  # the shorter arc


def decimate(vertices: np.ndarray, faces: np.ndarray, max_triangles: int):
    """At most ``max_triangles`` triangles by vertex clustering (for display only).

    Vertices are snapped to a cubic grid, merged per cell, and collapsed triangles dropped;
    the cell grows until the count fits. A mesh already small enough is returned as is.
    """
    vertices, faces, _ = decimated(vertices, faces, max_triangles)
    return vertices, faces


def decimated(vertices: np.ndarray, faces: np.ndarray, max_triangles: int):
    """:func:`decimate`, and the index (G,) into ``faces`` of each face kept (to keep its color).

    The cell is the finest (within 5 %, by bisection) whose clustering fits ``max_triangles``: a
    first guess from the extent alone left the 4092-triangle T-handle, whose cylinders are long
    thin triangles, with 114.
    """
    if len(faces) <= max_triangles:
        return vertices, faces, np.arange(len(faces))
    extent = float(np.ptp(vertices, axis=0).max())
    fine, coarse = 0.0, extent * np.sqrt(2.0 / max_triangles)  # about max_triangles on a sphere-like part
    result = _clustered(vertices, faces, coarse)
    while len(result[1]) > max_triangles:
        fine, coarse = coarse, coarse * 2.0
        result = _clustered(vertices, faces, coarse)
    fine = max(fine, coarse / 64)
    while coarse > 1.05 * fine:
        middle = np.sqrt(fine * coarse)
        trial = _clustered(vertices, faces, middle)
        if len(trial[1]) <= max_triangles:
            coarse, result = middle, trial
        else:
            fine = middle
    return result


def _clustered(vertices: np.ndarray, faces: np.ndarray, cell: float):
    """Vertices merged per cubic cell of edge ``cell``: centres, faces left, index of each kept face."""
    keys = np.floor((vertices - vertices.min(axis=0)) / cell).astype(np.int64)
    _, cluster, counts = np.unique(keys, axis=0, return_inverse=True, return_counts=True)
    cluster = cluster.ravel()
    centres = np.zeros((len(counts), 3))
    np.add.at(centres, cluster, vertices)
    centres /= counts[:, None]
    merged = cluster[faces]
    keep = (merged[:, 0] != merged[:, 1]) & (merged[:, 1] != merged[:, 2]) & (merged[:, 0] != merged[:, 2])
    unique = np.unique(np.sort(merged[keep], axis=1), axis=0, return_index=True)[1]
    kept = np.flatnonzero(keep)[np.sort(unique)]
    return centres, cluster[faces][kept], kept


def _frames(
    renderer: FrameRenderer,
    frame_times,
    q_frames,
    momentum_frames,
    omega_frames=None,
    progress: Callable[[int, int], None] | None = None,
) -> Callable[[int, int], Iterator[np.ndarray]]:
    """``frames(start, stop)``: yields the (height, width, 3) uint8 RGB frames ``start`` to ``stop``
    of the frame times, drawn by ``renderer`` (:class:`meshtumble.videoframes.FrameRenderer`).

    The origin (the centroid) is at the centre of the frame. Faces turned away from the camera are
    not drawn (no back face is painted over a front one: the dark streaks along long thin
    triangles); the inertial axes and L are drawn as triangles sorted with the part's, so the part
    hides them where it is in front. ``caption`` (the run: part, material, axis) is written at the
    top, the time and ω (part axes, ``omega_frames`` (K, 3) rad/s) at the bottom, when given;
    ``progress(k, K)`` is called after each frame.
    """
    total = len(frame_times)
    omegas = omega_frames if omega_frames is not None else [None] * total

    def frames(start: int, stop: int) -> Iterator[np.ndarray]:
        for k in range(start, stop):
            text, omega = f"t = {frame_times[k]:.3f} s", omegas[k]
            if omega is not None:
                text += "   ω = ({:+.3f}, {:+.3f}, {:+.3f}) rad/s, part axes".format(*omega)
            yield renderer.frame(q_frames[k], momentum_frames[k], text)
            if progress is not None:
                progress(k + 1, total)

    return frames
