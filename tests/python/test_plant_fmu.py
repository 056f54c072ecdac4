"""Tests of dist/FlexibleJointPlant.fmu (FMI 2.0 Co-Simulation) against the spec (docs/model.md §1)
and an independent scipy reference (reference.py).

Value references are always read from modelDescription.xml.
"""

from __future__ import annotations

import dataclasses

import fmpy
import numpy as np
import pytest

import reference as ref
from plant_driver import OUTPUT_NAMES, run_plant

T_END = 2.0
TAU_STEP = 0.1  # N.m, step in tau_m applied from t = 0
ANGLE_TOL = 1e-8  # rad
VELOCITY_TOL = 1e-6  # rad/s

PARAMETER_DEFAULTS = {
    "J_m": 0.00143,
    "J_l": 0.00173,
    "K": 10.658,
    "C": 0.0,
    "m_link": 0.0,
    "d_link": 0.5,
    "g": 9.81,
    "theta_l_start": 0.0,
    "omega_l_start": 0.0,
    "theta_m_start": 0.0,
    "omega_m_start": 0.0,
}
INPUTS = ("tau_m", "tau_l")
START_PARAMETERS = ("theta_l_start", "omega_l_start", "theta_m_start", "omega_m_start")

# Open-loop accuracy cases: FMU values by name (parameters and inputs) -> the same for the reference.
ACCURACY_CASES = {
    # horizontal arm, undamped: rigid-body parabola + 18.57 Hz shaft oscillation
    "linear": {"C": 0.0, "m_link": 0.0, "tau_m": TAU_STEP},
    # vertical arm, released from 0.3 rad with a relaxed shaft: the sin(theta_l) term matters
    "gravity": {"C": 0.0, "m_link": 0.5, "theta_l_start": 0.3, "theta_m_start": 0.3, "tau_m": TAU_STEP},
    # every parameter and input that the other cases leave at zero
    "gravity_damped_load_all_starts": {
        "C": 0.01,
        "m_link": 0.5,
        "theta_l_start": 0.3,
        "omega_l_start": 0.5,
        "theta_m_start": 0.25,
        "omega_m_start": -1.0,
        "tau_m": TAU_STEP,
        "tau_l": 0.02,
    },
}
STEP_SIZES = (1e-4, 1e-3, 1e-2)


def params_for(values: dict[str, float]) -> ref.PlantParams:
    """Reference parameters for FMU `values` (by FMU variable name; others at their defaults)."""
    full = {**PARAMETER_DEFAULTS, **values}
    return ref.PlantParams(**{f.name: full[f.name] for f in dataclasses.fields(ref.PlantParams)})


def start_state(values: dict[str, float]) -> list[float]:
    full = {**PARAMETER_DEFAULTS, **values}
    return [full[name] for name in START_PARAMETERS]


def reference_for(values: dict[str, float], times: np.ndarray) -> np.ndarray:
    """Reference states (theta_l, omega_l, theta_m, omega_m) at `times` for FMU `values`."""
    return ref.simulate(
        times,
        params_for(values),
        tau_m=values.get("tau_m", 0.0),
        tau_l=values.get("tau_l", 0.0),
        x0=start_state(values),
    )


def max_errors(states: np.ndarray, expected: np.ndarray) -> tuple[float, float]:
    """(max angle error, max velocity error) over all points."""
    err = np.abs(states - expected)
    return float(err[:, [0, 2]].max()), float(err[:, [1, 3]].max())


# --------------------------------------------------------------------------- modelDescription


def test_plant_fmu_exists(plant_fmu_candidate, plant_fmu_missing_message):
    """Fails (with the path) when dist/FlexibleJointPlant.fmu was not built; the other tests then error."""
    assert plant_fmu_candidate.is_file(), plant_fmu_missing_message
    assert plant_fmu_candidate.stat().st_size > 0


def test_interface_matches_spec(plant_model_description):
    md = plant_model_description
    assert md.fmiVersion == "2.0"
    assert md.coSimulation is not None, "no <CoSimulation> element"
    assert md.coSimulation.modelIdentifier == "FlexibleJointPlant"
    assert md.modelName == "FlexibleJointPlant"

    variables = {v.name: v for v in md.modelVariables}
    expected_names = set(INPUTS) | set(OUTPUT_NAMES) | set(PARAMETER_DEFAULTS)
    missing = expected_names - variables.keys()
    assert not missing, f"missing variables: {sorted(missing)}"

    wrong = []
    for name in INPUTS:
        v = variables[name]
        if v.causality != "input" or v.type != "Real" or v.start is None or float(v.start) != 0.0:
            wrong.append(f"{name}: causality={v.causality} type={v.type} start={v.start}")
    for name in OUTPUT_NAMES:
        v = variables[name]
        if v.causality != "output" or v.type != "Real":
            wrong.append(f"{name}: causality={v.causality} type={v.type}")
    for name, default in PARAMETER_DEFAULTS.items():
        v = variables[name]
        if v.causality != "parameter" or v.type != "Real" or v.start is None or float(v.start) != default:
            wrong.append(f"{name}: causality={v.causality} type={v.type} start={v.start} (want {default})")
    assert not wrong, "variables differ from docs/model.md:\n" + "\n".join(wrong)

    output_names = [u.variable.name for u in md.outputs]
    assert sorted(output_names) == sorted(OUTPUT_NAMES)

    units = {
        "tau_m": "N.m",
        "tau_l": "N.m",
        "tau_s": "N.m",
        "theta_l": "rad",
        "theta_m": "rad",
        "omega_l": "rad/s",
        "omega_m": "rad/s",
    }
    wrong_units = {n: variables[n].unit for n, u in units.items() if variables[n].unit != u}
    assert not wrong_units, f"units differ from docs/model.md: {wrong_units}"


def test_default_experiment_tolerance_is_tight(plant_model_description, report):
    de = plant_model_description.defaultExperiment
    assert de is not None and de.tolerance is not None, "no DefaultExperiment tolerance"
    report(f"DefaultExperiment tolerance = {de.tolerance}")
    # the accuracy tests below rely on the default; it must be far tighter than 1e-8 rad / 2 s
    assert 0 < float(de.tolerance) <= 1e-8


# --------------------------------------------------------------------------- simulation


def test_simulate_fmu_runs(plant_fmu_path, report):
    result = fmpy.simulate_fmu(
        str(plant_fmu_path),
        fmi_type="CoSimulation",
        start_time=0.0,
        stop_time=1.0,
        output_interval=1e-3,
        start_values={"tau_m": TAU_STEP},
        output=list(OUTPUT_NAMES),
    )
    assert len(result) == 1001
    for name in OUTPUT_NAMES:
        assert np.all(np.isfinite(result[name])), f"{name} has non-finite values"
    assert result["theta_l"][-1] > 0.0

    times = np.asarray(result["time"], dtype=float)
    np.testing.assert_allclose(times, np.arange(1001) * 1e-3, rtol=0, atol=1e-12)
    states = np.column_stack([result[n] for n in ("theta_l", "omega_l", "theta_m", "omega_m")])
    angle_err, velocity_err = max_errors(states, reference_for({"tau_m": TAU_STEP}, times))
    report(
        f"simulate_fmu vs reference: max angle error {angle_err:.3e} rad, max velocity error {velocity_err:.3e} rad/s"
    )
    assert angle_err <= ANGLE_TOL
    assert velocity_err <= VELOCITY_TOL


@pytest.mark.parametrize("h", STEP_SIZES, ids=lambda h: f"h={h:g}")
@pytest.mark.parametrize("case", list(ACCURACY_CASES))
def test_open_loop_step_accuracy(case, h, plant_model_description, plant_unzip_dir, report):
    values = ACCURACY_CASES[case]
    n = int(round(T_END / h))
    run = run_plant(plant_model_description, plant_unzip_dir, h, n, values)
    states = run.states()
    assert np.all(np.isfinite(states)), "non-finite outputs"

    expected = reference_for(values, run.times)
    # initial outputs are the start parameters
    np.testing.assert_array_equal(
        states[0], start_state(values), err_msg="outputs at t=0 differ from the *_start parameters"
    )

    angle_err, velocity_err = max_errors(states, expected)
    k_a = int(np.abs(states - expected)[:, [0, 2]].max(axis=1).argmax())
    k_v = int(np.abs(states - expected)[:, [1, 3]].max(axis=1).argmax())
    report(
        f"max angle error {angle_err:.3e} rad (t={run.times[k_a]:.4f}), "
        f"max velocity error {velocity_err:.3e} rad/s (t={run.times[k_v]:.4f})"
    )
    assert angle_err <= ANGLE_TOL, f"angle error {angle_err:.3e} rad > {ANGLE_TOL} at t={run.times[k_a]}"
    assert velocity_err <= VELOCITY_TOL, (
        f"velocity error {velocity_err:.3e} rad/s > {VELOCITY_TOL} at t={run.times[k_v]}"
    )


def test_shaft_torque_output(plant_model_description, plant_unzip_dir, report):
    values = ACCURACY_CASES["gravity_damped_load_all_starts"]
    assert values["C"] != 0.0
    h = 1e-3
    run = run_plant(plant_model_description, plant_unzip_dir, h, int(round(T_END / h)), values)
    p = params_for(values)
    out = run.outputs
    from_outputs = p.K * (out["theta_m"] - out["theta_l"]) + p.C * (out["omega_m"] - out["omega_l"])
    # K (theta_m - theta_l) cancels digits of angles up to a few rad: allow that rounding.
    scale = p.K * np.maximum(np.abs(out["theta_m"]), np.abs(out["theta_l"])) + p.C * np.maximum(
        np.abs(out["omega_m"]), np.abs(out["omega_l"])
    )
    allowed = 1e-12 + 64 * np.finfo(float).eps * scale
    diff = np.abs(out["tau_s"] - from_outputs)
    report(
        f"max |tau_s - (K dtheta + C domega)| = {diff.max():.3e} N.m (max |tau_s| = {np.abs(out['tau_s']).max():.3f})"
    )
    assert np.all(diff <= allowed), (
        f"tau_s differs from K(theta_m-theta_l)+C(omega_m-omega_l) by up to {diff.max():.3e}"
    )
    # and the shaft torque is not trivially zero in this case
    assert np.abs(out["tau_s"]).max() > 0.1

    expected = ref.shaft_torque(reference_for(values, run.times), p)
    tau_err = np.abs(out["tau_s"] - expected).max()
    # |d tau_s| <= K |d angle| + C |d velocity|
    assert tau_err <= p.K * 2 * ANGLE_TOL + p.C * 2 * VELOCITY_TOL


def test_setup_experiment_tolerance_is_honoured(plant_model_description, plant_unzip_dir, report):
    """Loose tolerance -> clearly larger error than the default; 1e-12 -> at least as accurate.

    Large communication steps (0.1 s, ~2 periods of the 18.6 Hz mode) so that the integrator's
    own step control, not the communication grid, limits its step size. Errors against the exact
    closed-form solution of the linear case, normalised by the accuracy budget (1e-8 rad, 1e-6 rad/s).
    The linear plant steps exactly by default: DOP853 is forced (stepping = Dop853, 2) for this,
    and the exact steps are checked to be the same for every tolerance.
    """
    values = ACCURACY_CASES["linear"]
    h = 0.1
    n = int(round(T_END / h))
    p = params_for(values)

    def error(tolerance, stepping=2):
        run = run_plant(
            plant_model_description, plant_unzip_dir, h, n, values, tolerance=tolerance, integers={"stepping": stepping}
        )
        states = run.states()
        assert np.all(np.isfinite(states))
        a, v = max_errors(states, ref.linear_closed_form(run.times, p, tau_m=TAU_STEP))
        return a, v, max(a / ANGLE_TOL, v / VELOCITY_TOL)

    exact = {tol: error(tol, stepping=1) for tol in (None, 1e-4, 1e-12)}
    assert len(set(exact.values())) == 1 and exact[None][2] <= 0.01, f"exact steps: {exact}"

    a_def, v_def, e_def = error(None)
    a_loose, v_loose, e_loose = error(1e-4)
    a_tight, v_tight, e_tight = error(1e-12)
    for label, a, v in (("default", a_def, v_def), ("1e-4", a_loose, v_loose), ("1e-12", a_tight, v_tight)):
        report(f"tolerance {label}: max angle error {a:.3e} rad, max velocity error {v:.3e} rad/s")

    # 1e-12 meets the accuracy budget even on this coarse grid
    assert e_tight <= 1.0, f"tolerance 1e-12: {a_tight:.3e} rad / {v_tight:.3e} rad/s"
    # a loose tolerance must visibly degrade the result: 10x the default's error and above
    # 1e-9 rad / 1e-7 rad/s (a tolerance that is ignored gives the same error as the default)
    assert e_loose > 10 * e_def and e_loose > 0.1, (
        f"tolerance 1e-4 not honoured? errors: default {a_def:.3e} rad / {v_def:.3e} rad/s, "
        f"1e-4 {a_loose:.3e} rad / {v_loose:.3e} rad/s"
    )
    # 1e-12 at least as accurate as the default, up to a noise floor well below the budget
    # (rounding of ~60 rad angles over ~10^4 steps): 1e-3 of the budget = 1e-11 rad, 1e-9 rad/s
    assert e_tight <= max(1.5 * e_def, 1e-3), (
        f"tolerance 1e-12 less accurate than the default: {a_tight:.3e} rad / {v_tight:.3e} rad/s "
        f"vs {a_def:.3e} rad / {v_def:.3e} rad/s"
    )


def test_two_instances_are_independent(plant_model_description, plant_unzip_dir, report):
    """Two instances in one process (same shared library), stepped alternately, with different
    parameters and inputs: each must follow its own reference (no state shared between instances)."""
    from fmpy.fmi2 import FMU2Slave

    md = plant_model_description
    vr = {v.name: v.valueReference for v in md.modelVariables}
    cases = [ACCURACY_CASES["linear"], ACCURACY_CASES["gravity_damped_load_all_starts"]]
    h, n = 1e-3, 500
    out_vrs = [vr[name] for name in ("theta_l", "omega_l", "theta_m", "omega_m")]
    fmus, data = [], [np.empty((n + 1, 4)) for _ in cases]
    try:
        for i in range(len(cases)):
            fmu = FMU2Slave(
                guid=md.guid,
                unzipDirectory=str(plant_unzip_dir),
                modelIdentifier=md.coSimulation.modelIdentifier,
                instanceName=f"plant{i}",
            )
            fmu.instantiate()
            fmus.append(fmu)
        for fmu, values in zip(fmus, cases, strict=True):
            fmu.setupExperiment(startTime=0.0)
            fmu.enterInitializationMode()
            fmu.setReal([vr[name] for name in values], [float(x) for x in values.values()])
        for fmu in fmus:
            fmu.exitInitializationMode()
        for fmu, d in zip(fmus, data, strict=True):
            d[0] = fmu.getReal(out_vrs)
        for k in range(n):
            for fmu, d in zip(fmus, data, strict=True):
                fmu.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
                d[k + 1] = fmu.getReal(out_vrs)
        for fmu in fmus:
            fmu.terminate()
    finally:
        for fmu in fmus:
            fmu.freeInstance()
        for fmu in fmus:
            fmu.freeLibrary()
    times = np.arange(n + 1) * h
    for values, d in zip(cases, data, strict=True):
        angle_err, velocity_err = max_errors(d, reference_for(values, times))
        report(
            f"instance with {sorted(values)}: max angle error {angle_err:.3e} rad, velocity {velocity_err:.3e} rad/s"
        )
        assert angle_err <= ANGLE_TOL
        assert velocity_err <= VELOCITY_TOL


def _new_slave(md, unzip_dir, name="plant"):
    from fmpy.fmi2 import FMU2Slave

    return FMU2Slave(
        guid=md.guid, unzipDirectory=str(unzip_dir), modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name
    )


def _initialized_slave(md, unzip_dir, values):
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = _new_slave(md, unzip_dir)
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setReal([vr[name] for name in values], [float(x) for x in values.values()])
    fmu.exitInitializationMode()
    return fmu, [vr[name] for name in ("theta_l", "omega_l", "theta_m", "omega_m")]


def test_variable_communication_steps(plant_model_description, plant_unzip_dir, report):
    """canHandleVariableCommunicationStepSize: an irregular grid (0.05 ms .. 30 ms) is as accurate."""
    md = plant_model_description
    assert md.coSimulation.canHandleVariableCommunicationStepSize, "the plant declares variable steps"
    values = ACCURACY_CASES["gravity_damped_load_all_starts"]
    rng = np.random.default_rng(12345)
    steps = rng.choice([5e-5, 1e-4, 1e-3, 2.5e-3, 1e-2, 3e-2], size=200)
    times = np.concatenate([[0.0], np.cumsum(steps)])
    fmu, out_vrs = _initialized_slave(md, plant_unzip_dir, values)
    data = np.empty((times.size, 4))
    try:
        data[0] = fmu.getReal(out_vrs)
        for k in range(steps.size):
            fmu.doStep(currentCommunicationPoint=times[k], communicationStepSize=times[k + 1] - times[k])
            data[k + 1] = fmu.getReal(out_vrs)
        fmu.terminate()
    finally:
        fmu.freeInstance()
        fmu.freeLibrary()
    angle_err, velocity_err = max_errors(data, reference_for(values, times))
    report(
        f"irregular grid to t={times[-1]:.3f}: max angle error {angle_err:.3e} rad, velocity {velocity_err:.3e} rad/s"
    )
    assert angle_err <= ANGLE_TOL
    assert velocity_err <= VELOCITY_TOL


def test_get_set_fmu_state(plant_model_description, plant_unzip_dir):
    """canGetAndSetFMUstate / canSerializeFMUstate (declared): restoring a saved state (directly or
    through serialization) and stepping again reproduces the same outputs exactly."""
    md = plant_model_description
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate, (
        "the plant declares FMU states"
    )
    values = ACCURACY_CASES["gravity_damped_load_all_starts"]
    h, n_first, n_second = 1e-3, 300, 200
    fmu, out_vrs = _initialized_slave(md, plant_unzip_dir, values)

    def run(k0):
        rows = []
        for k in range(k0, k0 + n_second):
            fmu.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
            rows.append(fmu.getReal(out_vrs))
        return np.array(rows)

    try:
        for k in range(n_first):
            fmu.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
        at_save = fmu.getReal(out_vrs)
        state = fmu.getFMUstate()
        first = run(n_first)

        fmu.setFMUstate(state)
        assert fmu.getReal(out_vrs) == at_save, "outputs after setFMUstate differ from those at getFMUstate"
        again = run(n_first)
        np.testing.assert_array_equal(again, first)

        if md.coSimulation.canSerializeFMUstate:
            blob = fmu.serializeFMUstate(state)
            assert len(blob) > 0
            restored = fmu.deSerializeFMUstate(blob)
            fmu.setFMUstate(restored)
            assert fmu.getReal(out_vrs) == at_save
            np.testing.assert_array_equal(run(n_first), first)
            fmu.freeFMUstate(restored)
        fmu.freeFMUstate(state)
        fmu.terminate()
    finally:
        fmu.freeInstance()
        fmu.freeLibrary()

    expected = reference_for(values, np.arange(n_first + n_second + 1) * h)[n_first + 1 :]
    angle_err, velocity_err = max_errors(first, expected)
    assert angle_err <= ANGLE_TOL and velocity_err <= VELOCITY_TOL


# --------------------------------------------------------------------------- other tools


def test_libcosim_execution(plant_fmu_path, plant_vr, report):
    from libcosimpy._internal import get_last_error_message
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.WARNING)
    step_ns = 1_000_000  # 1 ms
    n = 1000  # 1 s
    execution = CosimExecution.from_step_size(step_size=step_ns)
    slave = CosimLocalSlave(fmu_path=str(plant_fmu_path), instance_name="plant")
    index = execution.add_local_slave(local_slave=slave)
    assert index >= 0, f"libcosim could not load the FMU: {get_last_error_message()}"
    observer = CosimObserver.create_last_value()
    assert execution.add_observer(observer=observer)

    assert execution.real_initial_value(slave_index=index, variable_reference=plant_vr["tau_m"], value=TAU_STEP), (
        get_last_error_message()
    )

    names = ("theta_l", "omega_l", "theta_m", "omega_m", "tau_s")
    vrs = [plant_vr[name] for name in names]
    data = np.empty((n, len(names)))
    for k in range(n):
        assert execution.step(), f"step {k} failed: {get_last_error_message()}"
        data[k] = observer.last_real_values(slave_index=index, variable_references=vrs)
    status = execution.status()
    assert status.current_time == n * step_ns

    assert np.all(np.isfinite(data)), "non-finite outputs"
    theta_l = data[:, 0]
    assert theta_l[-1] > 0.0, f"theta_l did not move: {theta_l[-1]}"

    times = np.arange(1, n + 1) * (step_ns * 1e-9)
    expected = reference_for({"tau_m": TAU_STEP}, np.concatenate([[0.0], times]))[1:]
    angle_err, velocity_err = max_errors(data[:, :4], expected)
    report(
        f"libcosim vs reference: theta_l(1 s) = {theta_l[-1]:.6f} rad, max angle error {angle_err:.3e} rad, "
        f"max velocity error {velocity_err:.3e} rad/s"
    )
    assert angle_err <= ANGLE_TOL
    assert velocity_err <= VELOCITY_TOL
