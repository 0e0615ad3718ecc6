"""meshtumble.shapes (the registry): SHAPES and its register, build_shape, exact_solid and reference_for;
parts that carry their shape through load_part; a shape of the user's."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from meshtumble.core.solids import ExactSolid
from meshtumble.errors import MeshtumbleError
from meshtumble.geometry import load_part
from meshtumble.massprops import analyze
from meshtumble.materials import find_material
from meshtumble.shapes import (
    SHAPES,
    BuiltinPart,
    Parameter,
    Shape,
    build_shape,
    build_t_handle,
    exact_solid,
    make_part,
    reference_for,
)

REPO = Path(__file__).resolve().parents[2]
TITANIUM = find_material("titanium")


def test_the_part_keeps_its_shape_through_load_part_and_replace():
    part = load_part("T-Handle", segments=32)
    assert isinstance(part, BuiltinPart) and part.shape == "t-handle" and part.segments == 32
    copy = dataclasses.replace(part, units_source="option")
    assert copy.parameters == part.parameters and exact_solid(copy) is not None


def test_the_inventor_reference_is_for_the_default_dimensions_only():
    assert reference_for(load_part("t-handle", segments=16)) == SHAPES["t-handle"].reference
    assert reference_for(build_t_handle(diameter=0.02, segments=16)) is None
    assert reference_for(load_part(REPO / "shapes" / "t_handle.stl")) is None  # a mesh file


# ------------------------------------------------------------------------------------------
# a shape of the user's


def build_box(width=0.02, depth=0.03, height=0.05, segments=None, units="mm"):
    """A box centred on the origin, m; 12 triangles wound outwards."""
    corners = np.array([[x, y, z] for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)])
    vertices = corners * [width, depth, height]
    faces = np.array(
        [
            [0, 1, 3],
            [0, 3, 2],
            [4, 6, 7],
            [4, 7, 5],
            [0, 4, 5],
            [0, 5, 1],
            [2, 3, 7],
            [2, 7, 6],
            [0, 2, 6],
            [0, 6, 4],
            [1, 5, 7],
            [1, 7, 3],
        ]
    )
    return make_part(
        vertices, faces, shape="box", units=units, parameters={"width": width, "depth": depth, "height": height}
    )


def box_exact(width, depth, height):
    """A box's integrals in closed form: ∫x² dV = w³ d h / 12, etc."""
    volume = width * depth * height
    return ExactSolid(
        volume=volume,
        area=2 * (width * depth + depth * height + width * height),
        centroid=np.zeros(3),
        second_moments_origin=np.diag([width**2, depth**2, height**2]) * volume / 12,
    )


@pytest.fixture
def box_shape():
    shape = Shape(
        build_box,
        {"width": Parameter(0.02, "m"), "depth": Parameter(0.03, "m"), "height": Parameter(0.05, "m")},
        exact=box_exact,
    )
    SHAPES.register("Box", shape)
    yield shape
    SHAPES.unregister("box")


def test_a_registered_shape_loads_by_name_and_has_its_exact_solid(box_shape):
    part = load_part("box")
    assert part.name == "box" and part.source == "built-in" and part.closed
    analysis = analyze(part, TITANIUM)
    mass = 0.02 * 0.03 * 0.05 * 4510.0
    # the box's moments m (d² + h²)/12 ... in closed form, which the 12 flat triangles hit exactly
    np.testing.assert_allclose(
        analysis.properties.inertia_centroid.diagonal(),
        mass / 12 * np.array([0.03**2 + 0.05**2, 0.02**2 + 0.05**2, 0.02**2 + 0.03**2]),
        rtol=1e-12,
    )
    assert all(abs(e) < 1e-12 for e in analysis.tessellation_error().values())
    with pytest.raises(ValueError, match="registered already"):
        SHAPES.register("BOX", box_shape)  # names are case-insensitive


def test_registering_a_shape_refuses_what_is_not_a_shape():
    with pytest.raises(ValueError, match="expected Shape"):
        SHAPES.register("thing", lambda: None)
    with pytest.raises(ValueError, match="needs a non-empty name"):
        SHAPES.register("  ", SHAPES["t-handle"])
    with pytest.raises(ValueError, match="builder is not callable"):
        SHAPES.register("thing", Shape(None, {}))


def test_build_shape_builds_a_registered_name_and_refuses_others():
    part = build_shape(" T-Handle ", segments=16, units="in")
    assert isinstance(part, BuiltinPart) and part.shape == "t-handle" and part.units == "in"
    np.testing.assert_array_equal(part.vertices, load_part("t-handle", segments=16).vertices)  # metres either way
    assert build_shape("t-handle").units == "mm"
    with pytest.raises(MeshtumbleError, match=r"^unknown shape 'sphere' \(built-in: t-handle, explorer-1\)$"):
        build_shape("sphere")
    with pytest.raises(MeshtumbleError, match="unknown length unit 'furlong'"):
        build_shape("t-handle", units="furlong")
