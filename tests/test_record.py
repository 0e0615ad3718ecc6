"""meshtumble.record: the run record is checked once (shapes, finite, non-decreasing times), in one vocabulary."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from meshtumble.record import SAMPLED, MotionRecord, RecordedPart, RecordedPointMass, RunRecord, checked_times


def motion(n=5):
    """Keyword arrays of a valid MotionRecord: a tetrahedron spinning about part z."""
    t = np.linspace(0.0, 0.4, n)
    omega = np.tile([0.0, 0.0, 2.0], (n, 1))
    return dict(
        vertices=np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float) * 0.01,
        faces=np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]),
        t=t,
        q_part=np.column_stack([np.cos(t), 0 * t, 0 * t, np.sin(t)]),
        omega_part=omega,
        energy=np.full(n, 2e-6),
        angular_momentum_norm=np.full(n, 2e-6),
        rel_energy_error=np.zeros(n),
        rel_momentum_error=np.zeros(n),
        angular_momentum_inertial=np.tile([0.0, 0.0, 2e-6], (n, 1)),
        principal_axes=np.eye(3),
        principal_moments=np.array([1e-6, 1e-6, 1e-6]),
    )


def test_a_valid_record_holds_float64_arrays_of_the_documented_shapes():
    record = MotionRecord(**{**motion(), "t": [0.0, 0.1, 0.2, 0.3, 0.4], "faces": [[0, 2, 1]] * 4})
    assert record.t.dtype == np.float64 and record.t.shape == (5,)
    assert record.faces.dtype == np.int64 and record.faces.shape == (4, 3)
    for key, tail in SAMPLED.items():
        value = getattr(record, key)
        assert value.dtype == np.float64 and value.shape == (5, *tail), key
    assert record.name == "part"


@pytest.mark.parametrize(
    "key, value, message",
    [
        ("omega_part", np.zeros((4, 3)), r"omega_part: expected shape \(5, 3\), got \(4, 3\)"),
        ("q_part", np.zeros((5, 3)), r"q_part: expected shape \(5, 4\)"),
        ("energy", np.zeros((5, 1)), r"energy: expected shape \(5\)"),
        ("angular_momentum_inertial", np.zeros(5), r"angular_momentum_inertial: expected shape \(5, 3\)"),
        ("principal_axes", np.eye(2), r"principal_axes: expected shape \(3, 3\)"),
        ("principal_moments", [1.0, 2.0], r"principal_moments: expected shape \(3\)"),
        ("vertices", np.zeros((4, 2)), r"vertices: expected shape \(N, 3\)"),
        ("faces", [[0, 1, 4]], "faces: index out of range of vertices"),
        ("faces", [[-1, 1, 2]], "faces: index out of range of vertices"),
    ],
)
def test_wrong_shapes_and_indices_are_refused_naming_the_field(key, value, message):
    with pytest.raises(ValueError, match=message):
        MotionRecord(**{**motion(), key: value})


@pytest.mark.parametrize("key", ["t", "q_part", "omega_part", "energy", "rel_momentum_error", "vertices"])
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_values_are_refused_naming_the_field(key, bad):
    arrays = motion()
    value = np.array(arrays[key], dtype=float)
    value.flat[1] = bad
    with pytest.raises(ValueError, match=f"^{key}: contains NaN or infinity$"):
        MotionRecord(**{**arrays, key: value})


def test_times_must_be_there_and_not_go_back():
    with pytest.raises(ValueError, match=r"^t: times must be non-decreasing$"):
        MotionRecord(**{**motion(), "t": [0.0, 0.2, 0.1, 0.3, 0.4]})
    with pytest.raises(ValueError, match=r"^t: no samples$"):
        checked_times([])
    np.testing.assert_array_equal(checked_times([0.0, 0.0, 1.0]), [0.0, 0.0, 1.0])  # repeated times pass


def test_a_changed_copy_is_checked_again():
    record = MotionRecord(**motion())
    assert dataclasses.replace(record, name="min axis").name == "min axis"
    with pytest.raises(ValueError, match="omega_part"):
        dataclasses.replace(record, omega_part=record.omega_part[:-1])
    with pytest.raises(dataclasses.FrozenInstanceError):
        record.name = "other"


def test_the_record_speaks_the_simulation_vocabulary():
    """No unit suffixes and no body/world names: the fields are Simulation's (part and inertial frames)."""
    from meshtumble.dynamics import Simulation

    names = [f.name for f in dataclasses.fields(RunRecord)]
    simulation = {f.name for f in dataclasses.fields(Simulation)}
    assert set(SAMPLED) | {"t"} <= simulation
    for name in names:
        assert not name.endswith(("_s", "_J", "_rad_s", "_kg_m2")), name
        assert "body" not in name and "world" not in name, name


def test_from_run_builds_the_part_frame_mesh_once_from_analysis_and_simulation():
    from meshtumble.dynamics import initial_omega, simulate
    from meshtumble.geometry import load_part
    from meshtumble.massprops import analyze
    from meshtumble.materials import find_material
    from meshtumble.options import RunOptions

    analysis = analyze(load_part("t-handle"), find_material("titanium"))
    p = analysis.properties
    options = RunOptions(axis="max", duration=0.05).check()
    omega0 = initial_omega(p.principal_moments, p.principal_axes, "max")
    sim = simulate(p.principal_moments, p.principal_axes, omega0, np.arange(51) * 1e-3)
    record = RunRecord.from_run(analysis, options, sim)
    np.testing.assert_allclose(record.vertices, analysis.part.vertices - p.centroid)
    np.testing.assert_array_equal(record.faces, analysis.part.faces)
    for key in ("t", *SAMPLED):
        np.testing.assert_array_equal(getattr(record, key), getattr(sim, key))
    np.testing.assert_array_equal(record.principal_moments, p.principal_moments)
    assert record.name == analysis.part.name
    assert record.analysis is analysis and record.options is options and record.simulation is sim
    assert RunRecord.from_run(analysis, options, sim, name="max axis").name == "max axis"


@pytest.mark.parametrize(
    "parts, masses, message",
    [
        ([RecordedPart("a", 0, 3, (1, 2, 3))], (), "parts: cover 3 faces of 4"),
        ([RecordedPart("a", 1, 4, (1, 2, 3))], (), "do not follow on from 0"),
        ([RecordedPart("a", 0, 4, (1, 2))], (), r"color: expected shape \(3\)"),
        ([RecordedPart("a", 0, 4, (1, 2, 3))], [RecordedPointMass("a", 1.0, (0, 0, 0))], "'a' is given twice"),
        ((), [RecordedPointMass("p", 0.0, (0, 0, 0))], "mass 0.0 must be positive"),
        ((), [RecordedPointMass("p", 1.0, (0, 0))], r"at: expected shape \(3\)"),
    ],
)
def test_bad_pieces_are_refused_naming_them(parts, masses, message):
    with pytest.raises(ValueError, match=message):
        MotionRecord(**motion(), parts=parts, point_masses=masses)


def test_an_assemblys_pieces_give_each_face_its_parts_color_and_each_part_its_own_mesh():
    parts = [RecordedPart("a", 0, 1, (10, 20, 30)), RecordedPart("b", 1, 4, (40, 50, 60))]
    record = MotionRecord(**motion(), parts=parts, point_masses=[RecordedPointMass("p", 2, [0, 0, 1])])
    assert record.is_assembly and not MotionRecord(**motion()).is_assembly
    np.testing.assert_array_equal(record.face_colors(), [[10, 20, 30]] + [[40, 50, 60]] * 3)
    assert MotionRecord(**motion()).face_colors() is None
    vertices, faces = record.part_faces(record.parts[1])
    np.testing.assert_array_equal(vertices[faces], record.vertices[record.faces[1:]])
    assert len(vertices) == 4 and record.point_masses[0].at.dtype == np.float64
