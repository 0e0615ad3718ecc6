"""massprops.analyze_assembly: boxes of several materials placed by hand against closed forms
written out here; invariants by hypothesis (the merged mesh, a rigid motion of the whole assembly,
the parallel-axis theorem between every reported tensor); the dispatch of analyze_part.

Assemblies are built from :mod:`meshtumble.assembly.model` directly (a box placed with
``dataclasses.replace(part, vertices=R v + t, integrals=surface_integrals(...))``), so these
tests do not depend on the loaders. The helpers are shared with test_compare, test_report and
the CLI tests.
"""

import dataclasses
import json

import numpy as np
import pytest
from cubes import CUBE_FACES, CUBE_VERTICES
from hypothesis import given, settings
from hypothesis import strategies as st

from meshtumble.assembly import Assembly, Component, PointMass
from meshtumble.core.inertia import rotation_from_deg
from meshtumble.errors import MeshtumbleError
from meshtumble.geometry import checked_part, surface_integrals
from meshtumble.massprops import analyze, analyze_assembly, analyze_part, reference_for
from meshtumble.materials import Material, find_material
from meshtumble.requests import PartSpec, ReferenceSpec

ALUMINIUM, STEEL = find_material("al6061"), find_material("steel")


def box_part(sides, name="box"):
    """A box of ``sides`` (m) centred at the origin, its own axes, as a checked Part (units mm)."""
    vertices = (CUBE_VERTICES - 0.5) * np.asarray(sides, dtype=float)
    return checked_part(vertices, CUBE_FACES, name=name, source=f"{name}.stl", units="mm")


def placed(part, rotation, translation=(0.0, 0.0, 0.0)):
    """``part`` moved by p -> R p + t, with the integrals of the placed surface."""
    vertices = part.vertices @ np.asarray(rotation).T + np.asarray(translation, dtype=float)
    return dataclasses.replace(part, vertices=vertices, integrals=surface_integrals(vertices, part.faces))


def component(name, sides, material, angles=(0.0, 0.0, 0.0), translation=(0.0, 0.0, 0.0), mass_override=None):
    rotation = rotation_from_deg(angles)
    part = placed(box_part(sides, name), rotation, translation)
    return Component(name, part, material, rotation, np.asarray(translation, dtype=float), mass_override)


def box_tensor(mass, sides):
    """m/12 diag(b²+c², a²+c², a²+b²): a box about its centroid, its own axes (kg·m²)."""
    a, b, c = sides
    return mass / 12.0 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])


def steiner(mass, d):
    d = np.asarray(d, dtype=float)
    return mass * (d @ d * np.eye(3) - np.outer(d, d))


#: body: 20 × 10 × 5 mm aluminium at the origin; insert: 30 × 10 × 4 mm steel, turned and moved
BODY, INSERT = (0.020, 0.010, 0.005), (0.030, 0.010, 0.004)
INSERT_ANGLES, INSERT_AT = (10.0, 20.0, 30.0), (0.040, 0.015, -0.005)


def two_boxes(point_masses=()):
    return Assembly(
        name="bracket",
        source="bracket.toml",
        units="mm",
        components=(
            component("body", BODY, ALUMINIUM),
            component("insert", INSERT, STEEL, INSERT_ANGLES, INSERT_AT),
        ),
        point_masses=tuple(point_masses),
    )


def two_boxes_by_hand():
    """(mass, volume, area, centroid, centroid tensor) of :func:`two_boxes`, written out."""
    v1, v2 = np.prod(BODY), np.prod(INSERT)
    m1, m2 = ALUMINIUM.density * v1, STEEL.density * v2
    rot, t = rotation_from_deg(INSERT_ANGLES), np.asarray(INSERT_AT)
    mass = m1 + m2
    centroid = m2 * t / mass
    inertia = box_tensor(m1, BODY) + steiner(m1, -centroid) + rot @ box_tensor(m2, INSERT) @ rot.T
    inertia = inertia + steiner(m2, t - centroid)
    area = sum(2 * (a * b + b * c + c * a) for a, b, c in (BODY, INSERT))
    return mass, v1 + v2, area, centroid, inertia


def test_two_boxes_of_different_densities_by_hand():
    analysis = analyze_assembly(two_boxes())
    mass, volume, area, centroid, inertia = two_boxes_by_hand()
    p = analysis.properties
    assert p.mass == pytest.approx(mass, rel=1e-12)
    assert p.volume == pytest.approx(volume, rel=1e-12) and p.area == pytest.approx(area, rel=1e-12)
    np.testing.assert_allclose(p.centroid, centroid, rtol=1e-12, atol=1e-16)
    np.testing.assert_allclose(p.inertia_centroid, inertia, rtol=1e-10, atol=1e-16)
    assert abs(p.inertia_centroid[0, 1]) > 1e-3 * p.inertia_centroid[0, 0]  # products non-zero
    np.testing.assert_allclose(p.inertia_origin, inertia + steiner(mass, centroid), rtol=1e-10, atol=1e-16)
    np.testing.assert_allclose(np.sort(np.linalg.eigvalsh(inertia)), p.principal_moments, rtol=1e-10)
    assert p.density == pytest.approx(mass / volume)
    assert analysis.material.name == "mixed (2 materials)"
    assert analysis.material.density == pytest.approx(mass / volume) and "bracket.toml" in analysis.material.source
    assert analysis.part.name == "bracket" and analysis.part.source == "bracket.toml" and analysis.part.units == "mm"
    assert len(analysis.part.faces) == 24 and analysis.part.bodies == 2
    assert analysis.part.integrals.volume == pytest.approx(volume, rel=1e-12)
    assert analysis.exact is None and analysis.assembly is not None


def test_to_dict_keeps_every_key_of_one_part_and_adds_the_parts():
    analysis = analyze_assembly(two_boxes([PointMass("battery", 0.045, np.array([0.010, 0.0, 0.005]))]))
    one_part = analyze(box_part(BODY), ALUMINIUM).to_dict()
    out = json.loads(json.dumps(analysis.to_dict()))
    assert set(one_part) < set(out) and set(out) - set(one_part) == {"parts"}
    body, insert, battery = out["parts"]
    assert [r["name"] for r in out["parts"]] == ["body", "insert", "battery"]
    assert body["material"] == {"name": ALUMINIUM.name, "density_kg_m3": ALUMINIUM.density}
    assert body["volume_m3"] == pytest.approx(np.prod(BODY)) and body["centroid_m"] == pytest.approx(
        [0, 0, 0], abs=1e-15
    )
    m2 = STEEL.density * np.prod(INSERT)
    rot = rotation_from_deg(INSERT_ANGLES)
    assert insert["mass_kg"] == pytest.approx(m2) and insert["centroid_m"] == pytest.approx(INSERT_AT)
    np.testing.assert_allclose(
        insert["inertia_centroid_kg_m2"], rot @ box_tensor(m2, INSERT) @ rot.T, rtol=1e-10, atol=1e-16
    )
    assert battery == {
        "name": "battery",
        "material": None,
        "volume_m3": 0.0,
        "mass_kg": 0.045,
        "centroid_m": [0.010, 0.0, 0.005],
        "inertia_centroid_kg_m2": [[0.0] * 3] * 3,
    }
    assert sum(r["mass_kg"] for r in out["parts"]) == pytest.approx(out["mass_kg"])
    assert analysis.material.name == "mixed (2 materials) + 1 point mass"


def test_point_masses_add_their_own_tensor():
    points = [PointMass("a", 0.5, np.array([0.1, 0.0, 0.0])), PointMass("b", 0.25, np.array([0.0, -0.2, 0.05]))]
    single = Assembly("one", "one.toml", "mm", (component("body", BODY, ALUMINIUM),), tuple(points))
    p = analyze_assembly(single).properties
    m1 = ALUMINIUM.density * np.prod(BODY)
    # about the origin: the box's own tensor plus Σ m (|r|² E − r rᵀ)
    origin = box_tensor(m1, BODY) + sum(steiner(q.mass, q.at) for q in points)
    assert p.mass == pytest.approx(m1 + 0.75)
    np.testing.assert_allclose(p.centroid, sum(q.mass * q.at for q in points) / (m1 + 0.75), rtol=1e-12)
    np.testing.assert_allclose(p.inertia_origin, origin, rtol=1e-10, atol=1e-12 * origin.max())
    assert p.volume == pytest.approx(np.prod(BODY))


def test_the_same_part_placed_six_times():
    # six 40 × 10 × 8 mm steel boxes, box k turned by k·60° about z and moved r = 0.1 m along that
    # direction: Σ cos² = Σ sin² = 3, Σ sin cos = 0, so with the box's own diag(A, B, C)
    # I = diag(3(A + B) + 3 m r², 3(A + B) + 3 m r², 6 C + 6 m r²) about the centroid, at the origin
    sides, r, n = (0.040, 0.010, 0.008), 0.1, 6
    parts = tuple(
        component(
            f"blade{k}", sides, STEEL, (0, 0, 60.0 * k), (r * np.cos(np.pi * k / 3), r * np.sin(np.pi * k / 3), 0)
        )
        for k in range(n)
    )
    analysis = analyze_assembly(Assembly("rotor", "rotor.toml", "mm", parts))
    m = STEEL.density * np.prod(sides)
    a, b, c = np.diag(box_tensor(m, sides))
    expected = np.diag([3 * (a + b) + 3 * m * r * r, 3 * (a + b) + 3 * m * r * r, 6 * c + 6 * m * r * r])
    p = analysis.properties
    assert p.mass == pytest.approx(n * m) and np.allclose(p.centroid, 0.0, atol=1e-15)
    np.testing.assert_allclose(p.inertia_centroid, expected, rtol=1e-10, atol=1e-12 * expected.max())
    assert analysis.symmetry == "axisymmetric"
    assert analysis.material is STEEL  # one material, no point mass: the material itself


def test_a_mass_override_sets_the_mass_and_scales_the_tensor():
    volume = np.prod(BODY)
    given = Material("Aluminium 6061 (mass given)", 0.125 / volume, "mass = 125 g")
    overridden = Assembly("one", "one.toml", "mm", (component("body", BODY, given, mass_override=0.125),))
    p = analyze_assembly(overridden).properties
    assert p.mass == pytest.approx(0.125, rel=1e-12)
    np.testing.assert_allclose(p.inertia_centroid, box_tensor(0.125, BODY), rtol=1e-10, atol=1e-18)
    assert analyze_assembly(overridden).to_dict()["parts"][0]["mass_kg"] == pytest.approx(0.125)


def test_an_assembly_without_parts_is_refused():
    with pytest.raises(MeshtumbleError, match=r"^empty.toml: .*at least one part"):
        analyze_assembly(Assembly("empty", "empty.toml", "mm", (), (PointMass("p", 1.0, np.zeros(3)),)))


SIDES = st.tuples(*[st.floats(0.01, 0.2)] * 3)
ANGLES = st.tuples(*[st.floats(-180.0, 180.0)] * 3)
SHIFT = st.tuples(*[st.floats(-1.0, 1.0)] * 3)


@settings(max_examples=25, deadline=None)
@given(boxes=st.lists(st.tuples(SIDES, ANGLES), min_size=1, max_size=4))
def test_equal_densities_give_the_merged_mesh(boxes):
    # boxes of at most 0.35 m across, 1 m apart: disjoint bodies of one mesh
    parts = tuple(
        component(f"b{k}", sides, STEEL, angles, (1.0 * k, 0.3 * k, 0.0)) for k, (sides, angles) in enumerate(boxes)
    )
    assembly = Assembly("merged", "merged.toml", "m", parts)
    vertices, faces, _ = assembly.merged_vertices_faces()
    whole = analyze(checked_part(vertices, faces, name="whole", source="whole.stl", units="m"), STEEL).properties
    total = analyze_assembly(assembly).properties
    assert total.mass == pytest.approx(whole.mass, rel=1e-10) and total.volume == pytest.approx(whole.volume, rel=1e-10)
    np.testing.assert_allclose(total.centroid, whole.centroid, rtol=1e-10, atol=1e-12)
    scale = np.abs(whole.inertia_centroid).max()
    np.testing.assert_allclose(total.inertia_centroid, whole.inertia_centroid, atol=1e-10 * scale)
    np.testing.assert_allclose(
        total.inertia_origin, whole.inertia_origin, atol=1e-10 * np.abs(whole.inertia_origin).max()
    )


@settings(max_examples=25, deadline=None)
@given(angles=ANGLES, shift=SHIFT)
def test_moving_the_whole_assembly_moves_centroid_and_tensor(angles, shift):
    before = analyze_assembly(two_boxes([PointMass("battery", 0.045, np.array([0.010, 0.0, 0.005]))])).properties
    rot, t = rotation_from_deg(angles), np.asarray(shift)
    moved = []
    for c in two_boxes().components:
        rotation, translation = rot @ c.rotation, rot @ c.translation + t
        part = placed(box_part(BODY if c.name == "body" else INSERT, c.name), rotation, translation)
        moved.append(Component(c.name, part, c.material, rotation, translation))
    point = PointMass("battery", 0.045, rot @ np.array([0.010, 0.0, 0.005]) + t)
    after = analyze_assembly(Assembly("moved", "moved.toml", "mm", tuple(moved), (point,))).properties
    assert after.mass == pytest.approx(before.mass, rel=1e-12)
    np.testing.assert_allclose(after.centroid, rot @ before.centroid + t, atol=1e-12)
    scale = np.abs(before.inertia_centroid).max()
    np.testing.assert_allclose(after.inertia_centroid, rot @ before.inertia_centroid @ rot.T, atol=1e-9 * scale)
    np.testing.assert_allclose(after.principal_moments, before.principal_moments, rtol=1e-9)


def test_about_the_centroid_gives_the_centroid_tensor():
    analysis = analyze_assembly(two_boxes())
    p = analysis.properties
    ref = reference_for(p, "mm", ReferenceSpec(about=tuple(p.centroid * 1000.0)))
    np.testing.assert_allclose(ref.about_point, p.centroid, rtol=1e-15)
    np.testing.assert_allclose(ref.inertia_about_point, p.inertia_centroid, rtol=1e-12, atol=1e-20)


@settings(max_examples=25, deadline=None)
@given(angles=ANGLES, about=SHIFT, direction=SHIFT)
def test_every_reported_tensor_is_parallel_axis_consistent(angles, about, direction):
    if np.linalg.norm(direction) < 1e-3:
        direction = (0.0, 0.0, 1.0)
    analysis = analyze_assembly(two_boxes())
    spec = ReferenceSpec(about=tuple(1000.0 * np.asarray(about)), frame_deg=angles, axis_line=(*about, *direction))
    out = dataclasses.replace(analysis, reference=reference_for(analysis.properties, "mm", spec)).to_dict()
    rot = rotation_from_deg(angles)
    mass, c = out["mass_kg"], rot.T @ np.asarray(out["centroid_m"])  # the centroid in the frame's axes
    centroid_tensor = np.asarray(out["inertia_centroid_kg_m2"])
    scale = np.abs(centroid_tensor).max()
    # origin and about-point tensors (frame axes) follow from the centroid tensor (frame axes)
    np.testing.assert_allclose(out["inertia_origin_kg_m2"], centroid_tensor + steiner(mass, c), atol=1e-9 * scale)
    p = rot.T @ np.asarray(out["about_point_m"])
    np.testing.assert_allclose(
        out["inertia_about_point_kg_m2"], centroid_tensor + steiner(mass, c - p), atol=1e-9 * scale
    )
    # the frame's tensor is Rᵀ I R of the part-axes tensor
    np.testing.assert_allclose(centroid_tensor, rot.T @ analysis.properties.inertia_centroid @ rot, atol=1e-12 * scale)
    # each part's tensor in the frame, shifted to the total centroid, sums to the total
    parts = sum(
        np.asarray(r["inertia_centroid_kg_m2"]) + steiner(r["mass_kg"], rot.T @ np.asarray(r["centroid_m"]) - c)
        for r in out["parts"]
    )
    np.testing.assert_allclose(parts, centroid_tensor, atol=1e-9 * scale)
    # the line through `about` (lengths in mm there, m here) along `direction`
    line = out["axis_line"]
    u = np.asarray(direction) / np.linalg.norm(direction)
    about_m = 0.001 * np.asarray(about)
    offset = np.asarray(out["centroid_m"]) - about_m
    perpendicular = offset - (offset @ u) * u
    along = u @ analysis.properties.inertia_centroid @ u + mass * perpendicular @ perpendicular
    assert line["moment_kg_m2"] == pytest.approx(along, rel=1e-9) and line["point_m"] == pytest.approx(about_m)


def test_analyze_part_dispatches_to_the_assembly_loader(monkeypatch):
    import meshtumble.assembly

    asked = []

    def load(spec, default_material):
        asked.append((spec, default_material))
        return two_boxes() if spec.source.endswith(".toml") else None

    monkeypatch.setattr(meshtumble.assembly, "load", load, raising=False)
    spec = PartSpec("bracket.toml", material_map="insert*=steel,*=al6061")
    analysis = analyze_part(spec, None, reference=ReferenceSpec(about=(0.0, 0.0, 0.0)))
    assert asked == [(spec, None)] and analysis.assembly is not None and analysis.material.name.startswith("mixed")
    np.testing.assert_allclose(analysis.reference.inertia_about_point, analysis.properties.inertia_origin, rtol=1e-12)
    # a plain part: the loader says None and today's path runs
    plain = analyze_part(PartSpec(segments=16), find_material("titanium"))
    assert plain.assembly is None and plain.part.name == "t-handle" and plain.exact is not None
    # a plain part without a material: part_material's refusal naming it, before the part is read
    with pytest.raises(
        MeshtumbleError, match=r"^no-such-file\.stl: no material: give --material NAME or --density VALUE"
    ):
        analyze_part(PartSpec("no-such-file.stl"), None)


def test_a_scene_file_assembly_says_where_its_unit_came_from(tmp_path):
    """An OBJ declares no unit: its objects are in the default mm (or --units), not 'from the file'."""
    from cubes import CUBE_FACES, CUBE_VERTICES

    from meshtumble.massprops import analyze_part
    from meshtumble.materials import find_material
    from meshtumble.requests import PartSpec

    lines = []
    for k, (name, shift) in enumerate((("a", 0.0), ("b", 3.0))):
        lines.append(f"o {name}")
        lines += [f"v {x + shift!r} {y!r} {z!r}" for x, y, z in CUBE_VERTICES.tolist()]
        lines += [f"f {a + 1 + 8 * k} {b + 1 + 8 * k} {c + 1 + 8 * k}" for a, b, c in CUBE_FACES.tolist()]
    path = tmp_path / "two.obj"
    path.write_text("\n".join(lines) + "\n")
    default = analyze_part(PartSpec(str(path), material_map="*=steel"), None)
    given = analyze_part(PartSpec(str(path), units="cm", material_map="*=steel"), None)
    assert default.part.units_source == "default" and given.part.units_source == "option"
    steel = find_material("steel").density
    assert default.properties.mass == pytest.approx(2 * steel * 1e-9, rel=1e-12)  # two 1 mm cubes
    assert given.properties.mass == pytest.approx(2 * steel * 1e-6, rel=1e-12)  # two 1 cm cubes


@pytest.mark.parametrize("shift, warned", [(1e3, False), (1e8, False), (1e9, True), (1e12, True)])
def test_an_assembly_far_from_its_origin_is_warned(shift, warned):
    """A 1 m box moved ``shift`` m along x: its centroids carry 2.2e-16 of that distance, so the
    centroid tensor keeps about 2.2e-16 × shift / √3 m: warned beyond 1e-7 (the report's 6 digits),
    i.e. from about 7.8e8 m on (found by a hostile try-out: 0.16 % off at 1e12 m, silently)."""
    steel = find_material("steel")
    assembly = Assembly("far", "far.toml", "m", (component("box", (1.0, 1.0, 1.0), steel, translation=(shift, 0, 0)),))
    notes = [w for w in analyze_assembly(assembly).part.warnings if "from the assembly origin" in w]
    assert bool(notes) is warned
    if warned:
        assert f"lie {shift + 1:.3g} m from the assembly origin" in notes[0]
