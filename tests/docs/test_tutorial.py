"""The tutorial (docs/tutorial.md) runs as written, and says what the article's study finds: the
flip interval against 2K(k)/λ from scipy's own complete elliptic integral (not meshtumble's
Carlson R_F), the min and max runs stable, the pictures the docs build shows made."""

from __future__ import annotations

import re
import shlex

import numpy as np
import pytest
from docpages import DOCS, HOOK, code_blocks, run_page
from scipy.special import ellipk

from meshtumble import cli

TUTORIAL = DOCS / "tutorial.md"


def flip_interval(moments: np.ndarray, omega: np.ndarray) -> float:
    """2K(k)/λ of Landau & Lifshitz §37 for principal moments I1 < I2 < I3 and L² > 2E·I2."""
    i1, i2, i3 = moments
    two_e, l2 = float(np.sum(moments * omega**2)), float(np.sum((moments * omega) ** 2))
    assert l2 > two_e * i2  # circles the max axis: the formula's side of the separatrix
    lam = np.sqrt((i3 - i2) * (l2 - two_e * i1) / (i1 * i2 * i3))
    k2 = (i2 - i1) * (two_e * i3 - l2) / ((i3 - i2) * (l2 - two_e * i1))
    return float(2 * ellipk(k2) / lam)


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    return tmp_path_factory.mktemp("tutorial")


@pytest.fixture(scope="module")
def page(folder):
    return run_page(TUTORIAL, folder)


def test_mass_properties_agree_with_inventor(page):
    assert len(page["comparison"]) == 6 and all(c.agrees for c in page["comparison"])
    # the exact solid's moments (docs/mass-properties.md §5), kg·m²: the mesh within 1e-4
    exact = np.array([0.1155443, 0.2994311, 0.4084842]) * 1e-4
    np.testing.assert_allclose(page["p"].principal_moments, exact, rtol=1e-4)


def test_the_study_flips_about_the_intermediate_axis_only(page):
    runs = page["study"].runs
    assert list(runs) == ["min", "max", "intermediate"]
    assert runs["min"].summary["stable"] and runs["min"].summary["flips"] == 0
    assert runs["max"].summary["stable"] and runs["max"].summary["flips"] == 0
    flipping = runs["intermediate"].summary
    assert not flipping["stable"] and flipping["flips"] == 5  # 20 s / 3.84 s, the first at 2.25 s
    p = page["p"]
    omega0 = p.principal_axes @ np.array(runs["intermediate"].record.omega_part[0])
    assert flipping["flip_interval_s"] == pytest.approx(flip_interval(p.principal_moments, omega0), rel=1e-12)


def test_every_picture_the_page_shows_is_made(page, folder):
    made = {
        f"images/study/{plot}_{axis}.png": folder / run.path / f"{plot}.png"
        for axis, run in page["study"].runs.items()
        for plot in HOOK.PLOTS
    }
    shown = re.findall(r"\]\((images/[^)]+)\)", TUTORIAL.read_text(encoding="utf-8"))
    assert len(shown) == 4
    for name in shown:
        assert made[name].read_bytes().startswith(b"\x89PNG\r\n")


def test_forward_euler_drifts_and_the_exact_solution_does_not(page):
    errors = page["errors"]
    assert errors["exact"] < 1e-14 < errors["rk4"] < 1e-9 < errors["splitting"] < 1e-7 < 1e-2 < errors["euler"]


def test_the_damped_spin_ends_about_the_max_axis(page):
    assert page["damped"].final_axis == "max" and page["damped"].final_axis_fraction > 0.999


def test_the_command_runs_the_study(tmp_path, monkeypatch, capsys):
    (command,) = code_blocks(TUTORIAL.read_text(encoding="utf-8"), "sh")
    words = shlex.split(command)
    assert words[0] == "meshtumble"
    monkeypatch.chdir(tmp_path)
    assert cli.main(words[1:]) == 0
    folders = sorted(path.name.rsplit("_", 2)[0] for path in (tmp_path / "outputs").iterdir())
    assert folders == ["t-handle_intermediate", "t-handle_max", "t-handle_min"]
    assert "6 of 6 agree" in capsys.readouterr().out
