"""Real descriptions (tests/data/robots, with their sources): a UR5 URDF audited against its
collision meshes, and the Allegro hand's MJCF against MuJoCo's compiler."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import trimesh
from robotfiles import mujoco_body

from meshtumble.cli import main
from meshtumble.robots import audit_description

DATA = Path(__file__).parents[1] / "data" / "robots"
UR5 = DATA / "ur5" / "urdf" / "ur5.urdf"
ALLEGRO = DATA / "allegro" / "right_hand.xml"
PACKAGES = {"ur_description": DATA / "ur5"}


def test_ur5_collision_meshes_against_trimesh():
    """Each link's computed COM and tensor at its declared mass from trimesh's own integration of
    the same OBJ (an independent reference), moved by the collision origin; the open base mesh a row."""
    _, rows, _ = audit_description(UR5, packages=PACKAGES, geometry="collision")
    by_name = {r.link.name: r for r in rows}
    assert "surface is not closed" in by_name["base_link_inertia"].reason
    assert by_name["base_link_inertia"].computed is None
    for name in ("shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link", "wrist_2_link", "wrist_3_link"):
        row = by_name[name]
        (geometry,) = row.used
        # the file's own winding: its inner bodies wound inwards are cavities for both
        mesh = trimesh.load(geometry.mesh, force="mesh", process=True)
        mass = row.link.inertial.mass
        pose = geometry.pose
        com = pose[:3, :3] @ mesh.center_mass + pose[:3, 3]
        inertia = pose[:3, :3] @ (mesh.moment_inertia * mass / mesh.volume) @ pose[:3, :3].T
        assert row.computed.mass == mass
        np.testing.assert_allclose(row.computed.com, com, atol=1e-9)
        np.testing.assert_allclose(row.computed.inertia, inertia, atol=1e-9 * np.abs(inertia).max())


def test_ur5_visuals_missing_are_rows_not_the_end(capsys):
    code = main(["analyze", str(UR5), "--package-path", f"ur_description={DATA / 'ur5'}"])
    out = capsys.readouterr().out
    assert code == 0
    assert "no such mesh file" in out and "shoulder_link" in out


def test_ur5_unresolved_package_is_a_row(monkeypatch):
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    _, rows, _ = audit_description(UR5, geometry="collision")
    assert all(r.computed is None for r in rows if r.used)
    assert "package 'ur_description' not found" in next(r.reason for r in rows if r.used)


def test_ur5_ros_package_path(monkeypatch, tmp_path):
    """ROS_PACKAGE_PATH: an entry that holds a folder named as the package, or is one."""
    (tmp_path / "ur_description").symlink_to(DATA / "ur5", target_is_directory=True)
    monkeypatch.setenv("ROS_PACKAGE_PATH", f"{tmp_path / 'nothing'}:{tmp_path}")
    _, rows, _ = audit_description(UR5, geometry="collision")
    assert sum(r.computed is not None for r in rows if r.used) == 6
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(DATA / "ur5"))  # named ur5, holding no ur_description
    _, rows, _ = audit_description(UR5, geometry="collision")
    assert all(r.computed is None for r in rows if r.used)


@pytest.mark.parametrize("mode", ["exact", "convex"])
def test_allegro_against_mujoco(tmp_path, mode):
    """MuJoCo weighs each geom by its density; with inertia="exact" its mesh integration is the
    same solid's, equal to ours to float32 round-off (MuJoCo keeps mesh vertices as float32, re-centred),
    with its default ("convex": the convex hull) several links come out far heavier."""
    mujoco = pytest.importorskip("mujoco")
    _, rows, _ = audit_description(ALLEGRO)
    text = ALLEGRO.read_text().replace("<mesh file=", f'<mesh inertia="{mode}" file=')
    copy = ALLEGRO.with_name(f"_test_{mode}_{tmp_path.name}.xml")
    copy.write_text(text)
    try:
        model = mujoco.MjModel.from_xml_path(str(copy))
    finally:
        copy.unlink()
    errors = []
    for row in rows:
        assert row.mass_source == "geom densities (MuJoCo's rule)"
        mass, ipos, inertia = mujoco_body(model, row.link.name)
        errors.append(abs(row.computed.mass / mass - 1))
        if mode == "exact":
            np.testing.assert_allclose(row.computed.com, ipos, atol=1e-7)
            np.testing.assert_allclose(row.computed.inertia, inertia, atol=1e-6 * np.abs(inertia).max())
    if mode == "exact":
        assert max(errors) < 1e-6
    else:
        assert max(errors) > 0.3  # the hulls of the hollow-looking links: MuJoCo's default overweighs them
