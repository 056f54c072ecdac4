"""The native engine (dist/libcosim_loop.so, crate cosim-loop) against the Python loop.

The masters' Python loops (``engine="python"``) are the reference: every closed-loop case of
test_closed_loop.py and test_arm2_closed_loop.py, run through both engines, gives the same
trajectory to the bit; the reproduction's gain sets the same SSE (and its tunings the same cost at
every evaluation); FMU errors the same exception, time and log; and the instances go on alike.
Then what the library refuses before the loop starts, how a missing library is told, its glibc
symbol versions, and a native session under valgrind memcheck.
"""

from __future__ import annotations

import ctypes
import math
import os
import re
import shutil
import subprocess
import sys
import warnings

import numpy as np
import pytest

import test_arm2_closed_loop as arm_cases
import test_closed_loop as link_cases
from flexjoint import ClosedLoop, FmuError, Sine, Slave, Step, experiments, native
from flexjoint.arm2 import Arm2Loop, Hold
from flexjoint.native import NativeLibraryMissing, NativeLoop, WiringRefused
from flexjoint.paper import NDC, TABLE_2
from flexjoint.reproduce import Settings, jobs, run_job

ENGINES = ("python", "native")


def same_bits(a, b, what: str = "") -> None:
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape and a.dtype == b.dtype, f"{what}: {a.shape} {a.dtype} vs {b.shape} {b.dtype}"
    if a.tobytes() != b.tobytes():
        k = np.flatnonzero(a.view(np.uint8) != b.view(np.uint8))[0] // a.itemsize
        pytest.fail(f"{what} differs first at flat index {k}: {a.flat[k]!r} vs {b.flat[k]!r}")


def same_trajectory(a, b) -> None:
    for name, column in a.columns().items():
        same_bits(column, b.columns()[name], name)


def _both_engines(loop_class, *fmus):
    """One loop of these FMUs per engine, closed after the module's tests."""
    with loop_class(*fmus, engine="python") as python, loop_class(*fmus, engine="native") as native_loop:
        yield {"python": python, "native": native_loop}


@pytest.fixture(scope="module")
def loops(plant_fmu_path, controller_fmu_path):
    yield from _both_engines(ClosedLoop, plant_fmu_path, controller_fmu_path)


@pytest.fixture(scope="module")
def arm_loops(arm2_fmu_path, arm2_controller_fmu_path):
    yield from _both_engines(Arm2Loop, arm2_fmu_path, arm2_controller_fmu_path)


def test_native_is_the_default_engine(plant_fmu_path, controller_fmu_path, monkeypatch):
    monkeypatch.delenv("FLEXJOINT_ENGINE", raising=False)
    with ClosedLoop(plant_fmu_path, controller_fmu_path) as loop:
        assert loop.engine == "native"
    monkeypatch.setenv("FLEXJOINT_ENGINE", "python")
    with ClosedLoop(plant_fmu_path, controller_fmu_path) as loop:
        assert loop.engine == "python"
    with pytest.raises(ValueError, match="engine must be one of"):
        ClosedLoop(plant_fmu_path, controller_fmu_path, engine="fortran")


# --------------------------------------------------------------------------- single link


@pytest.mark.parametrize("name", list(link_cases.CASES))
def test_single_link_cases_are_bit_identical(name, loops):
    case = link_cases.CASES[name]
    runs = {engine: link_cases.run_fmus(loop, case) for engine, loop in loops.items()}
    same_trajectory(runs["python"], runs["native"])


@pytest.mark.parametrize("reuse", ["state", "reset"])
def test_one_loop_switching_engines_between_runs(reuse, plant_fmu_path, controller_fmu_path):
    with ClosedLoop(plant_fmu_path, controller_fmu_path, reuse=reuse) as loop:
        loop.configure(controller={"mode": "CascadePPI"})
        runs = []
        for engine in ("native", "python", "native"):
            loop.engine = engine
            runs.append(loop.simulate(Sine(1.0, 1.0), 1.0, 1e-3, TABLE_2["CascadePPI"]))
        same_trajectory(runs[0], runs[1])
        same_trajectory(runs[0], runs[2])
        assert loop.plant.time == loop.controller.time == 1.0


@pytest.mark.parametrize("name", ["ndc-saturated-step", "ppi-table2-step"])
def test_variable_communication_steps(name, plant_fmu_path, controller_fmu_path):
    """The variable-step master of test_closed_loop.py (Python, on Slave) against the library
    wired the same way by hand (steps[k] = t_{k+1} − t_k)."""
    case = link_cases.CASES[name]
    times = link_cases.alternating_grid(link_cases.HORIZON)
    states, taus = link_cases.run_on_grid(plant_fmu_path, controller_fmu_path, case, times)
    theta_ref, omega_ref = link_cases.SIGNALS[case.signal][1](times)
    with Slave(plant_fmu_path, "plant") as plant, Slave(controller_fmu_path, "controller") as controller:
        plant.initialize(**case.plant)
        controller.initialize(**case.controller_settings(), **case.law.gains())
        loop = NativeLoop(
            (plant, controller),
            [
                ("get", 0, ("theta_l", "omega_l", "theta_m", "omega_m"), 2),
                ("set", 1, ("theta_ref", "omega_ref", "theta_l", "omega_l"), 0),
                ("set", 1, ("omega_m",), 5),
                ("get", 1, ("tau_m",), 6),
                ("set", 0, ("tau_m",), 6),
            ],
            row_ops=4,
            row_len=7,
        )
        rows = np.zeros((times.size, 7))
        rows[:, 0], rows[:, 1] = theta_ref, omega_ref
        result = loop.run(rows, times, np.diff(times))
    assert result.outcome == native.COMPLETED and result.point == times.size - 1
    same_bits(rows[:, 2:6], states, "states")
    same_bits(rows[:, 6], taus, "tau_m")


# --------------------------------------------------------------------------- two-link arm

SMOOTH, REFERENCE = arm_cases.SMOOTH, arm_cases.REFERENCE
ARM_CASES = {  # configure(**), reference, horizon, h, gains, simulate options
    "smooth-none": ({"controller": {"feedforward": "None"}}, REFERENCE, 2.0, 1e-4, SMOOTH, {}),
    "smooth-model-based": ({"controller": {"feedforward": "ModelBased"}}, REFERENCE, 2.0, 1e-4, SMOOTH, {}),
    "wrong-model-stiff-joints": (
        {
            "arm": {"Kj1": 1e4, "Kj2": 5e3, "m2": 1.2, "J1": 0.04, "q1_start": -1.4, "theta1_start": -1.4},
            "controller": {"feedforward": "ModelBased", "m2_hat": 1.0, "lc2_hat": 0.22, "J1_hat": 0.05, "g_hat": 9.8},
        },
        REFERENCE,
        1.0,
        1e-3,
        {**SMOOTH, "K2": 30.0},
        {},
    ),
    "switching-law": ({}, REFERENCE, 0.5, 1e-4, {**SMOOTH, "phi": 0.0, "K2": 30.0}, {}),
    "first-point": (
        {"arm": {"q1_start": -1.3, "theta1_start": -1.25, "dq2_start": 0.4}},
        REFERENCE,
        0.01,
        1e-3,
        SMOOTH,
        {},
    ),
    "hold": ({}, Hold(), 0.2, 1e-4, SMOOTH, {}),
    # stopped by the divergence check (default blocks of 100 rows, and blocks of 7)
    "diverging-k2-0": ({}, REFERENCE, 2.0, 1e-4, {**SMOOTH, "K2": 0.0}, {}),
    "diverging-check-every-7": ({}, REFERENCE, 2.0, 1e-4, {**SMOOTH, "K2": 0.0}, {"check_every": 7}),
    "tracking-error-limit": ({}, REFERENCE, 1.0, 1e-4, {**SMOOTH, "kp": 5.0}, {"max_error": 0.05}),
    # no check in time: the arm's integrator gives up (flagged, not raised)
    "integrator-failure": (
        {},
        REFERENCE,
        2.0,
        1e-4,
        {**SMOOTH, "K2": 0.0},
        {"check_every": 10**9, "max_error": 1e300, "max_velocity": 1e300},
    ),
}


def same_arm_trajectory(a, b) -> None:
    for name in ("t", "q_ref", "dq_ref", "ddq_ref", "q", "dq", "theta", "dtheta", "tau"):
        same_bits(getattr(a, name), getattr(b, name), name)
    assert (a.diverged, a.reason, a.h, a.horizon, a.gains) == (b.diverged, b.reason, b.h, b.horizon, b.gains)


@pytest.mark.parametrize("name", list(ARM_CASES))
def test_arm_cases_are_bit_identical(name, arm_loops):
    settings, reference, horizon, h, gains, options = ARM_CASES[name]
    runs = {}
    for engine, loop in arm_loops.items():
        loop.configure(**settings)
        runs[engine] = loop.simulate(reference, horizon, h, gains=gains, **options)
    same_arm_trajectory(runs["python"], runs["native"])
    if name.startswith("diverging") or name in ("tracking-error-limit", "integrator-failure"):
        assert runs["native"].diverged and runs["native"].t[-1] < horizon
    else:
        assert not runs["native"].diverged
    if name == "integrator-failure":
        assert runs["native"].reason.startswith("the arm's integrator failed")


def test_a_refused_arm_input_raises_alike(arm_loops):
    """A NaN reference from t = 0.05 s: the controller refuses it, through both engines."""

    def nan_later(t):
        q, dq, ddq = REFERENCE(t)
        q[t >= 0.05] = np.nan
        return q, dq, ddq

    errors = {}
    for engine, loop in arm_loops.items():
        loop.configure()
        loop.arm.log.clear()
        loop.controller.log.clear()
        with pytest.raises(FmuError) as info:
            loop.simulate(nan_later, 0.2, 1e-3, gains=SMOOTH)
        errors[engine] = describe(info.value)
        again = loop.simulate(Hold(), 0.2, 1e-4, gains=SMOOTH)  # restored from the stored state
        assert not again.diverged and np.abs(again.e).max() < 1e-9
    assert errors["python"] == errors["native"]
    assert errors["native"][:3] == ("arm2_controller", "fmi2SetReal", 3)


# --------------------------------------------------------------------------- the reproduction


def test_every_gain_set_of_the_reproduction_gives_the_same_sse():
    """Every job of the (quick) reproduction: the paper's gains and the sweeps give the same SSE
    and metrics; every tuning makes the same evaluations at the same cost and ends at the same gains."""
    s = Settings.quick(quiet=True)
    job_list = jobs(s)
    assert {j.gain_set for j in job_list} >= {
        "paper",
        "nm-paper",
        "nm-generic",
        "nm-paper-stable",
        "nm-generic-stable",
        "nm-paper-stable-kvff",
    }
    try:
        for job in job_list:
            out = {}
            for engine in ENGINES:
                experiments.loop_for(job.controller, job.exp).engine = engine
                out[engine] = run_job(job)
            py, nat = out["python"], out["native"]
            assert py["row"]["sse"] == nat["row"]["sse"] or (
                math.isinf(py["row"]["sse"]) and math.isinf(nat["row"]["sse"])
            ), job.id
            assert py["row"]["gains"] == nat["row"]["gains"], job.id
            assert py["row"]["stability"]["long_run"] == nat["row"]["stability"]["long_run"], job.id
            assert py["row"]["run_error"] == nat["row"]["run_error"], job.id
            assert py["columns"].keys() == nat["columns"].keys()
            for name in py["columns"]:
                same_bits(py["columns"][name], nat["columns"][name], f"{job.id} {name}")
            if py["tuning"] is not None:
                assert py["tuning"]["history"] == nat["tuning"]["history"], job.id
                assert py["tuning"]["gains"] == nat["tuning"]["gains"], job.id
    finally:
        if experiments._LOOP is not None:
            experiments._LOOP.engine = "native"


# --------------------------------------------------------------------------- FMU errors


def describe(error: FmuError) -> tuple:
    return (
        error.instance,
        error.function,
        error.status,
        str(error),
        [(r.status, r.category, r.message) for r in error.log],
        type(error),
    )


def fail_and_continue(loop: ClosedLoop, reference, gains: dict, horizon: float = 1.0):
    """One run that fails with an FmuError, then a normal run on the same instances."""
    loop.configure(controller={"mode": NDC})
    loop.plant.log.clear()
    loop.controller.log.clear()
    before = loop.simulate(Step(1.0), 0.5, 1e-3, TABLE_2[NDC])
    with pytest.raises(FmuError) as info:
        loop.simulate(reference, horizon, 1e-3, gains)
    failed_at = loop.failed_at
    after = loop.simulate(Step(1.0), 0.5, 1e-3, TABLE_2[NDC])
    same_trajectory(before, after)
    return describe(info.value), failed_at, after


@pytest.mark.parametrize("reuse", ["state", "reset"])
def test_a_diverging_plant_fails_alike_and_the_instances_go_on(reuse, plant_fmu_path, controller_fmu_path):
    """K_d = −5 pumps energy in until the plant's integrator gives up in fmi2DoStep."""
    out = {}
    for engine in ENGINES:
        with ClosedLoop(plant_fmu_path, controller_fmu_path, reuse=reuse, engine=engine) as loop:
            out[engine] = fail_and_continue(loop, Step(1.0), {**TABLE_2[NDC], "Kd": -5.0})
    (err_py, t_py, after_py), (err_nat, t_nat, after_nat) = out["python"], out["native"]
    assert err_py == err_nat and t_py == t_nat
    assert err_nat[:3] == ("plant", "fmi2DoStep", 3) and 0.0 < t_nat < 1.0
    assert any("fmi2DoStep" in message for _, _, message in err_nat[4])
    same_trajectory(after_py, after_nat)


def test_a_nan_input_fails_alike(loops):
    """θ_ref = NaN from t = 0.5 s: the controller refuses it in fmi2SetReal at that point."""

    def nan_from_half(t):
        theta, omega = Step(1.0)(t)
        return np.where(t >= 0.5, np.nan, theta), omega

    out = {engine: fail_and_continue(loop, nan_from_half, TABLE_2[NDC]) for engine, loop in loops.items()}
    assert out["python"][:2] == out["native"][:2]
    error, failed_at, _ = out["native"]
    assert error[:3] == ("controller", "fmi2SetReal", 3) and failed_at == 0.5
    assert "theta_ref" in error[3]


# --------------------------------------------------------------------------- refused before the loop


@pytest.fixture
def logged_slaves(plant_fmu_path, controller_fmu_path):
    """Two initialized instances that log every FMI call (logCalls), to see that none is made."""
    with (
        Slave(plant_fmu_path, "plant", logging_on=True) as plant,
        Slave(controller_fmu_path, "controller", logging_on=True) as controller,
    ):
        plant.initialize()
        controller.initialize()
        yield plant, controller


LINK_OPS = [
    ("get", 0, ("theta_l", "omega_l", "omega_m", "theta_m"), 2),
    ("set", 1, ("theta_ref", "omega_ref", "theta_l", "omega_l", "omega_m"), 0),
    ("get", 1, ("tau_m",), 6),
    ("set", 0, ("tau_m",), 6),
]


def grid(n: int, row_len: int = 8):
    return np.zeros((n + 1, row_len)), np.arange(n + 1) * 1e-3, np.full(n, 1e-3)


def refused(loop: NativeLoop, rows, times, steps, pattern: str) -> None:
    slaves = loop.slaves
    calls = [len(s.log) for s in slaves]
    with pytest.raises(WiringRefused, match=pattern):
        loop.run(rows, times, steps)
    assert [len(s.log) for s in slaves] == calls, "an FMU function was called"
    assert not rows.any(), "the buffer was written"


def test_the_refusal_test_would_see_a_call(logged_slaves):
    """The FMUs do log every call here: a run that is not refused adds log records."""
    loop = NativeLoop(logged_slaves, LINK_OPS, row_ops=3, row_len=8)
    before = [len(s.log) for s in logged_slaves]
    loop.run(*grid(3))
    assert all(len(s.log) > n for s, n in zip(logged_slaves, before, strict=True))


def test_a_value_reference_the_fmu_does_not_have_is_refused(logged_slaves):
    loop = NativeLoop(logged_slaves, LINK_OPS, row_ops=3, row_len=8)
    loop._ops[1].vrs[4] = 4242  # the wiring as the library sees it: a reference the controller lacks
    refused(
        loop,
        *grid(10),
        r"op 1 \(fmi2SetReal on FMU 1 'controller'\): value reference 4242 is not among the \d+ writable",
    )
    loop = NativeLoop(logged_slaves, LINK_OPS, row_ops=3, row_len=8)
    loop._ops[0].vrs[0] = 4242
    refused(
        loop, *grid(10), r"op 0 \(fmi2GetReal on FMU 0 'plant'\): value reference 4242 is not among the \d+ readable"
    )
    # a variable that exists, in the wrong direction: the plant's output set as an input
    loop = NativeLoop(logged_slaves, [("set", 0, ("theta_l",), 0)], row_ops=1, row_len=8)
    refused(
        loop, *grid(10), r"op 0 \(fmi2SetReal on FMU 0 'plant'\): value reference \d+ is not among the \d+ writable"
    )
    # a name the model description does not have is caught before the library is involved
    with pytest.raises(KeyError, match="has no variable 'theta_x'"):
        NativeLoop(logged_slaves, [("get", 0, ("theta_x",), 0)], row_ops=1, row_len=8)


def test_an_inconsistent_buffer_is_refused(logged_slaves):
    loop = NativeLoop(logged_slaves, LINK_OPS, row_ops=3, row_len=8)
    rows, times, steps = grid(10)
    refused(loop, np.zeros((11, 7)), times, steps, "the buffer's rows have 7 doubles, the wiring's 8")
    refused(loop, rows, times[:-1], steps, "10 times for 11 rows")
    refused(loop, rows, times, np.full(11, 1e-3), "11 steps for 11 rows")
    refused(loop, np.zeros((0, 8)), times[:0], steps[:0], "the buffer has no row")
    refused(loop, rows, times, np.where(np.arange(10) == 3, 0.0, 1e-3), r"steps\[3\] = 0 is not a finite step > 0")
    refused(loop, rows, np.where(np.arange(11) == 4, np.inf, times), steps, r"times\[4\] = inf is not finite")
    refused(loop, np.zeros((11, 16))[:, :8], times, steps, "rows must be a C-contiguous float64")
    refused(loop, np.zeros((11, 8), dtype=np.float32), times, steps, "rows must be a C-contiguous float64")
    refused(loop, np.zeros(88), times, steps, "rows must be 2-D")
    with_column_past_the_row = NativeLoop(logged_slaves, [("get", 0, ("theta_l", "omega_l"), 7)], row_ops=1, row_len=8)
    refused(with_column_past_the_row, rows, times, steps, r"columns 7\.\.9 do not fit a row of 8 doubles")
    too_many_row_ops = NativeLoop(logged_slaves, LINK_OPS, row_ops=5, row_len=8)
    refused(too_many_row_ops, rows, times, steps, "row_ops = 5 but there are 4 ops")


def test_a_closed_instance_is_refused(plant_fmu_path, controller_fmu_path):
    loop = ClosedLoop(plant_fmu_path, controller_fmu_path, engine="native")
    loop.configure()
    native_loop = loop.cosim.native_loop()
    loop.close()
    with pytest.raises(WiringRefused, match="plant is closed"):
        native_loop.run(*grid(3))


def test_an_exception_in_the_check_stops_the_loop_and_is_raised(logged_slaves):
    loop = NativeLoop(logged_slaves, LINK_OPS, row_ops=3, row_len=8)
    seen = []

    def check(first, last):
        seen.append((first, last))
        if last >= 5:
            raise ZeroDivisionError("from the check")
        return False

    rows, times, steps = grid(20)
    rows[:, 0] = 1.0  # θ_ref
    with pytest.raises(ZeroDivisionError, match="from the check"):
        loop.run(rows, times, steps, check, check_every=3)
    assert seen == [(0, 2), (3, 5)]
    assert not rows[6:, 2:].any() and rows[5, 6] != 0.0  # stopped after row 5 was filled


# --------------------------------------------------------------------------- the library itself


@pytest.fixture
def no_library(monkeypatch, tmp_path):
    monkeypatch.setattr(native, "SEARCH_PATH", (tmp_path / native.LIBRARY_NAME,))
    native.library.cache_clear()
    yield
    native.library.cache_clear()  # the next use loads the real library again


def test_a_missing_library_is_told_and_the_fallback_only_taken_when_asked(
    no_library, plant_fmu_path, controller_fmu_path, arm2_fmu_path, arm2_controller_fmu_path
):
    with pytest.raises(
        NativeLibraryMissing,
        match=r"libcosim_loop\.so is not built .* run scripts/build-fmus\.sh, "
        r"or choose the Python loop with engine='python'",
    ):
        ClosedLoop(plant_fmu_path, controller_fmu_path)
    with pytest.raises(NativeLibraryMissing):
        Arm2Loop(arm2_fmu_path, arm2_controller_fmu_path, engine="native")
    with pytest.warns(RuntimeWarning, match="using the Python loop"):
        loop = ClosedLoop(plant_fmu_path, controller_fmu_path, engine="auto")
    with loop:
        assert loop.engine == "python"
        assert loop.simulate(Step(1.0), 0.1, 1e-3).theta_l.size == 101
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with ClosedLoop(plant_fmu_path, controller_fmu_path, engine="python") as loop:
            assert loop.engine == "python"


def test_the_library_checks_its_abi_against_the_header(repo_root):
    lib = native.library()
    assert native.find_library() == repo_root / "dist" / native.LIBRARY_NAME
    header = (repo_root / "crates" / "cosim-loop" / "include" / "cosim_loop.h").read_text()
    defines = {m[1]: int(m[2]) for m in re.finditer(r"#define (COSIM_\w+) \(?(-?\d+)\)?", header)}
    assert defines["COSIM_ABI_VERSION"] == native.ABI_VERSION == lib.cosim_abi_version()
    assert (defines["COSIM_OP_GET"], defines["COSIM_OP_SET"]) == (native.OP_GET, native.OP_SET)
    assert [defines[f"COSIM_FN_{n}"] for n in ("GET_REAL", "SET_REAL", "DO_STEP")] == [0, 1, 2]
    assert [defines[f"COSIM_{n}"] for n in ("COMPLETED", "FMU_ERROR", "STOPPED", "REFUSED", "INTERNAL")] == [
        native.COMPLETED,
        native.FMU_ERROR,
        native.STOPPED,
        native.REFUSED,
        native.INTERNAL,
    ]
    for i, struct in enumerate(
        (native.CosimFmu, native.CosimOp, native.CosimWiring, native.CosimRun, native.CosimResult)
    ):
        assert lib.cosim_struct_size(i) == ctypes.sizeof(struct), struct.__name__
    # NULL arguments: refused, with the reason
    result = native.CosimResult()
    assert lib.cosim_run(None, None, result) == native.REFUSED
    assert result.text == "cosim_run refused: the wiring is NULL"
    assert lib.cosim_run(None, None, None) == native.REFUSED


def test_the_library_loads_on_glibc_2_17(repo_root):
    """Built like the FMUs by scripts/build-fmus.sh: glibc 2.17's symbol versions at most."""
    objdump = shutil.which("objdump")
    assert objdump, "objdump (binutils) is needed to read the symbol versions"
    out = subprocess.run([objdump, "-T", str(native.find_library())], capture_output=True, text=True, check=True).stdout
    versions = sorted({tuple(int(x) for x in v.split(".")) for v in re.findall(r"GLIBC_(\d+(?:\.\d+)+)", out)})
    assert versions and versions[-1] <= (2, 17), f"needs GLIBC_{'.'.join(map(str, versions[-1]))}"
    assert re.search(r"\bcosim_run\b", out) and re.search(r"\bcosim_abi_version\b", out)


def test_a_native_session_under_valgrind_memcheck(
    repo_root, plant_fmu_path, controller_fmu_path, arm2_fmu_path, arm2_controller_fmu_path, report
):
    """native_valgrind_run.py (every path of the native loop once, real FMUs through fmpy) under
    memcheck: no error.

    Python rather than a Rust harness, because what is checked is the native engine as the master
    uses it: the ctypes structs, arrays and callbacks the package builds, the buffers numpy owns, the
    FMUs fmpy loaded. PYTHONMALLOC=malloc sends the interpreter's allocations to malloc, so
    memcheck sees them; valgrind-python.supp suppresses the interpreter's and the loader's own noise
    (none of it in the library or the FMUs). No leak check: the interpreter does not free at exit.
    """
    valgrind = shutil.which("valgrind")
    assert valgrind, "valgrind is needed (Debian package valgrind)"
    script = repo_root / "tests" / "python" / "native_valgrind_run.py"
    supp = repo_root / "tests" / "python" / "valgrind-python.supp"
    cmd = [
        valgrind,
        "--tool=memcheck",
        f"--suppressions={supp}",
        "--error-exitcode=99",
        "--leak-check=no",
        sys.executable,
        str(script),
        str(plant_fmu_path),
        str(controller_fmu_path),
        str(arm2_fmu_path),
        str(arm2_controller_fmu_path),
    ]
    env = {**os.environ, "PYTHONMALLOC": "malloc"}
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=600, env=env)
    summary = re.search(r"ERROR SUMMARY: (\d+) errors from \d+ contexts \(suppressed: (\d+) from (\d+)\)", done.stderr)
    assert summary, done.stderr[-3000:]
    report(
        f"memcheck: {summary[1]} errors "
        f"({summary[2]} of the interpreter's and loader's suppressed, {summary[3]} contexts)"
    )
    assert "native session done" in done.stdout, done.stdout + done.stderr[-3000:]
    assert done.returncode == 0 and summary[1] == "0", done.stderr[-6000:]
