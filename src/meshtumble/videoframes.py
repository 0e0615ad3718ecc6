"""The frames of ``tumble.mp4``: the part, the inertial axes and L, drawn by matplotlib's Agg renderer.

A frame is the part's front faces, Lambert-shaded from a light fixed in the inertial frame, and the
inertial axes and L as flat arrows, all triangles sorted far to near (matplotlib's painter's
order), under the texts. What does not change from frame to frame is made once
(:class:`FrameRenderer`): the view (matplotlib's 3D projection, read once from an ``Axes3D``), the
white background and the texts that do not change (caption, legend, axis letters, as an overlay).
Each frame then costs one Agg call for all its triangles (one unit triangle mapped onto each by
its own affine transform, no ``Path`` per triangle), the clock text, and the overlay. The pictures
are those of matplotlib's ``Poly3DCollection`` of the same triangles (tests/test_video.py).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .core.mesh import unit_face_normals
from .core.quaternion import to_rotation_matrix
from .outputs.drawing import part_radius
from .outputs.plots import AXIS_COLORS

#: light direction in the inertial frame (towards the light), for Lambert shading
LIGHT_DIR = np.array([0.4, -0.5, 0.77])
_AMBIENT = 0.25
_VIEW_ELEV_DEG, _VIEW_AZIM_DEG = 22.0, -58.0
#: width of the faces' edges, drawn in the face's own color (no background seams between faces), pt
EDGE_WIDTH_PT = 0.4
#: pieces each arrow is cut into, so that the part's faces hide what is behind them (the triangles
#: are sorted by depth, not pixels)
ARROW_PIECES = 16
#: color of the angular momentum's arrow and legend
MOMENTUM_COLOR = "goldenrod"


def view_direction(elev_deg: float = _VIEW_ELEV_DEG, azim_deg: float = _VIEW_AZIM_DEG) -> np.ndarray:
    """Unit vector (3,) from the scene towards matplotlib's camera for ``view_init(elev, azim)``."""
    elev, azim = np.radians(elev_deg), np.radians(azim_deg)
    return np.array([np.cos(elev) * np.cos(azim), np.cos(elev) * np.sin(azim), np.sin(elev)])


def arrow_triangles(tip: np.ndarray, width: float, view: np.ndarray) -> np.ndarray:
    """An arrow from the origin to ``tip`` (3,) as flat triangles facing ``view``: a ribbon of
    :data:`ARROW_PIECES` pieces and a head, (2 · ARROW_PIECES + 1, 3, 3)."""
    length = float(np.linalg.norm(tip))
    if length == 0.0:
        return np.empty((0, 3, 3))
    direction = tip / length
    side = np.cross(direction, view)
    side = side / max(float(np.linalg.norm(side)), 1e-300) * width
    head = 0.1 * length
    stops = np.linspace(0.0, length - head, ARROW_PIECES + 1)[:, None] * direction
    a, b = stops[:-1], stops[1:]
    ribbon = np.concatenate(
        [np.stack([a - side, b - side, b + side], axis=1), np.stack([a - side, b + side, a + side], axis=1)]
    )
    base = (length - head) * direction
    point = np.array([[base - 3.0 * side, tip, base + 3.0 * side]])
    return np.concatenate([ribbon, point])


class FrameRenderer:
    """Draws frames (height, width, 3) uint8 RGB of one part; see the module's description.

    Parameters
    ----------
    vertices : (V, 3) float, m
        The part in the part frame, centroid at the origin (at the centre of every frame).
    faces : (F, 3) int
        Its triangles (outward winding: faces turned away from the camera are not drawn).
    base_rgb : (3,) or (F, 3) float in [0, 1]
        The faces' unlit color.
    width, height : int
        Frame size, pixels.
    momentum_size : float, kg m^2/s
        |L| drawn 1.4 part radii long.
    caption : str, optional
        The run (part, material, axis), written at the top with the legend; the clock (time and
        ω) is then at the bottom, else at the top.
    """

    def __init__(self, vertices, faces, base_rgb, width: int, height: int, *, momentum_size: float, caption=None):
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.colors import to_rgba
        from matplotlib.figure import Figure

        dpi = 100
        self.figure = Figure(figsize=(width / dpi, height / dpi), dpi=dpi)
        self.canvas = FigureCanvasAgg(self.figure)
        radius = part_radius(vertices)
        self.axes = self._axes(radius)
        self.view = view_direction()
        self.thickness = 0.006 * radius
        self.momentum_scale = 1.4 * radius / max(float(momentum_size), 1e-300)
        self.fixed_triangles, self.fixed_rgba = self._inertial_axes(radius)
        self.momentum_rgba = np.array(to_rgba(MOMENTUM_COLOR))
        self.clock = self._texts(caption)
        self._centre_origin(width, height)
        self.overlay = self._static_overlay()
        self.canvas.draw()
        self.renderer = self.canvas.get_renderer()
        self.background = self.renderer.copy_from_bbox(self.figure.bbox)
        self.projection = np.array(self.axes.get_proj())
        self.to_pixels = self.axes.transData.get_matrix().copy()
        self.triangles = _triangles(self.figure, self.axes)
        self.part_triangles = vertices[faces]  # (F, 3, 3)
        self.part_normals = unit_face_normals(vertices, faces)
        self.base = np.broadcast_to(np.asarray(base_rgb, dtype=float), (len(faces), 3))

    def _axes(self, radius: float) -> Any:
        axes: Any = self.figure.add_axes((0, 0, 1, 1), projection="3d")  # an Axes3D: the view only
        limit = 1.6 * radius
        axes.set_xlim(-limit, limit)
        axes.set_ylim(-limit, limit)
        axes.set_zlim(-limit, limit)
        axes.set_box_aspect((1, 1, 1), zoom=1.5)
        axes.view_init(elev=_VIEW_ELEV_DEG, azim=_VIEW_AZIM_DEG)
        axes.set_axis_off()
        return axes

    def _inertial_axes(self, radius: float) -> tuple[np.ndarray, np.ndarray]:
        """The inertial axes' arrows (triangles (K, 3, 3), RGBA (K, 4)), lettered, x red, y green, z blue."""
        from matplotlib.colors import to_rgba

        triangles, colors = [], []
        for axis, name in enumerate("xyz"):
            tip = np.zeros(3)
            tip[axis] = 1.3 * radius
            arrow = arrow_triangles(tip, self.thickness, self.view)
            triangles.append(arrow)
            colors.append(np.tile(to_rgba(AXIS_COLORS[name]), (len(arrow), 1)))
            self.axes.text(*(1.12 * tip), name, color=AXIS_COLORS[name])
        return np.concatenate(triangles), np.concatenate(colors)

    def _texts(self, caption):
        """The caption and legend (static) and the clock (its text set per frame)."""
        axes = self.axes
        if caption is None:  # the keyword API's layout: the time, then the legend, top left
            clock = axes.text2D(0.02, 0.95, "", transform=axes.transAxes)
            axes.text2D(0.02, 0.90, "— L (inertial)", color=MOMENTUM_COLOR, transform=axes.transAxes)
            return clock
        axes.text2D(0.02, 0.95, caption, fontsize=9, transform=axes.transAxes)
        axes.text2D(0.02, 0.90, "— L (inertial)", color=MOMENTUM_COLOR, fontsize=9, transform=axes.transAxes)
        return axes.text2D(0.02, 0.03, "", fontsize=9, family="monospace", transform=axes.transAxes)

    def _centre_origin(self, width: int, height: int) -> None:
        """Shift the axes so that the origin (the centroid) is at the centre of the frame."""
        from mpl_toolkits.mplot3d import proj3d  # type: ignore[import-untyped]

        self.canvas.draw()  # the projection
        x, y, _ = proj3d.proj_transform(0.0, 0.0, 0.0, self.axes.get_proj())
        px, py = self.axes.transData.transform((x, y))
        self.axes.set_position((0.5 - px / width, 0.5 - py / height, 1, 1))

    def _static_overlay(self) -> tuple[tuple[slice, slice], np.ndarray, np.ndarray]:
        """The texts that do not change, drawn once on a transparent frame: the rows and columns
        they cover, their color (h, w, 3) times their opacity and their opacity (h, w, 1) there
        (float32, 0-255 and 0-1). They are then hidden."""
        patches = (self.figure.patch, self.axes.patch)
        for patch in patches:
            patch.set_visible(False)
        self.clock.set_visible(False)
        self.canvas.draw()
        rgba = np.asarray(self.canvas.buffer_rgba()).astype(np.float64) / 255.0
        for patch in patches:
            patch.set_visible(True)
        self.clock.set_visible(True)
        for text in self.axes.texts:
            if text is not self.clock:
                text.set_visible(False)
        rows, cols = np.nonzero(rgba[..., 3] > 0)
        if len(rows) == 0:
            return (slice(0, 0), slice(0, 0)), np.zeros((0, 0, 3)), np.zeros((0, 0, 1))
        region = (slice(rows.min(), rows.max() + 1), slice(cols.min(), cols.max() + 1))
        opacity = rgba[region][..., 3:].astype(np.float32)
        return region, (rgba[region][..., :3] * 255.0 * opacity).astype(np.float32), opacity

    def scene(self, q: np.ndarray, momentum: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The triangles (K, 3, 3), m (inertial), and their RGBA (K, 4) at attitude ``q`` (4,) (part
        to inertial, scalar first) with angular momentum ``momentum`` (3,) (inertial): the part's
        front faces shaded, the inertial axes, L."""
        rotation = to_rotation_matrix(q)
        normals = self.part_normals @ rotation.T
        front = normals @ self.view > 0
        light = LIGHT_DIR / np.linalg.norm(LIGHT_DIR)
        lambert = np.clip(normals[front] @ light, 0, None)
        shaded = np.clip(self.base[front] * (_AMBIENT + (1 - _AMBIENT) * lambert[:, None]), 0, 1)
        arrow = arrow_triangles(momentum * self.momentum_scale, 1.5 * self.thickness, self.view)
        triangles = np.concatenate([self.part_triangles[front] @ rotation.T, self.fixed_triangles, arrow])
        lit = np.column_stack([shaded, np.ones(len(shaded))])
        return triangles, np.concatenate([lit, self.fixed_rgba, np.tile(self.momentum_rgba, (len(arrow), 1))])

    def frame(self, q: np.ndarray, momentum: np.ndarray, clock: str) -> np.ndarray:
        """The frame (height, width, 3) uint8 of :meth:`scene` with the clock text ``clock``."""
        triangles, colors = self.scene(q, momentum)
        pixels, depth = self._project(triangles)
        order = np.argsort(depth)[::-1]  # far to near, as matplotlib's Poly3DCollection sorts
        self.renderer.restore_region(self.background)
        self.triangles.show(pixels[order], colors[order])
        self.triangles.draw(self.renderer)
        self.clock.set_text(clock)
        self.clock.draw(self.renderer)
        image = np.array(np.asarray(self.renderer.buffer_rgba())[..., :3])
        region, color, opacity = self.overlay  # the static texts, over everything drawn
        image[region] = np.rint(color + image[region] * (1.0 - opacity)).astype(np.uint8)
        return image

    def _project(self, triangles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Pixel positions (K, 3, 2) of the corners of ``triangles`` (K, 3, 3) and each triangle's
        depth (K,) (the mean of its corners', matplotlib's ``zsort="average"``)."""
        m = self.projection
        w = triangles @ m[3, :3] + m[3, 3]
        projected = (triangles @ m[:3, :3].T + m[:3, 3]) / w[..., None]
        t = self.to_pixels
        pixels = projected[..., :2] @ t[:2, :2].T + t[:2, 2]
        return pixels, projected[..., 2].mean(axis=1)


def _triangles(figure, axes):
    """A collection that draws (K, 3, 2) pixel triangles in one Agg call, clipped as the axes' artists."""
    from matplotlib import collections, path, transforms

    unit = path.Path([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.0, 0.0]], closed=True)

    class Triangles(collections.Collection):
        """Each triangle the image of one unit triangle by its own affine transform (pixels)."""

        def __init__(self) -> None:
            super().__init__(linewidths=EDGE_WIDTH_PT, transform=transforms.IdentityTransform())
            self._paths = [unit]
            self._transforms = np.empty((0, 3, 3))

        def show(self, pixels: np.ndarray, rgba: Any) -> None:  # (K, 4) RGBA
            origin = pixels[:, 0]
            affine = np.zeros((len(pixels), 3, 3))
            affine[:, :2, 0] = pixels[:, 1] - origin
            affine[:, :2, 1] = pixels[:, 2] - origin
            affine[:, :2, 2] = origin
            affine[:, 2, 2] = 1.0
            self._transforms = affine
            self.set_offsets(np.zeros((len(pixels), 2)))  # Agg draws max(paths, offsets) items
            self.set_facecolor(rgba)
            self.set_edgecolor(rgba)  # edges in the face's own color: no background seams

    triangles = Triangles()
    triangles.set_figure(figure)
    triangles.set_clip_path(axes.patch)
    return triangles
