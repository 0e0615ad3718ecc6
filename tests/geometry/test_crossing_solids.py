"""Crossing, touching, nested and repeated bodies: measured without --union, the solid with it,
against closed forms and unions of disjoint pieces (trimesh's mass properties, boxes' closed forms)
to 1e-9 relative in mass, centroid and tensor."""

import numpy as np
import pytest
import trimesh
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from meshtumble.core.triangles import properties_from_integrals
from meshtumble.errors import MeshtumbleError
from meshtumble.geometry.load import part_from_soup

RTOL = 1e-9


def _part(soup, **options):
    """The part of a soup in mm (float64 throughout)."""
    return part_from_soup(
        np.array(soup, dtype=np.float64), name="t", source="t.stl", units="mm", units_source="option", **options
    )


def _box(low, high):
    mesh = trimesh.creation.box(bounds=[low, high])
    return mesh.vertices[mesh.faces]


def _pin(radius, z0, z1, sections=48):
    mesh = trimesh.creation.cylinder(radius=radius, height=z1 - z0, sections=sections)
    mesh.apply_translation([0, 0, 0.5 * (z0 + z1)])
    return mesh.vertices[mesh.faces]


def _prism(polygon, height):
    """A closed prism over a planar polygon (which may cross itself): caps fanned from corner 0."""
    n = len(polygon)
    corners = np.vstack([np.c_[polygon, np.zeros(n)], np.c_[polygon, np.full(n, height)]])
    faces = [[0, i + 1, i] for i in range(1, n - 1)] + [[n, n + i, n + i + 1] for i in range(1, n - 1)]
    faces += [f for i in range(n) for f in ([i, (i + 1) % n, n + (i + 1) % n], [i, n + (i + 1) % n, n + i])]
    return corners[np.array(faces)]


def _reference(pieces):
    """Volume (m³), centroid (m), inertia about it (kg·m² at unit density) of disjoint closed
    pieces (soups in mm), from trimesh's mass properties of each."""
    volume, first, second = 0.0, np.zeros(3), np.zeros((3, 3))
    for soup in pieces:
        mesh = trimesh.Trimesh(**trimesh.triangles.to_kwargs(np.asarray(soup) * 1e-3))
        assert mesh.is_watertight and mesh.volume > 0
        v, c = mesh.volume, np.asarray(mesh.center_mass)
        inertia = np.asarray(mesh.moment_inertia)  # about c
        volume += v
        first += v * c
        second += inertia + v * (np.dot(c, c) * np.eye(3) - np.outer(c, c))  # about the origin
    centroid = first / volume
    return volume, centroid, second - volume * (np.dot(centroid, centroid) * np.eye(3) - np.outer(centroid, centroid))


def _assert_solid(part, pieces):
    volume, centroid, inertia = _reference(pieces)
    p = properties_from_integrals(part.integrals)
    assert p.volume == pytest.approx(volume, rel=RTOL)
    scale = float(np.sqrt(inertia.trace() / volume))  # the radius of gyration: centroid errors relative to it
    assert np.abs(p.centroid - centroid).max() <= RTOL * scale
    assert np.abs(p.inertia_centroid - inertia).max() <= RTOL * np.abs(inertia).max()


@pytest.mark.parametrize("diameter", [40.0, 10.0, 2.0, 0.5])
def test_a_pin_through_a_plate_is_warned_and_united(diameter):
    plate = _box([-50, -50, 0], [50, 50, 5])
    radius = diameter / 2
    soup = np.concatenate([plate, _pin(radius, -10, 20)])
    counted = _part(soup)
    common = 0.5 * 48 * radius**2 * np.sin(2 * np.pi / 48) * 5.0 * 1e-9  # the pin inside the plate, m³
    assert counted.overlap == pytest.approx(common, rel=1e-9)
    assert any("surfaces cross (bodies 1 and 2)" in w and "counted more than once" in w for w in counted.warnings)
    united = _part(soup, union=True)
    assert united.method == "united" and united.overlap == 0.0
    _assert_solid(united, [plate, _pin(radius, -10, 0), _pin(radius, 5, 20)])


def test_the_issue_table_is_right_with_union_and_warned_without():
    plus = np.concatenate([_box([-50, -5, 0], [50, 5, 10]), _box([-5, -50, 0], [5, 50, 10])])
    counted = _part(plus)
    assert counted.integrals.volume == pytest.approx(20000e-9, rel=1e-12)
    assert counted.overlap == pytest.approx(1000e-9, rel=1e-9)
    assert any("5.263% of the part's solid, 19000 mm³" in w for w in counted.warnings)
    _assert_solid(
        _part(plus, union=True),
        [_box([-50, -5, 0], [50, 5, 10]), _box([-5, -50, 0], [5, -5, 10]), _box([-5, 5, 0], [5, 50, 10])],
    )
    cube = _box([0, 0, 0], [10, 10, 10])
    twice = _part(np.concatenate([cube, cube]))
    assert twice.integrals.volume == pytest.approx(2000e-9) and twice.overlap == pytest.approx(1000e-9, rel=1e-12)
    once = _part(np.concatenate([cube, cube]), union=True)
    assert once.method == "united" and any("written twice" in w for w in once.warnings)
    _assert_solid(once, [cube])


@pytest.mark.parametrize("ratio", [0.02, 0.1, 0.3, 0.5, 0.8, 1.0, 1.5, 4.0])
def test_a_figure_8_extrusion_is_its_two_lobes(ratio):
    """A bow tie: the lobe right of the crossing is wound clockwise (winding number −1)."""
    left, height = (-10.0, 8.0), 10.0
    right = (6.0, 8.0 * ratio)
    outline = np.array([[left[0], -left[1]], [right[0], right[1]], [right[0], -right[1]], [left[0], left[1]]])
    crossing = left[0] + left[1] / (left[1] + right[1]) * (right[0] - left[0])  # where the diagonals meet (y = 0)
    lobes = [
        _prism(np.array([[left[0], -left[1]], [crossing, 0.0], [left[0], left[1]]]), height),
        _prism(np.array([[crossing, 0.0], [right[0], -right[1]], [right[0], right[1]]]), height),
    ]
    if ratio == 1.0:  # the lobes cancel: a signed volume of zero
        with pytest.raises(MeshtumbleError, match=r"encloses no volume.*its surfaces cross: --union"):
            _part(_prism(outline, height))
        _assert_solid(_part(_prism(outline, height), union=True), lobes)
        return
    counted = _part(_prism(outline, height))
    assert any("body 1 with itself" in w for w in counted.warnings)
    # the body is turned so that its larger lobe counts positively: the smaller is counted negatively
    small = min(trimesh.Trimesh(**trimesh.triangles.to_kwargs(lobe * 1e-3)).volume for lobe in lobes)
    assert counted.overlap == pytest.approx(-2 * small, rel=1e-9)
    _assert_solid(_part(_prism(outline, height), union=True), lobes)
    with pytest.raises(MeshtumbleError, match=r"surfaces cross \(body 1 with itself\).*--strict"):
        _part(_prism(outline, height), strict=True)


def test_strict_refuses_any_crossing_or_overlap_and_passes_a_clean_part():
    plate = _box([-50, -50, 0], [50, 50, 5])
    with pytest.raises(MeshtumbleError, match=r"t\.stl: surfaces cross \(bodies 1 and 2\).*refused \(--strict\)"):
        _part(np.concatenate([plate, _pin(1.0, -10, 20)]), strict=True)
    with pytest.raises(MeshtumbleError, match="bodies overlap"):
        _part(np.concatenate([plate, _box([0, 0, 1], [1, 1, 2])]), strict=True)
    clean = _part(np.concatenate([plate, _box([60, 0, 0], [70, 10, 10])]), strict=True)
    assert clean.overlap == 0.0 and clean.method == "exact"


def test_a_cavity_through_the_wall_is_refused_as_ambiguous():
    outer = _box([0, 0, 0], [10, 10, 10])
    cavity = _box([2, 2, 2], [8, 8, 12])[:, ::-1]  # wound inwards, breaking through the top
    with pytest.raises(MeshtumbleError, match="wound inwards \\(a cavity\\), crosses the surface of body 1"):
        _part(np.concatenate([outer, cavity]), union=True)
    nested = _part(np.concatenate([outer, _box([2, 2, 2], [8, 8, 8])[:, ::-1]]), union=True)
    assert nested.integrals.volume == pytest.approx((1000 - 216) * 1e-9, rel=1e-12)


def _grid_reference(boxes):
    """Volume, centroid and inertia (SI, unit density) of the union of axis-aligned boxes (mm),
    exactly: the cells of the grid of their faces that lie in any box, each a box (closed form)."""
    cuts = [np.unique(np.concatenate([[b[0][k], b[1][k]] for b in boxes])) for k in range(3)]
    pieces = []
    for x0, x1 in zip(cuts[0][:-1], cuts[0][1:]):
        for y0, y1 in zip(cuts[1][:-1], cuts[1][1:]):
            for z0, z1 in zip(cuts[2][:-1], cuts[2][1:]):
                centre = np.array([x0 + x1, y0 + y1, z0 + z1]) / 2
                if any(np.all((centre > b[0]) & (centre < b[1])) for b in boxes):
                    pieces.append((np.array([x0, y0, z0]), np.array([x1, y1, z1])))
    volume, first, second = 0.0, np.zeros(3), np.zeros((3, 3))
    for low, high in pieces:
        size, centre = (high - low) * 1e-3, (high + low) / 2 * 1e-3
        v = float(np.prod(size))
        own = v / 12 * np.diag([size[1] ** 2 + size[2] ** 2, size[0] ** 2 + size[2] ** 2, size[0] ** 2 + size[1] ** 2])
        volume, first = volume + v, first + v * centre
        second += own + v * (np.dot(centre, centre) * np.eye(3) - np.outer(centre, centre))
    c = first / volume
    return volume, c, second - volume * (np.dot(c, c) * np.eye(3) - np.outer(c, c))


@settings(deadline=None, max_examples=40)  # each example unites meshes: time varies, never a result
@given(
    st.lists(
        st.tuples(st.tuples(*[st.integers(0, 6)] * 3), st.tuples(*[st.integers(1, 4)] * 3)), min_size=2, max_size=4
    )
)
def test_placed_boxes_that_cross_touch_or_nest_unite_to_the_exact_solid(placed):
    boxes = [(np.array(low, float), np.array(low, float) + size) for low, size in placed]
    corners = [tuple(np.where(np.array(c), high, low)) for low, high in boxes for c in np.ndindex(2, 2, 2)]
    # boxes sharing a corner are welded into one body touching itself: not judged (said so), see
    # test_checks; their faces may still touch, cross over shared planes, nest
    assume(len(set(corners)) == len(corners))
    soup = np.concatenate([_box(low, high) for low, high in boxes])
    volume, centroid, inertia = _grid_reference(boxes)
    try:
        part = _part(soup, union=True)
    except MeshtumbleError as exc:  # boxes welded at a corner or an edge: refused, never a wrong number
        assert "not a closed 2-manifold" in str(exc) or "welded at a corner or an edge" in str(exc)
        return
    if any("solids touch at an edge or a vertex" in w for w in part.warnings):  # welded: not judged, and said
        assert not np.isfinite(part.overlap)
        return
    p = properties_from_integrals(part.integrals)
    assert p.volume == pytest.approx(volume, rel=RTOL)
    assert np.abs(p.centroid - centroid).max() <= RTOL * 1e-2
    assert np.abs(p.inertia_centroid - inertia).max() <= RTOL * np.abs(inertia).max()
    counted = _part(soup)
    if np.isfinite(counted.overlap):  # measured: the counted volume less what it counts wrongly is the solid
        assert counted.integrals.volume - counted.overlap == pytest.approx(volume, rel=RTOL)
