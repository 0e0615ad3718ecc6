"""meshtumble.requests: the typed requests and the defaults the command line and the stages share."""

from __future__ import annotations

import dataclasses
import subprocess
import sys

import pytest

from meshtumble.names import PRINCIPAL_NAMES
from meshtumble.requests import DEFAULT_PART, STUDY_AXES, STUDY_MATERIAL, OutputSpec, PartSpec


def test_part_spec_defaults_to_the_built_in_part():
    assert PartSpec() == PartSpec(source=DEFAULT_PART, units=None, segments=None, weld_tol=None, union=False)


def test_the_default_part_is_a_registered_shape_and_loads():
    from meshtumble.massprops import analyze_part
    from meshtumble.materials import find_material
    from meshtumble.shapes import SHAPES

    assert DEFAULT_PART in SHAPES
    analysis = analyze_part(PartSpec(segments=16), find_material(STUDY_MATERIAL))
    assert analysis.part.name == DEFAULT_PART and analysis.part.segments == 16 and analysis.part.units == "mm"


def test_output_spec_defaults_are_the_command_lines():
    assert OutputSpec() == OutputSpec(folder="outputs", record=True, video=False, plot_format="png")


def test_requests_are_frozen():
    for request in (PartSpec(), OutputSpec()):
        with pytest.raises(dataclasses.FrozenInstanceError):
            request.source = "x"  # type: ignore[misc]


def test_the_study_runs_each_principal_axis_once_in_a_known_material():
    from meshtumble.materials import find_material

    assert sorted(STUDY_AXES) == sorted(PRINCIPAL_NAMES) and len(set(STUDY_AXES)) == 3
    assert find_material(STUDY_MATERIAL).density == 4510.0  # Inventor's titanium: the article's values


def test_requests_are_import_light():
    code = "import sys, meshtumble.requests; sys.exit('numpy' in sys.modules)"
    assert subprocess.run([sys.executable, "-c", code]).returncode == 0
