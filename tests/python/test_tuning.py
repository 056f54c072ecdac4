"""Nelder-Mead tuning through the FMUs (flexjoint.tuning) and the cost it minimises (eq. 8)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from flexjoint.experiments import Experiment, simulate
from flexjoint.metrics import error_at_sampling_times, metrics, sse
from flexjoint.paper import GENERIC, NDC, PPI, TABLE_2
from flexjoint.stability import closed_loop_matrix, sampled_matrix
from flexjoint.tuning import FAIL, tune
from helpers import run_flexjoint

SHORT_STEP = Experiment("step", horizon=0.3)


@pytest.fixture(scope="module", autouse=True)
def _fmus(repo_root):
    for name in ("FlexibleJointPlant.fmu", "FlexibleJointController.fmu"):
        if not (repo_root / "dist" / name).is_file():
            pytest.fail(f"dist/{name} missing: run scripts/build-fmus.sh", pytrace=False)


def _start_sse(controller, gains, exp):
    return sse(simulate(controller, gains, exp))


@pytest.mark.parametrize("controller", [NDC, PPI])
def test_tuner_lowers_sse_from_a_poor_start(controller, report):
    start = GENERIC[controller]
    before = _start_sse(controller, start, SHORT_STEP)
    result = tune(controller, SHORT_STEP, start, maxfev=60, progress=False, start_label="generic")
    report(
        f"{controller}: SSE {before:.4g} -> {result.sse:.4g} in {result.nfev} evaluations "
        f"({result.ms_per_evaluation:.2f} ms each)"
    )
    assert result.nfev <= 60
    assert result.sse < 0.8 * before
    # the reported best is what a fresh run of the best gains gives
    assert sse(simulate(controller, result.gains, SHORT_STEP)) == pytest.approx(result.sse, rel=1e-12)
    assert len(result.history) == result.nfev
    assert all(np.diff(result.best_history) <= 0)


def test_stability_aware_tuning_returns_a_stable_gain_set():
    exp = SHORT_STEP
    start = GENERIC[NDC]
    before = _start_sse(NDC, start, exp)
    result = tune(NDC, exp, start, maxfev=60, stability_aware=True, min_decay=0.1, progress=False)
    assert result.sse < before
    a = closed_loop_matrix(NDC, result.gains, exp.plant, exp.theta_eq)
    assert np.max(np.linalg.eigvals(a).real) <= -0.1 + 1e-9
    rho = np.max(np.abs(np.linalg.eigvals(sampled_matrix(NDC, result.gains, exp.h, exp.plant, exp.theta_eq))))
    assert rho <= math.exp(-0.1 * exp.h) + 1e-12


def test_stability_aware_tuning_rejects_an_unstable_start_without_simulating_it():
    # Table 2's NDC violates C3: the first evaluation is charged the penalty, no FMU run.
    result = tune(NDC, SHORT_STEP, TABLE_2[NDC], maxfev=8, stability_aware=True, progress=False)
    assert result.history[0] > 1e3 * _start_sse(NDC, TABLE_2[NDC], SHORT_STEP)
    assert result.simulated < result.nfev


def test_a_diverging_run_costs_a_finite_penalty_and_the_search_goes_on():
    # K_d = −5 pumps energy in: the plant's integrator fails within 0.6 s (an FmuError).
    exp = Experiment("step", horizon=0.8)
    start = {**TABLE_2[NDC], "Kd": -5.0}
    result = tune(NDC, exp, start, names=("Kd",), maxfev=12, progress=False)
    assert FAIL * 800 < result.history[0] < 2 * FAIL * 800
    assert all(math.isfinite(c) for c in result.history)
    assert result.cost < result.history[0]


@pytest.mark.parametrize("h", [1e-3, 5e-4, 2e-3])
def test_sse_is_the_sum_over_1ms_samples_of_the_error(h):
    exp = Experiment("step", horizon=0.2, h=h)
    traj = simulate(PPI, TABLE_2[PPI], exp)
    ts = np.arange(1, 201) * 1e-3
    e = np.interp(ts, traj.t, traj.e)  # exact at the communication points when T_s is a multiple of h
    if h <= 1e-3:
        assert np.array_equal(error_at_sampling_times(traj), traj.e[int(round(1e-3 / h)) :: int(round(1e-3 / h))][:200])
    assert sse(traj) == pytest.approx(float(np.sum(e**2)), rel=1e-12)


def test_step_metrics_of_a_known_trajectory():
    traj = simulate(PPI, TABLE_2[PPI], Experiment("step"))
    m = metrics(traj, "step")
    assert m["overshoot_pct"] == pytest.approx(100 * (traj.theta_l.max() - 1.0))
    assert 0 < m["rise_time_s"] < 0.1
    late = traj.t >= m["settling_time_s"]
    assert np.all(np.abs(traj.theta_l[late] - 1.0) <= 0.02)
    assert np.abs(traj.theta_l[traj.t < m["settling_time_s"]][-1] - 1.0) > 0.02
    assert m["peak_torque"] == pytest.approx(np.max(np.abs(traj.tau_m)))


def test_tune_command_line(tmp_path):
    out = tmp_path / "tune.json"
    args = "tune --controller ppi --experiment sine --horizon 0.3 --maxfev 15 --start generic --stability-aware".split()
    done = run_flexjoint(*args, "--json", str(out), "--long-factor", "2", timeout=120)
    assert done.returncode == 0, done.stderr
    assert "evaluations, best SSE" in done.stderr  # progress is shown
    data = json.loads(out.read_text())
    assert data["tuning"]["nfev"] <= 15 and len(data["history"]) == data["tuning"]["nfev"]
    assert set(data["result"]["gains"]) == {"kpp", "kvp", "kvi", "kvff"}
