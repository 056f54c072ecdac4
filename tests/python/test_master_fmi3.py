"""The project's master on the FMI 3.0 edition of the FMUs (dist/fmi3/, flexjoint.fmu.Slave3 over
fmpy's FMU3Slave) against the FMI 2.0 edition (dist/, Slave over FMU2Slave), both on the Python
engine: every closed-loop case of test_closed_loop.py (the four single-link controller modes:
NDC, P-PI with motor and with link velocity, SMC) and of test_native_engine.py (the arm, both
feed-forward items, its stops and its integrator failure) gives the same trajectory to the bit;
FMU errors name the fmi3 function; the CLI writes the same files with ``--fmi 3``; the native
engine drives the FMI 3.0 edition too, bit for bit.
"""

from __future__ import annotations

import ctypes
import json
import os
import pathlib
import statistics
import subprocess
import sys
import time

import numpy as np
import pytest

import flexjoint
import test_closed_loop as link_cases
import test_native_engine as engine_cases
from flexjoint import ClosedLoop, FmuError, Step
from flexjoint.arm2 import Arm2Loop
from flexjoint.fmu import STEP_ENDED, Slave, Slave3, open_slave
from flexjoint.native import resolve_engine
from flexjoint.paper import NDC, TABLE_2
from flexjoint.paths import ARM2_IDS, SINGLE_LINK_IDS, fmu_file

same_bits, same_trajectory = engine_cases.same_bits, engine_cases.same_trajectory
H, HORIZON = 1e-3, 2.0
FOUR_MODES = {("NonlinearDamping", None), ("CascadePPI", "Motor"), ("CascadePPI", "Link"), ("SlidingMode", None)}


def fmi3_files(identifiers) -> tuple:
    paths = tuple(fmu_file(identifier, 3) for identifier in identifiers)
    for path in paths:
        if not path.is_file():
            pytest.fail(f"{path} not found: scripts/build-fmus.sh writes the FMI 3 edition there", pytrace=False)
    return paths


def both_editions(loop, fmi2_paths, fmi3_ids):
    """The same loop once per edition, Python engine: {2: FMI 2.0 loop, 3: FMI 3.0 loop}."""
    with (
        loop(*fmi2_paths, engine="python", fmi=2) as two,
        loop(*fmi3_files(fmi3_ids), engine="python", fmi=3) as three,
    ):
        yield {2: two, 3: three}


@pytest.fixture(scope="module")
def links(plant_fmu_path, controller_fmu_path):
    """One single-link loop per edition, Python engine."""
    yield from both_editions(ClosedLoop, (plant_fmu_path, controller_fmu_path), SINGLE_LINK_IDS)


@pytest.fixture(scope="module")
def arms(arm2_fmu_path, arm2_controller_fmu_path):
    yield from both_editions(Arm2Loop, (arm2_fmu_path, arm2_controller_fmu_path), ARM2_IDS)


def test_the_loops_load_the_edition_asked_for(links, arms):
    for loops in (links, arms):
        assert {fmi: loop.fmi for fmi, loop in loops.items()} == {2: 2, 3: 3}
        assert all(loop.engine == "python" for loop in loops.values())
    assert type(links[2].plant) is Slave and type(links[3].plant) is Slave3
    assert type(arms[3].arm) is Slave3 and type(arms[3].controller) is Slave3
    assert links[3].plant.description.fmiVersion == "3.0" and links[3].plant.path.parent.name == "fmi3"


# --------------------------------------------------------------------------- single link


def test_the_cases_cover_the_four_controller_modes():
    covered = {
        (s["mode"], s.get("velocity_feedback"))
        for s in (case.controller_settings() for case in link_cases.CASES.values())
    }
    assert covered >= FOUR_MODES


@pytest.mark.parametrize("name", list(link_cases.CASES))
def test_single_link_cases_are_bit_identical_to_fmi2(name, links):
    case = link_cases.CASES[name]
    runs = {fmi: link_cases.run_fmus(loop, case) for fmi, loop in links.items()}
    assert np.abs(runs[2].theta_l).max() > 0.1, "the loop moves the link"
    same_trajectory(runs[2], runs[3])


def test_the_enumeration_items_set_through_fmi3_set_int64_select_four_laws(links):
    """mode and velocity_feedback by item name (fmi3SetInt64): four different trajectories, each
    the one FMI 2 gives for the same items."""
    runs = {}
    for mode, feedback in sorted(FOUR_MODES, key=str):
        settings = {"mode": mode, **({"velocity_feedback": feedback} if feedback else {})}
        plant = {"C": 0.02} if feedback == "Link" else {}  # a link-velocity inner loop needs shaft damping
        out = {}
        for fmi, loop in links.items():
            loop.configure(plant=plant, controller=settings)
            out[fmi] = loop.simulate(Step(1.0), 1.0, H, link_cases.PPI_LINK.gains() if feedback == "Link" else None)
        same_trajectory(out[2], out[3])
        runs[mode, feedback] = out[3].tau_m.tobytes()
    assert len(set(runs.values())) == 4


def test_an_unknown_item_is_refused_by_name_and_a_wrong_value_by_the_fmu(links):
    loop = links[3]
    with pytest.raises(ValueError, match="'Bangbang' is not one of"):
        loop.configure(controller={"mode": "Bangbang"})
    loop.controller.log.clear()
    with pytest.raises(FmuError) as info:
        loop.configure(controller={"mode": 7})
    # the FMU's own message, routed through instanceEnvironment to this instance's log
    assert info.value.function == "fmi3SetInt64" and info.value.instance == "controller"
    assert "fmi3SetInt64" in str(info.value) and "mode" in str(info.value)
    assert not loop.plant.log or all(r.status < 2 for r in loop.plant.log)


@pytest.mark.parametrize("reuse", ["state", "reset"])
def test_runs_restore_the_stored_states_or_reset_alike(reuse, plant_fmu_path, controller_fmu_path):
    """Several runs on the same instances, other gains in between: fmi3SetFMUState (or fmi3Reset
    and a new initialization) brings both FMUs back to t = 0, as in FMI 2."""
    files = {2: (plant_fmu_path, controller_fmu_path), 3: fmi3_files(SINGLE_LINK_IDS)}
    runs = {}
    for fmi, (plant, controller) in files.items():
        with ClosedLoop(plant, controller, reuse=reuse, engine="python", fmi=fmi) as loop:
            loop.configure(controller={"mode": NDC})
            components = (loop.plant.component, loop.controller.component)
            first = loop.simulate(Step(1.0), 1.0, H, TABLE_2[NDC])
            other = loop.simulate(Step(1.0), 1.0, H, {**TABLE_2[NDC], "Kp": 3.0})
            again = loop.simulate(Step(1.0), 1.0, H, TABLE_2[NDC])
            assert (loop.plant.component, loop.controller.component) == components and loop.runs == 3
            same_trajectory(first, again)
            assert np.abs(other.theta_l - first.theta_l).max() > 1e-3
            runs[fmi] = (first, other)
    for a, b in zip(runs[2], runs[3], strict=True):
        same_trajectory(a, b)


def test_a_diverging_plant_fails_alike_with_the_fmi3_function_named(plant_fmu_path, controller_fmu_path):
    """K_d = −5: the plant's integrator gives up in fmi3DoStep where it does in fmi2DoStep, with
    the same rows up to there; then the instances go on from their stored states."""
    files = {2: (plant_fmu_path, controller_fmu_path), 3: fmi3_files(SINGLE_LINK_IDS)}
    out = {}
    for fmi, pair in files.items():
        with ClosedLoop(*pair, engine="python", fmi=fmi) as loop:
            loop.configure(controller={"mode": NDC})
            with pytest.raises(FmuError) as info:
                loop.simulate(Step(1.0), 1.0, H, {**TABLE_2[NDC], "Kd": -5.0})
            failure = loop.cosim.failure
            after = loop.simulate(Step(1.0), 0.5, H, TABLE_2[NDC])
            out[fmi] = (engine_cases.describe(info.value), failure, after)
    (e2, f2, after2), (e3, f3, after3) = out[2], out[3]
    assert e2[:3] == ("plant", "fmi2DoStep", 3) and e3[:3] == ("plant", "fmi3DoStep", 3)
    assert (f2.point, f2.time) == (f3.point, f3.time) and 0.0 < f3.time < 1.0
    assert any("fmi3DoStep" in message for _, _, message in e3[4])
    same_bits(f2.rows[: f2.point + 1], f3.rows[: f3.point + 1], "rows up to the failure")
    same_trajectory(after2, after3)


def test_a_nan_reference_is_refused_in_fmi3_set_float64(links):
    def nan_from_half(t):
        theta, omega = Step(1.0)(t)
        return np.where(t >= 0.5, np.nan, theta), omega

    (e2, t2, _), (e3, t3, _) = (engine_cases.fail_and_continue(links[f], nan_from_half, TABLE_2[NDC]) for f in (2, 3))
    assert e2[:3] == ("controller", "fmi2SetReal", 3) and e3[:3] == ("controller", "fmi3SetFloat64", 3)
    assert t2 == t3 == 0.5 and "theta_ref" in e3[3]


def test_a_step_that_asks_to_terminate_ends_the_run(links):
    """fmi3DoStep returning OK with terminateSimulation = true (our FMUs never do): a fixed-step
    loop cannot go on, so the run ends there with an FmuError that says so."""
    loop = links[3]
    loop.configure(controller={"mode": NDC})
    plant = loop.plant
    real = plant.raw("fmi3DoStep")

    def terminating(instance, t, h, no_set_prior, event, terminate, early, last):
        status = real(instance, t, h, no_set_prior, event, terminate, early, last)
        if t >= 0.25 - h / 2:
            ctypes.c_bool.from_address(terminate).value = True
        return status

    plant._raw["fmi3DoStep"], plant._loop = terminating, None
    try:
        with pytest.raises(FmuError, match="fmi3DoStep returned early.*set terminateSimulation") as info:
            loop.simulate(Step(1.0), 1.0, H, TABLE_2[NDC])
    finally:
        plant._raw["fmi3DoStep"], plant._loop = real, None
    failure = loop.cosim.failure
    assert (failure.function, failure.status, failure.point) == ("fmi3DoStep", STEP_ENDED, 250)
    assert info.value.status == STEP_ENDED
    full = loop.simulate(Step(1.0), 1.0, H, TABLE_2[NDC])  # the real step again, from the stored state
    assert full.t[-1] == 1.0 and np.isfinite(full.theta_l).all()


# --------------------------------------------------------------------------- two-link arm


@pytest.mark.parametrize("name", list(engine_cases.ARM_CASES))
def test_arm_cases_are_bit_identical_to_fmi2(name, arms):
    settings, reference, horizon, h, gains, options = engine_cases.ARM_CASES[name]
    runs = {}
    for fmi, loop in arms.items():
        loop.configure(**settings)
        runs[fmi] = loop.simulate(reference, horizon, h, gains=gains, **options)
    if name == "integrator-failure":  # the reason names the FMI call that failed
        assert runs[2].reason.startswith("the arm's integrator failed") and "fmi2DoStep" in runs[2].reason
        assert "fmi3DoStep" in runs[3].reason
        runs[3].reason = runs[3].reason.replace("fmi3DoStep", "fmi2DoStep")
    engine_cases.same_arm_trajectory(runs[2], runs[3])
    assert runs[3].diverged == (name.startswith("diverging") or name in ("tracking-error-limit", "integrator-failure"))


def test_the_arm_feedforward_items_select_different_laws(arms):
    out = {}
    for item in ("None", "ModelBased"):
        runs = {}
        for fmi, loop in arms.items():
            loop.configure(controller={"feedforward": item})
            runs[fmi] = loop.simulate(engine_cases.REFERENCE, HORIZON, H, gains=engine_cases.SMOOTH)
        engine_cases.same_arm_trajectory(runs[2], runs[3])
        assert not runs[3].diverged
        out[item] = runs[3].tau
    assert np.abs(out["None"] - out["ModelBased"]).max() > 1e-3


# --------------------------------------------------------------------------- engines and editions


def test_the_native_engine_drives_fmi3_to_the_bit(monkeypatch, links, plant_fmu_path):
    """The native loop on the FMI 3.0 edition (fmi3GetFloat64, fmi3SetFloat64, fmi3DoStep):
    the Python engine's trajectory on FMI 3, and so FMI 2's, bit for bit; the editions mix; "auto"
    and the default choose it, and ``$FLEXJOINT_ENGINE`` is honoured."""
    files = fmi3_files(SINGLE_LINK_IDS)
    monkeypatch.delenv("FLEXJOINT_ENGINE", raising=False)
    gains = TABLE_2[NDC]
    links[2].configure(controller={"mode": NDC})
    fmi2_python = links[2].simulate(Step(1.0), HORIZON, H, gains)
    with ClosedLoop(*files, engine="native", fmi=3) as native, ClosedLoop(*files) as default:
        assert native.engine == default.engine == "native" and native.fmi == 3
        for loop in (native, default):
            loop.configure(controller={"mode": NDC})
            same_trajectory(loop.simulate(Step(1.0), HORIZON, H, gains), fmi2_python)
        native.engine = "python"
        same_trajectory(native.simulate(Step(1.0), HORIZON, H, gains), fmi2_python)
    monkeypatch.setenv("FLEXJOINT_ENGINE", "python")
    with ClosedLoop(*files) as chosen:
        assert chosen.engine == "python"
    monkeypatch.delenv("FLEXJOINT_ENGINE")
    assert resolve_engine("auto", 3) == resolve_engine(None, 3) == "native"
    with ClosedLoop(plant_fmu_path, files[1], engine="native") as mixed:  # FMI 2 plant, FMI 3 controller
        assert (type(mixed.plant), type(mixed.controller), mixed.engine) == (Slave, Slave3, "native")
        mixed.configure(controller={"mode": NDC})
        same_trajectory(mixed.simulate(Step(1.0), HORIZON, H, gains), fmi2_python)


@pytest.mark.parametrize("name", list(engine_cases.ARM_CASES))
def test_the_native_engine_drives_the_fmi3_arm_to_the_bit(name, arms):
    settings, reference, horizon, h, gains, options = engine_cases.ARM_CASES[name]
    runs = {}
    for engine in ("python", "native"):
        arms[3].engine = engine
        arms[3].configure(**settings)
        runs[engine] = arms[3].simulate(reference, horizon, h, gains=gains, **options)
    arms[3].engine = "python"
    engine_cases.same_arm_trajectory(runs["python"], runs["native"])
    if name == "integrator-failure":
        assert "fmi3DoStep" in runs["native"].reason


def test_the_edition_picks_the_archives_and_a_mismatch_is_refused(monkeypatch, plant_fmu_path):
    monkeypatch.delenv("FLEXJOINT_ENGINE", raising=False)
    monkeypatch.setenv("FLEXJOINT_FMI", "3")
    with ClosedLoop() as loop:  # dist/fmi3/ by default
        assert loop.fmi == 3 and loop.plant.path == fmu_file(SINGLE_LINK_IDS[0], 3)
        assert loop.engine == "native"
    monkeypatch.delenv("FLEXJOINT_FMI")
    with Arm2Loop(engine="python", fmi=3) as arm:
        assert arm.arm.path == fmu_file(ARM2_IDS[0], 3) and arm.controller.path == fmu_file(ARM2_IDS[1], 3)
    with pytest.raises(ValueError, match="is an FMI 2 archive, and fmi=3"):
        ClosedLoop(plant_fmu_path, None, engine="python", fmi=3)
    with pytest.raises(ValueError, match="use Slave3"):
        Slave(fmu_file(SINGLE_LINK_IDS[0], 3))
    with pytest.raises(ValueError, match="use Slave "):
        Slave3(plant_fmu_path)
    with pytest.raises(ValueError, match="fmi must be 2 or 3"):
        fmu_file("FlexibleJointPlant", 1)
    monkeypatch.setenv("FLEXJOINT_FMI", "4")
    with pytest.raises(ValueError, match="FLEXJOINT_FMI must be 2 or 3"):
        ClosedLoop(engine="python")
    with open_slave(fmu_file(SINGLE_LINK_IDS[1], 3), "c") as slave:
        assert type(slave) is Slave3 and slave.name == "c"


# --------------------------------------------------------------------------- command line


def cli(*args: str, tmp_path=None) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k not in ("FLEXJOINT_ENGINE", "FLEXJOINT_FMI")}
    package = str(pathlib.Path(flexjoint.__file__).resolve().parents[1])  # the flexjoint under test
    env["PYTHONPATH"] = os.pathsep.join([package, *filter(None, [env.get("PYTHONPATH")])])
    return subprocess.run(
        [sys.executable, "-m", "flexjoint", *args], capture_output=True, text=True, env=env, cwd=tmp_path, timeout=600
    )


def test_cli_simulate_fmi3_writes_what_fmi2_writes(tmp_path):
    outputs = {}
    for fmi in ("2", "3"):
        csv = tmp_path / f"fmi{fmi}.csv"
        args = ("simulate", "--controller", "ppi", "--experiment", "sine", "--long-factor", "2")
        done = cli(*args, "--engine", "python", "--fmi", fmi, "--csv", str(csv))
        assert done.returncode == 0, done.stderr
        outputs[fmi] = (done.stdout, csv.read_bytes())
    assert outputs["2"] == outputs["3"]
    row = json.loads(outputs["3"][0])
    assert row["controller"] == "CascadePPI" and row["run_error"] is None and row["sse"] > 0
    assert row["stability"]["long_run"] is not None
    header, *lines = outputs["3"][1].decode().splitlines()
    assert header.startswith("t,theta_ref") and len(lines) == 4001
    # --engine native (the default) writes the same
    native = tmp_path / "native.csv"
    args = ("simulate", "--controller", "ppi", "--experiment", "sine", "--long-factor", "2")
    done = cli(*args, "--engine", "native", "--fmi", "3", "--csv", str(native))
    assert done.returncode == 0, done.stderr
    assert (done.stdout, native.read_bytes()) == outputs["3"]


def test_cli_tune_fmi3_makes_the_same_evaluations(tmp_path):
    out = {}
    for fmi in ("2", "3"):
        args = ("tune", "--controller", "ndc", "--maxfev", "12", "--long-factor", "1", "--quiet")
        done = cli(*args, "--engine", "python", "--fmi", fmi, "--json", str(tmp_path / f"t{fmi}.json"))
        assert done.returncode == 0, done.stderr
        out[fmi] = json.loads((tmp_path / f"t{fmi}.json").read_text())
    for result in out.values():  # wall-clock times
        result["tuning"].pop("elapsed_s")
        result["tuning"].pop("ms_per_evaluation")
    assert out["2"]["history"] == out["3"]["history"] and len(out["3"]["history"]) >= 12
    assert out["2"] == out["3"]


def test_cli_rejects_fmi_with_an_ssp_package(tmp_path):
    done = cli("simulate", "--ssp", "x.ssp", "--fmi", "3", tmp_path=tmp_path)
    assert done.returncode == 2 and "SSP package brings its own FMUs" in done.stderr


# --------------------------------------------------------------------------- cost


def test_closed_loop_run_time_fmi2_vs_fmi3(links, report):
    """A 2 s closed-loop run at h = 1 ms (NDC, Table 2) on the Python engine, per edition: medians
    of interleaved runs (the FMI 3 loop adapts three calls in Python, see Slave3.loop_functions)."""
    times: dict[int, list[float]] = {2: [], 3: []}
    results = {}
    for loop in links.values():
        loop.configure(controller={"mode": NDC})
    for _ in range(15):
        for fmi, loop in links.items():
            start = time.perf_counter()
            results[fmi] = loop.simulate(Step(1.0), HORIZON, H, TABLE_2[NDC])
            times[fmi].append(time.perf_counter() - start)
    same_trajectory(results[2], results[3])
    ms = {fmi: 1e3 * statistics.median(t) for fmi, t in times.items()}
    report(
        f"2 s closed loop at 1 ms, Python engine, median of 15: FMI 2 {ms[2]:.1f} ms, FMI 3 {ms[3]:.1f} ms "
        f"({ms[3] / ms[2]:.2f}x); fastest {1e3 * min(times[2]):.1f} / {1e3 * min(times[3]):.1f} ms"
    )
    assert ms[3] < 5 * ms[2]  # the same FMU work; a thin Python adapter more per call
