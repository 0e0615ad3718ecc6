"""--compare: the printed precision decides agreement; units and sign conventions are honoured."""

from pathlib import Path

import numpy as np
import pytest

from meshtumble.compare import _printed, compare
from meshtumble.errors import MeshtumbleError
from meshtumble.geometry import load_part
from meshtumble.massprops import analyze
from meshtumble.materials import find_material


@pytest.mark.parametrize(
    "value, tolerance",
    [
        ("0.299", 0.0005),
        ("0.2990", 0.00005),
        ("0", 0.5),
        ("0.000", 0.0005),
        (0.001, 0.0005),
        ("1.5e-3", 0.00005),
        ("12", 0.5),
        ("1.20E+2", 0.5),
        (47, 0.5),
    ],
)
def test_half_a_unit_in_the_last_printed_digit(value, tolerance, tmp_path):
    assert _printed(value, "x", tmp_path)[2] == pytest.approx(tolerance)


@pytest.mark.parametrize("value", ["abc", "nan", "inf", True, [1]])
def test_non_numbers_are_refused(value, tmp_path):
    with pytest.raises(MeshtumbleError):
        _printed(value, "x", tmp_path)


@pytest.fixture(scope="module")
def t_handle():
    return analyze(load_part("t-handle"), find_material("titanium"))


def write(tmp_path, text):
    path = tmp_path / "ip.toml"
    path.write_text(text)
    return path


def test_the_article_values_agree(t_handle):
    rows = compare(t_handle, Path(__file__).resolve().parents[1] / "shapes" / "t_handle.iproperties.toml")
    assert len(rows) == 6 and all(r.agrees for r in rows)


def test_one_digit_off_disagrees(t_handle, tmp_path):
    path = write(tmp_path, '[units]\ninertia = "kg-cm2"\n[center_of_gravity_inertia]\nIxx = "0.298"\nIyy = "0.408"\n')
    rows = {r.quantity: r for r in compare(t_handle, path)}
    assert not rows["Ixx at CoG"].agrees and rows["Iyy at CoG"].agrees


def test_units_are_converted(t_handle, tmp_path):
    p = t_handle.properties
    path = write(
        tmp_path,
        f'[units]\nlength = "in"\nmass = "lb"\n[general]\n'
        f'mass = "{p.mass / 0.45359237:.6f}"\nvolume = "{p.volume / 0.0254**3:.6f}"\n'
        f'center_of_gravity = ["{p.centroid[0] / 0.0254:.6f}", "0.000000", "0.000000"]\n'
        f'[center_of_gravity_inertia]\nIzz = "{p.inertia_centroid[2, 2] / (0.45359237 * 0.0254**2):.8f}"\n',
    )
    rows = compare(t_handle, path)
    assert len(rows) == 6 and all(r.agrees for r in rows), [(r.quantity, r.printed, r.ours) for r in rows]
    assert rows[-1].unit == "lb-in2"


def test_positive_products_flip_the_sign(tmp_path):
    # a box in the first octant has ∫xy dm > 0: tensor Ixy < 0, positive-convention Ixy > 0
    import trimesh

    box = trimesh.creation.box(extents=(0.02, 0.03, 0.05))
    box.apply_translation((0.01, 0.015, 0.025))
    stl = tmp_path / "box.stl"
    box.export(stl)
    result = analyze(load_part(stl, units="m"), find_material("water"))
    ixy = result.properties.inertia_origin[0, 1]
    assert ixy < 0
    text = '[units]\nlength = "m"\ninertia = "kg-m2"\nproducts = "{}"\n[global_inertia]\nIxy = "{:.6e}"\n'
    positive = compare(result, write(tmp_path, text.format("positive", -ixy)))
    tensor = compare(result, write(tmp_path, text.format("tensor", ixy)))
    assert positive[0].agrees and tensor[0].agrees
    assert not compare(result, write(tmp_path, text.format("positive", ixy)))[0].agrees


@pytest.mark.parametrize(
    "text, message",
    [
        ("this is = not toml [", "not valid TOML"),
        ('[units]\nlength = "furlong"\n[center_of_gravity_inertia]\nIxx = "1"\n', "length"),
        ("[center_of_gravity_inertia]\nIqq = 1\n", "Iqq"),
        ('[general]\ncenter_of_gravity = ["1", "2"]\n', "three"),
        ("[units]\n", "no values"),
        ('units = "mm"\n', "units must be a table"),
        ("global_inertia = 3\n", "global_inertia must be a table"),
    ],
)
def test_bad_reference_files_are_refused_naming_the_file(t_handle, tmp_path, text, message):
    path = write(tmp_path, text)
    with pytest.raises(MeshtumbleError, match=message) as info:
        compare(t_handle, path)
    assert str(path) in str(info.value)


def test_missing_reference_file(t_handle, tmp_path):
    with pytest.raises(MeshtumbleError, match="no such file"):
        compare(t_handle, tmp_path / "nope.toml")
    assert np.isfinite(t_handle.properties.mass)


def test_unreadable_reference_file_is_refused(t_handle, tmp_path, monkeypatch):
    import errno
    import os

    path = write(tmp_path, '[center_of_gravity_inertia]\nIxx = "0.299"\n')
    real_open = os.open

    def denied(file, *args, **kwargs):  # the loader opens with os.open (O_NONBLOCK)
        if str(file) == str(path):
            raise PermissionError(errno.EACCES, "Permission denied", str(file))
        return real_open(file, *args, **kwargs)

    monkeypatch.setattr(os, "open", denied)
    with pytest.raises(MeshtumbleError, match="cannot read: Permission denied"):
        compare(t_handle, path)
