"""What a sweep writes in its run folder: ``sweep.parquet``, ``sweep.png``, ``polhodes.rrd``, ``summary.json``.

- ``sweep.parquet``: one row per case (sample-major): ``case``, ``sample``, ``direction_x/y/z``
  (unit, part axes), ``nearest_axis`` (min, intermediate, max; symmetry axis, equal-moment plane,
  any for a symmetric sample), ``encircled_axis`` (min or max: the axis the polhode circles, from
  L²/2E against I_mid; null on the separatrix or with none), ``separatrix_margin``
  ((L²/2E − I_mid)/I_mid), ``polhode_period_s``, ``stable``, ``flip_interval_s`` (null unless the
  start flips: nearest the intermediate axis), ``flips`` (int64).
- ``sweep.png``: the sphere of initial directions of sample 0 (the part as analyzed) in Mollweide's
  equal-area projection (longitude atan2(y, x), latitude asin z, part axes), each direction
  colored by the axis its polhode circles (blues: min, reds: max) and shaded by its polhode
  period (log scale, longest next to the separatrices), the two separatrices (the great circles
  L²/2E = I_mid through the intermediate axis) drawn, the ± principal axes marked; above
  :data:`MAP_POINTS` directions, equal-area cells (:data:`MAP_CELLS`) colored by the median
  period of the directions of the cell's majority.
- ``polhodes.rrd``: a few polhodes of sample 0 (ω(t)/|ω| in part axes over the sweep's duration, as
  line strips under ``/polhodes/<n>``, red if the start flips, blue if not) and the principal axes.
- ``summary.json``: the sweep's settings and, per sample, its moments and fraction of flipping
  starts.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from .cases import ENCIRCLED_NAMES, NEAREST_NAMES, fibonacci_directions
from .run import SweepResult

__all__ = ["MAP_POINTS", "POLHODES", "summary", "write_map", "write_polhodes", "write_table"]

#: most directions drawn as dots in the map (more: equal-area cells)
MAP_POINTS = 200_000
#: polhodes in the recording, and samples along each
POLHODES = 12
POLHODE_SAMPLES = 2000


def write_table(result: SweepResult, path: Path) -> None:
    """``sweep.parquet`` (module docstring)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    n, s = result.spec.directions, result.samples
    d = result.directions()
    v = result.verdicts
    interval = v.flip_interval
    table = pa.table(
        {
            "case": pa.array(np.arange(n * s, dtype=np.int64)),
            "sample": pa.array(np.repeat(np.arange(s, dtype=np.int32), n)),
            "direction_x": pa.array(np.tile(d[:, 0], s)),
            "direction_y": pa.array(np.tile(d[:, 1], s)),
            "direction_z": pa.array(np.tile(d[:, 2], s)),
            "nearest_axis": pa.DictionaryArray.from_arrays(pa.array(v.nearest, pa.int8()), pa.array(NEAREST_NAMES)),
            "encircled_axis": pa.DictionaryArray.from_arrays(
                pa.array(np.where(v.encircled == 2, 1, 0).astype(np.int8), mask=v.encircled < 0),
                pa.array([ENCIRCLED_NAMES[0], ENCIRCLED_NAMES[2]]),
            ),
            "separatrix_margin": pa.array(v.margin, mask=np.isnan(v.margin)),
            "polhode_period_s": pa.array(v.period, mask=np.isnan(v.period)),
            "stable": pa.array(v.stable),
            "flip_interval_s": pa.array(interval, mask=np.isnan(interval)),
            "flips": pa.array(v.flips, pa.int64()),
        }
    )
    pq.write_table(table, path)


def summary(result: SweepResult, extra: dict) -> dict:
    """``summary.json``'s object."""
    n = result.spec.directions
    flipping = np.isfinite(result.verdicts.flip_interval).reshape(result.samples, n)
    encircled = result.verdicts.encircled.reshape(result.samples, n)
    return {
        **extra,
        "directions": n,
        "spin_rad_s": result.spec.spin,
        "duration_s": result.spec.duration,
        "samples": result.samples,
        "cases": n * result.samples,
        "flipping_fraction": float(flipping.mean()),
        "encircling_min_fraction": float((encircled == 0).mean()),
        "encircling_max_fraction": float((encircled == 2).mean()),
        "per_sample": [
            {
                "principal_moments_kg_m2": m.tolist(),
                "flipping_fraction": float(f.mean()),
                "encircling_min_fraction": float((e == 0).mean()),
                "encircling_max_fraction": float((e == 2).mean()),
            }
            for m, f, e in zip(result.moments, flipping, encircled)
        ],
        "seconds": result.seconds,
    }


def write_summary(result: SweepResult, extra: dict, path: Path) -> None:
    path.write_text(json.dumps(summary(result, extra), indent=2) + "\n", encoding="utf-8")


def _lon_lat(d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return np.arctan2(d[..., 1], d[..., 0]), np.arcsin(np.clip(d[..., 2], -1.0, 1.0))


def write_map(result: SweepResult, path: Path, title: str) -> None:
    """``sweep.png`` (module docstring)."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.colors import LogNorm
    from matplotlib.figure import Figure

    n = result.spec.directions
    period = result.verdicts.period[:n]
    encircled = result.verdicts.encircled[:n]
    fig = Figure(figsize=(10, 6.8), dpi=120, layout="constrained")
    engine = fig.get_layout_engine()
    if engine is not None:
        engine.set(rect=(0.0, 0.03, 1.0, 0.97))  # type: ignore[call-arg]  # room for the footnote
    ax = fig.add_subplot(projection="mollweide")
    finite = period[np.isfinite(period)]
    norm = None
    if finite.size:
        low, high = float(finite.min()), float(finite.max())
        norm = LogNorm(low, high if high > low else low * 1.01)
    art = None
    for code, cmap in ((0, "Blues"), (2, "Reds")):
        mine = (encircled == code) & np.isfinite(period)
        if not mine.any():
            continue
        if n <= MAP_POINTS:  # every direction a dot
            lon, lat = _lon_lat(fibonacci_directions(n))
            size = dot_sizes(lon, lat)
            drawn = np.flatnonzero(mine)[np.argsort(-size[mine], kind="stable")]  # big dots under small ones
            art = ax.scatter(lon[drawn], lat[drawn], s=size[drawn], c=period[drawn], cmap=cmap, norm=norm, linewidths=0)
            art.set_rasterized(True)
        else:  # equal-area cells (equal steps of longitude and of sin latitude)
            art = _binned(ax, n, period, mine, cmap, norm)
        if art is not None:
            bar = fig.colorbar(
                art, ax=ax, orientation="horizontal", shrink=0.45, pad=0.03,
                label=f"polhode period, circling the {ENCIRCLED_NAMES[code]} axis",
            )  # fmt: skip
            seconds_ticks(bar.ax.xaxis)
    _separatrices(ax, result.moments[0], result.axes[0])
    for k, name in enumerate(("min", "int", "max")):
        for sign in (1.0, -1.0):
            a = sign * result.axes[0, k]
            x, y = _lon_lat(a)
            ax.plot([x], [y], marker="*", markersize=13, color="crimson", markeredgecolor="k")
            ax.annotate(f"{'+' if sign > 0 else '-'}{name}", (x, y), xytext=(6, 6), textcoords="offset points")
    ax.grid(True, alpha=0.3)
    ax.set_xticklabels([])
    ax.set_title(title, pad=22)
    fig.text(
        0.01, 0.01,
        "blues: the polhode circles the min axis, reds: the max axis; black: the separatrices L²/2E = I_mid; "
        "longitude atan2(y, x), latitude asin(z), part axes",
        fontsize=8,
    )  # fmt: skip
    fig.savefig(path)


#: width of the map's ellipse, pt (Mollweide's 2:1 ellipse, 4√2 map units wide, in the 10 in figure)
MAP_WIDTH_PT = 660.0
#: largest dot where the map is not stretched, pt² (a few directions are dots, not blobs)
MAX_DOT_PT2 = 30.0


def dot_sizes(lon: np.ndarray, lat: np.ndarray) -> np.ndarray:
    """The area (pt², matplotlib's ``s``) of the dots of ``n`` directions at ``lon``, ``lat`` (rad).

    A dot is 1.25 times the spacing of ``n`` points spread evenly (hexagonally) over the sphere,
    stretched as Mollweide's map stretches it there (the largest singular value of the map's local
    scale, :func:`mollweide_stretch`): many directions cover the map with no gaps (a lattice of
    dots smaller than their spacing beat with the pixels, a moiré). Directions too few to cover
    the map with dots of :data:`MAX_DOT_PT2` stay even dots of that size.
    """
    spacing = np.sqrt(4.0 * np.pi / len(lon) / (np.sqrt(3.0) / 2.0))  # on the unit sphere, rad
    points_per_unit = MAP_WIDTH_PT / (4.0 * np.sqrt(2.0))
    diameter = 1.25 * spacing * points_per_unit
    if diameter > np.sqrt(MAX_DOT_PT2):  # a few directions (below about 10 000): even dots
        return np.full(len(lon), MAX_DOT_PT2)
    return (diameter * mollweide_stretch(lon, lat)) ** 2


def mollweide_stretch(lon: np.ndarray, lat: np.ndarray) -> np.ndarray:
    """The largest stretch (≥ 1, at most 8) of Mollweide's map x = (2√2/π) λ cos θ, y = √2 sin θ,
    2θ + sin 2θ = π sin φ, at ``lon`` λ, ``lat`` φ (rad): the largest singular value of its
    Jacobian per unit length on the sphere (the map is equal-area: the product of both is 1)."""
    theta = np.asarray(lat, dtype=float).copy()
    for _ in range(60):  # Newton's method; converges in a few steps but near the poles
        f = 2 * theta + np.sin(2 * theta) - np.pi * np.sin(lat)
        theta -= f / np.maximum(2 + 2 * np.cos(2 * theta), 1e-12)
    cos_theta = np.maximum(np.cos(theta), 1e-9)
    dtheta = np.pi * np.cos(lat) / (4 * cos_theta**2)  # dθ/dφ
    k = 2 * np.sqrt(2) / np.pi
    jacobian = np.zeros((len(lon), 2, 2))
    jacobian[:, 0, 0] = k * cos_theta / np.maximum(np.cos(lat), 1e-9)  # east, per radian on the sphere
    jacobian[:, 0, 1] = -k * lon * np.sin(theta) * dtheta  # north
    jacobian[:, 1, 1] = np.sqrt(2) * cos_theta * dtheta
    return np.clip(np.linalg.svd(jacobian, compute_uv=False)[:, 0], 1.0, 8.0)


def seconds_ticks(axis) -> None:
    """Ticks of a log-scaled period axis at 1, 2 and 5 × 10ⁿ s, labelled ``2 s`` (not ``2×10⁰``);
    no minor labels."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter, NullLocator

    axis.set_major_locator(LogLocator(base=10.0, subs=(1.0, 2.0, 5.0)))
    axis.set_major_formatter(FuncFormatter(lambda value, _: f"{value:g} s"))
    axis.set_minor_locator(NullLocator())
    axis.set_minor_formatter(NullFormatter())


def separatrix_circles(moments: np.ndarray, axes: np.ndarray, points: int = 721) -> list[np.ndarray]:
    """The separatrices of a body as unit directions (part axes), two arrays (points, 3); none for
    a body with two equal moments. In principal axes ``L² = 2E·I2`` is
    ``I3 ω3² (I3 − I2) = I1 ω1² (I2 − I1)``: the planes ``ω3 = ±r ω1`` through the intermediate
    axis, ``r = √(I1 (I2 − I1) / (I3 (I3 − I2)))``, great circles of the sphere of directions."""
    i1, i2, i3 = moments
    if not (i1 < i2 < i3):
        return []
    r = np.sqrt(i1 * (i2 - i1) / (i3 * (i3 - i2)))
    s = np.linspace(0.0, 2 * np.pi, points)[:, None]
    circles = []
    for sign in (1.0, -1.0):
        u = np.array([1.0, 0.0, sign * r]) / np.hypot(1.0, r)
        principal = np.cos(s) * np.array([0.0, 1.0, 0.0]) + np.sin(s) * u
        circles.append(principal @ np.asarray(axes))  # rows of axes: principal axes in part coordinates
    return circles


def _separatrices(ax, moments: np.ndarray, axes: np.ndarray) -> None:
    for circle in separatrix_circles(moments, axes):
        lon, lat = _lon_lat(circle)
        breaks = np.flatnonzero(np.abs(np.diff(lon)) > np.pi) + 1  # the seam of the projection
        for piece_lon, piece_lat in zip(np.split(lon, breaks), np.split(lat, breaks)):
            ax.plot(piece_lon, piece_lat, color="k", linewidth=1.2)


#: cells of the binned map: longitude × sin(latitude)
MAP_CELLS = (360, 180)


def _binned(ax, n: int, values: np.ndarray, mine: np.ndarray, cmap: str, norm):
    """A cell map of the directions: the median of ``values`` over the directions ``mine`` of each
    cell where they are the majority; empty elsewhere."""
    nx, ny = MAP_CELLS
    lon, lat = _lon_lat(fibonacci_directions(n))
    ix = np.minimum(((lon + np.pi) / (2 * np.pi) * nx).astype(np.intp), nx - 1)
    iy = np.minimum(((np.sin(lat) + 1.0) / 2.0 * ny).astype(np.intp), ny - 1)
    cell = iy * nx + ix
    total = np.bincount(cell, minlength=nx * ny)
    count = np.bincount(cell, weights=mine, minlength=nx * ny)
    keyed = np.where(mine, values, np.nan)
    order = np.lexsort((keyed, cell))  # by cell, then value (NaN last)
    start = np.searchsorted(cell[order], np.arange(nx * ny))
    median = np.full(nx * ny, np.nan)
    has = count > total / 2
    mid = start[has] + (count[has] // 2).astype(np.intp)
    median[has] = keyed[order][mid]
    lon_edges = np.linspace(-np.pi, np.pi, nx + 1)
    lat_edges = np.arcsin(np.linspace(-1.0, 1.0, ny + 1))
    return ax.pcolormesh(lon_edges, lat_edges, median.reshape(ny, nx), cmap=cmap, norm=norm, rasterized=True)


def polhode_directions(result: SweepResult) -> np.ndarray:
    """The starts drawn in the recording: a small Fibonacci lattice of :data:`POLHODES`, (P, 3)."""
    return fibonacci_directions(POLHODES)


def write_polhodes(result: SweepResult, path: Path, run_name: str) -> None:
    """``polhodes.rrd`` (module docstring), through the project's Rerun writer."""
    from ..core.rigidbody import exact_solution
    from ..recording.stream import write_stream
    from .cases import verdicts

    spec = result.spec
    moments, axes = result.moments[0], result.axes[0]
    starts = polhode_directions(result) * spec.spin
    omega0 = starts @ axes.T
    stable = verdicts(moments, omega0, spec.duration, spec.symmetry_tol).stable
    t = np.linspace(0.0, spec.duration, POLHODE_SAMPLES)
    omega, _ = exact_solution(moments, omega0, t)
    paths = omega @ axes  # principal -> part axes
    paths /= np.maximum(np.linalg.norm(paths, axis=-1, keepdims=True), 1e-300)

    from ..recording.stream import import_rerun

    rr = import_rerun()
    import rerun.blueprint as rrb

    def log(rec) -> None:
        rec.log("polhodes", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        rec.log(
            "polhodes/principal_axes",
            rr.Arrows3D(
                vectors=axes * 1.2, colors=[[230, 80, 80], [80, 200, 80], [80, 120, 230]], labels=["min", "int", "max"]
            ),
            static=True,
        )
        for i, (line, ok) in enumerate(zip(paths, stable)):
            color = [70, 110, 220] if ok else [220, 60, 60]
            rec.log(f"polhodes/{i}", rr.LineStrips3D([line], colors=[color], radii=[0.004]), static=True)

    blueprint = rrb.Blueprint(rrb.Spatial3DView(origin="/polhodes", name="polhodes (ω/|ω|, part axes)"))
    write_stream(path, recording_id=run_name, recording_name=run_name, blueprint=blueprint, log=log)
