"""meshtumble.recording.layout: the entity paths of one run and of a combined recording, the views of
the blueprint on them, and its time panel on the ``sim_time`` timeline (read back with rerun's reader)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from rrdfiles import blueprint_columns, blueprint_views, entity_paths, read_chunks, uniform_spin

from meshtumble.recording import write_combined_recording, write_recording
from meshtumble.recording.layout import RunViews, entity_name, part_paths

#: what one run logs, by hand: the scene, the part (mesh, principal axes, polhode, attitude and ω), L, the plots
ONE_RUN = {
    "/world",
    "/world/body",
    "/world/body/mesh",
    "/world/body/principal_axes",
    "/world/body/polhode",
    "/world/angular_momentum",
    "/plots/energy",
    "/plots/momentum",
    "/plots/errors",
}


def test_the_views_of_one_run_and_their_plot_ranges():
    run = SimpleNamespace(name="box", energy=np.array([0.5, 2.0, -3.0]), angular_momentum_norm=np.array([1.0, 1.0]))
    views = RunViews.under("world/a", "plots/a", run)
    assert (views.label, views.world, views.omega) == ("box", "world/a", "world/a/body")
    assert (views.energy, views.angular_momentum_norm, views.errors) == (
        "plots/a/energy",
        "plots/a/momentum",
        "plots/a/errors",
    )
    # from 0 to 1.5 × the peak of |value|: 1.5 × 3 and 1.5 × 1
    assert (views.energy_top, views.momentum_top) == (4.5, 1.5)
    still = SimpleNamespace(name="still", energy=np.zeros(3), angular_momentum_norm=np.zeros(3))
    assert (RunViews.under("w", "p", still).energy_top, RunViews.under("w", "p", still).momentum_top) == (1.0, 1.0)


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
        ("TimeSeries", "plots/errors", "relative errors"),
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
        }
    assert entity_paths(path) == expected
    # one 3D view of the whole scene; side by side each run shows ω and its errors, named after it
    assert blueprint_views(path) == [
        ("3D", "/world", "tumbling"),
        ("TimeSeries", "plots/max_axis/errors", "relative errors — max axis"),
        ("TimeSeries", "plots/min_axis/errors", "relative errors — min axis"),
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
