"""meshtumble.recording.layout: the entity paths of one run and of a combined recording, the views of
the blueprint on them, and its time panel on the ``sim_time`` timeline (read back with rerun's reader)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from rrdfiles import blueprint_columns, blueprint_views, entity_paths, read_chunks, read_column, uniform_spin

from meshtumble.recording import write_combined_recording, write_recording
from meshtumble.recording.layout import RunViews, entity_name, part_paths

#: what one run logs, by hand: the scene, the part (mesh, principal axes, polhode, attitude and ω), L, the plots
ONE_RUN = {
    "/world",
    "/world/body",
    "/world/body/mesh",
    "/world/body/principal_axes",
    "/world/body/principal_axes/labels",
    "/world/body/polhode",
    "/world/angular_momentum",
    "/plots/energy",
    "/plots/momentum",
    "/plots/errors",
    "/plots/errors_log10",
}


def _run(name, energy, momentum, omega, errors, t=(0.0, 10.0)):
    return SimpleNamespace(
        name=name, energy=np.array(energy), angular_momentum_norm=np.array(momentum), omega_part=np.array(omega),
        rel_energy_error=np.array(errors[0]), rel_momentum_error=np.array(errors[1]), t=np.array(t),
    )  # fmt: skip


def test_the_views_of_one_run_and_their_plot_ranges():
    run = _run("box", [0.5, 2.0, -3.0], [1.0, 1.0], [[0.0, 4.0, -0.1], [2.0, 0.0, 0.1]], ([1e-15, -3e-9], [0.0, 2e-16]))
    views = RunViews.under("world/a", "plots/a", run)
    assert (views.label, views.world, views.omega) == ("box", "world/a", "world/a/body")
    assert (views.energy, views.angular_momentum_norm, views.errors, views.errors_log10) == (
        "plots/a/energy",
        "plots/a/momentum",
        "plots/a/errors",
        "plots/a/errors_log10",
    )
    # from 0 to 1.5 × the peak of |value|: 1.5 × 3 and 1.5 × 1; ω from -0.1 to 4 and 8 % of that beyond
    assert (views.energy_top, views.momentum_top) == (4.5, 1.5)
    assert views.omega_range == pytest.approx((-0.1 - 0.328, 4.0 + 0.328))
    # log₁₀ 3e-9 = -8.52: the errors' plot tops at half a decade above, rounded up: -8
    assert views.errors_top == -8.0
    # the time axis: the run, 2 % before and 5 % after (its last label not cut)
    assert views.time_range == pytest.approx((-0.2, 10.5))
    still = _run("still", np.zeros(3), np.zeros(3), np.zeros((2, 3)), (np.zeros(2), np.zeros(2)))
    still_views = RunViews.under("w", "p", still)
    assert (still_views.energy_top, still_views.momentum_top, still_views.omega_range) == (1.0, 1.0, (-1.0, 1.0))
    assert still_views.errors_top == -13.0  # exact: the floor's decades up to 10⁻¹³


def test_the_blueprint_declares_every_plots_range_and_the_errors_on_a_log_scale(tmp_path):
    """Read back from the file: each time series has its y range (ω's curves and 0 with 8 % margins, the errors
    from the floor 10⁻¹⁷ in log₁₀) and the time axis the run's span with its margins."""
    spin = uniform_spin(n=50)
    path = write_recording(tmp_path / "tumble.rrd", recording_id="ranges", name="box", **spin)
    origins = blueprint_columns(path, "ViewBlueprint:space_origin")
    ranges = blueprint_columns(path, "ScalarAxis:range")
    times = blueprint_columns(path, "TimeAxis:view_range")
    by_origin = {origins[view][0]: view for view in origins}
    y = {origin: ranges[f"{view}/ScalarAxis"][0] for origin, view in by_origin.items() if origin != "/world"}
    low, high = min(0.0, spin["omega_part"].min()), max(0.0, spin["omega_part"].max())
    pad = 0.08 * (high - low)
    assert y["world/body"] == pytest.approx([low - pad, high + pad])
    assert y["plots/energy"] == pytest.approx([0.0, 1.5 * np.abs(spin["energy"]).max()])
    assert y["plots/errors_log10"][0] == -17.5 and -13.0 <= y["plots/errors_log10"][1] <= 0.0
    for origin, view in by_origin.items():
        if origin != "/world":
            (span,) = times[f"{view}/TimeAxis"]
            assert span["start"] < 0 < spin["t"][-1] * 1e9 < span["end"]  # ns
    _, logged = read_column(path, "/plots/errors_log10", "Scalars:scalars")
    expected = np.column_stack([spin["rel_energy_error"], spin["rel_momentum_error"]])
    np.testing.assert_allclose(logged, np.log10(np.maximum(np.abs(expected), 1e-17)), rtol=1e-6)


@pytest.mark.parametrize(
    "name, segment",
    [("min axis", "min_axis"), ("t-handle_2", "t-handle_2"), ("a / b (c)", "a_b_c"), ("零件", "run"), ("", "run")],
)
def test_a_run_name_becomes_one_safe_entity_path_segment(name, segment):
    assert entity_name(name) == segment


def test_a_recording_of_one_run_has_its_entities_and_views_on_sim_time(tmp_path):
    path = write_recording(tmp_path / "tumble.rrd", recording_id="one", name="box", **uniform_spin(n=50))
    assert entity_paths(path) == ONE_RUN
    assert blueprint_views(path) == [
        ("3D", "/world", "tumbling"),
        ("TimeSeries", "plots/energy", "kinetic energy (J)"),
        ("TimeSeries", "plots/errors_log10", "relative errors, log₁₀ |error| (−12 = 10⁻¹²)"),
        ("TimeSeries", "plots/momentum", "|L| (kg·m²/s)"),
        ("TimeSeries", "world/body", "ω body (rad/s)"),
    ]
    assert list(blueprint_columns(path, "TimePanelBlueprint:timeline").values()) == [["sim_time"]]
    for entity in ("/world/body", "/plots/energy", "/plots/errors", "/world/angular_momentum"):
        chunks = read_chunks(path, entity, None, static=False)
        assert chunks and all("sim_time" in chunk.to_record_batch().schema.names for chunk in chunks)


def test_a_combined_recording_puts_each_run_under_its_own_name(tmp_path):
    names = ["min axis", "max axis"]
    runs = [dict(uniform_spin(n=50, seed=i), name=name) for i, name in enumerate(names)]
    path = write_combined_recording(tmp_path / "tumble.rrd", runs, recording_id="combined")
    expected = {"/world"}
    for key in ("min_axis", "max_axis"):
        expected |= {
            f"/world/{key}",
            f"/world/{key}/label",
            f"/world/{key}/body",
            f"/world/{key}/body/mesh",
            f"/world/{key}/body/principal_axes",
            f"/world/{key}/body/polhode",
            f"/world/{key}/angular_momentum",
            f"/plots/{key}/energy",
            f"/plots/{key}/momentum",
            f"/plots/{key}/errors",
            f"/plots/{key}/errors_log10",
        }
    assert entity_paths(path) == expected
    # one 3D view of the whole scene; side by side each run shows ω and its errors, named after it
    assert blueprint_views(path) == [
        ("3D", "/world", "tumbling"),
        ("TimeSeries", "plots/max_axis/errors_log10", "relative errors, log₁₀ |error| (−12 = 10⁻¹²) — max axis"),
        ("TimeSeries", "plots/min_axis/errors_log10", "relative errors, log₁₀ |error| (−12 = 10⁻¹²) — min axis"),
        ("TimeSeries", "world/max_axis/body", "ω body (rad/s) — max axis"),
        ("TimeSeries", "world/min_axis/body", "ω body (rad/s) — min axis"),
    ]
    assert list(blueprint_columns(path, "TimePanelBlueprint:timeline").values()) == [["sim_time"]]


def test_an_assemblys_parts_are_entities_under_the_body_named_safely():
    run = SimpleNamespace(parts=[SimpleNamespace(name="body"), SimpleNamespace(name="insert #1")])
    assert part_paths("world/body", run) == ["world/body/parts/body", "world/body/parts/insert_1"]
    # names that become the same once made safe are told apart in part order (found by a hostile try-out:
    # two Japanese names both became 'run' and simulate ended in a traceback)
    clash = SimpleNamespace(parts=[SimpleNamespace(name=n) for n in ("a b", "a_b", "ボディ", "ナット", "a/b")])
    assert part_paths("world/body", clash) == [
        "world/body/parts/a_b",
        "world/body/parts/a_b_2",
        "world/body/parts/run",
        "world/body/parts/run_2",
        "world/body/parts/a_b_3",
    ]


def test_one_runs_3d_view_looks_at_the_centroid_from_the_videos_side(tmp_path):
    """The eye at 3.6 part radii along the video's view direction, looking at the centroid, Z up."""
    from meshtumble.outputs.drawing import part_radius
    from meshtumble.videoframes import view_direction

    spin = uniform_spin(n=20)
    path = write_recording(tmp_path / "tumble.rrd", recording_id="eye", name="box", **spin)
    (position,) = blueprint_columns(path, "EyeControls3D:position").values()
    (target,) = blueprint_columns(path, "EyeControls3D:look_target").values()
    np.testing.assert_allclose(position[0], 3.6 * part_radius(spin["vertices"]) * view_direction(), rtol=1e-6)
    assert target[0] == [0.0, 0.0, 0.0]
