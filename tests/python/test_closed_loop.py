"""The two FMUs coupled by flexjoint.ClosedLoop (Gauss-Seidel, docs/model.md §3) against the independent
sampled-data reference (sampled_reference.py: scipy plant + the laws written from docs/model.md §2).

Both sides run the same scheme on the same grid, so they differ only by the plant FMU's
integration error (DOP853 at the default tolerance 1e-10) and rounding: far below 1e-6 rad.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import sampled_reference as sr
from flexjoint import ClosedLoop, Sine, Slave, Step

THETA_TOL = 1e-6  # rad, max |θ_l(FMUs) − θ_l(reference)|
H = 1e-3
HORIZON = 2.0

NDC_TABLE_3 = sr.NDC_TABLE_3
NDC_STABLE = sr.NDC_STABLE  # Table 2 is not Routh-stable (C3 < 0); these gains are, and Ki matters
# Non-collocated inner loop: with C = 0 no positive gains stabilise it (the characteristic
# polynomial lacks its s^4 term), so this case adds shaft damping C = 0.02 and lowers kvp.
PPI_LINK = sr.CascadePPI(kpp=10.0, kvp=0.05, kvi=0.432, kvff=1.0, feedback="Link")
SMC_LAYER = sr.SlidingMode(kp_s=2.0, kv_s=0.1, gamma0=0.05, phi=1.0, K2=0.1)

SIGNALS = {  # name -> (reference side, FMU side)
    "step": (sr.step(1.0), Step(1.0)),
    "sine": (sr.sine(1.0, 1.0), Sine(1.0, 1.0)),
}


@dataclasses.dataclass(frozen=True)
class Case:
    law: object
    signal: str
    plant: dict = dataclasses.field(default_factory=dict)
    tau_max: float = 0.0
    stable: bool | None = None  # verdict of the linearised sampled loop at h (None: nonlinear plant)

    def controller_settings(self) -> dict:
        """Parameters fixed at initialization."""
        settings = {"mode": self.law.mode, "tau_max": self.tau_max}
        if isinstance(self.law, sr.CascadePPI):
            settings["velocity_feedback"] = self.law.feedback
        return settings

    def reference(self, **options) -> sr.SampledRun:
        return sr.simulate(
            self.law,
            SIGNALS[self.signal][0],
            horizon=HORIZON,
            h=H,
            plant=sr.PlantParams(**self.plant),
            tau_max=self.tau_max,
            **options,
        )


CASES = {
    "ppi-table2-step": Case(sr.CascadePPI(), "step", stable=True),
    "ndc-table3-sine": Case(NDC_TABLE_3, "sine", stable=False),
    "smc-layer-step": Case(SMC_LAYER, "step", stable=True),
    "ppi-link-kvff-sine": Case(PPI_LINK, "sine", plant={"C": 0.02}, stable=True),
    "ndc-saturated-step": Case(NDC_STABLE, "step", tau_max=0.5, stable=True),
    "ppi-gravity-step": Case(sr.CascadePPI(), "step", plant={"m_link": 0.5}),
}


@pytest.fixture(scope="module")
def loop(plant_fmu_path, controller_fmu_path):
    with ClosedLoop(plant_fmu_path, controller_fmu_path) as closed_loop:
        yield closed_loop


def run_fmus(loop: ClosedLoop, case: Case):
    loop.configure(plant=case.plant, controller=case.controller_settings())
    return loop.simulate(SIGNALS[case.signal][1], HORIZON, H, gains=case.law.gains())


def differences(fmu_states: np.ndarray, fmu_tau: np.ndarray, ref: sr.SampledRun) -> dict[str, float]:
    d = np.abs(fmu_states - ref.x)
    return {
        "theta_l": d[:, 0].max(),
        "theta_m": d[:, 2].max(),
        "omega": d[:, [1, 3]].max(),
        "tau_m": np.abs(fmu_tau - ref.tau_m).max(),
    }


def states_of(traj) -> np.ndarray:
    return np.column_stack([traj.theta_l, traj.omega_l, traj.theta_m, traj.omega_m])


@pytest.fixture(scope="module")
def runs(loop):
    """Each case once: (FMU trajectory, reference run)."""
    return {name: (run_fmus(loop, case), case.reference()) for name, case in CASES.items()}


# --------------------------------------------------------------------------- agreement


@pytest.mark.parametrize("name", list(CASES))
def test_fmus_match_the_sampled_reference(name, runs, report):
    traj, ref = runs[name]
    np.testing.assert_allclose(traj.t, ref.t, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(traj.theta_ref, ref.theta_ref)
    states = states_of(traj)
    assert np.all(np.isfinite(states)) and np.all(np.isfinite(traj.tau_m))
    d = differences(states, traj.tau_m, ref)
    k = int(np.abs(traj.theta_l - ref.theta_l).argmax())
    report(
        f"max |dtheta_l| {d['theta_l']:.2e} rad (t = {traj.t[k]:.3f}), |dtheta_m| {d['theta_m']:.2e} rad, "
        f"|domega| {d['omega']:.2e} rad/s, |dtau_m| {d['tau_m']:.2e} N.m; "
        f"theta_l(2 s) = {ref.theta_l[-1]:.5f}, max |tau_m| = {np.abs(ref.tau_m).max():.3f}"
    )
    assert d["theta_l"] <= THETA_TOL, f"theta_l differs by {d['theta_l']:.3e} rad at t = {traj.t[k]}"
    # the other states and the torque follow from the same errors (|dtau| ~ gains·|dx|)
    assert d["theta_m"] <= THETA_TOL
    assert d["omega"] <= 1e-4
    assert d["tau_m"] <= 1e-4


def _spectral_radius(case: Case) -> float:
    jac = sr.loop_map_jacobian(case.law, sr.PlantParams(**case.plant), h=H, theta_ref=0.0)
    return float(np.abs(np.linalg.eigvals(jac)).max())


@pytest.mark.parametrize("name", [n for n, c in CASES.items() if c.stable is not None])
def test_linearised_sampled_loop_verdict(name, report):
    """Spectral radius of the linearised loop map at h = 1 ms (docs/model.md §3: report the verdict).

    NDC Table 3 is stable in continuous time (slowest pair −2.5 ± 74j 1/s) but not sampled at
    1 ms: the hold's delay moves that pair to +0.86 ± 72.7j. The comparison above holds anyway.
    """
    case = CASES[name]
    rho = _spectral_radius(case)
    report(f"spectral radius {rho:.6f} at h = {H:g} s ({'stable' if rho < 1 else 'UNSTABLE'})")
    assert (rho < 1.0) == case.stable, f"spectral radius {rho}"


# --------------------------------------------------------------------------- exact steps

# The plant steps exactly (matrix exponential) while it is linear (m_link = 0): every case but
# the gravity one. The reference steps with scipy's expm (plant_step="exact").
LINEAR_CASES = [n for n, c in CASES.items() if not c.plant.get("m_link")]
EXACT_TOL = 1e-11  # rad, exact steps against the expm reference
PATHS_TOL = 2e-11  # rad, exact steps against the forced DOP853 path


@pytest.mark.parametrize("name", LINEAR_CASES)
def test_exact_steps_match_the_matrix_exponential_reference(name, loop, runs, report):
    case = CASES[name]
    traj, _ = runs[name]
    ref = case.reference(plant_step="exact")
    loop.configure(plant={**case.plant, "stepping": "Dop853"}, controller=case.controller_settings())
    forced = loop.simulate(SIGNALS[case.signal][1], HORIZON, H, gains=case.law.gains())
    exact_error = np.abs(traj.theta_l - ref.theta_l).max()
    dop853_error = np.abs(forced.theta_l - ref.theta_l).max()
    paths = np.abs(traj.theta_l - forced.theta_l).max()
    report(
        f"max |dtheta_l| against expm: exact steps {exact_error:.2e} rad, DOP853 {dop853_error:.2e} rad; "
        f"exact against DOP853 {paths:.2e} rad"
    )
    assert exact_error <= EXACT_TOL
    assert paths <= PATHS_TOL


def test_ppi_table2_step_settles(runs, report):
    traj, _ = runs["ppi-table2-step"]
    e = np.abs(1.0 - traj.theta_l)
    settled = traj.t[np.nonzero(e > 0.02)[0][-1] + 1]
    report(f"2% settling {settled:.3f} s, overshoot {100 * (traj.theta_l.max() - 1):.2f} %")
    assert e[-1] < 1e-3 and settled < 1.5


def test_sliding_mode_layer_uses_both_branches(runs, report):
    """The step starts far outside the boundary layer (|s| > φ: ±γ0) and ends inside it (s/φ)."""
    traj, _ = runs["smc-layer-step"]
    law = SMC_LAYER
    s = (law.kp_s / law.kv_s) * (traj.theta_ref - traj.theta_l) + (traj.omega_ref - traj.omega_l)
    outside = int(np.sum(np.abs(s) > law.phi))
    report(f"{outside} of {s.size} samples outside the layer; |e(2 s)| = {abs(1 - traj.theta_l[-1]):.2e} rad")
    assert 0 < outside < s.size
    assert abs(1.0 - traj.theta_l[-1]) < 0.01
    # without the layer (sgn) the same gains give another trajectory: φ is honoured
    no_layer = dataclasses.replace(CASES["smc-layer-step"], law=dataclasses.replace(law, phi=0.0)).reference()
    assert np.abs(no_layer.theta_l - traj.theta_l).max() > 100 * THETA_TOL


def test_link_velocity_feedback_is_used(runs, report):
    traj, _ = runs["ppi-link-kvff-sine"]
    case = CASES["ppi-link-kvff-sine"]
    motor = dataclasses.replace(case, law=dataclasses.replace(PPI_LINK, feedback="Motor")).reference()
    no_ff = dataclasses.replace(case, law=dataclasses.replace(PPI_LINK, kvff=0.0)).reference()
    d_motor = np.abs(motor.theta_l - traj.theta_l).max()
    d_ff = np.abs(no_ff.theta_l - traj.theta_l).max()
    report(f"max |theta_l(Link) - theta_l(Motor)| = {d_motor:.3e} rad, without kvff {d_ff:.3e} rad")
    assert d_motor > 100 * THETA_TOL and d_ff > 100 * THETA_TOL


def test_anti_windup_path_is_exercised(runs, report):
    traj, ref = runs["ndc-saturated-step"]
    tau_max = CASES["ndc-saturated-step"].tau_max
    assert np.abs(traj.tau_m).max() == tau_max, "the limit is reached and never exceeded"
    # both branches of the conditional integration: held, and integrating back out of the limit
    unwinding = ref.saturated_steps - ref.held_steps
    windup = CASES["ndc-saturated-step"].reference(anti_windup=False)
    d = np.abs(windup.theta_l - traj.theta_l).max()
    report(
        f"{ref.saturated_steps} saturated samples, integrator held at {ref.held_steps}, "
        f"integrating while saturated at {unwinding}; without anti-windup theta_l differs by {d:.3e} rad"
    )
    assert ref.held_steps > 0 and unwinding > 0
    assert d > 100 * THETA_TOL
    assert abs(1.0 - traj.theta_l[-1]) < 0.01


# --------------------------------------------------------------------------- variable steps


def alternating_grid(horizon: float, steps=(1e-3, 2e-3)) -> np.ndarray:
    n_pairs = int(np.ceil(horizon / sum(steps)))
    return np.concatenate([[0.0], np.cumsum(np.tile(steps, n_pairs))])


def run_on_grid(plant_fmu, controller_fmu, case: Case, times: np.ndarray):
    """A Gauss-Seidel master on an arbitrary grid, straight on flexjoint.Slave."""
    signal = SIGNALS[case.signal][1]
    theta_ref, omega_ref = signal(times)
    n = times.size - 1
    states, taus = np.empty((n + 1, 4)), np.empty(n + 1)
    with Slave(plant_fmu, "plant") as plant, Slave(controller_fmu, "controller") as controller:
        plant.initialize(**case.plant)
        controller.initialize(**case.controller_settings(), **case.law.gains())
        plant_out = plant.port("theta_l", "omega_l", "theta_m", "omega_m")
        plant_in = plant.port("tau_m")
        ctrl_in = controller.port("theta_ref", "omega_ref", "theta_l", "omega_l", "omega_m")
        ctrl_out = controller.port("tau_m")
        for k in range(n + 1):
            y = list(plant.read(plant_out))
            states[k] = y
            controller.write(ctrl_in, [theta_ref[k], omega_ref[k], y[0], y[1], y[3]])
            taus[k] = controller.read(ctrl_out)[0]
            if k == n:
                break
            plant.write(plant_in, [taus[k]])
            h = times[k + 1] - times[k]
            plant.do_step(times[k], h)
            controller.do_step(times[k], h)
    return states, taus


@pytest.mark.parametrize("name", ["ndc-saturated-step", "ppi-table2-step"])
def test_variable_communication_steps(name, plant_fmu_path, controller_fmu_path, report):
    case = CASES[name]
    times = alternating_grid(HORIZON)
    states, taus = run_on_grid(plant_fmu_path, controller_fmu_path, case, times)
    ref = sr.simulate(
        case.law, SIGNALS[case.signal][0], times, plant=sr.PlantParams(**case.plant), tau_max=case.tau_max
    )
    d = differences(states, taus, ref)
    # a controller that integrated with a fixed 1 ms instead of the actual step
    fixed = sr.simulate(
        case.law,
        SIGNALS[case.signal][0],
        times,
        plant=sr.PlantParams(**case.plant),
        tau_max=case.tau_max,
        euler_steps=H,
    )
    d_fixed = np.abs(fixed.theta_l - states[:, 0]).max()
    report(
        f"{times.size - 1} steps of 1/2 ms to {times[-1]:.3f} s: max |dtheta_l| {d['theta_l']:.2e} rad, "
        f"|dtau_m| {d['tau_m']:.2e} N.m; fixed-1-ms integrator would differ by {d_fixed:.2e} rad"
    )
    assert d["theta_l"] <= THETA_TOL
    assert d["tau_m"] <= 1e-4
    assert d_fixed > 100 * THETA_TOL
