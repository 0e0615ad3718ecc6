"""MJCF parts read since: mesh assets given by their vertices (with faces, and without: their
convex hull, as MuJoCo takes them), box and ellipsoid ``fromto``; the elements MuJoCo's compiler
expands (``<composite>``, ``<replicate>``, ...) refused in one line naming the body. The reference
is MuJoCo 4's compiled ``body_mass``, ``body_ipos`` and full tensor."""

from __future__ import annotations

import numpy as np
import pytest
from robotfiles import mujoco_body

from meshtumble.cli import main
from meshtumble.errors import MeshtumbleError
from meshtumble.robots import audit_description

mujoco = pytest.importorskip("mujoco")

#: a tetrahedron wound outwards, and the 8 corners of a box plus an inner point (its hull the box;
#: binary fractions, which MuJoCo keeps exactly in its float32 vertices)
TETRA = "0 0 0  1 0 0  0 1 0  0 0 1"
TETRA_FACES = "0 2 1  0 1 3  0 3 2  1 2 3"
CORNERS = " ".join(f"{x} {y} {z}" for x in (-0.125, 0.25) for y in (-0.0625, 0.0625) for z in (0, 0.375)) + " 0 0 0.125"

MODEL = f"""<mujoco model="parts">
  <compiler angle="degree"/>
  <asset>
    <mesh name="tetra" vertex="{TETRA}" face="{TETRA_FACES}" scale="0.2 0.1 0.3" refpos="0.01 0.02 0"/>
    <mesh name="hull" vertex="{CORNERS}" refquat="0.9 0.1 0.2 0.3"/>
  </asset>
  <worldbody>
    <body name="tetra" pos="0.1 0 0" euler="10 20 30">
      <geom type="mesh" mesh="tetra" pos="0 0.1 0" density="2000"/>
    </body>
    <body name="hull" pos="0 1 0"><geom type="mesh" mesh="hull" euler="0 30 0"/></body>
    <body name="box" pos="0 0 1"><geom type="box" fromto="0.1 0.2 0.3 0.5 0.7 1.1" size="0.05 0.08 0.3"/></body>
    <body name="ellipsoid" pos="1 0 1">
      <geom type="ellipsoid" fromto="0 0 0 0.2 -0.1 0.4" size="0.04 0.09 0.5" density="700"/>
    </body>
  </worldbody>
</mujoco>"""


def test_inline_meshes_and_fromto_boxes_equal_mujoco(tmp_path):
    path = tmp_path / "parts.xml"
    path.write_text(MODEL)
    model = mujoco.MjModel.from_xml_path(str(path))
    _, rows, _ = audit_description(path)
    assert [r.link.name for r in rows] == ["tetra", "hull", "box", "ellipsoid"]
    for row in rows:
        assert row.computed is not None, row.reason
        mass, ipos, inertia = mujoco_body(model, row.link.name)
        assert row.computed.mass == pytest.approx(mass, rel=1e-9), row.link.name
        np.testing.assert_allclose(row.computed.com, ipos, atol=1e-9, err_msg=row.link.name)
        np.testing.assert_allclose(row.computed.inertia, inertia, atol=1e-9 * np.abs(inertia).max())
    tetra = rows[0]
    assert tetra.computed.mass == pytest.approx(2000 * 0.2 * 0.1 * 0.3 / 6, rel=1e-12)  # closed form
    assert rows[2].computed.mass == pytest.approx(1000 * 0.1 * 0.1 * np.linalg.norm([0.4, 0.5, 0.8]), rel=1e-12)


def test_inline_mesh_problems_are_said(tmp_path, capsys):
    bad = tmp_path / "bad.xml"
    bad.write_text('<mujoco><asset><mesh name="m" vertex="0 0 0 1 0 0 0 1 0 0 0 1" face="0 1 7"/></asset></mujoco>')
    with pytest.raises(MeshtumbleError, match="face names vertex 7, of 4"):
        audit_description(bad)
    flat = tmp_path / "flat.xml"
    flat.write_text(
        '<mujoco><asset><mesh name="m" vertex="0 0 0 1 0 0 0 1 0 1 1 0"/></asset>'
        '<worldbody><body name="b"><geom type="mesh" mesh="m"/></body></worldbody></mujoco>'
    )
    (row,) = audit_description(flat)[1]
    assert row.computed is None and "no convex hull with a volume (they lie on a plane" in row.reason


@pytest.mark.parametrize(
    "element",
    [
        '<composite type="grid" count="3 3 1" spacing="0.1"><geom size="0.02"/></composite>',
        '<replicate count="3" offset="0.1 0 0"><geom size="0.02"/></replicate>',
    ],
    ids=["composite", "replicate"],
)
def test_expanded_elements_are_refused_naming_the_body(tmp_path, capsys, element):
    """MuJoCo 4 expands ``<replicate>`` into three geoms (and no longer reads ``<composite>``);
    meshtumble reads neither, and says so in one line rather than weigh the body without them."""
    text = f'<mujoco><worldbody><body name="arm"><geom size="0.1"/>{element}</body></worldbody></mujoco>'
    path = tmp_path / "model.xml"
    path.write_text(text)
    tag = element[1:].split()[0]
    if tag == "replicate":
        assert mujoco.MjModel.from_xml_path(str(path)).ngeom == 4
    else:
        with pytest.raises(ValueError, match="unrecognized element"):
            mujoco.MjModel.from_xml_path(str(path))
    assert main(["analyze", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and f"body 'arm': <{tag}> is not read" in err


def test_mesh_refpos_refquat_and_scale_in_mujocos_order(tmp_path):
    """MuJoCo shifts by −refpos, turns by refquat's conjugate, then scales: with a uniform scale
    (and with a non-uniform one without a turn) the result equals MuJoCo's; a turn with a
    non-uniform scale is a row saying it is not read."""
    from robotfiles import box_stl

    box_stl(tmp_path / "b.stl", (0.3, 0.2, 0.1), offset=(0.05, 0.02, 0.01))
    meshes = {
        "uniform": 'refpos="0.01 0.02 0.03" refquat="0.9 0.1 0.2 0.3" scale="1.5 1.5 1.5"',
        "stretched": 'refpos="0.01 0.02 0.03" scale="2 1 0.5"',
        "turned": 'refpos="0.01 0.02 0.03" refquat="0.9 0.1 0.2 0.3" scale="2 1 0.5"',
    }
    assets = "".join(f'<mesh name="{n}" file="b.stl" {a}/>' for n, a in meshes.items())
    bodies = "".join(
        f'<body name="{n}" pos="0 0 {i}"><geom type="mesh" mesh="{n}"/></body>' for i, n in enumerate(meshes)
    )
    path = tmp_path / "ref.xml"
    path.write_text(f"<mujoco><asset>{assets}</asset><worldbody>{bodies}</worldbody></mujoco>")
    model = mujoco.MjModel.from_xml_path(str(path))
    rows = {r.link.name: r for r in audit_description(path)[1]}
    for name in ("uniform", "stretched"):
        mass, ipos, inertia = mujoco_body(model, name)
        assert rows[name].computed.mass == pytest.approx(mass, rel=1e-9), name
        np.testing.assert_allclose(rows[name].computed.com, ipos, atol=1e-9, err_msg=name)
        np.testing.assert_allclose(rows[name].computed.inertia, inertia, atol=1e-9 * np.abs(inertia).max())
    assert rows["turned"].computed is None and "refquat with a non-uniform scale" in rows["turned"].reason
