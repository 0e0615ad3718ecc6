"""Tests of meshtumble.core.crossing_kernels: the compiled search finds exactly what the numpy
path (tests/core/test_crossings.py holds it to exact references) finds, pair for pair, and its
proof that a vertex's faces meet only there fails whenever it should."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from meshtumble.core import crossings
from meshtumble.core.crossing_kernels import fans_apart


def _both(vertices, faces, monkeypatch):
    """find_crossings by the numpy path and by the compiled one."""
    monkeypatch.setattr(crossings, "COMPILED_FROM", 10**18)
    monkeypatch.setattr(crossings, "COMPILED_FAN_PAIRS", 10**18)
    numpy_path = crossings.find_crossings(vertices, faces)
    monkeypatch.setattr(crossings, "COMPILED_FROM", 0)
    compiled = crossings.find_crossings(vertices, faces)
    return numpy_path, compiled


def _same(numpy_path, compiled) -> None:
    assert compiled.candidates == numpy_path.candidates
    for kind in ("crossing", "touching"):
        assert sorted(map(tuple, getattr(compiled, kind).tolist())) == sorted(
            map(tuple, getattr(numpy_path, kind).tolist())
        ), kind


def _icosphere(level=2, radius=1.0, centre=(0.0, 0.0, 0.0)):
    import trimesh

    sphere = trimesh.creation.icosphere(subdivisions=level, radius=radius)
    return np.asarray(sphere.vertices) + centre, np.asarray(sphere.faces)


@settings(max_examples=60)
@given(st.integers(0, 2**32 - 1), st.integers(2, 200), st.sampled_from([4, 12, 60]))
def test_the_same_pairs_as_numpy_on_random_indexed_soups(seed, count, pool):
    """Triangles over a small pool of integer points: shared corners and edges, exact touches,
    coplanar overlaps and crossings all happen."""
    rng = np.random.default_rng(seed)
    vertices = rng.integers(0, 4, size=(pool, 3)).astype(float) * 0.5
    faces = np.array([rng.choice(pool, 3, replace=False) for _ in range(count)])
    area = np.linalg.norm(np.cross(*(vertices[faces[:, 1:]] - vertices[faces[:, :1]]).transpose(1, 0, 2)), axis=1)
    faces = faces[area > 0]
    with pytest.MonkeyPatch.context() as monkeypatch:
        _same(*_both(vertices, faces, monkeypatch))


@settings(max_examples=30)
@given(st.integers(0, 2**32 - 1), st.sampled_from([1.0, 1e-200, 1e150]))
def test_the_same_pairs_as_numpy_on_noisy_soups(seed, scale):
    """Float noise: nearly every sign is certified by the filter in the kernel, but for tiny
    (underflowing) and huge (overflowing) coordinates, where the exact path decides them all."""
    rng = np.random.default_rng(seed)
    vertices = rng.normal(size=(40, 3)) * scale
    faces = np.array([rng.choice(40, 3, replace=False) for _ in range(120)])
    with pytest.MonkeyPatch.context() as monkeypatch, np.errstate(over="ignore", invalid="ignore"):
        _same(*_both(vertices, faces, monkeypatch))  # the numpy filter overflows there, on purpose


def test_a_mesh_with_a_coordinate_not_finite_is_left_to_numpy(monkeypatch):
    vertices, faces = _icosphere()
    vertices[3, 0] = np.nan
    monkeypatch.setattr(crossings, "COMPILED_FROM", 0)
    monkeypatch.setattr(crossings, "_compiled_crossings", None)  # would fail if called
    with np.errstate(invalid="ignore"):  # the numpy path's Morton code of a NaN box
        assert crossings.find_crossings(vertices, faces).candidates > 0


def test_crossing_and_touching_bodies_as_numpy(monkeypatch):
    a, fa = _icosphere()
    b, fb = _icosphere(centre=(1.2, 0.3, 0.1))  # crosses the first
    cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float) + 3
    cube_faces = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1]])
    cube_faces = np.concatenate([cube_faces, [[2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]]])
    vertices = np.concatenate([a, b, cube, cube])  # the cube written twice: touching, coplanar
    faces = np.concatenate([fa, fb + len(a), cube_faces + len(a) + len(b), cube_faces + len(a) + len(b) + 8])
    numpy_path, compiled = _both(vertices, faces, monkeypatch)
    _same(numpy_path, compiled)
    assert len(compiled.crossing) > 0 and len(compiled.touching) > 0


def test_a_fine_closed_surface_has_every_fan_proved_and_no_crossing(monkeypatch):
    vertices, faces = _icosphere(level=4)
    assert fans_apart(vertices, faces).all()
    numpy_path, compiled = _both(vertices, faces, monkeypatch)
    _same(numpy_path, compiled)
    assert len(compiled.crossing) == 0 and len(compiled.touching) == 0


def _cone(turns: int, sides: int, lift: float = 0.3):
    """A fan of ``sides`` faces round the origin whose far edges go ``turns`` times round it,
    rising as they go (a screw when turns > 1), closed back to the start."""
    angle = 2 * np.pi * turns * np.arange(sides) / sides
    rim = np.stack([np.cos(angle), np.sin(angle), lift * np.sin(angle / turns)], axis=1)
    vertices = np.concatenate([[[0.0, 0.0, 0.0]], rim])
    faces = np.array([[0, 1 + k, 1 + (k + 1) % sides] for k in range(sides)])
    return vertices, faces


def test_a_fan_that_winds_once_is_proved():
    vertices, faces = _cone(1, 12)
    assert fans_apart(vertices, faces)[0]


def test_a_fan_that_winds_twice_is_not_proved_and_its_crossings_are_found(monkeypatch):
    vertices, faces = _cone(2, 13)  # the second turn passes through the first beyond the centre
    assert not fans_apart(vertices, faces)[0]
    numpy_path, compiled = _both(vertices, faces, monkeypatch)
    _same(numpy_path, compiled)
    assert len(compiled.crossing) > 0


def test_an_open_fan_is_not_proved():
    vertices, faces = _cone(1, 12)
    assert not fans_apart(vertices, faces[:-1])[0]  # one face short: the far edges do not close


def test_a_fan_whose_far_edges_branch_is_not_proved():
    """Far edges c→a, a→w, w→b, w→c: each turns the right way and the ray through the first one's
    midpoint meets one sector, but w starts two edges and ends one (b ends one only)."""
    angles = np.radians([0.0, 100.0, 200.0, 300.0])  # c, a, w, b
    rim = np.stack([np.cos(angles), np.sin(angles), np.full(4, 0.1)], axis=1)
    vertices = np.concatenate([[[0.0, 0.0, 0.0]], rim])
    c, a, w, b = 1, 2, 3, 4
    faces = np.array([[0, c, a], [0, a, w], [0, w, b], [0, w, c]])
    assert not fans_apart(vertices, faces)[0]


def test_two_cones_pinched_at_one_vertex_are_not_proved(monkeypatch):
    up, faces = _cone(1, 9)
    down = up * [1, 1, -1] + [0, 0, 0]
    down[1:, 2] -= 1.0  # below the shared apex
    vertices = np.concatenate([up, down[1:]])
    other = np.where(faces == 0, 0, faces + 9)[:, ::-1]
    assert not fans_apart(vertices, np.concatenate([faces, other]))[0]
    _same(*_both(vertices, np.concatenate([faces, other]), monkeypatch))


def test_a_fan_folded_through_itself_is_not_proved(monkeypatch):
    vertices, faces = _cone(1, 12)
    vertices[4, 2] = -2.0  # one far corner pulled down through the fan
    vertices[4, :2] *= -0.2
    proved = fans_apart(vertices, faces)[0]
    numpy_path, compiled = _both(vertices, faces, monkeypatch)
    _same(numpy_path, compiled)
    assert not (proved and len(numpy_path.crossing))


@pytest.mark.parametrize("threaded_from", [0, 10**9])
def test_the_two_threads_find_what_one_finds_and_what_numpy_finds(monkeypatch, threaded_from):
    """The bucket pairs shared between two threads (THREADED_PAIRS 0) or scanned on one: the
    same pairs as the numpy path, on two spheres crossing each other and a soup of crossings."""
    from meshtumble.core import crossing_search

    monkeypatch.setattr(crossing_search, "THREADED_PAIRS", threaded_from)
    a, fa = _icosphere(3)
    b, fb = _icosphere(3, radius=0.8, centre=(0.9, 0.1, 0.0))
    rng = np.random.default_rng(11)
    c = rng.integers(0, 4, size=(30, 3)).astype(float) * 0.5
    fc = np.array([rng.choice(30, 3, replace=False) for _ in range(300)])
    fc = fc[np.linalg.norm(np.cross(c[fc[:, 1]] - c[fc[:, 0]], c[fc[:, 2]] - c[fc[:, 0]]), axis=1) > 0]
    vertices = np.concatenate([a, b, c])
    faces = np.concatenate([fa, fb + len(a), fc + len(a) + len(b)])
    numpy_path, compiled = _both(vertices, faces, monkeypatch)
    assert len(compiled.crossing) > 0
    _same(numpy_path, compiled)
