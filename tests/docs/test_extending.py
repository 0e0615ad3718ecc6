"""The "how to extend" page (docs/extending.md) runs as written, and each extension does what it
says, checked against an independent value: a cube's and a brick's closed forms, the exact
solution and Heun's order, the invariants of a dipole in a uniform field, the exported JSON and
the energy file against the run's own arrays. The registries are restored afterwards."""

from __future__ import annotations

import json

import numpy as np
import pytest
from docpages import DOCS, run_page

from meshtumble import exports, readers, shapes, writers
from meshtumble.core import quaternion as quat
from meshtumble.dynamics import methods
from meshtumble.materials import find_material

REGISTRIES = (
    readers.READERS,
    shapes.SHAPES,
    methods.METHODS,
    writers.WRITERS,
    exports.FORMATS,
)


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    return tmp_path_factory.mktemp("extending")


@pytest.fixture(scope="module")
def page(folder):
    saved = [dict(registry) for registry in REGISTRIES]
    try:
        yield run_page(DOCS / "extending.md", folder)
    finally:
        for registry, entries in zip(REGISTRIES, saved):
            for name in [name for name in registry if name not in entries]:
                registry.unregister(name)
            for name, entry in entries.items():
                registry.register(name, entry, replace=True)


def test_the_reader_reads_the_cube(page):
    part = page["tri_part"]
    assert part.units == "m" and part.closed and part.bodies == 1
    assert part.integrals.volume == pytest.approx(0.02**3, rel=1e-12)  # the cube's closed form


def test_the_shape_is_measured_against_its_closed_form(page):
    brick = page["brick"]
    a, b, c = 0.04, 0.02, 0.01
    mass = find_material("al6061").density * a * b * c
    closed = np.sort([mass * (b * b + c * c) / 12, mass * (a * a + c * c) / 12, mass * (a * a + b * b) / 12])
    np.testing.assert_allclose(brick.properties.principal_moments, closed, rtol=1e-12)
    errors = brick.tessellation_error()
    assert set(errors) >= {"volume", "Ixx"} and max(abs(e) for e in errors.values()) < 1e-12


def test_the_integrator_is_second_order_against_the_exact_solution(page):
    simulate, exact = page["simulate"], page["exact_run"]
    error = np.abs(page["heun_run"].omega_part - exact.omega_part).max()
    assert 0 < error < 1e-6  # rad/s, 5 s at 1 ms
    halved = np.arange(10001) * 5e-4  # the same 5 s at 0.5 ms: every other sample is one of t
    finer = simulate(page["moments"], page["axes"], page["omega0"], halved, method="heun")
    ratio = error / np.abs(finer.omega_part[::2] - exact.omega_part).max()
    assert 3.6 < ratio < 4.4  # halving the step quarters the error: second order


def heun_inputs(page):
    return page["moments"], page["axes"], page["omega0"], page["t"]


def test_the_new_method_refuses_torques(page):
    from meshtumble.errors import MeshtumbleError

    with pytest.raises(MeshtumbleError, match="--method heun: integrates torque-free equations only"):
        page["simulate"](*heun_inputs(page), method="heun", damper=(1e-7, 1e-7))


def test_the_dipole_keeps_its_energy_and_momentum_along_the_field(page):
    moments, magnet = page["moments"], page["magnet"]
    omega, q = page["omega_m"], page["q_m"]
    field, dipole = np.array(magnet.field), np.array(magnet.dipole)
    body_field = quat.rotate(quat.conjugate(q), field)  # R(q)ᵀ B, by the core's own quaternions
    kinetic = 0.5 * np.sum(moments * omega**2, axis=1)
    total = kinetic - body_field @ dipole
    assert np.ptp(kinetic) > 0.05 * np.abs(total).max()  # the torque does work: a real test
    assert np.ptp(total) < 1e-10 * np.abs(kinetic).max()
    along = quat.rotate(q, moments * omega) @ field
    assert np.ptp(along) < 1e-10 * np.abs(moments * omega).sum(axis=1).max() * np.linalg.norm(field)


def test_the_export_format_writes_the_body(page, folder):
    exported, brick = page["exported"], page["brick"]
    written = json.loads((folder / exported.model).read_text())
    assert written["mass_kg"] == brick.properties.mass
    assert written["meshes"] == ["brick.stl"] and (folder / exported.folder / "brick.stl").is_file()
    assert written["inertia_kg_m2"]["ixx"] == pytest.approx(brick.properties.inertia_centroid[0, 0], rel=1e-15)


def test_the_writer_adds_its_file_to_the_run(page, folder):
    run = page["run"]
    path = folder / run.path / "energy.csv"
    table = np.loadtxt(path, delimiter=",", skiprows=1)
    assert path.read_text().splitlines()[0] == "t_s,energy_J"
    np.testing.assert_array_equal(table[:, 0], run.record.simulation.t)
    np.testing.assert_array_equal(table[:, 1], run.record.simulation.energy)
