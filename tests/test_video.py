"""meshtumble.video: frame count and size of the MP4, exact frame times, slerp, decimation."""

from __future__ import annotations

import imageio.v2 as imageio
import numpy as np
import pytest

from meshtumble.errors import MeshtumbleError
from meshtumble.video import decimate, decimated, render_video, sample_frame_times, slerp


def box():
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
    faces = np.array(
        [[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
         [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]]
    )  # fmt: skip
    return 0.5 * corners * [0.1, 0.05, 0.02], faces


def read_frames(path):
    """All frames of a video (the reader's length is inf for mp4: no ``list(reader)``)."""
    with imageio.get_reader(path) as reader:
        return [frame for frame in reader]


def spin_about_z(t, rate_rad_s=3.0):
    angle = rate_rad_s * np.asarray(t)
    return np.column_stack([np.cos(angle / 2), 0 * angle, 0 * angle, np.sin(angle / 2)])


def test_video_has_one_frame_per_exact_frame_time_and_the_asked_size(tmp_path):
    duration_s, fps, size = 0.5, 24, (160, 120)
    t = np.linspace(0, duration_s, 137)  # sample times unrelated to frame times
    vertices, faces = box()
    path = render_video(
        tmp_path / "tumble.mp4",
        vertices=vertices,
        faces=faces,
        t=t,
        q_part=spin_about_z(t),
        angular_momentum_inertial=[0, 0, 1e-4],
        fps=fps,
        size=size,
    )
    frames = read_frames(path)
    # frames at k / fps for every k with k / fps <= duration: floor(duration * fps) + 1
    assert len(frames) == int(np.floor(duration_s * fps)) + 1 == 13
    assert frames[0].shape == (size[1], size[0], 3)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["tumble.mp4"]


#: the colors of the inertial axes' arrows in the frames (matplotlib's tab:red, tab:green, tab:blue)
AXIS_RGB = {"x": (214, 39, 40), "y": (44, 160, 44), "z": (31, 119, 180)}


def quarter_turn(axis):
    """Scalar-first quaternion of a quarter turn about inertial ``axis`` (identity for None)."""
    if axis is None:
        return np.array([1.0, 0.0, 0.0, 0.0])
    q = np.zeros(4)
    q[0] = q[1 + "xyz".index(axis)] = np.sqrt(0.5)
    return q


def bar_alignment(frame):
    """|cos| of the angle, in the image, between the drawn bar's long axis and each inertial axis's arrow.

    The bar is the grey (unsaturated, not white) pixels below the text lines; its long axis is
    the principal direction of those pixels; an axis's direction runs from the bar's centre (the
    origin, where the arrows start) to the mean of the pixels of its color.
    """
    f = frame.astype(int)
    rows, cols = np.indices(f.shape[:2])
    grey = (np.ptp(f, axis=2) < 40) & (f.mean(axis=2) < 200) & (rows > 0.15 * f.shape[0])
    points = np.column_stack([cols[grey], rows[grey]]).astype(float)
    centre = points.mean(axis=0)
    long_axis = np.linalg.eigh(np.cov((points - centre).T))[1][:, -1]
    alignment = {}
    for name, rgb in AXIS_RGB.items():
        near = np.abs(f - rgb).max(axis=2) < 50
        direction = np.column_stack([cols[near], rows[near]]).mean(axis=0) - centre
        alignment[name] = abs(direction @ long_axis) / np.linalg.norm(direction)
    return alignment


@pytest.mark.parametrize("turn, along", [(None, "x"), ("z", "y"), ("y", "z")])
def test_the_part_is_drawn_where_its_attitude_puts_it(tmp_path, turn, along):
    """A bar along part x, held at identity, a quarter turn about z (x -> y) or about y (x -> -z):
    its silhouette lies along the arrow of the inertial axis the attitude takes part x to."""
    corners, faces = box()
    vertices = corners / [0.1, 0.05, 0.02] * [0.1, 0.012, 0.012]
    path = render_video(
        tmp_path / "bar.mp4",
        vertices=vertices,
        faces=faces,
        t=[0.0, 0.1],
        q_part=np.tile(quarter_turn(turn), (2, 1)),
        angular_momentum_inertial=[-1.0, -1.0, 0.0],  # its arrow away from the axes'
        fps=10,
        size=(320, 240),
    )
    (frame, *_) = read_frames(path)
    alignment = bar_alignment(frame)
    assert alignment[along] > 0.99, alignment
    assert all(value < 0.9 for name, value in alignment.items() if name != along), alignment


def test_callable_attitude_and_no_overwrite(tmp_path):
    vertices, faces = box()
    asked = []

    def attitude(times):
        asked.append(times)
        return spin_about_z(times)

    path = tmp_path / "clip.mp4"
    render_video(
        path, vertices=vertices, faces=faces, t=[0.0, 0.25], q_part=spin_about_z([0, 0.25]),
        angular_momentum_inertial=[0, 0, 1.0], fps=8, size=(64, 48), attitude=attitude,
    )  # fmt: skip
    np.testing.assert_allclose(asked[0], np.arange(3) / 8)
    with pytest.raises(MeshtumbleError, match="already exists"):
        render_video(
            path, vertices=vertices, faces=faces, t=[0.0, 0.25],
            q_part=spin_about_z([0, 0.25]), angular_momentum_inertial=[0, 0, 1.0], size=(64, 48),
        )  # fmt: skip


def test_odd_size_is_refused(tmp_path):
    vertices, faces = box()
    with pytest.raises(ValueError, match="even"):
        render_video(
            tmp_path / "x.mp4", vertices=vertices, faces=faces, t=[0, 1],
            q_part=spin_about_z([0, 1]), angular_momentum_inertial=[0, 0, 1], size=(65, 48),
        )  # fmt: skip


def test_frame_times_include_the_end_when_whole():
    np.testing.assert_allclose(sample_frame_times(0.0, 1.0, 24), np.arange(25) / 24)
    assert len(sample_frame_times(2.0, 2.99, 24)) == 24  # floor(0.99 * 24) + 1
    assert len(sample_frame_times(0.0, 0.0, 24)) == 1


def test_slerp_recovers_a_uniform_spin_between_samples():
    t = np.array([0.0, 0.1, 0.3, 0.35, 1.0])
    at = np.linspace(0, 1, 41)
    q = spin_about_z(t)
    q[2] *= -1  # same rotation, other sign: slerp must take the short arc
    np.testing.assert_allclose(np.abs(np.sum(slerp(t, q, at) * spin_about_z(at), axis=1)), 1, atol=1e-12)


def test_decimation_caps_the_triangle_count():
    import trimesh

    sphere = trimesh.creation.icosphere(subdivisions=5)  # 20480 triangles
    vertices, faces = decimate(sphere.vertices, sphere.faces, 2000)
    assert 200 < len(faces) <= 2000
    assert faces.max() < len(vertices)
    _small_v, small_f = decimate(sphere.vertices, sphere.faces, 10**6)
    assert small_f is sphere.faces or np.array_equal(small_f, sphere.faces)


def test_decimated_keeps_the_index_of_each_face_it_keeps():
    import trimesh

    sphere = trimesh.creation.icosphere(subdivisions=4)
    vertices, faces, kept = decimated(sphere.vertices, sphere.faces, 1000)
    assert len(kept) == len(faces) <= 1000
    # each kept face's corners are the cluster centres of the original face's corners: near them
    original = sphere.vertices[sphere.faces[kept]]
    assert np.abs(vertices[faces] - original).max() < 0.2
    _, _, all_kept = decimated(sphere.vertices, sphere.faces, 10**6)
    np.testing.assert_array_equal(all_kept, np.arange(len(sphere.faces)))


def raw_frame(vertices, faces, q=(1.0, 0.0, 0.0, 0.0), size=(320, 240), **kwargs):
    """One frame as the renderer makes it, before H.264 (exact colors)."""
    from meshtumble.outputs.drawing import PART_COLOR
    from meshtumble.video import _frames
    from meshtumble.videoframes import FrameRenderer

    momentum = np.array([[-1.0, -1.0, 0.0]])
    omega = kwargs.pop("omega_frames", None)
    renderer = FrameRenderer(vertices, faces, np.asarray(PART_COLOR), *size, momentum_size=np.sqrt(2.0), **kwargs)
    frames = _frames(renderer, np.zeros(1), np.array([q], float), momentum, omega_frames=omega)
    return next(iter(frames(0, 1))).astype(int)


def grey(frame):
    """Pixels of the part: unsaturated and darker than the white background."""
    return (np.ptp(frame, axis=2) < 40) & (frame.mean(axis=2) < 200)


def test_the_centroid_is_at_the_centre_of_the_frame_and_hides_the_axes_behind_it():
    """A cube about its centroid (the origin, where the arrows start): its silhouette is centred in the
    frame (it was ~25 px off in 480), and the arrows' first length, inside the cube, is hidden by it."""
    corners, faces = box()
    frame = raw_frame(corners / [0.1, 0.05, 0.02] * 0.02, faces)  # a 20 mm cube
    rows, cols = np.indices(frame.shape[:2])
    part = grey(frame) & (rows > 0.15 * frame.shape[0])
    centre = np.array([cols[part].mean(), rows[part].mean()])
    np.testing.assert_allclose(centre, [160, 120], atol=3.0)
    near = np.hypot(cols - 160, rows - 120) < 0.3 * np.sqrt(part.sum() / np.pi)  # well inside the silhouette
    colored = np.ptp(frame, axis=2) > 60
    assert part[near].all() and not colored[near].any()


def test_no_back_face_is_painted_over_a_front_face():
    """A long thin bar of long thin triangles: every part pixel has the shade of a face turned to the
    camera (back faces painted over front ones left dark streaks along the bar)."""
    from meshtumble.core.mesh import unit_face_normals
    from meshtumble.outputs.drawing import PART_COLOR
    from meshtumble.videoframes import _AMBIENT, LIGHT_DIR, view_direction

    corners, faces = box()
    vertices = corners / [0.1, 0.05, 0.02] * [0.2, 0.03, 0.03]
    q = (np.cos(0.3), 0.2 * np.sin(0.3), 0.5 * np.sin(0.3), 0.84 * np.sin(0.3))
    q = np.asarray(q) / np.linalg.norm(q)
    frame = raw_frame(vertices, faces, q=q, size=(480, 360))
    from meshtumble.core.quaternion import to_rotation_matrix

    normals = unit_face_normals(vertices, faces) @ to_rotation_matrix(q).T
    light = LIGHT_DIR / np.linalg.norm(LIGHT_DIR)
    shades = np.asarray(PART_COLOR) * (_AMBIENT + (1 - _AMBIENT) * np.clip(normals @ light, 0, None))[:, None] * 255
    front = normals @ view_direction() > 0
    rows = np.indices(frame.shape[:2])[0]
    pixels = frame[grey(frame) & (rows > 0.15 * frame.shape[0])]
    distance_front = np.abs(pixels[:, None, :] - shades[front][None]).max(axis=2).min(axis=1)
    assert np.mean(distance_front <= 4) > 0.85  # all but the antialiased outline and the arrows' edges
    back_only = [s for s in shades[~front] if np.abs(shades[front] - s).max(axis=1).min() > 12]
    for shade in back_only:  # no pixel takes a shade only a back face has
        assert not np.any(np.abs(pixels - shade).max(axis=1) <= 3)


def test_the_t_handle_keeps_most_of_its_triangles():
    """Decimation takes the finest grid that fits: the 4092-triangle T-handle keeps close to 3000
    (a first guess from its extent alone left 114, long slivers that showed as streaks)."""
    from meshtumble.geometry import load_part

    part = load_part("t-handle")
    _, faces, _ = decimated(part.vertices, part.faces, 3000)
    assert 2700 <= len(faces) <= 3000


def test_a_run_is_captioned_and_its_progress_shown_on_a_terminal():
    import io

    from meshtumble import writers

    class Terminal(io.StringIO):
        def isatty(self):
            return True

    assert writers._progress(io.StringIO()) is None  # a log or a pipe: nothing
    terminal = Terminal()
    show = writers._progress(terminal)
    show(1, 3)
    show(3, 3)
    assert (
        terminal.getvalue()
        == "\rmeshtumble: rendering tumble.mp4: 1/3 frames\rmeshtumble: rendering tumble.mp4: 3/3 frames\n"
    )
    from meshtumble.geometry import load_part
    from meshtumble.massprops import analyze
    from meshtumble.materials import find_material
    from meshtumble.options import RunOptions
    from meshtumble.record import RunRecord
    from meshtumble.runs import simulate_part

    analysis = analyze(load_part("t-handle"), find_material("titanium"))
    options = RunOptions(axis="intermediate", duration=0.01).check()
    record = RunRecord.from_run(analysis, options, simulate_part(analysis, options))
    assert writers.video_caption(record) == "t-handle (Titanium), intermediate axis"


def test_a_frame_is_the_picture_matplotlib_draws_of_the_same_triangles():
    """The renderer projects, sorts and draws the triangles itself (one Agg call) and lays the static
    texts over them: the reference is matplotlib's own Axes3D drawing the same triangles as a
    Poly3DCollection (its projection, its depth sort, its edges) with every text, in the same figure."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    from meshtumble.outputs.drawing import PART_COLOR
    from meshtumble.videoframes import EDGE_WIDTH_PT, FrameRenderer

    corners, faces = box()
    vertices = corners / [0.1, 0.05, 0.02] * [0.2, 0.06, 0.03]
    q = np.array([np.cos(0.4), 0.3 * np.sin(0.4), 0.6 * np.sin(0.4), 0.74 * np.sin(0.4)])
    q /= np.linalg.norm(q)
    momentum = np.array([0.3, -0.5, 0.8])
    renderer = FrameRenderer(vertices, faces, PART_COLOR, 320, 240, momentum_size=1.0, caption="a box, x axis")
    frame = renderer.frame(q, momentum, "t = 1.250 s")

    triangles, colors = renderer.scene(q, momentum)
    for text in renderer.axes.texts:
        text.set_visible(True)
    mesh = Poly3DCollection(triangles, facecolors=colors, edgecolors=colors, linewidths=EDGE_WIDTH_PT)
    renderer.axes.add_collection3d(mesh)
    renderer.canvas.draw()
    reference = np.asarray(renderer.canvas.buffer_rgba())[..., :3].astype(int)

    difference = np.abs(frame.astype(int) - reference).max(axis=2)
    assert (np.ptp(reference, axis=2) > 60).sum() > 200  # the arrows and the colored letters are there
    assert grey(reference).sum() > 2000  # and the part
    assert difference.max() <= 2  # rounding of the texts' blending only


@pytest.mark.parametrize("total", [5, 24, 97])
def test_frames_rendered_on_two_cores_are_sent_in_order(total, monkeypatch):
    """The second half of a video's frames rendered in a forked child (each frame here says its
    index and the process that drew it): every frame sent once, in order, the later half drawn
    elsewhere from 24 frames on. (Other tests may leave threads alive in this process, which keep
    a run in one process: the count is taken as meshtumble's alone.)"""
    import os
    import threading

    monkeypatch.setattr(threading, "active_count", lambda: 1)

    from meshtumble.video import TWO_PROCESS_FRAMES, _send_on_two_cores

    shape = (4, 6, 3)

    def frames(start, stop):
        for k in range(start, stop):
            frame = np.zeros(shape, dtype=np.uint8)
            frame[0, 0, 0], frame[0, 1] = k, np.frombuffer(os.getpid().to_bytes(3, "little"), np.uint8)
            yield frame

    sent = []
    _send_on_two_cores(frames, total, shape, lambda frame: sent.append(frame.copy()))
    assert [int(f[0, 0, 0]) for f in sent] == list(range(total))
    drawn_by = [int.from_bytes(f[0, 1].tobytes(), "little") for f in sent]
    here = os.getpid() % (1 << 24)
    if total < TWO_PROCESS_FRAMES:
        assert set(drawn_by) == {here}
    else:
        assert drawn_by[: total // 2] == [here] * (total // 2)
        assert here not in drawn_by[total // 2 :] and len(set(drawn_by[total // 2 :])) == 1
