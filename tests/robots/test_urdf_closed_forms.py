"""URDF links whose meshes are boxes and prisms: the computed inertials against closed forms
(textbook box, the inscribed-polygon prism), meshes in mm with scale 0.001 and in metres,
offset and turned by visual origins; declared inertials right and wrong."""

from __future__ import annotations

import numpy as np
import pytest
from robotfiles import box_inertia, box_stl, cylinder_stl, inertia_attrs, prism_inertia, rpy_matrix

from meshtumble.robots import audit_description

SIZE = (0.25, 0.125, 0.5)  # m, exact in binary
XYZ, RPY = np.array([0.1, -0.2, 0.3]), (0.3, -0.7, 1.1)


def urdf(tmp_path, links: str, joints: str = "", name: str = "robot.urdf"):
    path = tmp_path / name
    path.write_text(f'<?xml version="1.0"?>\n<robot name="r">\n{links}\n{joints}\n</robot>\n')
    return path


def _j(values) -> str:
    return " ".join(repr(float(v)) for v in values)


def link(name, mass, com, tensor, geometry, origin=(XYZ, RPY)):
    xyz, rpy = origin
    return f"""<link name="{name}">
  <inertial><origin xyz="{_j(com)}" rpy="0 0 0"/><mass value="{float(mass)!r}"/>
    <inertia {inertia_attrs(tensor)}/></inertial>
  <visual><origin xyz="{_j(xyz)}" rpy="{_j(rpy)}"/>
    <geometry>{geometry}</geometry></visual>
</link>"""


def expected_box(mass):
    r = rpy_matrix(*RPY)
    return r @ box_inertia(mass, SIZE) @ r.T


@pytest.mark.parametrize("scale", [0.001, 1.0], ids=["mm-scaled", "metres"])
def test_box_mesh_link_matches_closed_form(tmp_path, scale):
    box_stl(tmp_path / "box.stl", SIZE, scale=scale)
    mesh = f'<mesh filename="box.stl" scale="{scale} {scale} {scale}"/>'
    expected = expected_box(3.0)
    path = urdf(tmp_path, link("box", 3.0, XYZ, expected, mesh))
    _, rows, _ = audit_description(path)
    row = rows[0]
    assert row.computed.mass == pytest.approx(3.0, rel=1e-12)
    np.testing.assert_allclose(row.computed.com, XYZ, atol=1e-12)
    np.testing.assert_allclose(row.computed.inertia, expected, atol=1e-12 * np.abs(expected).max())
    assert row.density == pytest.approx(3.0 / np.prod(SIZE), rel=1e-12)
    assert row.errors["inertia_rel_error"] < 1e-10 and row.errors["com_error_m"] < 1e-12
    assert row.verdict == "agrees"


def test_prism_mesh_link_matches_closed_form(tmp_path):
    cylinder_stl(tmp_path / "cyl.stl", 0.125, 0.5, sections=64, scale=0.001)
    r = rpy_matrix(*RPY)
    expected = r @ prism_inertia(2.0, 0.125, 0.5, 64) @ r.T
    mesh = '<mesh filename="cyl.stl" scale="0.001 0.001 0.001"/>'
    _, rows, _ = audit_description(urdf(tmp_path, link("cyl", 2.0, XYZ, expected, mesh)))
    np.testing.assert_allclose(rows[0].computed.inertia, expected, atol=1e-9 * np.abs(expected).max())
    assert rows[0].verdict == "agrees"


def test_mm_mesh_without_scale_is_caught(tmp_path):
    """The survey's failure: a mm mesh read as metres is 1000× too big; the tensor at the declared
    mass is 1e6× the declared one, said as a unit slip."""
    box_stl(tmp_path / "box.stl", SIZE, scale=0.001)
    expected = expected_box(3.0)
    _, rows, _ = audit_description(urdf(tmp_path, link("box", 3.0, XYZ, expected, '<mesh filename="box.stl"/>')))
    assert rows[0].errors["inertia_rel_error"] > 1e5
    assert "meshes in mm read as metres" in rows[0].verdict and rows[0].verdict.startswith("disagrees")


def test_box_primitive_and_wrong_declared_inertials(tmp_path):
    right = expected_box(3.0)
    flipped = right * (2 * np.eye(3) - 1)
    about_origin = right + 3.0 * (XYZ @ XYZ * np.eye(3) - np.outer(XYZ, XYZ))
    shape = f'<box size="{_j(SIZE)}"/>'
    links = "\n".join(
        [
            link("right", 3.0, XYZ, right, shape),
            link("flipped", 3.0, XYZ, flipped, shape),
            link("origin", 3.0, XYZ, about_origin, shape),
            link("placeholder", 3.0, XYZ, np.eye(3) * 0.01, shape),
            link("moved", 3.0, XYZ + [0.05, 0, 0], right, shape),
        ]
    )
    _, rows, _ = audit_description(urdf(tmp_path, links))
    verdicts = {r.link.name: r.verdict for r in rows}
    assert verdicts["right"] == "agrees"
    assert "opposite sign" in verdicts["flipped"]
    assert "about the link origin" in verdicts["origin"]
    assert "placeholder" in verdicts["placeholder"]
    assert "centre of mass off" in verdicts["moved"]
    moved = next(r for r in rows if r.link.name == "moved")
    assert moved.errors["com_error_m"] == pytest.approx(0.05, rel=1e-12)
    flipped_row = next(r for r in rows if r.link.name == "flipped")
    off = right - np.diag(np.diag(right))
    assert flipped_row.errors["inertia_rel_error"] == pytest.approx(
        np.linalg.norm(2 * off) / np.linalg.norm(flipped), rel=1e-9
    )


def test_material_computes_mass_from_geometry(tmp_path):
    from meshtumble.materials import find_material
    from meshtumble.robots.audit import MassRule

    shape = f'<box size="{_j(SIZE)}"/>'
    path = urdf(tmp_path, link("b", 3.0, XYZ, expected_box(3.0), shape))
    steel = find_material("steel")
    _, rows, _ = audit_description(path, rule=MassRule(steel))
    mass = steel.density * np.prod(SIZE)
    assert rows[0].computed.mass == pytest.approx(mass, rel=1e-12)
    assert rows[0].errors["mass_rel_error"] == pytest.approx(mass / 3.0 - 1, rel=1e-12)
    np.testing.assert_allclose(rows[0].computed.inertia, expected_box(mass), rtol=1e-12, atol=1e-15)


def test_zero_pose_totals_follow_joint_origins(tmp_path):
    """Two unit boxes, the child's joint turned 90° about z and moved: the total COM by hand."""
    shape = '<box size="0.1 0.1 0.1"/>'
    tensor = box_inertia(1.0, (0.1, 0.1, 0.1))
    a = link("a", 1.0, (0.0, 0.0, 0.0), tensor, shape, origin=((0, 0, 0), (0, 0, 0)))
    b = link("b", 3.0, (0.2, 0.0, 0.0), box_inertia(3.0, (0.1,) * 3), shape, origin=((0.2, 0, 0), (0, 0, 0)))
    joint = (
        '<joint name="j" type="revolute"><parent link="a"/><child link="b"/>'
        '<origin xyz="0 0 1" rpy="0 0 1.5707963267948966"/></joint>'
    )
    robot, rows, _ = audit_description(urdf(tmp_path, a + b, joint))
    from meshtumble.robots.audit import totals

    total = totals(robot, rows, "computed")
    assert total["mass_kg"] == pytest.approx(4.0)
    np.testing.assert_allclose(total["com_m"], [0.0, 3 * 0.2 / 4, 3.0 / 4], atol=1e-12)
