"""The corpus gives the same answers, to the bit, as before the speed work of issue 23.

``tests/data/corpus_unchanged.json`` holds what meshtumble computed at commit 48ff1ff (before the
speed work) for every file of ``tests/data/corpus``, ``tests/data/synthetic`` (a sphere whose poles are fans of
points 1e-15 mm apart, to be welded; ten hollow balls, nested bodies with cavities) and
``tests/data/step``, each loaded twice
(the default weld, and ``--weld-tol 1e-6``, which merges more): the whole ``analyze --json``
object (floats are written by ``repr``, which reads back to the same bits), the SHA-256 of the
checked part's vertices and faces (their order included), or, for a refused file, the refusal's
one line. It was written by ``python tests/test_corpus_unchanged.py --record`` at that commit, and
written again when issues 19–25 were merged (0.5.0), after checking that every number and both
mesh digests of every file were still those of 48ff1ff to the bit: what changed were the warnings
and notes those issues meant to change (crossings measured, routine repairs as notes, plausibility,
the B-rep overlap check) and one refusal that now gives a crack's rim distance. It was recorded once
more when PLY and OFF came to be read without trimesh (issue 23): the one file that changed is
``trimesh_comments.off``, whose quads are fanned in the file's order (trimesh put them in another),
so its triangles' order and its rounding noise moved (centroid 1e-20 m from 0, products 1e-29); every
other PLY and OFF file's numbers and digests stayed those of trimesh's reading to the bit. When glTF
came to be read without trimesh, one glTF file was added to the corpus (a ``data:`` URI, three
primitives in one node: bodies ``Cube``, ``Cube_1``, ``Cube_2``); its entries were recorded through
trimesh's reading, and the native reader gives the same to the bit.

This is a regression record, not a reference for correctness: that meshtumble's numbers are right
is held by ``tests/test_corpus.py``, which compares the same files at test time with two
independent programs, trimesh and MuJoCo (to 1e-9), and by ``tests/cad`` against closed forms.
Together: the numbers were right (against trimesh and MuJoCo) and have not moved by one bit, and
every refusal and warning is word for word the same.

The record holds for the libraries it was made with (numpy's LAPACK for the principal frame,
OpenCASCADE for the STEP tessellations; the glTF files were read through trimesh when it was made,
and the native glTF reader gives the same bits): a new
version of one of them that changes their own output by a bit fails this test on purpose; once the
difference is seen to be theirs (the failure names the first field that moved, in ulps), record again.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import sys
from pathlib import Path

import numpy as np
import pytest

DATA = Path(__file__).parent / "data"
RECORD = DATA / "corpus_unchanged.json"
DENSITY = 1000.0
#: the loads of each file: (key, weld_tol)
WELDS = (("default", None), ("weld-tol 1e-6", 1e-6))
CAD_SUFFIXES = (".step", ".stp", ".iges", ".igs", ".brep")


def corpus_files() -> list[tuple[str, str]]:
    """(path relative to tests/data, unit) of every corpus, synthetic and STEP file."""
    rows = []
    with open(DATA / "corpus" / "SOURCES.tsv") as stream:
        lines = [line.rstrip("\n").split("\t") for line in stream if line.strip() and not line.startswith("#")]
    header = lines[0]
    for fields in lines[1:]:
        row = dict(zip(header, fields))
        rows.append((f"corpus/{row['file']}", row["units"]))
    rows += [(f"synthetic/{p.name}", "mm") for p in sorted((DATA / "synthetic").glob("*.stl"))]
    rows += [(f"step/{p.name}", "") for p in sorted((DATA / "step").iterdir()) if p.suffix.lower() in CAD_SUFFIXES]
    return rows


def _digest(array: np.ndarray) -> str:
    array = np.ascontiguousarray(array)
    return hashlib.sha256(f"{array.dtype.str}{array.shape}".encode() + array.tobytes()).hexdigest()


def outcome(relative: str, units: str, weld_tol: float | None) -> dict:
    """What meshtumble makes of one file: its ``--json`` object and digests, or its refusal."""
    from meshtumble.errors import MeshtumbleError
    from meshtumble.massprops import analyze_part
    from meshtumble.materials import Material
    from meshtumble.requests import PartSpec

    path = str(DATA / relative)
    spec = PartSpec(source=path, units=units or None, weld_tol=weld_tol)
    try:
        analysis = analyze_part(spec, Material("test", DENSITY, "test"))
    except MeshtumbleError as exc:
        return {"refused": str(exc).replace(path, "<file>")}
    result = analysis.to_dict()
    result.pop("file")
    part = analysis.part
    result["vertices_sha256"] = _digest(part.vertices)
    result["faces_sha256"] = _digest(part.faces)
    # JSON has no NaN or infinity: keep them as text, everything else as it is
    return json.loads(json.dumps(result, default=str, allow_nan=True).replace("NaN", '"NaN"'))


def _cad_available() -> bool:
    """Whether the STEP files can be read (CI requires it: ``MESHTUMBLE_REQUIRE_CAD=1``)."""
    from meshtumble.cad import available

    return available() or os.environ.get("MESHTUMBLE_REQUIRE_CAD") == "1"


def cases() -> list:
    recorded = json.loads(RECORD.read_text()) if RECORD.exists() else {}
    out = []
    for relative, units in corpus_files():
        for key, weld_tol in WELDS:
            out.append(pytest.param(relative, units, key, weld_tol, recorded, id=f"{relative}[{key}]"))
    return out


def test_record_covers_the_corpus():
    """The record has every file of the corpus and every load of it, and nothing else."""
    recorded = json.loads(RECORD.read_text())
    wanted = {f"{relative}[{key}]" for relative, _ in corpus_files() for key, _ in WELDS}
    assert set(recorded) == wanted
    refused = [k for k, v in recorded.items() if "refused" in v]
    assert 8 <= len(refused) < len(recorded) // 2, refused  # both kinds are held


@pytest.mark.parametrize(("relative", "units", "key", "weld_tol", "recorded"), cases())
def test_same_answer_to_the_bit(relative, units, key, weld_tol, recorded):
    """Every number, warning, refusal and the checked mesh itself are those of commit 48ff1ff."""
    if relative.lower().endswith(CAD_SUFFIXES) and not _cad_available():
        pytest.skip("OpenCASCADE (the cad extra) is not installed")
    expected = recorded[f"{relative}[{key}]"]
    got = outcome(relative, units, weld_tol)
    assert got == expected, _first_difference(expected, got)


def _first_difference(expected, got, where: str = "") -> str:
    """Where two JSON values first differ, for the failure message."""
    if isinstance(expected, dict) and isinstance(got, dict):
        for k in sorted(set(expected) | set(got)):
            if expected.get(k, "<missing>") != got.get(k, "<missing>"):
                return _first_difference(expected.get(k, "<missing>"), got.get(k, "<missing>"), f"{where}.{k}")
    if isinstance(expected, list) and isinstance(got, list) and len(expected) == len(got):
        for i, (a, b) in enumerate(zip(expected, got)):
            if a != b:
                return _first_difference(a, b, f"{where}[{i}]")
    if isinstance(expected, float) and isinstance(got, float):
        ulps = (got - expected) / math.ulp(expected) if expected else float("inf")
        return f"{where}: {expected!r} -> {got!r} ({ulps:+.0f} ulp)"
    return f"{where}: {expected!r} -> {got!r}"


def record() -> None:
    """Write the record from the meshtumble now installed (done once, at commit 48ff1ff)."""
    out = {}
    for relative, units in corpus_files():
        if relative.lower().endswith(CAD_SUFFIXES) and not _cad_available():
            raise SystemExit("the record needs the cad extra (OpenCASCADE)")
        for key, weld_tol in WELDS:
            out[f"{relative}[{key}]"] = outcome(relative, units, weld_tol)
    RECORD.write_text(json.dumps(out, indent=1, sort_keys=True, ensure_ascii=False) + "\n")
    print(f"wrote {len(out)} outcomes to {RECORD}")


if __name__ == "__main__":
    if sys.argv[1:] == ["--record"]:
        record()
    else:
        raise SystemExit(__doc__)
