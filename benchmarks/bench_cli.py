"""End-to-end timings of the command line, each against a baseline measured in the same run.

Run: ``.venv/bin/python benchmarks/bench_cli.py [--repeat 3]``.

- ``meshtumble --help`` against ``python -c pass`` (the interpreter's own start-up); goal < 0.2 s.
- ``meshtumble simulate`` of the article's intermediate-axis case (20 s at 1 ms, 20,001 samples)
  with and without the recording; goals: < 3 s without it, and the recording adds ≤ 50 %.
- The recording of a 200 s run (200,001 samples): its write time inside the run (< 1 s) and size
  (< 15 MB), against the time of the same run's CSV files.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

EXE = [sys.executable, "-m", "meshtumble"]


def best_wall(argv: list[str], repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        subprocess.run(argv, check=True, stdout=subprocess.DEVNULL)
        best = min(best, time.perf_counter() - start)
    return best


def in_process_recording_cost(duration: float, repeat: int) -> tuple[float, float, float, int]:
    """(simulate s, CSV+plots+config s, recording s, recording bytes) for one run, best of ``repeat``."""
    from meshtumble.geometry import load_part
    from meshtumble.massprops import analyze
    from meshtumble.materials import find_material
    from meshtumble.options import RunOptions
    from meshtumble.record import RunRecord
    from meshtumble.recording import record_run
    from meshtumble.requests import OutputSpec
    from meshtumble.runs import simulate_part, timed
    from meshtumble.writers import RECORDING_FILE, publish_run

    analysis = analyze(load_part("t-handle"), find_material("titanium"))
    options = RunOptions(axis="intermediate", duration=duration).check()
    sim_s = files_s = record_s = float("inf")
    size = 0
    for _ in range(repeat):
        sim, wall = timed(simulate_part, analysis, options)
        sim_s = min(sim_s, wall)
        record = RunRecord.from_run(analysis, options, sim)
        with tempfile.TemporaryDirectory() as out:
            _, wall = timed(publish_run, record, OutputSpec(folder=out, record=False), wall=0.0)
            files_s = min(files_s, wall)
            path = Path(out) / RECORDING_FILE
            _, wall = timed(record_run, path, record, recording_id="bench")
            record_s = min(record_s, wall)
            size = path.stat().st_size
    return sim_s, files_s, record_s, size


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()

    python = best_wall([sys.executable, "-c", "pass"], 3 * args.repeat)
    help_s = best_wall([*EXE, "--help"], 3 * args.repeat)
    print(
        f"meshtumble --help        {help_s:.3f} s   python -c pass {python:.3f} s   "
        f"ratio {help_s / python:.2f}   goal < 0.2 s: {'met' if help_s < 0.2 else 'MISSED'}"
    )

    with tempfile.TemporaryDirectory() as out:
        common = [*EXE, "simulate", "t-handle", "--material", "titanium", "--axis", "intermediate", "--out", out]
        bare = best_wall([*common, "--no-record"], args.repeat)
        recorded = best_wall(common, args.repeat)
    print(f"simulate --no-record     {bare:.3f} s   goal < 3 s: {'met' if bare < 3 else 'MISSED'}")
    print(
        f"simulate (with .rrd)     {recorded:.3f} s   adds {100 * (recorded / bare - 1):.0f} % "
        f"(goal ≤ 50 %: {'met' if recorded <= 1.5 * bare else 'MISSED'})"
    )

    for duration in (20.0, 200.0):
        sim_s, files_s, record_s, size = in_process_recording_cost(duration, args.repeat)
        samples = int(round(duration / 1e-3)) + 1
        print(
            f"{samples:>7} samples: simulate {sim_s:.3f} s, CSV+plots+config {files_s:.3f} s, "
            f"recording {record_s:.3f} s ({record_s / files_s:.2f}× the files), {size / 1e6:.1f} MB"
        )
    print("(200k-sample goals: recording < 1 s and < 15 MB)")


if __name__ == "__main__":
    main()
