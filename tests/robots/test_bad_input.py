"""Bad robot descriptions: one-line refusals naming the link (or joint), or a row saying why."""

from __future__ import annotations

import math

import pytest

from meshtumble.cli import main
from meshtumble.errors import MeshtumbleError
from meshtumble.robots import audit_description

BOX = '<visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>'
INERTIAL = '<inertial><mass value="{m}"/><inertia ixx="{i}" ixy="0" ixz="0" iyy="{i}" iyz="0" izz="{i}"/></inertial>'


def write(tmp_path, body: str, name="r.urdf"):
    path = tmp_path / name
    path.write_text(body)
    return path


def urdf(links: str, joints: str = "") -> str:
    return f'<robot name="r">{links}{joints}</robot>'


def joint(parent, child, name="j"):
    return f'<joint name="{name}" type="fixed"><parent link="{parent}"/><child link="{child}"/></joint>'


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (urdf('<link name="a"/><link name="a"/>'), "link 'a' is defined twice"),
        (urdf('<link name="a"/><link name="b"/>', joint("a", "b") + joint("b", "a", "k")), "joint cycle"),
        (urdf('<link name="a"/><link name="b"/>', joint("a", "b") + joint("a", "b", "k")), "link 'b' has two parent"),
        (urdf('<link name="a"/>', joint("a", "zz")), "joint 'j' names child link 'zz'"),
        (urdf('<link name="a"><visual><origin xyz="0 nan 0"/>' + BOX[8:] + "</link>"), "link 'a' visual"),
        (urdf('<link name="a"><visual><origin xyz="0 0"/>' + BOX[8:] + "</link>"), "expected 3 numbers"),
        ("<robot><link", "not well-formed XML"),
        ('<?xml version="1.0"?><sdf/>', "not a URDF <robot>"),
    ],
)
def test_refusals_name_the_link(tmp_path, text, message):
    with pytest.raises(MeshtumbleError, match=message.replace("(", r"\(").replace(")", r"\)")):
        audit_description(write(tmp_path, text))


def test_refusal_on_the_command_line_is_one_line(tmp_path, capsys):
    path = write(tmp_path, urdf('<link name="a"/><link name="a"/>'))
    assert main(["analyze", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "link 'a' is defined twice" in err


def test_nan_inertial_and_missing_mesh_are_rows(tmp_path):
    links = (
        f'<link name="nan">{INERTIAL.format(m="nan", i="0.1")}{BOX}</link>'
        f'<link name="neg">{INERTIAL.format(m="1", i="-0.1")}{BOX}</link>'
        f'<link name="gone">{INERTIAL.format(m="1", i="0.1")}'
        '<visual><geometry><mesh filename="missing.stl"/></geometry></visual></link>'
    )
    _, rows, _ = audit_description(write(tmp_path, urdf(links, joint("nan", "neg") + joint("neg", "gone", "k"))))
    nan, neg, gone = rows
    assert nan.computed is None and "NaN" in nan.reason
    assert "declared tensor is not physical" in neg.link.inertial.problem and "invalid" in neg.verdict
    assert neg.computed.mass == 1.0  # its mass is usable, its tensor not: the geometry gives one
    assert gone.computed is None and "no such mesh file" in gone.reason


def test_nan_inertial_weighed_with_a_material(tmp_path, capsys):
    links = f'<link name="nan">{INERTIAL.format(m="nan", i="0.1")}{BOX}</link>'
    path = write(tmp_path, urdf(links))
    assert main(["analyze", str(path), "--material", "steel", "--json"]) == 0
    import json

    out = json.loads(capsys.readouterr().out)
    (link,) = out["links"]
    assert link["declared"]["mass_kg"] is None and link["declared_valid"] is False
    assert math.isclose(link["computed"]["mass_kg"], 7850 * 1e-3, rel_tol=1e-12)


def test_entities_are_not_expanded(tmp_path):
    """An external entity (XXE) is not read: the secret never reaches a name."""
    secret = tmp_path / "secret.txt"
    secret.write_text("SECRET")
    text = (
        f'<?xml version="1.0"?><!DOCTYPE r [<!ENTITY x SYSTEM "file://{secret}">]>'
        '<robot name="r"><link name="a&x;"/></robot>'
    )
    try:
        robot, _, _ = audit_description(write(tmp_path, text))
    except MeshtumbleError as exc:
        assert "SECRET" not in str(exc)
    else:
        assert all("SECRET" not in link.name for link in robot.links)


def test_mjcf_refusals(tmp_path):
    twice = '<mujoco><worldbody><body name="a"/><body name="a"/></worldbody></mujoco>'
    with pytest.raises(MeshtumbleError, match="body 'a' is defined twice"):
        audit_description(write(tmp_path, twice, "m.xml"))
    loop = '<mujoco><include file="m2.xml"/></mujoco>'
    write(tmp_path, loop, "m2.xml")
    with pytest.raises(MeshtumbleError, match="include cycle"):
        audit_description(write(tmp_path, loop, "m2.xml"))
    bad_angle = '<mujoco><compiler angle="grad"/><worldbody/></mujoco>'
    with pytest.raises(MeshtumbleError, match="angle='grad'"):
        audit_description(write(tmp_path, bad_angle, "m3.xml"))
    unknown_mesh = '<mujoco><worldbody><body name="b"><geom type="mesh" mesh="nope"/></body></worldbody></mujoco>'
    _, rows, _ = audit_description(write(tmp_path, unknown_mesh, "m4.xml"))
    assert "is not an asset" in rows[0].reason


def test_robot_options_refused_for_a_part(capsys):
    assert main(["analyze", "t-handle", "--material", "ti", "--geometry", "collision"]) == 2
    assert "applies to a robot description" in capsys.readouterr().err


def test_hostile_values(tmp_path, capsys):
    """What the try-out found: a mesh path naming a folder, words for numbers in an MJCF geom, an
    empty --material-map, an empty --link."""
    folder_mesh = urdf(
        f'<link name="a">{INERTIAL.format(m="1", i="0.1")}'
        f'<visual><geometry><mesh filename="{tmp_path}"/></geometry></visual></link>'
    )
    _, rows, _ = audit_description(write(tmp_path, folder_mesh))
    assert rows[0].reason.endswith("a folder, not a mesh file")
    words = '<mujoco><worldbody><body name="b"><geom size="0.1" mass="heavy"/></body></worldbody></mujoco>'
    with pytest.raises(MeshtumbleError, match="body 'b' geom 'geom 1': mass: expected numbers"):
        audit_description(write(tmp_path, words, "w.xml"))
    path = write(tmp_path, urdf(f'<link name="a">{INERTIAL.format(m="1", i="0.1")}{BOX}</link>'), "ok.urdf")
    assert main(["analyze", str(path), "--material-map", ""]) == 2
    assert "--material-map ''" in capsys.readouterr().err
    assert main(["simulate", str(path), "--link", "", "--out", str(tmp_path / "o")]) == 2
    assert "no link named ''" in capsys.readouterr().err


def test_mirroring_scale_keeps_a_positive_solid(tmp_path):
    """scale="-1 1 1" mirrors the mesh: its volume stays positive, its products change sign."""
    from robotfiles import box_stl

    box_stl(tmp_path / "b.stl", (0.25, 0.125, 0.5), offset=(0.5, 0.25, 0.0))
    shape = '<visual><geometry><mesh filename="b.stl" scale="{s}"/></geometry></visual>'
    links = "".join(
        f'<link name="{n}">{INERTIAL.format(m="1", i="0.1")}{shape.format(s=s)}</link>'
        for n, s in (("plain", "1 1 1"), ("mirrored", "-1 1 1"))
    )
    _, rows, _ = audit_description(write(tmp_path, urdf(links, joint("plain", "mirrored"))))
    plain, mirrored = rows
    assert mirrored.density == pytest.approx(plain.density, rel=1e-12)
    assert mirrored.computed.com[0] == pytest.approx(-plain.computed.com[0], rel=1e-12)
    flip = mirrored.computed.inertia * [[1, -1, -1], [-1, 1, 1], [-1, 1, 1]]
    assert flip == pytest.approx(plain.computed.inertia, rel=1e-12, abs=1e-18)
