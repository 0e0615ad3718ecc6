"""The README's Python examples run as written (from the repository root, as a user would), and the
numbers they print are right: checked against the T-handle's closed form derived here, the
article's printed Inventor values, trimesh's integrals of the same mesh and scipy's integration of
Euler's equations — never against meshtumble's own output."""

import math
import os
import re
from pathlib import Path

import numpy as np
import pytest
import trimesh
from scipy.integrate import solve_ivp
from scipy.special import ellipk

REPO = Path(__file__).resolve().parents[1]
TITANIUM = 4510.0  # kg/m³, the density that reproduces the article's values (docs/mass-properties.md §5)

# the article's Inventor iProperties of the T-handle, kg·cm² about the CoG (products printed as 0)
ARTICLE = {"Ixx": "0.299", "Iyy": "0.408", "Izz": "0.116", "Ixy": "0.000", "Iyz": "0.000", "Ixz": "0.000"}


def t_handle_closed_form(diameter=0.01, stem=0.05, bar=0.1, density=TITANIUM):
    """Volume (m³), area (m²), mass (kg), CoG x (m) and (Ixx, Iyy, Izz) about the CoG (kg·m²) of
    the union of a stem (axis x, 0 ≤ x ≤ stem) and a bar (axis z, |z| ≤ bar/2), both of radius r.

    Their overlap is the x ≥ 0 half of the Steinmetz bicylinder y² + z² ≤ r², x² + y² ≤ r²: its
    slice at height y is a square of half-side a = √(r² − y²), so (integrating over y in [−r, r])
    its volume is ∫ 2a² dy = 8r³/3, ∫x dV = ∫ a³ dy = 3πr⁴/8, ∫x² dV = ∫z² dV = ∫ (2/3)a⁴ dy =
    32r⁵/45 and ∫y² dV = ∫ 2a²y² dy = 8r⁵/15. The union's area: both lateral surfaces, less the
    4r² of each inside the other (half of each cylinder's 8r² on the bicylinder), and three caps.
    """
    r, pi = diameter / 2, math.pi
    v_stem, v_bar, v_overlap = pi * r**2 * stem, pi * r**2 * bar, 8 * r**3 / 3
    volume = v_stem + v_bar - v_overlap
    x_bar = (v_stem * stem / 2 - 3 * pi * r**4 / 8) / volume
    # ∫x² dV, ∫y² dV, ∫z² dV about the origin: stem + bar − overlap
    sxx = pi * r**2 * stem**3 / 3 + bar * pi * r**4 / 4 - 32 * r**5 / 45
    syy = stem * pi * r**4 / 4 + bar * pi * r**4 / 4 - 8 * r**5 / 15
    szz = stem * pi * r**4 / 4 + pi * r**2 * bar**3 / 12 - 32 * r**5 / 45
    mass = density * volume
    moments = np.array(
        [density * (syy + szz), density * (sxx + szz) - mass * x_bar**2, density * (sxx + syy) - mass * x_bar**2]
    )
    area = 2 * pi * r * (stem + bar) + 3 * pi * r**2 - 8 * r**2
    return volume, area, mass, x_bar, moments


def flip_interval(moments, omega):
    """2K(k)/λ, the time between flips (Landau & Lifshitz §37; docs/exact-solution.md §2), for principal
    ``moments`` (kg·m², any order) and ω in the same axes (rad/s)."""
    order = np.argsort(moments)
    inertia, w = np.asarray(moments, float)[order], np.asarray(omega, float)[order]
    two_e, l2 = np.sum(inertia * w**2), np.sum((inertia * w) ** 2)
    if l2 < two_e * inertia[1]:  # L circles the min axis: relabel so that one formula serves
        inertia = inertia[::-1]
    i1, i2, i3 = inertia
    lam2 = (i3 - i2) * (l2 - two_e * i1) / (i1 * i2 * i3)
    k2 = (i2 - i1) * (two_e * i3 - l2) / ((i3 - i2) * (l2 - two_e * i1))
    return 2 * ellipk(k2) / math.sqrt(lam2)


def test_the_closed_forms_reproduce_the_published_figures():
    """The helpers above against docs/mass-properties.md §5 (converged values of the exact solid)
    and docs/stability.md §3."""
    volume, area, mass, x_bar, moments = t_handle_closed_form()
    assert volume * 1e9 == pytest.approx(11447.6391, abs=5e-5)  # mm³
    assert mass == pytest.approx(0.05162885, abs=5e-9)  # kg
    assert x_bar * 1e3 == pytest.approx(8.511664, abs=5e-7)  # mm
    np.testing.assert_allclose(moments * 1e4, [0.2994311, 0.4084842, 0.1155443], atol=5e-8)  # kg·cm²
    assert area * 1e6 == pytest.approx(4748.0, abs=0.05)  # mm², as compare's docstring prints Inventor's
    # the article's printed moments spun 4 rad/s about x: a flip every 2K/λ = 3.857445 s (docs/stability.md §3)
    assert flip_interval([0.299, 0.408, 0.116], [4.0, 0.1, 0.1]) == pytest.approx(3.857445, abs=5e-7)


def mesh_of(part):
    """trimesh's integrals (Eberly's, independent of meshtumble) of a part's mesh, in metres."""
    mesh = trimesh.Trimesh(np.asarray(part.vertices), np.asarray(part.faces), process=False)
    mesh.density = TITANIUM
    return mesh


def euler_flips(moments, omega0, t):
    """Sign changes of ω along the intermediate axis, from scipy's DOP853 on Euler's equations."""
    i1, i2, i3 = moments

    def rates(_, w):
        return [(i2 - i3) * w[1] * w[2] / i1, (i3 - i1) * w[2] * w[0] / i2, (i1 - i2) * w[0] * w[1] / i3]

    sol = solve_ivp(rates, (t[0], t[-1]), omega0, method="DOP853", t_eval=t, rtol=1e-11, atol=1e-12)
    assert sol.success
    intermediate = sol.y[int(np.argsort(moments)[1])]
    changes = np.nonzero(np.sign(intermediate[1:]) != np.sign(intermediate[:-1]))[0]
    return t[changes]


@pytest.fixture(scope="module")
def readme_run():
    """The README's Python blocks run in order in one namespace (later ones build on earlier ones,
    as in the README), from the repository root; every print call's arguments are kept."""
    blocks = re.findall(r"```python\n(.*?)```", (REPO / "README.md").read_text(), re.S)
    assert len(blocks) >= 2  # the mass-properties and the dynamics examples
    printed: list[tuple] = []

    def keep(*args, **kwargs):
        printed.append(args)
        print(*args, **kwargs)  # still printed: the README shows what a user sees

    namespace: dict = {"print": keep}
    cwd = Path.cwd()
    from meshtumble.cad import available

    cad = available() or os.environ.get("MESHTUMBLE_REQUIRE_CAD") == "1"  # CI: the CAD block must run
    try:
        os.chdir(REPO)
        for block in blocks:
            if "Deflection" in block and not cad:
                print("README's CAD example not run: the [cad] extra (OpenCASCADE) is not installed")
                continue
            exec(compile(block, "README.md", "exec"), namespace)
    finally:
        os.chdir(cwd)
    return namespace, printed


def test_readme_python_examples_run(readme_run):
    _, printed = readme_run
    lines = [" ".join(map(str, args)) for args in printed]  # as print wrote them
    assert len(lines) >= 10 and "Ixx at CoG 0.299 0.299" in "\n".join(lines)


def test_the_printed_mass_properties(readme_run):
    namespace, printed = readme_run
    mass, centroid, principal = printed[0]  # print(p.mass, p.centroid, p.principal_moments)
    _, _, exact_mass, x_bar, moments = t_handle_closed_form()
    mesh = mesh_of(namespace["part"])
    # against the exact solid: the 512-segment mesh is within 3e-5 of it
    assert mass == pytest.approx(exact_mass, rel=1e-4)
    np.testing.assert_allclose(centroid, [x_bar, 0.0, 0.0], rtol=1e-4, atol=1e-15)
    np.testing.assert_allclose(principal, np.sort(moments), rtol=1e-4)
    assert np.all(np.diff(principal) > 0)  # ascending, as the README says
    # against trimesh on the same mesh: round-off only
    assert mass == pytest.approx(mesh.mass, rel=1e-10)
    np.testing.assert_allclose(centroid, mesh.center_mass, rtol=1e-10, atol=1e-15)
    np.testing.assert_allclose(principal, np.sort(np.linalg.eigvalsh(mesh.moment_inertia)), rtol=1e-9)


def test_the_printed_tessellation_error(readme_run):
    namespace, printed = readme_run
    (errors,) = printed[1]  # print(result.tessellation_error())
    volume, area, _, _, moments = t_handle_closed_form()
    mesh = mesh_of(namespace["part"])
    expected = {"volume": mesh.volume / volume - 1, "area": mesh.area / area - 1}
    expected.update({f"I{a}{a}": m / x - 1 for a, m, x in zip("xyz", np.diag(mesh.moment_inertia), moments)})
    assert set(errors) == set(expected)
    for key, value in expected.items():
        assert errors[key] == pytest.approx(value, abs=1e-9), key
        assert -1e-4 < errors[key] < 0  # an inscribed polygon: a little less of everything


def test_the_printed_comparison_with_the_article(readme_run):
    _, printed = readme_run
    rows = [args for args in printed if len(args) == 4 and isinstance(args[0], str)]
    # print(c.quantity, c.printed, c.ours, c.agrees)
    assert [(q, p) for q, p, _, _ in rows] == [(f"{k} at CoG", v) for k, v in ARTICLE.items()]
    _, _, _, _, moments = t_handle_closed_form()
    exact = dict(zip(("Ixx", "Iyy", "Izz"), moments * 1e4))  # kg·cm²
    for quantity, text, ours, agrees in rows:
        key = quantity.split()[0]
        assert abs(ours - float(text)) <= 0.0005  # half a unit in the article's last digit
        assert agrees is True
        if key in exact:
            assert ours == pytest.approx(exact[key], rel=1e-4)
        else:
            assert abs(ours) < 1e-12  # the products of a part symmetric in y and z


def test_the_printed_dynamics(readme_run):
    namespace, printed = readme_run
    interval, flips, energy_error = next(args for args in printed if len(args) == 3 and isinstance(args[1], int))
    _, _, _, _, moments = t_handle_closed_form()
    omega0 = [4.0, 0.1, 0.1]  # 4 rad/s about the intermediate axis (x), 0.1 about the others
    assert interval == pytest.approx(flip_interval(moments, omega0), rel=1e-5)  # 3.84236 s
    t = np.arange(20001) * 1e-3
    seen = euler_flips(moments, omega0, t)
    assert flips == seen.size == 5  # from t ≈ 2.25 s, every 3.84 s, in 20 s
    np.testing.assert_allclose(namespace["sim"].flip_times, seen, atol=2e-3)
    assert np.diff(seen) == pytest.approx(interval, abs=2e-3)
    assert 0 <= energy_error < 1e-13  # the exact solution: round-off (docs/integrators.md §6: ≤ 1e-15)


def test_the_printed_wide_t_handle(readme_run):
    namespace, printed = readme_run
    parameters, ixx_error = next(args for args in printed if len(args) == 2 and isinstance(args[0], dict))
    assert parameters == {"diameter": 0.02, "stem_length": 0.05, "bar_length": 0.1}  # m
    _, _, _, _, moments = t_handle_closed_form(diameter=0.02)
    mesh = mesh_of(namespace["wide"])
    assert ixx_error == pytest.approx(mesh.moment_inertia[0, 0] / moments[0] - 1, abs=1e-9)
    assert -1e-3 < ixx_error < 0  # 256 segments: within 1e-3 (docs/mass-properties.md §5)


def test_ci_runs_the_readme_test_command():
    """`.ci/run` is the README's copy-paste test command, word for word (lint, format check, type
    check, the docs build, tests), so what CI checks is what a user is told to run."""
    commands = re.findall(r"```sh\n(python3 -m venv .venv && [^\n]*)\n```", (REPO / "README.md").read_text())
    assert len(commands) == 2  # the main job, and the tests
    test_command = next(c for c in commands if "pytest" in c)
    for step in ("ruff check", "ruff format --check", "mypy", "mkdocs build --strict", "pytest -q"):
        assert f".venv/bin/{step}" in test_command
    assert test_command in (REPO / ".ci" / "run").read_text().splitlines()
    # the CAD extra is installed and its tests must run, not skip (tests/cad/conftest.py); the docs
    # extra builds the documentation, warnings as errors
    assert ".venv/bin/pip install -q -e '.[test,cad,docs]'" in test_command
    assert "MESHTUMBLE_REQUIRE_CAD=1 .venv/bin/pytest -q" in test_command


def test_the_printed_cad_part(readme_run):
    """The README's STEP example: the T-handle's B-rep read back is the closed form (docs/mass-properties.md §5,
    ``core.solids.t_handle_exact``), its finer tessellation (1e-5 m) within 1e-4 of it."""
    namespace, printed = readme_run
    if "cad" not in namespace:  # not run: only where the [cad] extra is missing and CI does not require it
        from meshtumble.cad import available

        assert not available() and os.environ.get("MESHTUMBLE_REQUIRE_CAD") != "1"
        return
    from meshtumble.core.solids import t_handle_exact

    brep = namespace["cad"].brep
    volume, solids, error = next(args for args in printed if args == (brep.integrals.volume, brep.solids, brep.error))
    assert volume == pytest.approx(t_handle_exact().volume, rel=1e-12) and solids == 1 and 0 <= error < 1e-12
    errors = next(args[0] for args in printed if len(args) == 1 and isinstance(args[0], dict) and "Ixx" in args[0])
    assert set(errors) == {"volume", "area", "Ixx", "Iyy", "Izz"}
    assert all(-1e-4 < e < 0 for e in errors.values())  # inscribed facets: a little less of everything


def _readme_blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", (REPO / "README.md").read_text(), re.S)


@pytest.mark.parametrize("index", range(len(_readme_blocks())))
def test_each_python_block_runs_on_its_own(index):
    """A reader copies one block: it runs alone in a fresh interpreter, from the repository root
    (no name from an earlier block; blocks 2–5 raised NameError alone before)."""
    import subprocess
    import sys

    from meshtumble.cad import available

    block = _readme_blocks()[index]
    if "Deflection" in block and not (available() or os.environ.get("MESHTUMBLE_REQUIRE_CAD") == "1"):
        pytest.skip("the CAD block needs the [cad] extra (OpenCASCADE)")
    done = subprocess.run([sys.executable, "-c", block], cwd=REPO, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr.strip().splitlines()[-1:]


def test_the_printed_in_memory_box():
    """The README's Trimesh block: 2700 kg/m³ (Al 6061's library density) × 10 × 20 × 30 mm³."""
    import subprocess
    import sys

    (block,) = [b for b in _readme_blocks() if "trimesh.creation.box" in b]
    done = subprocess.run([sys.executable, "-c", block], cwd=REPO, capture_output=True, text=True, timeout=300)
    assert math.isclose(float(done.stdout.split()[-1]), 2700.0 * 10 * 20 * 30 * 1e-9, rel_tol=1e-12)
