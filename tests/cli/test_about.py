"""``analyze --about``, ``--frame``, ``--axis-line``: the tensor about any point, in any frame, the
moment about any line — against the closed forms of a box written here; bad values refused in one
line naming the option."""

import json

import numpy as np
import pytest
import trimesh
from cubes import CUBE_FACES, CUBE_VERTICES

from meshtumble.cli import main

# a 20 × 30 × 50 mm box with a corner at the origin, 1000 kg/m³
EDGES_MM = np.array([20.0, 30.0, 50.0])
MASS = 1000.0 * np.prod(EDGES_MM) * 1e-9  # 0.03 kg
CENTROID_M = EDGES_MM / 2 * 1e-3
A, B, C = EDGES_MM * 1e-3
AT_COG = MASS / 12 * np.diag([B * B + C * C, A * A + C * C, A * A + B * B])  # kg·m²


def steiner(mass, d):
    d = np.asarray(d, dtype=float)
    return mass * (d @ d * np.eye(3) - np.outer(d, d))


AT_ORIGIN = AT_COG + steiner(MASS, CENTROID_M)


@pytest.fixture(scope="module")
def box(tmp_path_factory):
    path = tmp_path_factory.mktemp("about") / "box.stl"
    trimesh.Trimesh(CUBE_VERTICES * EDGES_MM, CUBE_FACES, process=False).export(path)
    return str(path)


def analyze_json(capsys, box, *argv):
    code = main(["analyze", box, "--units", "mm", "--density", "1000 kg/m^3", "--json", *argv])
    out, err = capsys.readouterr()
    assert code == 0, err
    return json.loads(out)


def test_about_the_centroid_and_the_origin(capsys, box):
    at_cog = analyze_json(capsys, box, "--about", "10,15,25")
    assert at_cog["about_point_m"] == pytest.approx(CENTROID_M.tolist())
    np.testing.assert_allclose(at_cog["inertia_about_point_kg_m2"], AT_COG, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(at_cog["inertia_about_point_kg_m2"], at_cog["inertia_centroid_kg_m2"], atol=1e-15)
    at_origin = analyze_json(capsys, box, "--about", "0,0,0")
    np.testing.assert_allclose(at_origin["inertia_about_point_kg_m2"], AT_ORIGIN, rtol=1e-9)
    # a point of its own: (−10, 0, 5) mm, so d = c − p = (20, 15, 20) mm
    elsewhere = analyze_json(capsys, box, "--about=-10,0,5")
    d = np.array([20.0, 15.0, 20.0]) * 1e-3
    np.testing.assert_allclose(elsewhere["inertia_about_point_kg_m2"], AT_COG + steiner(MASS, d), rtol=1e-9)
    assert "frame_rotation_deg" not in elsewhere and "axis_line" not in elsewhere


def test_frame_expresses_every_tensor_in_the_rotated_axes(capsys, box):
    # Rz = 90°: the frame's x is the part's y, its y the part's −x, its z the part's z
    out = analyze_json(capsys, box, "--frame", "0,0,90", "--about", "0,0,0")
    assert out["frame_rotation_deg"] == [0.0, 0.0, 90.0]
    (ixx, ixy, ixz), (_, iyy, iyz), (_, _, izz) = AT_ORIGIN
    expected = np.array([[iyy, -ixy, iyz], [-ixy, ixx, -ixz], [iyz, -ixz, izz]])
    np.testing.assert_allclose(out["inertia_origin_kg_m2"], expected, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(out["inertia_about_point_kg_m2"], expected, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(out["inertia_centroid_kg_m2"], np.diag(np.diag(AT_COG)[[1, 0, 2]]), atol=1e-15)
    # the principal moments do not depend on the frame
    assert out["principal_moments_kg_m2"] == pytest.approx(sorted(np.diag(AT_COG)), rel=1e-9)


def test_axis_line_moments(capsys, box):
    along_z = analyze_json(capsys, box, "--axis-line", "0,0,0,0,0,2")["axis_line"]
    assert along_z["point_m"] == [0.0, 0.0, 0.0] and along_z["direction"] == [0.0, 0.0, 1.0]
    assert along_z["moment_kg_m2"] == pytest.approx(AT_COG[2, 2] + MASS * (CENTROID_M[0] ** 2 + CENTROID_M[1] ** 2))
    # along x through (10, 15, 0) mm: the centroid is 25 mm off the line
    along_x = analyze_json(capsys, box, "--axis-line", "10,15,0,-3,0,0")["axis_line"]
    assert along_x["moment_kg_m2"] == pytest.approx(AT_COG[0, 0] + MASS * 0.025**2, rel=1e-9)
    # the space diagonal through the centroid: uᵀ I_c u
    u = EDGES_MM / np.linalg.norm(EDGES_MM)
    diagonal = analyze_json(capsys, box, "--axis-line", "10,15,25,20,30,50")["axis_line"]
    assert diagonal["moment_kg_m2"] == pytest.approx(u @ AT_COG @ u, rel=1e-9)


def test_the_report_says_what_was_asked(capsys, box):
    argv = ["analyze", box, "--units", "mm", "--density", "1000 kg/m^3", "--report-units", "kg-mm2"]
    assert main([*argv, "--about", "0,0,0", "--frame", "0,0,90", "--axis-line", "0,0,0,0,0,1"]) == 0
    lines = capsys.readouterr().out.splitlines()
    frame = next(line for line in lines if line.startswith("Frame (--frame)"))
    assert "Rx 0 deg   Ry 0 deg   Rz 90 deg" in frame and "Rᵀ I R" in frame
    title = lines.index(
        "Inertial properties, about the point (0, 0, 0) mm (--about) (kg·mm²; products in the "
        "tensor convention, Ixy = -∫ x y dm, --frame axes)"
    )
    # about the origin in the frame, kg·mm²: Ixx' = Iyy = 29, Iyx' = −Ixy = 4.5 (Ixy = −m cx cy = −4.5)
    assert lines[title + 1].split() == ["Ixx", "29"]
    assert lines[title + 2].split()[:2] == ["Iyx", "4.5"]
    line = lines.index("Moment of inertia about the line through (0, 0, 0) mm along (0, 0, 1) (--axis-line)")
    assert lines[line + 1].split() == ["I", "13", "kg·mm²"]  # Izz at the origin, 3.25 + 0.03 (10² + 15²)
    assert main(argv) == 0
    plain = capsys.readouterr().out
    assert "--about" not in plain and "--frame" not in plain and "--axis-line" not in plain


@pytest.mark.parametrize(
    "option, value, message",
    [
        ("--about", "1,2", "expected 3 numbers, got 2"),
        ("--about", "1,x,2", "expected 3 comma-separated numbers"),
        ("--about", "1,nan,2", "every number must be finite"),
        ("--frame", "0,0,inf", "every number must be finite"),
        ("--frame", "0,0,0,0", "expected 3 numbers, got 4"),
        ("--axis-line", "0,0,0,1,0", "expected 6 numbers, got 5"),
        ("--axis-line", "0,0,0,0,0,0", "the direction DX,DY,DZ must not be zero"),
        ("--axis-line", "0,0,0,0,-0,0", "the direction DX,DY,DZ must not be zero"),
        ("--about", "1e308,0,0", "a coordinate beyond ±1e+60"),  # the tensor would be inf (hostile try-out)
        ("--axis-line", "0,-1e61,0,1,0,0", "a coordinate beyond ±1e+60"),
    ],
)
def test_bad_values_are_refused_in_one_line_naming_the_option(capsys, option, value, message):
    assert main(["analyze", "t-handle", "--material", "titanium", f"{option}={value}"]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and option in err and message in err


@pytest.mark.parametrize("direction", ["1e-320,0,0", "1e308,0,0", "-5e-324,0,0"])
def test_an_axis_line_direction_of_any_finite_size_counts_only_as_a_direction(capsys, box, direction):
    """Directions whose squared length under- or overflows (found by a hostile try-out: the JSON
    held Infinity and NaN) are the x axis through the centroid's line here."""
    line = analyze_json(capsys, box, f"--axis-line=10,15,25,{direction}")["axis_line"]
    assert line["direction"] == [1.0 if not direction.startswith("-") else -1.0, 0.0, 0.0]
    assert line["moment_kg_m2"] == pytest.approx(AT_COG[0, 0], rel=1e-9)
