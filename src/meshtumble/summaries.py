"""What a run and a study say in words: the lines ``simulate`` and ``tumble`` print.

Each function takes the run summaries (the dicts written as ``summary.json``, keys with unit
suffixes) and returns text; nothing is printed here.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path


def spin_verdict(summary: Mapping) -> str:
    """The run's verdict in words: stability and flips, or free precession for a symmetric part.

    Parameters
    ----------
    summary : mapping
        A run's summary (``summary.json``): ``symmetry``, ``nearest_axis``, ``stable``, ``flips``,
        ``flip_interval_s`` (s, or None), ``precession_rate_rad_s`` (rad/s, axisymmetric parts).

    Returns
    -------
    str
        One line.
    """
    if summary.get("torques"):
        return torqued_verdict(summary)
    symmetry = summary.get("symmetry", "asymmetric")
    if symmetry == "spherical":
        return "spherical part (three equal moments): ω stays constant in the body frame, no precession, no flips"
    if symmetry == "axisymmetric":
        rate = summary["precession_rate_rad_s"]
        period = f", period {2 * math.pi / abs(rate):.6g} s" if rate else ""
        return (
            f"axisymmetric part, L(0) nearest the {summary['nearest_axis']}: free precession, "
            f"neutrally stable, no flips; ω precesses about the symmetry axis at "
            f"Ω = (I_s − I_p)/I_p·ω_s = {rate:.6g} rad/s (body frame{period}); "
            f"axes in the equal-moment plane are arbitrary"
        )
    if "separatrix_margin" not in summary:  # a summary written before the verdict followed the motion
        flips, interval = summary["flips"], summary["flip_interval_s"]
        return f"nearest the {summary['nearest_axis']} axis: {'stable' if summary['stable'] else 'unstable'}" + (
            f", flips every {interval:.6f} s (predicted 2K/λ), {flips} seen" if interval else f", {flips} flips"
        )
    return motion_verdict(summary)


#: |separatrix margin| below which the verdict says the motion is close to changing its kind
NEAR_SEPARATRIX = 0.01

#: what a flip is, in one line (the report's and the summary's)
FLIP_MEANING = (
    "a flip is a sign change of ω along the intermediate axis, for a spin started nearest it: "
    "the axis turns over relative to L every 2K/λ"
)


def motion_verdict(summary: Mapping) -> str:
    """An asymmetric torque-free run's verdict from energy and momentum: the axis the polhode
    circles, the separatrix margin (D − I_mid)/I_mid (D = L²/2E), the cone, the polhode period,
    and the tennis-racket flips where they are meant (:mod:`meshtumble.dynamics.analysis`)."""
    nearest, encircled = summary["nearest_axis"], summary.get("encircled_axis")
    margin = summary.get("separatrix_margin")
    if margin is None:
        return "no spin: at rest"
    if encircled is None:
        return (
            f"on the separatrix (L²/2E = I_mid, margin {margin:.3g}): started nearest the {nearest} axis, "
            f"unstable, no polhode circles an axis{_flips(summary)}"
        )
    side = "above" if margin > 0 else "below"
    cone = (
        f"cones about the {encircled} axis (L²/2E {side} I_mid by {abs(margin):.4g} of it; the axis "
        f"{math.degrees(summary['cone_half_angle_min_rad']):.4g}°–{math.degrees(summary['cone_half_angle_rad']):.4g}° "
        f"from L"
    )
    period = summary.get("polhode_period_s")
    cone += f", polhode period {period:.6g} s)" if period else ", a steady spin)"
    if nearest == encircled:
        text = f"stable: {cone}"
    elif nearest == "intermediate":
        text = f"unstable about the intermediate axis, nearest L at the start: {cone}{_flips(summary)}"
    else:
        text = f"started nearest the {nearest} axis, but past the separatrix: {cone}"
    if abs(margin) < NEAR_SEPARATRIX:
        text += (
            f"; within {abs(margin):.2%} of the separatrix: a change of L²/2E that small "
            f"(a small push) changes the axis it circles"
        )
    return text


def _flips(summary: Mapping) -> str:
    interval, flips = summary.get("flip_interval_s"), summary.get("flips")
    return f"; flips every {interval:.6f} s (predicted 2K/λ), {flips} seen" if interval else ""


def torqued_verdict(summary: Mapping) -> str:
    """A torqued run's verdict: what acted, where the motion started and the axis it ends nearest to.

    Parameters
    ----------
    summary : mapping
        A torqued run's summary: ``torques`` (``models``, their settings), ``nearest_axis``,
        ``final_axis``, ``final_axis_rate_fraction``.
    """
    torques = summary["torques"]
    acting = []
    if "body_N_m" in torques:
        acting.append("body torque " + _vector(torques["body_N_m"], "N·m"))
    if "inertial_N_m" in torques:
        acting.append("inertial torque " + _vector(torques["inertial_N_m"], "N·m"))
    if "orbit_altitude_m" in torques:
        acting.append(
            f"gravity gradient at {torques['orbit_altitude_m'] / 1e3:.6g} km "
            f"(orbit period {torques['orbit_period_s']:.6g} s)"
        )
    if "damper_inertia_kg_m2" in torques:
        acting.append(
            f"damper J = {torques['damper_inertia_kg_m2']:.4g} kg·m², C = {torques['damper_damping_N_m_s']:.4g} N·m·s"
        )
    fraction = summary["final_axis_rate_fraction"]
    return (
        f"{'; '.join(acting)}: starts nearest the {summary['nearest_axis']} axis, ends nearest the "
        f"{summary['final_axis']} axis ({fraction:.4f} of |ω| about it)"
    )


def _vector(values, unit: str) -> str:
    return "(" + ", ".join(f"{v:.4g}" for v in values) + f") {unit}"


def human_summary(path: str | Path, summary: Mapping) -> str:
    """What ``meshtumble simulate`` prints of a run: its folder, method, verdict, energy and |L|.

    Parameters
    ----------
    path : str or Path
        The run folder.
    summary : mapping
        The run's summary (``summary.json``, with ``wall_s``).

    Returns
    -------
    str
        Five lines (a torqued run: its balances and work, and with a damper the energy dissipated),
        then the files the run folder holds, when it is there.
    """
    if summary.get("torques"):
        return "\n".join([_torqued_summary(path, summary), *files_line(path)])
    return "\n".join(
        [
            f"run folder      {path}",
            f"method          {summary['method']}, {summary['samples']} samples, {summary['duration_s']} s at "
            f"{summary['dt_s']} s, {summary['wall_s']:.3f} s wall",
            f"spin            {spin_verdict(summary)}",
            *(
                [f"flip            {FLIP_MEANING}"]
                if summary.get("flip_interval_s") and "separatrix_margin" in summary
                else []
            ),
            f"energy          {summary['energy_J']:.9g} J, max relative error {summary['max_rel_energy_error']:.2e}",
            f"|L|             {summary['angular_momentum_kg_m2_s']:.9g} kg·m²/s, max relative error "
            f"{summary['max_rel_momentum_error']:.2e}, "
            f"max drift of its direction {summary['max_momentum_angle_rad']:.2e} rad",
            *files_line(path),
        ]
    )


def files_line(path: str | Path) -> list[str]:
    """``files  config.toml, omega.csv, ..., tumble.mp4``: what the run folder holds, when it is
    there (a published run); nothing for a folder that is not."""
    folder = Path(path)
    if not folder.is_dir():
        return []
    return [f"files           {', '.join(sorted(p.name for p in folder.iterdir() if p.is_file()))}"]


def _torqued_summary(path: str | Path, summary: Mapping) -> str:
    lines = [
        f"run folder      {path}",
        f"method          {summary['method']}, {summary['samples']} samples, {summary['duration_s']} s at "
        f"{summary['dt_s']} s, {summary['wall_s']:.3f} s wall",
        f"motion          {torqued_verdict(summary)}",
        f"energy          {summary['energy_J']:.9g} J -> {summary['final_energy_J']:.9g} J, work of the torques "
        f"{summary['work_J']:.6g} J, max relative balance error {summary['max_rel_energy_balance_error']:.2e}",
        f"L (inertial)    |L| {summary['angular_momentum_kg_m2_s']:.9g} -> "
        f"{summary['final_angular_momentum_kg_m2_s']:.9g} kg·m²/s, max relative balance error "
        f"(L − L(0) − ∫τ dt) {summary['max_rel_momentum_balance_error']:.2e}",
    ]
    if "energy_dissipated_J" in summary:
        alone = summary["torques"].get("models") == ["damper"]
        kept = f"; part + damper L kept to {summary['max_rel_momentum_balance_error']:.2e} (relative)" if alone else ""
        lines.append(f"damper          dissipated {summary['energy_dissipated_J']:.6g} J{kept}")
    return "\n".join(lines)


def study_table(runs: Mapping[str, tuple[str | Path, Mapping]]) -> str:
    """The study's runs side by side; a symmetric part shows its free-precession rate Ω instead
    of a flip interval (and says that its axes in the equal-moment plane are arbitrary).

    Parameters
    ----------
    runs : mapping
        Spin axis → (run folder, run summary), in the order to show.

    Returns
    -------
    str
        The table, starting with an empty line.
    """
    lines = [
        "",
        f"  {'axis':<13} {'stable':<7} {'encircles':<9} {'margin':>10} {'flips':>5} {'flip interval':>15} "
        f"{'max rel. energy error':>22}  run folder",
    ]
    symmetries = set()
    for axis, (path, s) in runs.items():
        symmetry = s.get("symmetry", "asymmetric")
        symmetries.add(symmetry)
        if s["flip_interval_s"]:
            interval = f"{s['flip_interval_s']:.6f} s"
        elif symmetry == "axisymmetric":
            interval = f"Ω {s['precession_rate_rad_s']:.4g} rad/s"
        else:
            interval = "—"
        margin = s.get("separatrix_margin")
        lines.append(
            f"  {axis:<13} {'yes' if s['stable'] else 'no':<7} {s.get('encircled_axis') or '—':<9} "
            f"{'—' if margin is None else f'{margin:+.3g}':>10} {s['flips']:>5} {interval:>15} "
            f"{s['max_rel_energy_error']:>22.2e}  {path}"
        )
    lines.append(
        "  encircles: the axis the polhode circles (L²/2E above I_mid: max, below: min); "
        "margin (L²/2E − I_mid)/I_mid; " + FLIP_MEANING
    )
    if "axisymmetric" in symmetries:
        lines.append(
            "  axisymmetric part: free precession of ω about the symmetry axis at Ω (body frame) "
            "instead of flips; the two axes of the equal-moment plane are arbitrary"
        )
    elif "spherical" in symmetries:
        lines.append("  spherical part: every axis is principal, ω stays constant in the body frame, no flips")
    return "\n".join(lines)
