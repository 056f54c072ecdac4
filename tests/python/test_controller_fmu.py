"""Tests of dist/FlexibleJointController.fmu (FMI 2.0 Co-Simulation) against docs/model.md §2: the
interface, other tools (fmpy, libcosim), parameter validation and the sampling semantics (validation
by fmpy and fmutool, as for every FMU: test_packaging.py).

The control laws themselves are checked in closed loop by test_closed_loop.py; the oracle here is
the same independent reference (sampled_reference.py).
"""

from __future__ import annotations

import math

import fmpy
import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

import sampled_reference as sr
from flexjoint import ClosedLoop, FmuError, Slave, Step

INPUTS = ("theta_ref", "omega_ref", "theta_l", "omega_l", "omega_m")
MODES = {"NonlinearDamping": 1, "CascadePPI": 2, "SlidingMode": 3}
DEFAULT_LAWS = {
    "NonlinearDamping": sr.NonlinearDamping(),
    "CascadePPI": sr.CascadePPI(),
    "SlidingMode": sr.SlidingMode(),
}


def test_interface_matches_spec(controller_model_description):
    md = controller_model_description
    assert md.fmiVersion == "2.0" and md.coSimulation is not None
    assert md.modelName == md.coSimulation.modelIdentifier == "FlexibleJointController"
    v = {x.name: x for x in md.modelVariables}
    for name in INPUTS:
        assert (v[name].causality, v[name].type, float(v[name].start)) == ("input", "Real", 0.0), name
    assert (v["tau_m"].causality, v["tau_m"].unit) == ("output", "N.m")
    # direct feedthrough declared: tau_m depends on all five inputs
    (output,) = md.outputs
    assert output.variable.name == "tau_m"
    assert sorted(d.name for d in output.dependencies) == sorted(INPUTS)

    mode = v["mode"]
    assert (mode.causality, mode.variability, mode.type) == ("parameter", "fixed", "Enumeration")
    assert {i.name: int(i.value) for i in mode.declaredType.items} == MODES
    assert int(mode.start) == MODES["NonlinearDamping"]
    feedback = v["velocity_feedback"]
    assert (feedback.variability, [i.name for i in feedback.declaredType.items]) == ("fixed", ["Motor", "Link"])
    assert int(feedback.start) == 1

    # tunable gains with the defaults of docs/model.md (Table 2) and of the reference laws
    expected = {"tau_max": 0.0}
    for law in DEFAULT_LAWS.values():
        expected.update(law.gains())
    wrong = {
        name: (v[name].causality, v[name].variability, v[name].start)
        for name, default in expected.items()
        if v[name].causality != "parameter" or v[name].variability != "tunable" or float(v[name].start) != default
    }
    assert not wrong, f"parameters differ from docs/model.md / the reference defaults: {wrong}"


@pytest.mark.parametrize("mode", ["NonlinearDamping", "CascadePPI"])
def test_simulate_fmu_runs(controller_fmu_path, mode, report):
    """Open loop with a constant error e = 1 at rest: the integrator ramps, forward Euler is exact.

    NDC: τ = K_p + K_i t. P-PI: ω_c − ω = k_pp, so τ = k_vp k_pp + k_vi k_pp t.
    """
    result = fmpy.simulate_fmu(
        str(controller_fmu_path),
        fmi_type="CoSimulation",
        stop_time=1.0,
        output_interval=1e-3,
        start_values={"theta_ref": 1.0, "mode": MODES[mode]},
        output=["tau_m"],
    )
    t, tau = result["time"], result["tau_m"]
    assert len(t) == 1001 and np.all(np.isfinite(tau))
    law = DEFAULT_LAWS[mode]
    if mode == "NonlinearDamping":
        expected = law.Kp + law.Ki * t
    else:
        expected = law.kvp * law.kpp + law.kvi * law.kpp * t
    err = np.abs(tau - expected).max()
    report(f"tau_m(1 s) = {tau[-1]:.6f} N.m, max deviation from the ramp {err:.2e}")
    assert err < 1e-11  # rounding of 1000 Euler increments of a ~30 rad·s state


# --------------------------------------------------------------------------- parameters


def _controller(path, **parameters) -> Slave:
    slave = Slave(path, "controller")
    slave.initialize(**parameters)
    return slave


INVALID = [
    ("phi", -1.0, "below its minimum 0"),
    ("kv_s", 0.0, "not > 0"),
    ("Kp", math.nan, "not a finite number"),
    ("mode", 7, "not an item of ControllerMode"),
]


@pytest.mark.parametrize("name, value, why", INVALID, ids=[n for n, _, _ in INVALID])
def test_invalid_parameter_is_rejected_at_initialization(controller_fmu_path, name, value, why):
    slave = Slave(controller_fmu_path, "controller")
    try:
        with pytest.raises(FmuError) as info:
            slave.initialize(**{name: value})
        err = info.value
        assert err.status == 3 and err.function == ("fmi2SetInteger" if name == "mode" else "fmi2SetReal")
        messages = [r.message for r in err.log if r.status >= 2]
        assert len(messages) == 1, messages
        assert f"{name} = " in messages[0] and why in messages[0], messages[0]
        assert name in str(err)
    finally:
        slave.close()


@pytest.mark.parametrize("name, value, why", INVALID[:3], ids=[n for n, _, _ in INVALID[:3]])
def test_invalid_tunable_is_rejected_after_initialization(controller_fmu_path, name, value, why):
    """Also through fmpy's own FMU2Slave wrapper (FMICallException); the FMU state taken before
    the error restores a working instance (FMI 2.0 §2.1.3)."""
    slave = _controller(controller_fmu_path, mode="SlidingMode", phi=0.5)
    try:
        before = slave.get_state()
        with pytest.raises(FMICallException):
            slave.fmu.setReal([slave.vr(name)], [value])
        assert any(f"{name} = " in r.message and why in r.message for r in slave.log if r.status >= 2), slave.log
        slave.set_state(before, 0.0)
        slave.set(theta_ref=1.0)
        assert slave.get("tau_m")["tau_m"] == pytest.approx(
            sr.SlidingMode(phi=0.5).command(1, 0, 0, 0, 0, 0)[0], abs=1e-14
        )
        slave.do_step(0.0, 1e-3)
    finally:
        slave.close()


def test_error_message_goes_to_the_instance_that_failed(controller_fmu_path):
    """Two live instances (as in a closed loop): the first one's error is in its own FmuError."""
    first = _controller(controller_fmu_path)
    second = _controller(controller_fmu_path)
    try:
        with pytest.raises(FmuError, match=r"phi = -1 is below its minimum 0"):
            first.set(phi=-1.0)
        assert not [r for r in second.log if r.status >= 2], [str(r) for r in second.log]
    finally:
        first.close()
        second.close()


def test_mode_is_fixed_after_initialization(controller_fmu_path):
    slave = _controller(controller_fmu_path, mode="CascadePPI")
    try:
        with pytest.raises(FmuError, match="mode is a fixed parameter"):
            slave.set(mode="SlidingMode")
    finally:
        slave.close()


def test_kp_is_tunable_after_initialization(controller_fmu_path):
    slave = _controller(controller_fmu_path)  # NDC, Table 2
    try:
        slave.set(theta_ref=0.5)
        assert slave.get("tau_m")["tau_m"] == pytest.approx(11.237 * 0.5, abs=1e-14)
        slave.do_step(0.0, 1e-3)  # z = 0.5e-3
        slave.set(Kp=3.0)
        assert slave.get("tau_m")["tau_m"] == pytest.approx(3.0 * 0.5 + 5.503 * 0.5e-3, abs=1e-14)
        slave.do_step(1e-3, 1e-3)
        assert slave.get("Kp")["Kp"] == 3.0
    finally:
        slave.close()


# --------------------------------------------------------------------------- sampling


@pytest.mark.parametrize("mode", list(MODES))
def test_tau_m_is_direct_feedthrough(controller_fmu_path, mode):
    """τ_m answers the inputs set at the same communication point, before any fmi2DoStep; the step
    then integrates with the inputs at t_k over the step given (z_1 = h·integrand_0)."""
    law = DEFAULT_LAWS[mode]
    slave = _controller(controller_fmu_path, mode=mode)
    inputs = slave.port(*INPUTS)
    try:
        first = (0.8, 0.3, 0.2, -0.4, 1.5)
        second = (0.1, -0.2, 0.25, 0.6, -0.9)
        slave.write(inputs, first)
        assert slave.get("tau_m")["tau_m"] == pytest.approx(law.command(*first, 0.0)[0], abs=1e-13)
        # set again at the same point: the output follows at once
        slave.write(inputs, second)
        assert slave.get("tau_m")["tau_m"] == pytest.approx(law.command(*second, 0.0)[0], abs=1e-13)
        _, integrand, _ = law.command(*second, 0.0)
        h = 2.5e-3
        slave.do_step(0.0, h)
        slave.write(inputs, first)
        assert slave.get("tau_m")["tau_m"] == pytest.approx(law.command(*first, h * integrand)[0], abs=1e-13)
    finally:
        slave.close()


# --------------------------------------------------------------------------- libcosim


def test_libcosim_closed_loop(plant_fmu_path, controller_fmu_path, plant_vr, controller_vr, report):
    """Plant and controller connected in one libcosim execution, 2 s at 1 ms.

    libcosim's fixed-step algorithm steps all FMUs, then copies the outputs read after the step
    to the connected inputs, which are set before the next step (Jacobi). The controller's τ_m
    read after its step t_{k-1} → t_k is computed from the inputs of that step, y_{k-1}, and its
    new state z_k, so the plant holds τ_k = law(y_{k-1}, z_k): the measurement lags one step.
    The reference models exactly that (coupling="jacobi"), so the two agree to rounding; the
    Gauss-Seidel ClosedLoop differs by the lag.

    libcosim (this version) ignores FMI 2.0 Enumeration variables, so `mode` cannot be set: the
    run uses its start value NonlinearDamping, with Routh-stable gains set as Real initial values.
    """
    from libcosimpy._internal import get_last_error_message
    from libcosimpy.CosimConstants import success
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.ERROR)  # its "Enumeration variable type not supported" warnings
    law, n, step_ns = sr.NDC_STABLE, 2000, 1_000_000
    execution = CosimExecution.from_step_size(step_size=step_ns)
    plant = execution.add_local_slave(local_slave=CosimLocalSlave(fmu_path=str(plant_fmu_path), instance_name="plant"))
    ctrl = execution.add_local_slave(
        local_slave=CosimLocalSlave(fmu_path=str(controller_fmu_path), instance_name="controller")
    )
    assert plant >= 0 and ctrl >= 0, get_last_error_message()
    for name in ("theta_l", "omega_l", "omega_m"):
        assert execution.connect_real_variables(plant, plant_vr[name], ctrl, controller_vr[name]) == success
    assert execution.connect_real_variables(ctrl, controller_vr["tau_m"], plant, plant_vr["tau_m"]) == success
    mode_accepted = execution.integer_initial_value(ctrl, controller_vr["mode"], MODES["CascadePPI"])
    assert not mode_accepted, "libcosim now sets enumerations: run this test in CascadePPI with Table 2"
    assert execution.real_initial_value(ctrl, controller_vr["theta_ref"], 1.0)
    for name, value in law.gains().items():
        assert execution.real_initial_value(ctrl, controller_vr[name], value), get_last_error_message()
    observer = CosimObserver.create_last_value()
    assert execution.add_observer(observer=observer)

    state_vrs = [plant_vr[name] for name in ("theta_l", "omega_l", "theta_m", "omega_m")]
    states, tau = np.empty((n, 4)), np.empty(n)
    for k in range(n):
        assert execution.step(), f"step {k}: {get_last_error_message()}"
        states[k] = observer.last_real_values(slave_index=plant, variable_references=state_vrs)
        tau[k] = observer.last_real_values(slave_index=ctrl, variable_references=[controller_vr["tau_m"]])[0]
    assert execution.status().current_time == n * step_ns
    assert np.all(np.isfinite(states)) and np.all(np.isfinite(tau))
    assert abs(states[-1, 0] - 1.0) < 0.01, f"theta_l(2 s) = {states[-1, 0]}"

    jacobi = sr.simulate(law, sr.step(1.0), horizon=n * 1e-3, coupling="jacobi")
    gauss_seidel = sr.simulate(law, sr.step(1.0), horizon=n * 1e-3)
    with ClosedLoop(plant_fmu_path, controller_fmu_path) as loop:
        loop.configure(controller={"mode": "NonlinearDamping"})
        traj = loop.simulate(Step(1.0), n * 1e-3, 1e-3, gains=law.gains())

    d_jacobi = np.abs(states - jacobi.x[1:]).max()
    d_tau = np.abs(tau - jacobi.tau_m[1:]).max()  # observed after step k: the torque held next
    d_closed_loop = np.abs(states[:, 0] - traj.theta_l[1:]).max()
    d_schemes = np.abs(jacobi.theta_l - gauss_seidel.theta_l).max()
    report(
        f"theta_l(2 s) = {states[-1, 0]:.6f}; libcosim vs Jacobi reference: states {d_jacobi:.2e}, tau_m {d_tau:.2e}; "
        f"libcosim vs ClosedLoop (Gauss-Seidel): max |dtheta_l| {d_closed_loop:.3e} rad "
        f"(reference Jacobi vs Gauss-Seidel: {d_schemes:.3e} rad)"
    )
    # Same scheme, same plant integrator: only the plant FMU's integration error and rounding
    # remain (the closed-loop tests measure ~1e-13 rad); 1e-9 leaves three orders of margin.
    assert d_jacobi <= 1e-9 and d_tau <= 1e-8
    # the coupling explains the whole libcosim-vs-ClosedLoop difference
    assert d_closed_loop > 1e-3
    assert abs(d_closed_loop - d_schemes) <= 1e-9
