"""A link's visual split into open pieces (exporters split a mesh by color): the pieces are
checked as one surface in the link's frame; the body's visual geoms chosen over its collision
primitives in an MJCF by default."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from meshfiles import binary_stl
from robotfiles import box_inertia

from meshtumble.robots import audit_description

SIZE = (0.25, 0.125, 0.5)


def halves(tmp_path, scale=1.0):
    """The box's triangles in two open STL files (faces split by the sign of their centre's z)."""
    box = trimesh.creation.box(extents=SIZE)
    upper = box.triangles_center[:, 2] > 0
    for name, keep in (("top.stl", upper), ("bottom.stl", ~upper)):
        (tmp_path / name).write_bytes(binary_stl(box.triangles[keep] / scale))


def test_open_pieces_joined_in_the_link_frame(tmp_path):
    halves(tmp_path, scale=0.001)
    visual = (
        '<visual><origin xyz="0.1 0 0"/><geometry><mesh filename="{f}" scale="0.001 0.001 0.001"/></geometry></visual>'
    )
    link = (
        '<link name="a"><inertial><origin xyz="0.1 0 0"/><mass value="2"/>'
        '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>'
        + visual.format(f="top.stl")
        + visual.format(f="bottom.stl")
        + "</link>"
    )
    path = tmp_path / "r.urdf"
    path.write_text(f'<robot name="r">{link}</robot>')
    _, (row,), _ = audit_description(path)
    assert row.built_from == "mesh (2 pieces joined)"
    np.testing.assert_allclose(row.computed.com, [0.1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(row.computed.inertia, box_inertia(2.0, SIZE), atol=1e-12)


def test_pieces_that_do_not_close_say_so(tmp_path):
    halves(tmp_path)
    link = (
        '<link name="a"><inertial><mass value="2"/>'
        '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>'
        '<visual><geometry><mesh filename="top.stl"/></geometry></visual>'
        '<visual><origin xyz="0.01 0 0"/><geometry><mesh filename="bottom.stl"/></geometry></visual></link>'
    )
    path = tmp_path / "r.urdf"
    path.write_text(f'<robot name="r">{link}</robot>')
    _, (row,), _ = audit_description(path)
    assert row.computed is None and "its 2 meshes joined: surface is not closed" in row.reason


def test_mjcf_default_takes_the_visual_geoms(tmp_path):
    trimesh.creation.box(extents=SIZE).export(tmp_path / "b.stl")
    path = tmp_path / "m.xml"
    path.write_text(
        """<mujoco><asset><mesh file="b.stl"/></asset><worldbody><body name="b">
        <inertial pos="0 0 0" mass="2" diaginertia="1 1 1"/>
        <geom type="mesh" mesh="b" contype="0" conaffinity="0" group="2"/>
        <geom type="sphere" size="0.3" group="3"/>
        </body></worldbody></mujoco>"""
    )
    _, (row,), _ = audit_description(path)
    assert row.geometry == "visual" and row.built_from == "mesh"
    np.testing.assert_allclose(row.computed.inertia, box_inertia(2.0, SIZE), atol=1e-12)
    _, (collision,), _ = audit_description(path, geometry="collision")
    assert collision.built_from == "sphere"
    assert collision.computed.inertia[0, 0] == pytest.approx(0.4 * 2.0 * 0.09, rel=1e-12)
