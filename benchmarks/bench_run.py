"""Where a plain run's time goes: ``simulate t-handle --duration 20`` whole-process against
``analyze t-handle`` whole-process, measured in the same run (issue 22 item 3).

Run: ``.venv/bin/python benchmarks/bench_run.py [--repeat 3]``.

Each variant drops one output (the recording, the glTF) so that its cost is the difference; the
Python start-up (``python -c pass``) and the import of the package are shown alongside; a 4 s
run with and without ``--video`` (97 frames at 24 fps) gives the video's cost. The goals: the
whole run within 2.5× the analysis, the 4 s run with its video within 4×; the script prints each
ratio and ``met`` / ``NOT met``, on the wall clock and on CPU time (user + system, ffmpeg
included), the steadier of the two on a shared machine.
"""

from __future__ import annotations

import argparse
import resource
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


def best_wall(argv: list[str], repeat: int) -> tuple[float, float]:
    """The best whole-process wall time and the best CPU time (user + system, with the children it
    waited for: ffmpeg) of ``argv`` over ``repeat`` runs, s."""
    best, best_cpu = float("inf"), float("inf")
    for _ in range(repeat):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        best = min(best, time.perf_counter() - start)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        best_cpu = min(best_cpu, after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return best, best_cpu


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
    for clock, index in (("wall", 0), ("CPU", 1)):
        report(clock, {name: pair[index] for name, pair in times.items()})
    print(f"video frames per second (CPU, in one process, 640×480): {frames_per_second():.1f}")


def frames_per_second() -> float:
    """The T-handle's 97 frames of a 4 s run drawn as ``simulate --video`` draws them (captioned, the
    clock with ω), not encoded: frames per CPU second."""
    import numpy as np

    from meshtumble import api
    from meshtumble.options import RunOptions
    from meshtumble.outputs.drawing import PART_COLOR
    from meshtumble.runs import simulate_part
    from meshtumble.video import _frames, decimated, sample_frame_times, slerp

    analysis = api.analyze("t-handle")
    options = RunOptions(duration=4.0).check()
    sim = simulate_part(analysis, options)
    times = sample_frame_times(0.0, 4.0, 24)
    vertices, faces, _ = decimated(analysis.part.vertices - analysis.properties.centroid, analysis.part.faces, 3000)
    momentum = np.tile(sim.angular_momentum_inertial[0], (len(times), 1))
    omega = np.column_stack([np.interp(times, sim.t, w) for w in sim.omega_part.T])
    start = time.process_time()
    q = slerp(sim.t, sim.q_part, times)
    caption = "t-handle (Titanium), intermediate axis"
    frames = _frames(
        vertices, faces, np.asarray(PART_COLOR), times, q, momentum, 640, 480, caption=caption, omega_frames=omega
    )
    count = sum(1 for _ in frames)
    return count / (time.process_time() - start)


def report(clock: str, times: dict[str, float]) -> None:
    """Print the table of ``times`` (s) and the goals, on the ``clock`` (wall or CPU)."""
    analysis = times["analyze t-handle"]
    print(f"--- {clock} time")
    for name, seconds in times.items():
        print(f"{name:<34} {seconds:7.3f} s   {seconds / analysis:5.2f}× analyze")
    whole = times["simulate (every output)"]
    print(f"recording (.rrd) costs              {whole - times['simulate --no-record']:7.3f} s")
    print(f"glTF (.glb) costs                   {whole - times['simulate --no-gltf']:7.3f} s")
    print(f"outputs beyond the analysis cost    {whole - analysis:7.3f} s")
    video = times["simulate --duration 4 --video"]
    print(f"video ({FRAMES} frames) costs            {video - times['simulate --duration 4']:7.3f} s")
    ratio = whole / analysis
    print(f"whole run / analyze = {ratio:.2f} (goal ≤ {GOAL}): {'met' if ratio <= GOAL else 'NOT met'}")
    ratio = video / analysis
    print(f"video run / analyze = {ratio:.2f} (goal ≤ {VIDEO_GOAL}): {'met' if ratio <= VIDEO_GOAL else 'NOT met'}")


if __name__ == "__main__":
    main()
