"""meshtumble.summaries: what simulate and tumble print of their runs, from the summaries alone."""

from __future__ import annotations

import math

from meshtumble.summaries import human_summary, spin_verdict, study_table

ASYMMETRIC = {
    "method": "exact",
    "samples": 20001,
    "duration_s": 20.0,
    "dt_s": 0.001,
    "wall_s": 0.0421,
    "symmetry": "asymmetric",
    "nearest_axis": "intermediate",
    "stable": False,
    "flips": 5,
    "flip_interval_s": 3.912345678,
    "energy_J": 0.0123456789012,
    "max_rel_energy_error": 1.5e-15,
    "angular_momentum_kg_m2_s": 0.00614,
    "max_rel_momentum_error": 2.5e-15,
    "max_momentum_angle_rad": 3.5e-15,
}
#: the verdict fields of the article's intermediate-axis run (issue 19)
MOTION = {
    "encircled_axis": "max",
    "separatrix_margin": 1.622e-4,
    "polhode_period_s": 7.68471,
    "cone_half_angle_rad": math.radians(88.59),
    "cone_half_angle_min_rad": math.radians(22.27),
}
AXISYMMETRIC = {**ASYMMETRIC, "symmetry": "axisymmetric", "flips": 0, "flip_interval_s": None, "stable": True}
AXISYMMETRIC["precession_rate_rad_s"] = -2.0


def test_spin_verdict_of_an_asymmetric_part():
    assert spin_verdict(ASYMMETRIC) == (
        "nearest the intermediate axis: unstable, flips every 3.912346 s (predicted 2K/λ), 5 seen"
    )
    stable = {**ASYMMETRIC, "stable": True, "flips": 0, "flip_interval_s": None, "nearest_axis": "max"}
    assert spin_verdict(stable) == "nearest the max axis: stable, 0 flips"


def test_the_verdict_follows_the_motion():
    """Issue 19: the axis the polhode circles leads, from the margin; flips only for a start nearest
    the intermediate axis, with the one line saying what a flip is."""
    verdict = spin_verdict({**ASYMMETRIC, **MOTION})
    assert verdict.startswith("unstable about the intermediate axis, nearest L at the start: cones about the max axis")
    assert "flips every 3.912346 s" in verdict and "within 0.02% of the separatrix" in verdict
    coning = {**ASYMMETRIC, **MOTION, "encircled_axis": "min", "separatrix_margin": -0.3295}
    assert "cones about the min axis (L²/2E below I_mid by 0.3295 of it" in spin_verdict(coning)
    assert "separatrix" not in spin_verdict(coning).split(";")[-1]
    past = {**coning, "nearest_axis": "max", "stable": False, "flip_interval_s": None, "flips": 0}
    assert spin_verdict(past).startswith("started nearest the max axis, but past the separatrix: cones about the min")
    lines = human_summary("outputs/run", {**ASYMMETRIC, **MOTION}).splitlines()
    assert lines[3].startswith("flip            a flip is a sign change of ω along the intermediate axis")
    assert len(human_summary("outputs/run", past).splitlines()) == 5


def test_spin_verdict_of_symmetric_parts():
    verdict = spin_verdict(AXISYMMETRIC)
    assert "free precession" in verdict and "Ω = (I_s − I_p)/I_p·ω_s = -2 rad/s" in verdict
    assert f"period {2 * math.pi / 2:.6g} s" in verdict
    assert "no precession" in spin_verdict({**ASYMMETRIC, "symmetry": "spherical"})


def test_human_summary_has_five_lines_with_units():
    lines = human_summary("outputs/run", ASYMMETRIC).splitlines()
    assert len(lines) == 5 and lines[0] == "run folder      outputs/run"
    assert lines[1] == "method          exact, 20001 samples, 20.0 s at 0.001 s, 0.042 s wall"
    assert lines[3] == "energy          0.0123456789 J, max relative error 1.50e-15"
    assert lines[4].startswith("|L|             0.00614 kg·m²/s, max relative error 2.50e-15")


def test_study_table_shows_each_run_and_a_symmetric_parts_precession():
    table = study_table({"min": ("out/a", ASYMMETRIC), "max": ("out/b", AXISYMMETRIC)}).splitlines()
    assert table[0] == "" and table[1].split()[:5] == ["axis", "stable", "encircles", "margin", "flips"]
    assert table[2].split() == ["min", "no", "—", "—", "5", "3.912346", "s", "1.50e-15", "out/a"]
    assert "Ω -2 rad/s" in table[3] and table[3].endswith("out/b")
    assert table[4].startswith("  encircles: the axis the polhode circles")
    assert table[5].startswith("  axisymmetric part: free precession")
    plain = study_table({"min": ("out/a", {**ASYMMETRIC, **MOTION})}).splitlines()
    assert len(plain) == 4 and plain[2].split()[:5] == ["min", "no", "max", "+0.000162", "5"]


def test_the_summary_lists_the_run_folders_files(tmp_path):
    """A published run's summary ends with its files, tumble.mp4 among them when it was rendered."""
    for name in ("config.toml", "omega.csv", "tumble.mp4", "tumble.glb"):
        (tmp_path / name).write_text("x")
    lines = human_summary(tmp_path, ASYMMETRIC).splitlines()
    assert len(lines) == 6 and lines[-1] == "files           config.toml, omega.csv, tumble.glb, tumble.mp4"
