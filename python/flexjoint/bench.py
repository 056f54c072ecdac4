"""Timing of the co-simulation.

``benchmark``: one closed-loop evaluation with each reuse strategy, and fmi2Reset vs restoring a
state (part of the report). ``compare``: the same 2 s evaluation (2000 steps at h = 1 ms) through
the native engine on FMI 2 and FMI 3, the Python engine on both, the all-Rust loop of the ABI
benchmark and libcosim, with the plant's exact steps and with DOP853 forced, in one run on one
machine with its load average, and optionally the whole reproduction with each engine and each
stepping (``python -m flexjoint bench``).
"""

from __future__ import annotations

import os
import re
import statistics
import subprocess
import tempfile
import time
import zipfile
from pathlib import Path

from .master import ClosedLoop
from .paper import NDC, TABLE_2
from .paths import CONTROLLER_FMU, PLANT_FMU, ROOT
from .references import Step


def _time(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def benchmark(
    reps: int = 30, horizon: float = 2.0, h: float = 1e-3, restore_reps: int = 300, engine: str | None = None
) -> dict:
    """Milliseconds per `horizon` run (NDC, Table 2, step) with each reuse strategy, and the
    cost of bringing both FMUs back to t = 0 alone: fmi2SetFMUstate vs fmi2Reset + initialization.

    The two strategies run interleaved (so that a disturbance hits both alike); medians are reported.
    """
    loops = {reuse: ClosedLoop(reuse=reuse, engine=engine) for reuse in ("state", "reset")}
    try:
        runs = {reuse: [] for reuse in loops}
        for loop in loops.values():
            loop.configure(controller={"mode": NDC})
            loop.simulate(Step(1.0), horizon, h, TABLE_2[NDC])  # warm up
        for _ in range(reps):
            for reuse, loop in loops.items():
                runs[reuse].append(_time(lambda loop=loop: loop.simulate(Step(1.0), horizon, h, TABLE_2[NDC])))
        state, reset = loops["state"], loops["reset"]
        back = {"state": [], "reset": []}
        for _ in range(restore_reps):
            back["state"].append(_time(state.cosim.restore))
            back["reset"].append(_time(reset.cosim.reinitialize))
        used = state.engine
    finally:
        for loop in loops.values():
            loop.close()
    out = {"horizon_s": horizon, "h": h, "reps": reps, "restore_reps": restore_reps, "engine": used}
    for reuse in loops:
        out[f"ms_per_run_{reuse}"] = 1e3 * statistics.median(runs[reuse])
        out[f"ms_per_run_{reuse}_min"] = 1e3 * min(runs[reuse])
    out["us_restore_state"] = 1e6 * statistics.median(back["state"])
    out["us_reset_initialize"] = 1e6 * statistics.median(back["reset"])
    out["faster"] = "state" if out["us_restore_state"] < out["us_reset_initialize"] else "reset"
    return out


# ---- the same evaluation four ways --------------------------------------------------------


# The loops timed side by side: (engine, FMI edition, plant stepping).
VARIANTS = {
    "native": ("native", 2, "ExactWhenLinear"),
    "native_dop853": ("native", 2, "Dop853"),
    "native_fmi3": ("native", 3, "ExactWhenLinear"),
    "python": ("python", 2, "ExactWhenLinear"),
    "python_fmi3": ("python", 3, "ExactWhenLinear"),
}


def _engines(reps: int, horizon: float, h: float) -> dict:
    """ms per run through each loop of VARIANTS, interleaved; two cases: the paper's (NDC,
    Table 2, 1 rad step) and the ABI benchmark's (the controller's default gains, θ_ref = 1)."""
    cases = {"paper": TABLE_2[NDC], "abi_bench": None}
    loops = {name: ClosedLoop(engine=engine, fmi=fmi) for name, (engine, fmi, _) in VARIANTS.items()}
    times = {(case, name): [] for case in cases for name in loops}
    try:
        for name, loop in loops.items():
            loop.configure(plant={"stepping": VARIANTS[name][2]}, controller={"mode": NDC})
            for gains in cases.values():
                loop.simulate(Step(1.0), horizon, h, gains)  # warm up
        for _ in range(reps):
            for case, gains in cases.items():
                for name, loop in loops.items():
                    times[case, name].append(
                        _time(lambda loop=loop, gains=gains: loop.simulate(Step(1.0), horizon, h, gains))
                    )
    finally:
        for loop in loops.values():
            loop.close()
    out = {}
    for (case, name), ts in times.items():
        out[f"{case}_{name}_ms"] = 1e3 * statistics.median(ts)
        out[f"{case}_{name}_ms_min"] = 1e3 * min(ts)
    return out


def _rust_abi_bench(timeout: float = 1800) -> dict:
    """`cargo run --release -p abi-tests --example bench` on the binaries packaged in dist/ (every
    FMU's, extracted under the names the harness loads); its closed-loop lines (2000 steps, all six
    calls), with exact and with DOP853 plant steps."""
    with tempfile.TemporaryDirectory() as lib_dir:
        for fmu in sorted(PLANT_FMU.parent.glob("*.fmu")):
            model = fmu.stem
            with zipfile.ZipFile(fmu) as z:
                Path(lib_dir, f"lib{model}.so").write_bytes(z.read(f"binaries/linux64/{model}.so"))
        cmd = ["cargo", "run", "--release", "--quiet", "-p", "abi-tests", "--example", "bench"]
        try:
            done = subprocess.run(
                cmd,
                cwd=ROOT,
                capture_output=True,
                text=True,
                timeout=timeout,
                env={**os.environ, "FMU_LIB_DIR": lib_dir},
            )
        except (OSError, subprocess.TimeoutExpired) as error:
            return {"rust_error": str(error)}
    found = {
        how: re.search(rf"closed loop \(.*?{how} plant steps\).*?: (\d+) ns; a 2 s run", done.stdout)
        for how in ("exact", "DOP853")
    }
    if done.returncode != 0 or not all(found.values()):
        return {"rust_error": f"exit {done.returncode}: {(done.stderr or done.stdout)[-500:]}"}
    # the ms figure is printed to 2 decimals: from the ns per step instead
    ns = {how: float(m[1]) for how, m in found.items()}
    step = re.search(r"plant fmi2DoStep\s+h = 0.001\s+exact\s+(\d+) ns/call", done.stdout)
    dop853 = re.search(r"plant fmi2DoStep\s+h = 0.001\s+DOP853 tol 1e-10\s+(\d+) ns/call", done.stdout)
    return {
        "rust_ns_per_step": ns["exact"],
        "rust_ms": ns["exact"] * 2000 / 1e6,
        "rust_dop853_ms": ns["DOP853"] * 2000 / 1e6,
        "plant_step_exact_ns": float(step[1]) if step else None,
        "plant_step_dop853_ns": float(dop853[1]) if dop853 else None,
        "rust_command": " ".join(cmd),
    }


def _libcosim(reps: int, n: int = 2000, step_ns: int = 1_000_000) -> dict:
    """libcosim (libcosimpy) on the same two FMUs: plant outputs → controller, τ_m → plant, θ_ref = 1,
    the controller at its start values (libcosim cannot set the `mode` enumeration; the start is the
    NDC). Its fixed-step algorithm couples Jacobi-style; the time is simulate_until over n steps only."""
    try:
        from libcosimpy.CosimExecution import CosimExecution
        from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
        from libcosimpy.CosimObserver import CosimObserver
        from libcosimpy.CosimSlave import CosimLocalSlave
    except ImportError as error:
        return {"libcosim_error": str(error)}
    from fmpy import read_model_description

    log_output_level(CosimLogLevel.ERROR)
    vr = {
        fmu: {v.name: v.valueReference for v in read_model_description(str(fmu)).modelVariables}
        for fmu in (PLANT_FMU, CONTROLLER_FMU)
    }
    times = []
    for _ in range(reps + 1):
        execution = CosimExecution.from_step_size(step_size=step_ns)
        plant = execution.add_local_slave(local_slave=CosimLocalSlave(fmu_path=str(PLANT_FMU), instance_name="plant"))
        ctrl = execution.add_local_slave(
            local_slave=CosimLocalSlave(fmu_path=str(CONTROLLER_FMU), instance_name="controller")
        )
        for name in ("theta_l", "omega_l", "omega_m"):
            execution.connect_real_variables(plant, vr[PLANT_FMU][name], ctrl, vr[CONTROLLER_FMU][name])
        execution.connect_real_variables(ctrl, vr[CONTROLLER_FMU]["tau_m"], plant, vr[PLANT_FMU]["tau_m"])
        execution.real_initial_value(ctrl, vr[CONTROLLER_FMU]["theta_ref"], 1.0)
        observer = CosimObserver.create_last_value()
        execution.add_observer(observer=observer)
        times.append(_time(lambda execution=execution: execution.simulate_until(target_time=n * step_ns)))
        assert execution.status().current_time == n * step_ns, "libcosim did not reach the end"
        del execution
    times = times[1:]  # the first includes loading
    return {"libcosim_ms": 1e3 * statistics.median(times), "libcosim_ms_min": 1e3 * min(times)}


def _main_command(engine: str, stepping: str) -> float:
    """Wall time of the main command without the build (`SKIP_BUILD=1 scripts/run.sh`: the
    reproduction, paper 2's study and the reduced robust study) with an engine and a stepping."""
    with tempfile.TemporaryDirectory() as out:
        t0 = time.perf_counter()
        subprocess.run(
            ["bash", str(ROOT / "scripts" / "run.sh"), "--out", out, "--quiet"],
            cwd=ROOT,
            check=True,
            env={**os.environ, "SKIP_BUILD": "1", "FLEXJOINT_ENGINE": engine, "FLEXJOINT_STEPPING": stepping},
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        return time.perf_counter() - t0


def _native_against_rust(rounds: int, reps: int) -> dict:
    """The ABI benchmark `rounds` times, each right after `reps` native runs of its loop (the
    controller's defaults, θ_ref = 1, 2 s at 1 ms): the ratio of each pair, so that a change of
    the machine's load between rounds (it is shared) hits both sides of a ratio alike."""
    ratios, rust_ms, native_ms = [], [], []
    with ClosedLoop(engine="native") as loop:
        loop.configure(controller={"mode": NDC})
        loop.simulate(Step(1.0), 2.0, 1e-3)
        for _ in range(rounds):
            native = 1e3 * statistics.median(_time(lambda: loop.simulate(Step(1.0), 2.0, 1e-3)) for _ in range(reps))
            rust = _rust_abi_bench()
            if "rust_error" in rust:
                return rust
            rust_ms.append(rust["rust_ms"])
            native_ms.append(native)
            ratios.append(native / rust["rust_ms"])
    return {
        "rust_ms": statistics.median(rust_ms),
        "rust_dop853_ms": rust["rust_dop853_ms"],  # the last round's
        "plant_step_exact_ns": rust["plant_step_exact_ns"],
        "plant_step_dop853_ns": rust["plant_step_dop853_ns"],
        "rust_ms_rounds": rust_ms,
        "rust_command": rust["rust_command"],
        "native_ms_rounds": native_ms,
        "native_over_rust_rounds": ratios,
        "native_over_rust": statistics.median(ratios),
    }


def compare(
    reps: int = 30,
    horizon: float = 2.0,
    h: float = 1e-3,
    rust: bool = True,
    libcosim: bool = True,
    reproduction: bool = False,
    rust_rounds: int = 5,
) -> dict:
    """The 2000-step evaluation through every loop there is, in one run (medians of `reps`)."""
    out: dict = {
        "horizon_s": horizon,
        "h": h,
        "steps": int(round(horizon / h)),
        "reps": reps,
        "cpu_count": os.cpu_count(),
        "load_average_1min": os.getloadavg()[0],
    }
    out.update(_engines(reps, horizon, h))
    if rust:
        out.update(_native_against_rust(rust_rounds, max(5, reps // 3)))
    if libcosim:
        out.update(_libcosim(max(3, reps // 4), out["steps"], int(round(h * 1e9))))
    out["python_over_native"] = out["paper_python_ms"] / out["paper_native_ms"]
    out["dop853_over_exact_native"] = out["paper_native_dop853_ms"] / out["paper_native_ms"]
    if "libcosim_ms" in out:
        out["libcosim_over_native"] = out["libcosim_ms"] / out["abi_bench_native_ms"]
    if reproduction:  # interleaved, twice each: the main command with exact steps and with DOP853
        runs = {name: [] for name in ("native", "native_dop853")}
        for _ in range(2):
            for name in runs:
                engine, _, stepping = VARIANTS[name]
                runs[name].append(_main_command(engine, stepping))
        for name, ts in runs.items():
            out[f"main_command_{name}_s"] = min(ts)
            out[f"main_command_{name}_s_runs"] = ts
        out["main_command_exact_over_dop853"] = min(runs["native"]) / min(runs["native_dop853"])
    return out
