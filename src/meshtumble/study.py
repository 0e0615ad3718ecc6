"""The article's study as a stage: several runs of one part and their combined recording, all or nothing."""

from __future__ import annotations

import shutil
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

from . import runs
from .massprops import Analysis
from .outputs import RunFolder, run_folder_name, uninterrupted
from .record import run_name
from .requests import OutputSpec
from .writers import RECORDING_FILE, WRITERS

if TYPE_CHECKING:  # the request's type, named in annotations only: stages do not import options
    from .options import RunOptions

#: the label of the study's folder holding the combined recording
STUDY_LABEL = "study"


@dataclass(frozen=True)
class StudyResult:
    """The published study.

    Attributes
    ----------
    runs : dict of str to meshtumble.runs.RunResult
        One published run per key of the options, in their order.
    combined : pathlib.Path or None
        The recording holding every run side by side (None when recordings are not written).
    """

    runs: dict[str, runs.RunResult]
    combined: Path | None


def run_study(
    analysis: Analysis,
    options: Mapping[str, RunOptions],
    output: OutputSpec,
    *,
    default_material=None,
    material_map: str | None = None,
) -> StudyResult:
    """Run and publish each of ``options`` (e.g. ``{"min": ..., "max": ..., "intermediate": ...}``).

    Each run gets its own folder (:func:`meshtumble.runs.run_part`); if the recording writer is
    selected, a folder ``<part>_study_<time>`` holds one recording of all runs side by side, each
    named ``"<key> axis"``. All or nothing: if one step fails (a full disk, SIGTERM), the folders
    this study already published are removed too.

    Parameters
    ----------
    analysis : meshtumble.massprops.Analysis
        The part and its mass properties.
    options : mapping of str to meshtumble.options.RunOptions
        Checked options of each run, by key.
    output : meshtumble.requests.OutputSpec
        The folder the run folders are made in, and what is written.
    default_material : meshtumble.materials.Material, optional
        For an assembly, the material of its parts that name none (:func:`meshtumble.runs.run_part`).
    material_map : str, optional
        For a scene file read as an assembly, the ``--material-map`` text (likewise).

    Returns
    -------
    StudyResult
    """
    results: dict[str, runs.RunResult] = {}
    published: list[Path] = []
    try:
        for key, opts in options.items():
            result = runs.run_part(analysis, opts, output, default_material=default_material, material_map=material_map)
            published.append(result.path)
            results[key] = result
        combined = None
        if WRITERS["recording"].selected(output):
            combined = _combined_recording(analysis, results, output)
            published.append(combined.parent)
    except BaseException:
        with uninterrupted():
            for path in published:
                shutil.rmtree(path, ignore_errors=True)
        raise
    return StudyResult(runs=results, combined=combined)


def _combined_recording(analysis: Analysis, results: Mapping[str, runs.RunResult], output: OutputSpec) -> Path:
    """Publish the study folder with every run's record side by side in one recording."""
    from .recording import write_combined_recording

    records = [replace(result.record, name=f"{key} axis") for key, result in results.items()]
    with RunFolder(output.folder, run_folder_name(run_name(analysis), STUDY_LABEL)) as folder:
        write_combined_recording(folder.tmp / RECORDING_FILE, records, recording_id=folder.name)
    return folder.path / RECORDING_FILE
