"""meshtumble.options: RunOptions' defaults, the range checks with their one-line refusals, the
memory estimate and its refusal, the study's options."""

from __future__ import annotations

import subprocess
import sys

import pytest

from meshtumble import limits, options
from meshtumble.core.tolerances import SYMMETRY_RTOL
from meshtumble.dynamics.methods import METHODS
from meshtumble.errors import MeshtumbleError
from meshtumble.limits import (
    MEMORY_FRACTION,
    SEGMENTS_RANGE,
    check_memory,
    check_range,
    check_segments,
    check_symmetry_tol,
    estimate_memory,
    fmt,
)
from meshtumble.names import AXES
from meshtumble.options import DEFAULTS, MAX_RATE, RunOptions, check_density, parse_omega, study_options
from meshtumble.requests import STUDY_AXES


def test_defaults_are_the_readmes():
    assert DEFAULTS == {
        "axis": "intermediate",
        "spin": 4.0,
        "perturb": 0.1,
        "omega": None,
        "duration": 20.0,
        "dt": 0.001,
        "method": "exact",
        "rtol": 1e-12,
        "torque_body": None,  # no torques and no damper by default (issue 14)
        "torque_inertial": None,
        "orbit_altitude": None,
        "damper": None,
    }
    assert RunOptions().check() == RunOptions(**DEFAULTS)
    assert DEFAULTS["method"] in METHODS and DEFAULTS["axis"] in AXES


def test_samples_include_both_ends_and_survive_round_off():
    assert RunOptions().samples == 20001
    assert RunOptions(duration=0.3, dt=0.1).samples == 4  # 0.3 / 0.1 = 2.9999999999999996
    assert RunOptions(duration=1.0, dt=0.3).samples == 4  # the last sample at 0.9 s, not beyond 1 s


def test_label_is_the_axis_or_omega():
    assert RunOptions(axis="max").label == "max"
    assert RunOptions(axis="max", omega=(0.0, 1.0, 0.0)).label == "omega"


@pytest.mark.parametrize(
    "fields, message",
    [
        ({"method": "rk5"}, "--method 'rk5': choose from exact, splitting, rk4, dop853, euler"),
        ({"axis": "diagonal"}, "--axis 'diagonal': choose from min, intermediate, max, x, y, z"),
        ({"dt": 0.0}, "--dt 0 s: must be above 0 s"),
        ({"dt": 1e-13}, "--dt 1e-13 s: must be at least 1e-12 s"),
        ({"dt": 2.0, "duration": 1.0}, "--dt 2 s is longer than --duration 1 s"),
        ({"duration": 2e12}, "--duration 2e+12 s: must be in (0, 1e+12] s"),
        ({"duration": float("nan")}, "--duration nan: must be finite"),
        ({"spin": 2e9}, "--spin 2e+09 rad/s: must be in [-1e+09, 1e+09] rad/s"),
        ({"perturb": True}, "--perturb True: expected a number"),
        ({"rtol": 1.0}, "--rtol 1: must be in [1e-15, 0.1]"),
        ({"omega": (1.0, 2.0)}, "--omega (1.0, 2.0): expected three numbers wx,wy,wz in rad/s"),
        ({"omega": (0.0, 0.0, float("inf"))}, "--omega component inf: must be finite"),
        ({"duration": 1e12, "dt": 1e-12}, "1e+24 samples, more than the 1e+12 considered"),
    ],
)
def test_impossible_options_are_refused_in_one_line(fields, message):
    with pytest.raises(MeshtumbleError) as caught:
        RunOptions(**fields).check()
    assert message in str(caught.value) and "\n" not in str(caught.value)


def test_an_omega_vector_needs_no_valid_axis():
    assert RunOptions(axis="nonsense", omega=(0.1, 4.0, 0.1)).check().omega == (0.1, 4.0, 0.1)


def test_numbers_in_messages_have_four_significant_digits():
    assert fmt(1 / 3) == "0.3333" and fmt(12) == "12" and fmt(10**30) == "1e+30" and fmt("x") == "'x'"
    with pytest.raises(MeshtumbleError, match=r"^--x 1\.235e\+300 m: must be at most 1 m$"):
        check_range("--x", 1.23456789e300, None, 1.0, " m")
    with pytest.raises(MeshtumbleError, match=r"^--x 1\.000e\+400: too large$"):  # an int beyond the floats
        check_range("--x", 10**400, None, None)
    with pytest.raises(MeshtumbleError, match=r"^--segments 1\.000e\+400: must be in \[3, 65536\]$"):
        check_segments(10**400)


def test_segments_are_whole_numbers_in_range():
    low, high = SEGMENTS_RANGE
    assert check_segments(low) == low and check_segments(64) == 64
    for bad, message in ((2.5, "expected a whole number"), (True, "expected a whole number"), (high + 1, "must be in")):
        with pytest.raises(MeshtumbleError, match=message):
            check_segments(bad)
    with pytest.raises(MeshtumbleError, match=r"^\[part\] segments 2: must be in \[3, 65536\]$"):
        check_segments(2, "[part] segments")


def test_density_and_symmetry_tolerance():
    assert check_density(4510) == 4510.0
    with pytest.raises(MeshtumbleError, match="--density 0 kg/m³: must be above 0 kg/m³"):
        check_density(0)
    assert check_symmetry_tol(None) == SYMMETRY_RTOL and check_symmetry_tol(0) == 0.0
    for bad in (-1e-9, 0.2, True, "1e-6"):
        with pytest.raises(MeshtumbleError, match=r"--symmetry-tol .*: must be a relative tolerance in"):
            check_symmetry_tol(bad)


def test_memory_estimate_adds_each_cost():
    assert estimate_memory() == 0
    assert estimate_memory(samples=10, flips=100, segments=2, triangles=3) == (
        10 * limits.BYTES_PER_SAMPLE
        + 100 * limits.BYTES_PER_FLIP
        + 2 * limits.BYTES_PER_SEGMENT
        + 3 * limits.BYTES_PER_TRIANGLE
    )


def test_a_run_beyond_the_memory_fraction_is_refused_with_the_figures(monkeypatch):
    monkeypatch.setattr(limits, "available_memory", lambda: 1_000_000_000)
    check_memory("fits", MEMORY_FRACTION * 1e9)  # at the limit: accepted
    with pytest.raises(MeshtumbleError, match=r"^big: needs about 0\.6 GB, more than 50% of the 1 GB available$"):
        check_memory("big", 6e8)
    with pytest.raises(MeshtumbleError, match=r"^2000001 samples \(--duration 2000 s at --dt 0\.001 s\): needs about"):
        RunOptions(duration=2000.0).check()  # 2e6 samples × 400 B = 0.8 GB > 0.5 GB
    monkeypatch.setattr(limits, "available_memory", lambda: None)  # unknown: nothing refused
    check_memory("anything", 1e30)


def test_available_memory_is_bounded_by_an_address_space_limit():
    code = (
        "import resource; resource.setrlimit(resource.RLIMIT_AS, (2 * 1024**3, resource.RLIM_INFINITY)); "
        "from meshtumble.limits import available_memory; print(available_memory())"
    )
    room = int(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout)
    assert 0 <= room < 2 * 1024**3


def test_parse_omega():
    assert parse_omega("0.1, 4,-0.1") == (0.1, 4.0, -0.1)
    for bad in ("1,2", "a,b,c", "1,2,nan", "1,2,3,4", ""):
        with pytest.raises(MeshtumbleError, match=r"--omega .*: expected three finite numbers"):
            parse_omega(bad)


def test_study_options_are_one_checked_run_per_axis():
    runs = study_options({"spin": 2.0, "duration": 1.0})
    assert tuple(runs) == STUDY_AXES == ("min", "max", "intermediate")
    assert all(o.axis == axis and o.spin == 2.0 and o.duration == 1.0 for axis, o in runs.items())
    assert study_options()["max"] == RunOptions(axis="max")
    with pytest.raises(MeshtumbleError, match="--spin"):
        study_options({"spin": MAX_RATE * 2})


def test_options_stay_import_light_and_keep_the_config_names():
    code = "import sys, meshtumble.options; sys.exit('numpy' in sys.modules)"
    assert subprocess.run([sys.executable, "-c", code]).returncode == 0
    assert not hasattr(options, "read_run_config")  # config reading lives in meshtumble.config
