"""Fuzzing the command line: hostile argv for every subcommand, each run in a child process.

Every case must end in exit 0 with valid outputs, or exit 2 with exactly one line on stderr;
never a traceback, never a file left behind by a refusal or a temporary of any kind, within a
memory limit (``RLIMIT_AS`` on the child) and a time limit.

Speed: one worker process imports meshtumble and its libraries once, with the memory limit
set, and forks a fresh child per case (``main(argv)`` in a clean process, its stdout and stderr
in files, SIGALRM as the time limit); ``os.wait4`` gives the child's peak memory. Hypothesis is
derandomised, so CI runs the same cases every time.
"""

from __future__ import annotations

import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

ROOT = Path(__file__).resolve().parents[2]
#: address-space limit of every child, and the time one case may take
MEMORY_LIMIT = 6 << 30
TIME_LIMIT_S = 40
#: peak resident memory a case may reach
RSS_LIMIT = 3 << 30

WORKER = r"""
import json, os, signal, sys, time, traceback
import numpy, scipy.integrate, scipy.special, matplotlib
matplotlib.use("Agg")
import matplotlib.figure, matplotlib.backends.backend_agg
import trimesh, rerun, rerun.blueprint
import meshtumble.cli, meshtumble.geometry, meshtumble.massprops, meshtumble.dynamics
import meshtumble.runs, meshtumble.recording, meshtumble.video, meshtumble.compare, meshtumble.report
for name in meshtumble.cli.SUBCOMMANDS:
    meshtumble.cli._load(name)
from meshtumble.cli import main

print(json.dumps({"ready": True}), flush=True)
for line in sys.stdin:
    case = json.loads(line)
    start = time.monotonic()
    pid = os.fork()
    if pid == 0:
        code = 99
        try:
            os.chdir(case["cwd"])
            for fd, name in ((1, "stdout"), (2, "stderr")):
                target = os.open(case[name], os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
                os.dup2(target, fd)
                os.close(target)
            devnull = os.open(os.devnull, os.O_RDONLY)
            os.dup2(devnull, 0)
            signal.alarm(case["timeout"])
            code = main(case["argv"])
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else 1
        except BaseException:
            traceback.print_exc()
            code = 99
        finally:
            try:
                sys.stdout.flush()
                sys.stderr.flush()
            finally:
                os._exit(code if isinstance(code, int) and 0 <= code < 256 else 98)
    _, status, usage = os.wait4(pid, 0)
    print(json.dumps({"status": os.waitstatus_to_exitcode(status), "maxrss": usage.ru_maxrss * 1024,
                      "wall": time.monotonic() - start}), flush=True)
"""


def _limit_memory():
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))


class Worker:
    def __init__(self):
        env = {**os.environ, "MPLBACKEND": "Agg", "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}
        env.pop("DISPLAY", None)
        env.pop("WAYLAND_DISPLAY", None)
        self.process = subprocess.Popen(
            [sys.executable, "-c", WORKER],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
            env=env,
            preexec_fn=_limit_memory,
        )
        ready = self.process.stdout.readline()
        assert json.loads(ready) == {"ready": True}, ready

    def run(self, argv: list[str], cwd: Path) -> dict:
        logs = Path(tempfile.mkdtemp(prefix="fuzz-logs-"))
        try:
            case = {
                "argv": argv,
                "cwd": str(cwd),
                "stdout": str(logs / "out"),
                "stderr": str(logs / "err"),
                "timeout": TIME_LIMIT_S,
            }
            self.process.stdin.write(json.dumps(case) + "\n")
            self.process.stdin.flush()
            reply = json.loads(self.process.stdout.readline())
            reply["stdout"] = (logs / "out").read_text(errors="replace")
            reply["stderr"] = (logs / "err").read_text(errors="replace")
            return reply
        finally:
            shutil.rmtree(logs, ignore_errors=True)

    def close(self):
        self.process.stdin.close()
        try:
            self.process.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()


@pytest.fixture(scope="module")
def worker():
    w = Worker()
    yield w
    w.close()


# --------------------------------------------------------------------------------------------
# Values
# --------------------------------------------------------------------------------------------

#: numbers at and past the float limits, and text that is not a number
NUMBERS = [
    "0",
    "-0",
    "1",
    "-1",
    "0.5",
    "4",
    "0.1",
    "1e-3",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "1.8e308",
    "5e-324",
    "-5e-324",
    "2.2250738585072014e-308",
    "1e-300",
    "1e300",
    "1e10",
    "1e-10",
    "nan",
    "NaN",
    "-nan",
    "inf",
    "-inf",
    "Infinity",
    "",
    " ",
    "1e",
    "0x10",
    "1_000",
    "١",
    "零",
    "½",
    "∞",
    "9" * 400,
    "--",
    "-1e-320",
]
TEXT = [
    "",
    " ",
    "零件",
    "é",
    "\u202e",
    "x" * 300,
    "-",
    "t-handle",
    "T-HANDLE",
    "steel",
    "titanium",
    "pla",
    "al6061",
    "unobtainium",
    "\t",
    "a\nb",
    "../..",
    "/",
]
#: durations that stay cheap when accepted (a valid 20 s run is tested elsewhere)
DURATIONS = ["0.1", "0.05", "0", "-0", "-1", "nan", "inf", "-inf", "1e308", "5e-324", "1e-300", "", "x", "١"]
STEPS = ["0.01", "0.001", "0.025", "5e-324", "1e-300", "1e-10", "0", "-0.001", "nan", "inf", "1e308", "1", ""]
PARTS = [
    "t-handle",
    "part.stl",
    "",
    "missing.stl",
    "零件.stl",
    "/dev/null",
    ".",
    "garbage.stl",
    "empty.stl",
    "T-Handle",
    "x" * 300,
]
DENSITIES = [
    "2.7 g/cm^3",
    "2700 kg/m^3",
    "0.163 lb/in^3",
    "1e-320 kg/m^3",
    "nan g/cc",
    "-1 kg/m^3",
    "1e308 lb/in^3",
    "inf kg/m^3",
    "2.7",
    "",
    "2.7 parsecs",
    "0 g/cm^3",
]
#: --config and --compare: special files, missing files, files of the wrong kind
CONFIGS = [
    "",
    "/dev/zero",
    "/dev/null",
    "missing.toml",
    "garbage.stl",
    ".",
    "part.stl",
    "empty-run",
    "零件.toml",
    "bad.toml",
]
INTS = ["3", "4", "64", "2", "0", "-1", "65536", "100000000", "1e3", "", "9" * 50, "nan", "٣"]

floats = st.sampled_from(NUMBERS)
texts = st.sampled_from(TEXT)


def option(name, values):
    """Either nothing or ``[name, value]``."""
    return st.one_of(st.just([]), values.map(lambda v: [name, v]))


def flag(name):
    return st.sampled_from([[], [name]])


def concat(*parts):
    return st.tuples(*parts).map(lambda lists: [item for part in lists for item in part])


@st.composite
def one_hostile(draw, head, valid: dict, hostile: dict, flags=()):
    """``head`` and options, each left out or given a valid value, but one (or none) given a
    hostile one: a refusal must name that option, and the valid rest must run."""
    argv = list(draw(head))
    target = draw(st.sampled_from([None, *sorted(hostile)]))
    for name in [*valid, *(name for name in hostile if name not in valid)]:
        if name == target:
            argv += [name, draw(st.sampled_from(hostile[name]))]
        elif name in valid and draw(st.booleans()):
            argv += [name, draw(st.sampled_from(valid[name]))]
    argv += [name for name in flags if draw(st.booleans())]
    return argv


UNITS = ["mm", "m", "in", "cm", "ft", "", "parsec", "MM", "零"]
PART_VALID = {"--units": ["mm", "cm"], "--segments": ["16", "32"], "--weld-tol": ["1e-10", "0", "1e-6"]}
PART_HOSTILE = {"--units": UNITS, "--segments": INTS, "--weld-tol": NUMBERS}

analyze_argv = one_hostile(
    st.tuples(
        st.just("analyze"),
        st.sampled_from(PARTS),
        st.sampled_from([("--material", "titanium"), ("--material", "steel"), ("--density", "2.7 g/cm^3")]),
    ).map(lambda t: [t[0], t[1], *t[2]]),
    {
        **PART_VALID,
        "--symmetry-tol": ["1e-6", "0"],
        "--report-units": ["kg-cm2", "lb-in2", "g-mm2"],
        "--products": ["tensor", "positive"],
        "--density": ["4.5 g/cm^3", "0.163 lb/in^3"],
    },
    {
        **PART_HOSTILE,
        "--symmetry-tol": NUMBERS,
        "--report-units": ["", "kg-m3", "零"],
        "--products": ["negative", ""],
        "--density": DENSITIES,
        "--material": TEXT,
        "--compare": CONFIGS,
    },
    flags=("--json", "--union"),
)

RUN_VALID = {
    "--dt": ["0.01", "0.025", "0.005"],
    "--method": ["exact", "splitting", "rk4", "dop853", "euler"],
    "--rtol": ["1e-9", "1e-6"],
    "--out": ["o", "sub/dir", "零件"],
    "--plot-format": ["png", "jpg"],
}
RUN_HOSTILE = {
    "--duration": DURATIONS + NUMBERS,
    "--dt": STEPS + NUMBERS,
    "--method": ["", "RK4", "leapfrog"],
    "--rtol": NUMBERS,
    "--out": ["", " ", "/dev/null/x", "/proc/x"],
    "--plot-format": ["svg", ""],
}

simulate_argv = one_hostile(
    st.sampled_from(
        [
            ["simulate", "t-handle", "--material", "titanium", "--duration", "0.1"],
            ["simulate", "part.stl", "--density", "4.5 g/cm^3", "--duration", "0.05"],
            ["simulate", "t-handle", "--material", "titanium", "--duration", "0.1", "--no-record"],
        ]
    ),
    {
        "--axis": ["min", "intermediate", "max", "x", "z"],
        "--spin": ["4", "0.5", "10"],
        "--perturb": ["0.1", "0"],
        "--symmetry-tol": ["1e-6", "0"],
        "--duration": ["0.1", "0.05"],
        **RUN_VALID,
        **PART_VALID,
    },
    {
        "--axis": ["", "w", "MIN"],
        "--spin": NUMBERS,
        "--perturb": NUMBERS,
        "--symmetry-tol": NUMBERS,
        "--omega": [
            "nan,0,0",
            "1e308,1e308,1e308",
            "",
            "1,2",
            "a,b,c",
            "0,0,0",
            "5e-324,0,0",
            "1e9,0,0",
            "١,٢,٣",
            "1,2,3,4",
            "inf,0,0",
            "1e10,1,1",
        ],
        "--config": CONFIGS,
        "--material": TEXT,
        "--density": DENSITIES,
        **RUN_HOSTILE,
        **PART_HOSTILE,
    },
    flags=("--json",),
)

tumble_argv = one_hostile(
    st.sampled_from(
        [
            ["tumble", "--duration", "0.05", "--no-record"],
            ["tumble", "part.stl", "--duration", "0.05"],
            ["tumble", "--material", "steel", "--duration", "0.05", "--no-record"],
        ]
    ),
    {"--spin": ["4", "1"], "--perturb": ["0.1"], **RUN_VALID},
    {"--spin": NUMBERS, "--perturb": NUMBERS, "--density": DENSITIES, **RUN_HOSTILE},
    flags=("--json",),
)

shape_argv = one_hostile(
    st.sampled_from([["shape", "t-handle", "--out", "s.stl"], ["shape", "t-handle", "--out", "sub/s.stl"]]),
    {"--segments": ["8", "64"], "--units": ["mm", "in", "m"]},
    {
        "--segments": INTS,
        "--units": ["", "km", "零"],
        "--out": ["", "dir/", "/dev/null", "x" * 300 + ".stl", " ", "/proc/s.stl"],
    },
) | concat(
    st.just(["shape"]),
    st.sampled_from(["", "T-HANDLE", "sphere", "零件", "x" * 300]).map(lambda v: [v]),
    st.just(["--out", "s.stl"]),
)

materials_argv = concat(st.just(["materials"]), flag("--json"), st.lists(texts, max_size=2))

replay_argv = concat(
    st.just(["replay"]),
    st.sampled_from(["missing.rrd", "", ".", "/dev/null", "garbage.rrd", "empty-run", "零件.rrd"]).map(lambda v: [v]),
    flag("--web"),
    option("--port", st.sampled_from(["0", "-1", "65536", "9" * 30, "nan", "80", ""])),
)

junk_argv = st.lists(
    st.sampled_from(TEXT + NUMBERS + ["--help", "--version", "analyze", "--json", "-h"]), min_size=0, max_size=4
)


# --------------------------------------------------------------------------------------------
# The checks
# --------------------------------------------------------------------------------------------

INPUTS = {"part.stl", "garbage.stl", "empty.stl", "garbage.rrd", "empty-run", "bad.toml"}


def make_workdir() -> Path:
    cwd = Path(tempfile.mkdtemp(prefix="fuzz-"))
    shutil.copy(ROOT / "shapes" / "t_handle.stl", cwd / "part.stl")
    (cwd / "garbage.stl").write_bytes(b"solid x\n facet normal nan nan\n" + bytes(range(256)))
    (cwd / "empty.stl").write_bytes(b"")
    (cwd / "garbage.rrd").write_bytes(b"RRF2" + bytes(64))
    (cwd / "empty-run").mkdir()
    (cwd / "bad.toml").write_text(
        '[part]\nsource = "part.stl"\n[mass_properties]\nprincipal_moments_kg_m2 = ["a", "b"]\n'
        "[simulation]\nduraton = 1e308\n"
    )
    return cwd


def strict_json(text: str):
    def refuse(constant):
        raise ValueError(f"{constant} is not JSON")

    return json.loads(text, parse_constant=refuse)


def new_files(cwd: Path) -> list[str]:
    return sorted(str(p.relative_to(cwd)) for p in cwd.rglob("*") if p.relative_to(cwd).parts[0] not in INPUTS)


def check(worker: Worker, argv: list[str]) -> dict:
    cwd = make_workdir()
    try:
        result = worker.run(argv, cwd)
        code, out, err = result["status"], result["stdout"], result["stderr"]
        if os.environ.get("MESHTUMBLE_FUZZ_LOG"):  # what the cases were and how they ended
            with open(os.environ["MESHTUMBLE_FUZZ_LOG"], "a", encoding="utf-8") as log:
                log.write(
                    json.dumps(
                        {
                            "argv": argv,
                            "exit": code,
                            "wall_s": round(result["wall"], 2),
                            "maxrss_mib": result["maxrss"] >> 20,
                            "stderr": err.strip().splitlines()[-1:],
                        },
                        ensure_ascii=False,
                    )
                    + "\n"
                )
        shown = f"argv={argv!r}\nexit {code}\nstderr:\n{err[-3000:]}"
        assert "Traceback" not in err, shown
        assert code in (0, 2), shown
        assert result["maxrss"] < RSS_LIMIT, f"{shown}\npeak memory {result['maxrss'] / 2**20:.0f} MiB"
        assert result["wall"] < TIME_LIMIT_S, shown
        temporaries = [p for p in cwd.rglob(".meshtumble-tmp-*")]
        assert not temporaries, f"{shown}\nleft: {temporaries}"
        if code == 2:
            lines = [line for line in err.splitlines() if line.strip()]
            assert len(lines) == 1 and lines[0].startswith("meshtumble"), shown
            assert new_files(cwd) == [], f"{shown}\nleft: {new_files(cwd)}"
            if "--json" in argv and out:  # a refusal under --json is also a JSON object on stdout
                assert set(strict_json(out)) == {"error"}, shown
            else:
                assert out == "", shown
        else:
            check_outputs(argv, out, cwd, shown)
        return result
    finally:
        shutil.rmtree(cwd, ignore_errors=True)


def check_outputs(argv: list[str], out: str, cwd: Path, shown: str) -> None:
    command = argv[0] if argv else None
    if "--json" in argv and command in ("analyze", "simulate", "tumble", "materials"):
        strict_json(out)
    if command in ("simulate", "tumble"):
        folders = [p for p in cwd.rglob("summary.json")]
        assert folders, f"{shown}\nno run folder in {new_files(cwd)}"
        for summary in folders:
            strict_json(summary.read_text())
            for name in ("config.toml", "omega.csv", "quaternion.csv"):
                assert (summary.parent / name).stat().st_size > 0, shown
    if command == "shape":
        written = [p for p in new_files(cwd)]
        assert len(written) >= 1, shown
        stl = next(p for p in cwd.rglob("*") if p.is_file() and p.relative_to(cwd).parts[0] not in INPUTS)
        count = int.from_bytes(stl.read_bytes()[80:84], "little")
        assert count > 0 and stl.stat().st_size == 84 + 50 * count, shown


def fuzz(examples: int):
    """Derandomised (the same cases on every run), no deadline (the time limit is the child's)."""
    examples *= int(os.environ.get("MESHTUMBLE_FUZZ_SCALE", "1"))  # a longer search, off CI
    return settings(
        max_examples=examples,
        derandomize=True,
        deadline=None,
        database=None,
        print_blob=False,
        suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
    )


@fuzz(10)
@given(argv=analyze_argv)
def test_fuzz_analyze(worker, argv):
    check(worker, argv)


@fuzz(20)
@given(argv=simulate_argv)
def test_fuzz_simulate(worker, argv):
    check(worker, argv)


@fuzz(5)
@given(argv=tumble_argv)
def test_fuzz_tumble(worker, argv):
    check(worker, argv)


@fuzz(8)
@given(argv=shape_argv)
def test_fuzz_shape(worker, argv):
    check(worker, argv)


@fuzz(4)
@given(argv=materials_argv)
def test_fuzz_materials(worker, argv):
    check(worker, argv)


@fuzz(6)
@given(argv=replay_argv)
def test_fuzz_replay(worker, argv):
    check(worker, argv)


@fuzz(6)
@given(argv=junk_argv)
def test_fuzz_any_argv(worker, argv):
    check(worker, argv)


def test_the_harness_catches_a_traceback_and_a_leftover(worker):
    """The checks can fail: a case that raises, and one that leaves a temporary, are caught."""
    result = worker.run(["analyze", "t-handle", "--material", "titanium", "--json"], make_workdir())
    assert result["status"] == 0 and strict_json(result["stdout"])["mass_kg"] > 0
    cwd = make_workdir()
    (cwd / ".meshtumble-tmp-host-1-0123abcd.x").mkdir()
    with pytest.raises(AssertionError, match="left"):
        try:
            result = worker.run(["materials"], cwd)
            assert not list(cwd.rglob(".meshtumble-tmp-*")), "left"
        finally:
            shutil.rmtree(cwd, ignore_errors=True)
