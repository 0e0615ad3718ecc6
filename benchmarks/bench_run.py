"""Where a plain run's time goes: ``simulate t-handle --duration 20`` whole-process against
``analyze t-handle`` whole-process, measured in the same run (issue 22 item 3).

Run: ``.venv/bin/python benchmarks/bench_run.py [--repeat 3]``.

Each variant drops one output (the recording, the glTF) so that its cost is the difference; the
Python start-up (``python -c pass``) and the import of the package are shown alongside. The goal
is the whole run within 2.5× the analysis; the script prints each ratio and ``met`` / ``NOT met``.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time

EXE = [sys.executable, "-m", "meshtumble"]
#: the goal: a whole run (every output) within this many times the analysis
GOAL = 2.5
#: the goal: a 4 s run with its video within this many times the analysis
VIDEO_GOAL = 4.0
#: frames of a 4 s video at 24 fps (both ends)
FRAMES = 97


def best_wall(argv: list[str], repeat: int) -> float:
    """The best whole-process wall time of ``argv`` over ``repeat`` runs, s."""
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        best = min(best, time.perf_counter() - start)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    repeat = parser.parse_args().repeat
    with tempfile.TemporaryDirectory() as out:
        run = [*EXE, "simulate", "t-handle", "--duration", "20", "--out", out]
        short = [*EXE, "simulate", "t-handle", "--duration", "4", "--out", out]
        times = {
            "python -c pass": best_wall([sys.executable, "-c", "pass"], repeat),
            "import meshtumble.cli": best_wall([sys.executable, "-c", "import meshtumble.cli"], repeat),
            "analyze t-handle": best_wall([*EXE, "analyze", "t-handle"], repeat),
            "simulate (every output)": best_wall(run, repeat),
            "simulate --no-record": best_wall([*run, "--no-record"], repeat),
            "simulate --no-gltf": best_wall([*run, "--no-gltf"], repeat),
            "simulate --no-record --no-gltf": best_wall([*run, "--no-record", "--no-gltf"], repeat),
            "simulate --duration 4": best_wall(short, repeat),
            "simulate --duration 4 --video": best_wall([*short, "--video"], repeat),
        }
    analysis = times["analyze t-handle"]
    for name, seconds in times.items():
        print(f"{name:<34} {seconds:7.3f} s   {seconds / analysis:5.2f}× analyze")
    whole = times["simulate (every output)"]
    print(f"recording (.rrd) costs              {whole - times['simulate --no-record']:7.3f} s")
    print(f"glTF (.glb) costs                   {whole - times['simulate --no-gltf']:7.3f} s")
    print(f"outputs beyond the analysis cost     {whole - analysis:7.3f} s")
    video = times["simulate --duration 4 --video"]
    print(f"video (4 s at 24 fps, {FRAMES} frames) costs  {video - times['simulate --duration 4']:7.3f} s")
    ratio = whole / analysis
    print(f"whole run / analyze = {ratio:.2f} (goal ≤ {GOAL}): {'met' if ratio <= GOAL else 'NOT met'}")
    ratio = video / analysis
    print(f"video run / analyze = {ratio:.2f} (goal ≤ {VIDEO_GOAL}): {'met' if ratio <= VIDEO_GOAL else 'NOT met'}")


if __name__ == "__main__":
    main()
