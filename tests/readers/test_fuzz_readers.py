"""Fuzzing every reader with mutated real files (issue 20, item 4): truncated, bytes flipped,
indices out of range, counts made huge. Each mutated file goes through ``meshtumble analyze``
(``main(argv)``), which must end in exit 0 (read, checked and integrated) or exit 2 with one line
on stderr naming the file: never a traceback, never a hang, within bounded memory.

The mutations are drawn from ``numpy.random.default_rng(seed)`` with a fixed seed per case, so
every run tries the same files. :data:`CASES` of them run in CI, shared among the readers; the
environment variable ``MESHTUMBLE_READER_FUZZ_CASES`` asks for more (the README's longer run uses
10 000).

The cases run in one worker process (meshtumble imported once) with an address-space limit
(``RLIMIT_AS``); each case has :data:`TIME_LIMIT_S` (``SIGALRM``) before it counts as a hang, a
limit far above what any case takes (they take milliseconds), so no result depends on timing. The
worker's peak resident memory is reported and held to :data:`RSS_LIMIT`.
"""

from __future__ import annotations

import functools
import io
import json
import os
import re
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

TESTS = Path(__file__).resolve().parents[1]
DATA = TESTS / "data"
#: mutations in all in CI (shared among the readers); MESHTUMBLE_READER_FUZZ_CASES overrides
CASES = int(os.environ.get("MESHTUMBLE_READER_FUZZ_CASES", "320"))
#: address-space limit of the worker, and the peak resident memory it may reach
MEMORY_LIMIT = 6 << 30
RSS_LIMIT = 3 << 30
#: seconds a case may take before it counts as a hang
TIME_LIMIT_S = 60

#: a sound .gltf with its buffers: readers/cube.glb converted by trimesh when first needed
CONVERTED = "converted/cube.gltf"

#: reader -> the real files it is fuzzed from (each one read cleanly by meshtumble or refused)
SEEDS = {
    "stl-binary": ["readers/unit_cube.STL", "corpus/ur5e_wrist3.stl"],
    "stl-ascii": ["readers/multibody.stl", "corpus/trimesh_soup.stl"],
    "obj": ["readers/negative_indices.obj", "corpus/manifold_Offset3.obj", "corpus/mujoco_mesh1.obj"],
    "ply": ["corpus/assimp_cube_binary.ply", "corpus/draco_test_pos_color_ascii.ply"],
    "off": ["corpus/trimesh_comments.off"],
    "glb": ["readers/cube.glb"],
    "gltf": ["readers/IndexOutOfRange.gltf", CONVERTED, "corpus/trimesh_rgb_cube_with_primitives.gltf"],
    "3mf": ["corpus/assimp_production_components.3mf", "readers/3mf_conformance/MUSTPASS_Chapter4.2_Components.3mf"],
}
KINDS = ("truncate", "flip", "indices", "counts")
#: what an index or a count becomes
HUGE = [b"0", b"-1", b"-99999999", b"65535", b"4294967295", b"4294967296", b"99999999999999999999", b"1e308"]

WORKER = r"""
import io, json, resource, signal, sys, traceback
limit = int(sys.argv[1])
resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
import meshtumble.cli, meshtumble.massprops, meshtumble.geometry, meshtumble.report
from meshtumble.cli import main
class Hang(Exception):
    pass
def alarm(signum, frame):
    raise Hang()
signal.signal(signal.SIGALRM, alarm)
print(json.dumps({"ready": True}), flush=True)
for line in sys.stdin:
    case = json.loads(line)
    out, err = io.StringIO(), io.StringIO()
    saved = sys.stdout, sys.stderr
    crash, code = None, None
    signal.alarm(case["time_limit"])
    try:
        sys.stdout, sys.stderr = out, err
        code = main(["analyze", case["path"], "--material", "steel"])
    except Hang:
        crash = "hang: more than %d s" % case["time_limit"]
    except BaseException:
        crash = traceback.format_exc()
    finally:
        signal.alarm(0)
        sys.stdout, sys.stderr = saved
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    print(json.dumps({"code": code, "err": err.getvalue(), "crash": crash, "rss": rss}), flush=True)
"""


def _integers(data: bytes, within: int | None = None) -> list[re.Match]:
    return [m for m in re.finditer(rb"(?<![\w.])-?\d+(?![\w.])", data) if within is None or m.start() < within]


def _replace(data: bytes, match: re.Match, value: bytes) -> bytes:
    return data[: match.start()] + value + data[match.end() :]


def mutate(data: bytes, kind: str, rng: np.random.Generator, text: bool) -> bytes:
    """``data`` mutated by ``kind``: truncated, 1 to 8 bytes flipped, an index (any integer of a
    text file; four bytes of a binary one) made out of range, or a count near the start made huge."""
    if kind == "truncate" or len(data) < 8:
        return data[: int(rng.integers(0, max(len(data), 1)))]
    if kind == "flip":
        mutated = bytearray(data)
        for at in rng.integers(0, len(data), size=int(rng.integers(1, 9))):
            mutated[at] ^= int(rng.integers(1, 256))
        return bytes(mutated)
    if text:
        found = _integers(data, 512 if kind == "counts" else None) or _integers(data)
        if not found:
            return data[:-1]
        return _replace(data, found[int(rng.integers(0, len(found)))], HUGE[int(rng.integers(0, len(HUGE)))])
    mutated = bytearray(data)
    if kind == "counts":  # a length or count field near the start (STL's at 80, GLB's chunk lengths, PLY's)
        at = int(rng.choice([80, 8, 12, 20] if len(data) > 84 else [0]))
    else:
        at = int(rng.integers(0, max(len(data) - 4, 1))) & ~3
    mutated[at : at + 4] = bytes(rng.choice([b"\xff\xff\xff\xff", b"\xff\xff\xff\x7f", b"\x00\x00\x00\x80"]))
    return bytes(mutated)


def _is_text(data: bytes) -> bool:
    return b"\0" not in data[:4096]


def make_case(reader: str, seed_file: Path, kind: str, seed: int, folder: Path) -> Path:
    """Write the mutated file (with what it refers to) into ``folder``; return the file to analyze."""
    rng = np.random.default_rng(seed)
    folder.mkdir(parents=True)
    if reader == "3mf" and rng.random() < 0.75:  # mutate the model inside, keep the zip sound
        with zipfile.ZipFile(seed_file) as archive:
            members = {info.filename: archive.read(info) for info in archive.infolist()}
        models = sorted(name for name in members if name.lower().endswith(".model"))
        target = models[int(rng.integers(0, len(models)))]
        members[target] = mutate(members[target], kind, rng, text=True)
        buffer = io.BytesIO()
        with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as archive:
            for name, content in members.items():
                archive.writestr(name, content)
        path = folder / seed_file.name
        path.write_bytes(buffer.getvalue())
        return path
    if reader == "gltf":  # the JSON or one of its buffers
        buffers = sorted(seed_file.parent.glob(f"{seed_file.stem.split('.')[0]}*.bin"))
        buffers = buffers or sorted(seed_file.parent.glob("gltf_buffer_*.bin"))
        victim = seed_file if rng.random() < 0.6 or not buffers else buffers[int(rng.integers(0, len(buffers)))]
        for source in [seed_file, *buffers]:
            data = source.read_bytes()
            (folder / source.name).write_bytes(
                mutate(data, kind, rng, text=source == seed_file) if source == victim else data
            )
        return folder / seed_file.name
    data = seed_file.read_bytes()
    path = folder / seed_file.name
    path.write_bytes(mutate(data, kind, rng, text=_is_text(data)))
    return path


def seed_path(name: str) -> Path:
    """The seed file ``name`` (under ``tests/data``, or :data:`CONVERTED`, made once)."""
    if name != CONVERTED:
        return DATA / name
    return Path(_converted_folder()) / "cube.gltf"


@functools.cache
def _converted_folder() -> str:
    import tempfile

    import trimesh

    folder = tempfile.mkdtemp(prefix="meshtumble-fuzz-seeds-")
    for name, data in trimesh.load(str(DATA / "readers" / "cube.glb")).export(file_type="gltf").items():
        (Path(folder) / ("cube.gltf" if name == "model.gltf" else name)).write_bytes(data)
    return folder


def cases_of(reader: str) -> list[tuple[str, Path, str, int]]:
    """The (reader, seed file, kind, seed) of this reader's share of :data:`CASES`."""
    count = max(1, CASES // len(SEEDS))
    files = [seed_path(name) for name in SEEDS[reader]]
    base = sorted(SEEDS).index(reader) * 1_000_003
    return [(reader, files[i % len(files)], KINDS[(i // len(files)) % len(KINDS)], base + i) for i in range(count)]


@pytest.fixture(scope="module")
def worker():
    process = subprocess.Popen(
        [sys.executable, "-c", WORKER, str(MEMORY_LIMIT)],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        text=True,
        cwd=str(TESTS),
    )
    assert process.stdout is not None and process.stdin is not None
    assert json.loads(process.stdout.readline()) == {"ready": True}

    def run(path: Path) -> dict:
        process.stdin.write(json.dumps({"path": str(path), "time_limit": TIME_LIMIT_S}) + "\n")
        process.stdin.flush()
        line = process.stdout.readline()
        assert line, f"the worker died on {path}"
        return json.loads(line)

    yield run
    process.stdin.close()
    process.wait(timeout=60)


def test_every_seed_file_is_read_or_refused_cleanly(worker):
    """The unmutated seeds themselves: each ends in 0 or a one-line 2 (some are refused as they are)."""
    for files in SEEDS.values():
        for name in files:
            result = worker(seed_path(name))
            assert result["crash"] is None and result["code"] in (0, 2), (name, result)
    assert worker(seed_path(CONVERTED))["code"] == 0  # the converted glTF is sound


@pytest.mark.parametrize("reader", sorted(SEEDS))
def test_mutated_files_never_crash_hang_or_exhaust_memory(worker, tmp_path, reader):
    failures = []
    outcomes = {0: 0, 2: 0}
    for reader_name, seed_file, kind, seed in cases_of(reader):
        path = make_case(reader_name, seed_file, kind, seed, tmp_path / f"case{seed}")
        result = worker(path)
        ok = result["crash"] is None and result["code"] in (0, 2)
        if ok and result["code"] == 2:
            lines = result["err"].splitlines()
            ok = len(lines) == 1 and str(path) in lines[0] and "Traceback" not in lines[0]
        if not ok:
            failures.append((seed_file.name, kind, seed, result))
        else:
            outcomes[result["code"]] += 1
        assert result["rss"] < RSS_LIMIT, (seed_file.name, kind, seed, result["rss"])
    assert not failures, failures[:3]
    assert outcomes[2] > 0  # the mutations do reach the readers' refusals
