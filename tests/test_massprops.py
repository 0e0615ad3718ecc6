"""The mass-properties stage: physical validity of the result, and what the report says of units."""

import dataclasses

import numpy as np
import pytest
import trimesh

from meshtumble.errors import MeshtumbleError
from meshtumble.geometry import load_part
from meshtumble.massprops import analyze
from meshtumble.materials import find_material
from meshtumble.report import analysis_report

STEEL = find_material("steel")


def bowtie_prism(right, left, length):
    """A prism over the self-intersecting quadrilateral (-xl, hl), (xr, -hr), (xr, hr), (-xl, -hl), mm.

    Its diagonals cross at the origin: the right lobe is wound outwards, the left one inwards,
    so the closed, edge-paired surface has a positive total volume but a negative-density lobe.
    """
    (xr, hr), (xl, hl) = right, left
    polygon = [(-xl, hl), (xr, -hr), (xr, hr), (-xl, -hl)]
    vertices = np.array([[x, y, z] for z in (0.0, length) for x, y in polygon])
    faces = [(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7)]
    for i in range(4):
        j = (i + 1) % 4
        faces += [(i, j, j + 4), (i, j + 4, i + 4)]
    return vertices, np.array(faces)


def write_ascii_stl(path, vertices, faces):
    lines = ["solid bowtie"]
    for triangle in vertices[faces]:
        lines += [
            "facet normal 0 0 0",
            "outer loop",
            *(f"vertex {float(x)!r} {float(y)!r} {float(z)!r}" for x, y, z in triangle),
            "endloop",
            "endfacet",
        ]
    path.write_text("\n".join(lines + ["endsolid bowtie"]) + "\n")
    return path


@pytest.mark.parametrize(
    "right, left, length, violated",
    [
        ((20, 20), (10, 10), 5, "I1 > 0 violated"),  # trimesh: two negative moments
        ((10, 10), (5, 3), 10, "I1 + I2 ≥ I3 violated"),  # trimesh: positive, but I1 + I2 < I3
    ],
)
def test_self_intersecting_surface_is_refused(tmp_path, right, left, length, violated):
    vertices, faces = bowtie_prism(right, left, length)
    # trimesh's integrals (Eberly's, an independent implementation) of the same surface
    reference = trimesh.Trimesh(vertices, faces, process=False)
    assert reference.volume > 0
    moments = np.linalg.eigvalsh(reference.moment_inertia)
    assert (moments[0] <= 0) == (violated == "I1 > 0 violated")
    assert moments[0] + moments[1] < moments[2]
    path = write_ascii_stl(tmp_path / "bowtie.stl", vertices, faces)
    part = load_part(path, units="mm")
    assert part.closed and part.bodies == 1  # the mesh checks cannot see it: it is edge-paired
    with pytest.raises(MeshtumbleError) as info:
        analyze(part, STEEL)
    message = str(info.value)
    assert message.startswith(f"{path}: not a physically valid solid: principal moments I1, I2, I3 = ")
    assert f"kg·m² ({violated}); the surface probably intersects itself" in message
    assert "\n" not in message


def test_a_thin_plate_at_the_triangle_inequality_is_accepted(tmp_path):
    """A 100 × 100 × 0.01 mm plate: I1 + I2 − I3 = 2·m·t²/12, 2e-8 of I3, far above round-off."""
    plate = trimesh.creation.box(extents=(100.0, 100.0, 0.01))
    path = tmp_path / "plate.stl"
    plate.export(path)
    analysis = analyze(load_part(path, units="mm"), STEEL)
    i1, i2, i3 = analysis.properties.principal_moments
    mass = analysis.properties.mass
    assert i1 + i2 - i3 == pytest.approx(2 * mass * (0.01e-3) ** 2 / 12, rel=1e-3)


@pytest.mark.parametrize(
    "source, label", [("default", "(default)"), ("file", "(from the file)"), ("option", "(--units)")]
)
def test_report_and_json_say_where_the_length_unit_came_from(source, label):
    part = dataclasses.replace(load_part("t-handle", segments=16), units_source=source)
    analysis = analyze(part, STEEL)
    first = analysis_report(analysis).splitlines()[0]
    assert first.endswith(f"(built-in; lengths in mm {label})")
    data = analysis.to_dict()
    assert data["units"] == "mm" and data["units_source"] == source


@pytest.mark.parametrize(
    "moments, expected",
    [
        ((1.0, 2.0, 3.0), ("asymmetric", None)),
        ((1.0, 1.0 + 5e-9, 1.94), ("axisymmetric", 2)),  # a torus: the symmetry axis is the max
        ((2e-3, 1.0, 1.0 + 3e-8), ("axisymmetric", 0)),  # a rod: the symmetry axis is the min
        ((1.0, 1.0 + 3e-8, 1.0 + 7e-8), ("spherical", None)),  # a cube
        ((1.0, 1.0 + 2e-6, 1.0 + 2e-6 + 3e-7), ("axisymmetric", 0)),  # a chain: the closer pair is equal
        ((1.0, 1.0 + 2e-6, 3.0), ("asymmetric", None)),  # 2e-6 apart: beyond the 1e-6 default
    ],
)
def test_symmetry_within_the_default_tolerance(moments, expected):
    from meshtumble.core.inertia import classify_symmetry
    from meshtumble.options import SYMMETRY_RTOL

    assert classify_symmetry(moments, SYMMETRY_RTOL) == expected


def test_analysis_of_the_t_handle_is_asymmetric_unless_the_tolerance_is_huge():
    part = load_part("t-handle", segments=16)
    assert analyze(part, STEEL).symmetry == "asymmetric"
    assert analyze(part, STEEL).to_dict()["symmetry_tolerance"] == 1e-6
    with pytest.raises(MeshtumbleError, match="--symmetry-tol"):
        analyze(part, STEEL, symmetry_tol=0.5)
