"""sweep.png's pictures: many directions cover the map (no lattice of dots, no moiré), the
colorbars are in seconds. Rendered with matplotlib's own Mollweide projection, read by pixels."""

from __future__ import annotations

import numpy as np

from meshtumble.sweep.cases import fibonacci_directions
from meshtumble.sweep.outputs import _lon_lat, dot_sizes, mollweide_stretch, seconds_ticks


def _map_pixels(sizes, n):
    """The map of ``n`` Fibonacci directions as black dots of ``sizes`` (pt²) in sweep.png's
    figure: RGB (H, W, 3) and the pixels well inside the ellipse (97 % of its semi-axes)."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10, 6.8), dpi=120, layout="constrained")
    canvas = FigureCanvasAgg(fig)
    ax = fig.add_subplot(projection="mollweide")
    ax.set_axis_off()
    lon, lat = _lon_lat(fibonacci_directions(n))
    ax.scatter(lon, lat, s=sizes, c="k", linewidths=0)
    canvas.draw()
    image = np.asarray(canvas.buffer_rgba())[..., :3].astype(int)
    box = ax.get_window_extent()
    rows, cols = np.indices(image.shape[:2])
    x = (cols + 0.5 - (box.x0 + box.x1) / 2) / (box.width / 2)
    y = (image.shape[0] - rows - 0.5 - (box.y0 + box.y1) / 2) / (box.height / 2)
    return image, x**2 + y**2 < 0.97**2


def test_twenty_thousand_directions_cover_the_map_with_no_gaps():
    """Dots 1.25 spacings wide, stretched where Mollweide's map stretches the lattice: no background
    pixel inside the ellipse. The dots of before (2 pt², smaller than their spacing: a lattice that
    beat with the pixels) leave most of it white."""
    n = 20_000
    lon, lat = _lon_lat(fibonacci_directions(n))
    image, inside = _map_pixels(dot_sizes(lon, lat), n)
    white = (image.min(axis=2) > 200) & inside
    assert inside.sum() > 100_000 and white.sum() == 0
    image, inside = _map_pixels(np.full(n, 2.0), n)
    assert ((image.min(axis=2) > 200) & inside).mean() > 0.3 * inside.mean()


def test_a_few_directions_stay_even_dots():
    for n in (200, 5000):
        lon, lat = _lon_lat(fibonacci_directions(n))
        np.testing.assert_array_equal(dot_sizes(lon, lat), 30.0)
    lon, lat = _lon_lat(fibonacci_directions(20_000))
    sizes = dot_sizes(lon, lat)
    assert sizes.max() > 4 * sizes.min()  # stretched where the map stretches the lattice
    np.testing.assert_allclose(
        sizes / mollweide_stretch(lon, lat) ** 2, sizes.min() / mollweide_stretch(lon, lat).min() ** 2
    )


def _mollweide(lon: float, lat: float) -> np.ndarray:
    """Mollweide's map (x, y) with θ from Brent's method to 1e-15 (SciPy), one point."""
    from scipy.optimize import brentq

    theta = brentq(lambda t: 2 * t + np.sin(2 * t) - np.pi * np.sin(lat), -np.pi / 2, np.pi / 2, xtol=1e-15)
    return np.array([2 * np.sqrt(2) / np.pi * lon * np.cos(theta), np.sqrt(2) * np.sin(theta)])


def test_mollweide_stretch_is_the_maps_own():
    """Against central differences of the map with θ solved by Brent's method, per radian on the
    sphere; and the map is matplotlib's (its own iteration is looser: 1e-3)."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    rng = np.random.default_rng(3)
    lon, lat = rng.uniform(-3.1, 3.1, 40), rng.uniform(-1.45, 1.45, 40)
    h = 1e-6
    reference = []
    for x, y in zip(lon, lat):
        east = (_mollweide(x + h, y) - _mollweide(x - h, y)) / (2 * h) / np.cos(y)
        north = (_mollweide(x, y + h) - _mollweide(x, y - h)) / (2 * h)
        reference.append(np.linalg.svd(np.column_stack([east, north]), compute_uv=False)[0])
    np.testing.assert_allclose(mollweide_stretch(lon, lat), np.clip(reference, 1.0, 8.0), rtol=1e-6)
    ax = Figure().add_subplot(projection="mollweide")
    mine = np.array([_mollweide(x, y) for x, y in zip(lon, lat)])
    np.testing.assert_allclose(ax.transProjection.transform(np.column_stack([lon, lat])), mine, atol=1e-3)


def test_the_colorbar_of_periods_is_in_seconds():
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import LogNorm
    from matplotlib.figure import Figure

    fig = Figure()
    canvas = FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    bar = fig.colorbar(ScalarMappable(LogNorm(1.6, 14.0), "Blues"), ax=ax, orientation="horizontal")
    seconds_ticks(bar.ax.xaxis)
    canvas.draw()
    labels = [t.get_text() for t in bar.ax.get_xticklabels() if t.get_visible() and t.get_text()]
    shown = [t for t, v in zip(labels, bar.ax.get_xticks()) if 1.6 <= v <= 14.0]
    assert labels and all(t.endswith(" s") for t in labels) and {"2 s", "5 s", "10 s"} <= set(shown)
    assert not any(t.get_text() for t in bar.ax.xaxis.get_minorticklabels())
