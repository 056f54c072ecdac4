"""Tests of dist/FlexibleJointArm2.fmu and dist/FlexibleJointArm2Controller.fmu (FMI 2.0 CS).

The arm is checked against arm2_reference.py, an independent model derived from the
kinematics (not from the closed-form M, C, g of the Rust code), integrated by scipy's DOP853 at
rtol = atol = 1e-12; the controller against the same module's version of paper 2's law.
Value references are read from modelDescription.xml (flexjoint.fmu.Slave does that).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import arm2_reference as ref
from flexjoint.fmu import FmuError, Slave

T_END = 2.0
STEP_SIZES = (1e-4, 1e-3, 1e-2)
ANGLE_TOL = 1e-8  # rad
VELOCITY_TOL = 1e-6  # rad/s
ANGLES = [0, 1, 4, 5]  # q1, q2, theta1, theta2 in the state order
VELOCITIES = [2, 3, 6, 7]

ARM_DEFAULTS = {
    "m1": 1.0,
    "m2": 1.0,
    "l1": 0.4,
    "l2": 0.4,
    "lc1": 0.2,
    "lc2": 0.2,
    "I1": 0.4 * 0.4 / 12.0,
    "I2": 0.4 * 0.4 / 12.0,
    "J1": 0.05,
    "J2": 0.05,
    "Kj1": 1000.0,
    "Kj2": 1000.0,
    "g": 9.81,
    "q1_start": -math.pi / 2,
    "q2_start": 0.0,
    "dq1_start": 0.0,
    "dq2_start": 0.0,
    "theta1_start": -math.pi / 2,
    "theta2_start": 0.0,
    "dtheta1_start": 0.0,
    "dtheta2_start": 0.0,
}
CONTROLLER_DEFAULTS = {
    "kp": 100.0,
    "kv": 10.0,
    "gamma0": 1.0,
    "gamma1": 0.0,
    "gamma2": 0.0,
    "phi": 0.0,
    "K2": 10.0,
    # the controller's nominal model (no joint stiffness in it) defaults to the arm's own defaults
    **{f"{k}_hat": ARM_DEFAULTS[k] for k in ("m1", "m2", "l1", "l2", "lc1", "lc2", "I1", "I2", "J1", "J2", "g")},
}
DEFLECTED = {"q1_start": -1.0, "q2_start": 0.5, "theta1_start": -0.98, "theta2_start": 0.49}

# Free-motion cases: FMU start values and inputs (names of the FMU) -> reference.
FREE_CASES = {
    # released from rest, off the equilibrium, joints deflected: swing + both elastic modes
    "deflected": dict(DEFLECTED),
    # the same with every start velocity non-zero
    "moving": {**DEFLECTED, "dq1_start": 1.5, "dq2_start": -2.0, "dtheta1_start": 1.2, "dtheta2_start": -1.6},
    # constant motor torques on top (the input path), another geometry and stiffness
    "torques_stiff": {
        "q1_start": 0.3,
        "q2_start": -1.2,
        "theta1_start": 0.31,
        "theta2_start": -1.21,
        "Kj1": 5000.0,
        "Kj2": 2000.0,
        "J1": 0.02,
        "tau_m1": 2.0,
        "tau_m2": -0.5,
    },
}


def arm_params(values: dict) -> ref.ArmParams:
    full = {**ARM_DEFAULTS, **values}
    return ref.ArmParams(**{k: full[k] for k in ref.ArmParams.__dataclass_fields__})


def start_state(values: dict) -> list[float]:
    full = {**ARM_DEFAULTS, **values}
    return [full[f"{name}_start"] for name in ref.STATE_NAMES]


def run_arm(path, values: dict, h: float, n: int, tolerance: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Times and outputs (q1, q2, dq1, dq2, theta1, theta2, dtheta1, dtheta2) at t_k = k h."""
    inputs = {k: v for k, v in values.items() if k.startswith("tau_")}
    parameters = {k: v for k, v in values.items() if k not in inputs}
    with Slave(path, "arm2_test") as arm:
        arm.initialize(tolerance=tolerance, **parameters)
        if inputs:
            arm.set(**inputs)
        port = arm.port(*ref.STATE_NAMES)
        out = np.empty((n + 1, 8))
        out[0] = arm.read(port)
        for k in range(n):
            arm.do_step(k * h, h)
            out[k + 1] = arm.read(port)
    return np.arange(n + 1) * h, out


def errors(out: np.ndarray, expected: np.ndarray) -> tuple[float, float]:
    d = np.abs(out - expected)
    return float(d[:, ANGLES].max()), float(d[:, VELOCITIES].max())


# --------------------------------------------------------------------------- the reference itself


def test_reference_kinematic_derivation_matches_the_closed_form():
    """arm2_reference derives M, c, g from the centres of mass; the FMU documentation states the
    closed form (Spong): they must agree, and M' - 2C must be skew (passivity)."""
    p = ref.ArmParams(m1=1.3, m2=0.7, l1=0.45, lc1=0.2, lc2=0.15, I1=0.02, I2=0.01)
    rng = np.random.default_rng(7)
    for _ in range(20):
        q = rng.uniform(-3, 3, 2)
        dq = rng.uniform(-4, 4, 2)
        c2, s2 = math.cos(q[1]), math.sin(q[1])
        m22 = p.m2 * p.lc2**2 + p.I2
        m12 = m22 + p.m2 * p.l1 * p.lc2 * c2
        m11 = p.m1 * p.lc1**2 + p.I1 + p.m2 * (p.l1**2 + 2 * p.l1 * p.lc2 * c2) + m22
        np.testing.assert_allclose(ref.mass_matrix(p, q), [[m11, m12], [m12, m22]], rtol=0, atol=1e-14)
        hc = p.m2 * p.l1 * p.lc2 * s2
        np.testing.assert_allclose(
            ref.bias(p, q, dq), [-hc * (2 * dq[0] * dq[1] + dq[1] ** 2), hc * dq[0] ** 2], atol=1e-13
        )
        g1 = (p.m1 * p.lc1 + p.m2 * p.l1) * p.g * math.cos(q[0]) + p.m2 * p.lc2 * p.g * math.cos(q[0] + q[1])
        np.testing.assert_allclose(ref.gravity(p, q), [g1, p.m2 * p.lc2 * p.g * math.cos(q[0] + q[1])], atol=1e-13)
        cm = ref.coriolis_matrix(p, q, dq)
        np.testing.assert_allclose(cm @ dq, ref.bias(p, q, dq), atol=1e-13)
        eps = 1e-6
        m_dot = (ref.mass_matrix(p, q + eps * dq) - ref.mass_matrix(p, q - eps * dq)) / (2 * eps)
        skew = m_dot - 2 * cm
        np.testing.assert_allclose(skew + skew.T, 0.0, atol=1e-8)


def test_reference_conserves_energy():
    p = arm_params({})
    times = np.linspace(0.0, T_END, 201)
    y = ref.free_motion(p, start_state(FREE_CASES["moving"]), times)
    energy = np.array([ref.energy(p, row) for row in y])
    drift = np.abs(energy - energy[0]).max() / abs(energy[0])
    assert drift < 1e-11, drift


# --------------------------------------------------------------------------- FlexibleJointArm2


def test_arm_interface(arm2_model_description):
    md = arm2_model_description
    assert md.fmiVersion == "2.0" and md.modelName == "FlexibleJointArm2"
    assert md.coSimulation.modelIdentifier == "FlexibleJointArm2"
    assert md.coSimulation.canHandleVariableCommunicationStepSize and md.coSimulation.canGetAndSetFMUstate
    v = {x.name: x for x in md.modelVariables}
    wrong = []
    for name in ("tau_m1", "tau_m2"):
        if v[name].causality != "input" or float(v[name].start) != 0.0 or v[name].unit != "N.m":
            wrong.append(name)
    for name in ref.STATE_NAMES:
        unit = "rad" if name.startswith(("q", "theta")) else "rad/s"
        if v[name].causality != "output" or v[name].unit != unit:
            wrong.append(name)
    for name, default in ARM_DEFAULTS.items():
        if v[name].causality != "parameter" or not math.isclose(float(v[name].start), default, rel_tol=1e-15):
            wrong.append(f"{name} start={v[name].start}")
    assert not wrong, wrong
    assert sorted(u.variable.name for u in md.outputs) == sorted(ref.STATE_NAMES)
    # the outputs are states (each depends on itself only): no direct feedthrough from the
    # torques (no algebraic loop)
    assert all([d.name for d in u.dependencies] == [u.variable.name] for u in md.outputs)
    assert 0 < float(md.defaultExperiment.tolerance) <= 1e-8


def test_hanging_pose_is_an_equilibrium(arm2_fmu_path):
    _, out = run_arm(arm2_fmu_path, {}, 1e-2, 100)
    # cos(-pi/2) = 6e-17 in floating point: a torque of ~1e-15 N.m, so "at rest" within 1e-10
    np.testing.assert_allclose(out - out[0], 0.0, atol=1e-10)
    np.testing.assert_allclose(out[0], start_state({}), atol=0)


@pytest.mark.parametrize("h", STEP_SIZES, ids=lambda h: f"h={h:g}")
@pytest.mark.parametrize("case", list(FREE_CASES))
def test_free_motion_accuracy(case, h, arm2_fmu_path, report):
    """Two seconds from a non-equilibrium start: ≤ 1e-8 rad and ≤ 1e-6 rad/s at every
    communication point, for communication steps of 0.1 ms, 1 ms and 10 ms."""
    values = FREE_CASES[case]
    n = int(round(T_END / h))
    times, out = run_arm(arm2_fmu_path, values, h, n)
    np.testing.assert_array_equal(out[0], start_state(values))
    u = (values.get("tau_m1", 0.0), values.get("tau_m2", 0.0))
    expected = ref.free_motion(arm_params(values), start_state(values), times, u=u)
    angle, velocity = errors(out, expected)
    report(
        f"max angle error {angle:.3e} rad, max velocity error {velocity:.3e} rad/s "
        f"(swing: q1 in [{out[:, 0].min():.3f}, {out[:, 0].max():.3f}] rad)"
    )
    assert angle <= ANGLE_TOL
    assert velocity <= VELOCITY_TOL
    # the motion is not trivial: the links swing and the joints oscillate
    assert np.ptp(out[:, 0]) > 0.2 and np.ptp(out[:, 4] - out[:, 0]) > 1e-3


@pytest.mark.parametrize("case", ["deflected", "moving", "torques_stiff"])
def test_energy_is_conserved(case, arm2_fmu_path, report):
    """No dissipation in the model: E is constant in free motion; with constant torques u,
    dE/dt = u·θ' so E − u·θ is constant."""
    values = FREE_CASES[case]
    p = arm_params(values)
    u = np.array([values.get("tau_m1", 0.0), values.get("tau_m2", 0.0)])
    _, out = run_arm(arm2_fmu_path, values, 1e-3, int(round(T_END / 1e-3)))
    invariant = np.array([ref.energy(p, y) for y in out]) - out[:, 4:6] @ u
    scale = max(abs(invariant[0]), np.ptp([ref.energy(p, y) for y in out]), 1.0)
    drift = float(np.abs(invariant - invariant[0]).max() / scale)
    report(f"max |ΔE| / {scale:.3f} J = {drift:.2e}")
    assert drift < 1e-8


def test_setup_experiment_tolerance_is_honoured(arm2_fmu_path, report):
    values = FREE_CASES["moving"]
    h, n = 0.1, 20
    expected = ref.free_motion(arm_params(values), start_state(values), np.arange(n + 1) * h)
    err = {}
    for tol in (1e-4, None, 1e-12):
        _, out = run_arm(arm2_fmu_path, values, h, n, tolerance=tol)
        err[tol] = errors(out, expected)[0]
    report(f"angle error at tolerance 1e-4: {err[1e-4]:.2e}, default: {err[None]:.2e}, 1e-12: {err[1e-12]:.2e} rad")
    assert err[1e-4] > 10 * err[None]
    assert err[1e-12] <= max(err[None], 1e-11) and err[None] <= ANGLE_TOL


def test_irregular_communication_grid(arm2_fmu_path, report):
    values = FREE_CASES["moving"]
    rng = np.random.default_rng(3)
    steps = rng.choice([5e-5, 1e-4, 1e-3, 3e-3, 1e-2, 4e-2], size=120)
    times = np.concatenate([[0.0], np.cumsum(steps)])
    with Slave(arm2_fmu_path, "arm2_irregular") as arm:
        arm.initialize(**values)
        port = arm.port(*ref.STATE_NAMES)
        out = [list(arm.read(port))]
        for t, h in zip(times[:-1], steps, strict=True):
            arm.do_step(t, h)
            out.append(list(arm.read(port)))
    angle, velocity = errors(np.array(out), ref.free_motion(arm_params(values), start_state(values), times))
    report(f"to t = {times[-1]:.3f} s: max angle error {angle:.3e} rad, velocity {velocity:.3e} rad/s")
    assert angle <= ANGLE_TOL and velocity <= VELOCITY_TOL


def test_fmu_state_restore_reproduces_the_run(arm2_fmu_path):
    """What Arm2Loop relies on: a state taken after initialization, restored, gives the same run."""
    values = {**FREE_CASES["moving"]}
    with Slave(arm2_fmu_path, "arm2_state") as arm:
        arm.initialize(**values)
        port = arm.port(*ref.STATE_NAMES)
        state = arm.get_state()

        def run():
            rows = []
            for k in range(300):
                arm.set(tau_m1=0.5 * math.sin(k * 0.01), tau_m2=-0.2)
                arm.do_step(k * 1e-3, 1e-3)
                rows.append(list(arm.read(port)))
            return np.array(rows)

        first = run()
        arm.set_state(state, 0.0)
        np.testing.assert_array_equal(arm.read(port), start_state(values))
        np.testing.assert_array_equal(run(), first)
        # and through serialization (canSerializeFMUstate)
        blob = arm.fmu.serializeFMUstate(state)
        restored = arm.fmu.deSerializeFMUstate(blob)
        arm.set_state(restored, 0.0)
        np.testing.assert_array_equal(run(), first)
        arm.free_state(restored)
        arm.free_state(state)


@pytest.mark.parametrize(
    "values, word",
    [({"Kj1": 0.0}, "Kj1"), ({"J2": -0.05}, "J2"), ({"m1": 0.0}, "m1"), ({"lc2": 0.0, "I2": 0.0}, "inertia")],
    ids=["Kj1=0", "J2<0", "m1=0", "massless link 2"],
)
def test_invalid_arm_parameters_are_refused(values, word, arm2_fmu_path):
    with Slave(arm2_fmu_path, "arm2_invalid") as arm:
        with pytest.raises(FmuError) as info:
            arm.initialize(**values)
    assert word in str(info.value), str(info.value)


# --------------------------------------------------------------------------- FlexibleJointArm2Controller


CONTROLLER_INPUTS = (
    "q_ref1",
    "q_ref2",
    "dq_ref1",
    "dq_ref2",
    "ddq_ref1",
    "ddq_ref2",
    "q1",
    "q2",
    "dq1",
    "dq2",
    "dtheta1",
    "dtheta2",
)


def test_controller_interface(arm2_controller_model_description):
    md = arm2_controller_model_description
    assert md.modelName == md.coSimulation.modelIdentifier == "FlexibleJointArm2Controller"
    v = {x.name: x for x in md.modelVariables}
    assert all(v[n].causality == "input" for n in CONTROLLER_INPUTS)
    for name, default in CONTROLLER_DEFAULTS.items():
        assert v[name].causality == "parameter" and math.isclose(float(v[name].start), default), name
    items = [i.name for i in v["feedforward"].declaredType.items]
    assert items == ["None", "ModelBased"]
    # tau_m1/2 depend directly on every input (direct feedthrough, declared)
    outputs = {u.variable.name: u for u in md.outputs}
    assert sorted(outputs) == ["tau_m1", "tau_m2"]
    for u in outputs.values():
        assert sorted(d.name for d in u.dependencies) == sorted(CONTROLLER_INPUTS)


def _law_cases():
    rng = np.random.default_rng(11)
    cases = []
    for k in range(40):
        gains = ref.Gains(
            kp=float(rng.uniform(1, 200)),
            kv=float(rng.uniform(0.5, 50)),
            gamma0=float(rng.uniform(0, 5)),
            gamma1=float(rng.uniform(0, 2)),
            gamma2=float(rng.uniform(0, 1)),
            phi=0.0 if k % 3 == 0 else float(rng.uniform(0.01, 2.0)),
            K2=float(rng.uniform(0, 30)),
            model_based=bool(k % 2),
        )
        inputs = rng.uniform(-2, 2, 12)
        cases.append((gains, inputs))
    return cases


def test_controller_law_matches_the_reference(arm2_controller_fmu_path, report):
    """Random gains and inputs, both feedforward settings, sgn and boundary layer."""
    nominal = ref.ArmParams(m1=1.2, m2=0.8, l1=0.35, lc1=0.15, lc2=0.25, I1=0.02, I2=0.01, J1=0.04, J2=0.06, g=9.7)
    hats = {
        "m1_hat": 1.2,
        "m2_hat": 0.8,
        "l1_hat": 0.35,
        "lc1_hat": 0.15,
        "lc2_hat": 0.25,
        "I1_hat": 0.02,
        "I2_hat": 0.01,
        "J1_hat": 0.04,
        "J2_hat": 0.06,
        "g_hat": 9.7,
    }
    worst = 0.0
    slaves = {}
    try:
        for model_based in (False, True):
            s = Slave(arm2_controller_fmu_path, f"ctrl_{model_based}")
            s.initialize(feedforward="ModelBased" if model_based else "None", **hats)
            slaves[model_based] = s
        for gains, x in _law_cases():
            s = slaves[gains.model_based]
            s.set(
                kp=gains.kp,
                kv=gains.kv,
                gamma0=gains.gamma0,
                gamma1=gains.gamma1,
                gamma2=gains.gamma2,
                phi=gains.phi,
                K2=gains.K2,
            )
            s.write(s.port(*CONTROLLER_INPUTS), x)
            tau = s.get("tau_m1", "tau_m2")
            expected = ref.law(gains, x[0:2], x[2:4], x[4:6], x[6:8], x[8:10], x[10:12], nominal)
            diff = max(abs(tau["tau_m1"] - expected[0]), abs(tau["tau_m2"] - expected[1]))
            worst = max(worst, diff / max(1.0, abs(expected[0]), abs(expected[1])))
            # fmi2DoStep has no state to advance: the torques are unchanged after a step
            s.do_step(s.time, 1e-3)
            assert s.get("tau_m1", "tau_m2") == tau
    finally:
        for s in slaves.values():
            s.close()
    report(f"max relative torque difference over 40 random cases: {worst:.2e}")
    assert worst < 1e-12


def test_controller_sign_and_boundary_layer(arm2_controller_fmu_path):
    """sgn(0) = 0 on the surface; inside the layer the switching term is linear in s."""
    with Slave(arm2_controller_fmu_path, "ctrl_layer") as c:
        c.initialize(kp=10.0, kv=2.0, gamma0=1.0, K2=0.0)
        assert c.get("tau_m1")["tau_m1"] == 0.0  # e = e' = 0: s = 0, sgn(0) = 0
        c.set(q_ref1=1e-9)  # s = 5e-9 > 0: the full switching gain
        assert math.isclose(c.get("tau_m1")["tau_m1"], 1.0 + 1e-8, rel_tol=1e-12)
        c.set(phi=0.1)
        assert math.isclose(c.get("tau_m1")["tau_m1"], 1e-8 + 5e-9 / 0.1, rel_tol=1e-9)


@pytest.mark.parametrize(
    "values, word", [({"kv": 0.0}, "kv"), ({"phi": -1.0}, "phi"), ({"gamma0": -0.5}, "gamma0"), ({"K2": -1.0}, "K2")]
)
@pytest.mark.parametrize("when", ["initialization", "after"])
def test_controller_parameter_validation(values, word, when, arm2_controller_fmu_path):
    with Slave(arm2_controller_fmu_path, "ctrl_invalid") as c:
        with pytest.raises(FmuError) as info:
            if when == "initialization":
                c.initialize(**values)
            else:
                c.initialize()
                c.set(**values)
    assert word in str(info.value), str(info.value)
