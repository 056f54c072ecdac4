"""flexjoint.stability against matrices built here, independently, from docs/model.md §1–§2."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.signal import cont2discrete

from flexjoint.experiments import Experiment, simulate
from flexjoint.paper import NDC, PLANT, PPI, TABLE_2, TABLE_3
from flexjoint.stability import (
    analyse,
    closed_loop_matrix,
    hurwitz,
    long_run,
    routh_conditions,
    routh_first_column,
    sampled_matrix,
)
from helpers import run_flexjoint

JM, JL, K = PLANT["J_m"], PLANT["J_l"], PLANT["K"]
RNG_SEED = 20240611


def ndc_matrix(kp, ki, kd, kn, c=0.0, g=0.0):
    """Jacobian of paper 1 eq. 13 at X = 0 (Γ(0) = 1), states (θ_l, ω_l, θ_m, ω_m, z), written out."""
    d = kd + kn
    return np.array(
        [
            [0, 1, 0, 0, 0],
            [-K / JL - g / JL, -c / JL, K / JL, c / JL, 0],
            [0, 0, 0, 1, 0],
            [(K - kp) / JM, c / JM, -K / JM, -(c + d) / JM, ki / JM],
            [-1, 0, 0, 0, 0],
        ],
        dtype=float,
    )


def ppi_matrix(kpp, kvp, kvi, c=0.0, g=0.0):
    """Cascaded P-PI with motor-velocity feedback, states (θ_l, ω_l, θ_m, ω_m, ξ):
    τ = k_vp (k_pp e − ω_m) + k_vi ξ, ξ' = k_pp e − ω_m, e = −θ_l."""
    return np.array(
        [
            [0, 1, 0, 0, 0],
            [-(K + g) / JL, -c / JL, K / JL, c / JL, 0],
            [0, 0, 0, 1, 0],
            [(K - kvp * kpp) / JM, c / JM, -K / JM, -(c + kvp) / JM, kvi / JM],
            [-kpp, 0, 0, -1, 0],
        ],
        dtype=float,
    )


def ndc_rhs(x, gains, c=0.0, g=0.0):
    """The nonlinear closed loop (eqs. 3–6, 11) with θ_ref = 0."""
    tl, wl, tm, wm, z = x
    e = -tl
    gamma = 1.0 + math.tanh(-gains["beta"] * e * e)
    tau = gains["Kp"] * e + gains["Ki"] * z - (gains["Kd"] + gains["Kn"] * gamma) * wm
    ts = K * (tm - tl) + c * (wm - wl)
    return np.array([wl, (ts - g * math.sin(tl)) / JL, wm, (tau - ts) / JM, e])


def random_ndc(rng):
    return {
        "Kp": rng.uniform(0.5, 20),
        "Ki": rng.uniform(-1, 10),
        "Kd": rng.uniform(-0.5, 0.5),
        "Kn": rng.uniform(-0.2, 0.6),
        "beta": rng.uniform(-300, 10),
    }


def random_ppi(rng):
    return {"kpp": rng.uniform(0, 80), "kvp": rng.uniform(-0.05, 0.4), "kvi": rng.uniform(-0.5, 2), "kvff": 0.0}


def same_spectrum(a, b, tol=1e-7):
    a, b = np.asarray(a), np.asarray(b)
    scale = max(1.0, np.max(np.abs(a)))
    return len(a) == len(b) and all(np.min(np.abs(b - z)) <= tol * scale for z in a)


@pytest.mark.parametrize("gravity", [0.0, 0.3])
def test_ndc_eigenvalues_match_an_independent_matrix(gravity):
    rng = np.random.default_rng(RNG_SEED)
    g = gravity * PLANT["g"] * PLANT["d_link"] / 2
    for _ in range(100):
        gains = random_ndc(rng)
        c = rng.choice([0.0, rng.uniform(0, 0.05)])
        plant = {"C": c, "m_link": gravity}
        mine = np.linalg.eigvals(ndc_matrix(gains["Kp"], gains["Ki"], gains["Kd"], gains["Kn"], c, g))
        theirs = np.linalg.eigvals(closed_loop_matrix(NDC, gains, plant))
        assert same_spectrum(mine, theirs), gains
        v = analyse(NDC, gains, Experiment("sine", C=c, m_link=gravity), long_factor=None)
        assert v.max_real_eig == pytest.approx(np.max(mine.real), abs=1e-7 * np.max(np.abs(mine)))


def test_the_written_out_matrix_is_the_jacobian_of_the_nonlinear_loop():
    rng = np.random.default_rng(RNG_SEED + 1)
    for _ in range(20):
        gains = random_ndc(rng)
        c, g = rng.uniform(0, 0.05), rng.uniform(0, 2)
        eps = 1e-6
        jac = np.column_stack(
            [(ndc_rhs(eps * u, gains, c, g) - ndc_rhs(-eps * u, gains, c, g)) / (2 * eps) for u in np.eye(5)]
        )
        expected = ndc_matrix(gains["Kp"], gains["Ki"], gains["Kd"], gains["Kn"], c, g)
        assert np.allclose(jac, expected, rtol=1e-6, atol=1e-6 * np.max(np.abs(expected)))


def test_characteristic_polynomial_is_the_one_of_model_md():
    rng = np.random.default_rng(RNG_SEED + 2)
    for _ in range(50):
        gains = random_ndc(rng)
        g = rng.uniform(0, 2)
        d = gains["Kd"] + gains["Kn"]
        kp, ki = gains["Kp"], gains["Ki"]
        expected = [
            1,
            d / JM,
            K / JM + (K + g) / JL,
            d * (K + g) / (JM * JL),
            K * (kp + g) / (JM * JL),
            K * ki / (JM * JL),
        ]
        coeffs = np.poly(ndc_matrix(kp, ki, gains["Kd"], gains["Kn"], 0.0, g))
        assert np.allclose(coeffs, expected, rtol=1e-8, atol=1e-8 * max(map(abs, expected)))


@pytest.mark.parametrize("gravity", [0.0, 0.4])
def test_routh_verdict_agrees_with_the_eigenvalue_verdict(gravity, report):
    rng = np.random.default_rng(RNG_SEED + 3)
    g = gravity * PLANT["g"] * PLANT["d_link"] / 2
    counts = {True: 0, False: 0}
    for _ in range(400):
        gains = random_ndc(rng)
        eig = np.linalg.eigvals(ndc_matrix(gains["Kp"], gains["Ki"], gains["Kd"], gains["Kn"], 0.0, g))
        if abs(np.max(eig.real)) < 1e-6:  # on the boundary: no verdict to compare
            continue
        by_eigenvalues = bool(np.max(eig.real) < 0)
        conditions = routh_conditions(gains, {"m_link": gravity})
        by_routh = all(v > 0 for v in conditions.values())
        assert by_routh == by_eigenvalues, (gains, conditions, eig)
        v = analyse(NDC, gains, Experiment("sine", m_link=gravity), long_factor=None)
        assert v.routh_stable == by_routh and v.routh == {k: val > 0 for k, val in conditions.items()}
        counts[by_eigenvalues] += 1
    report(f"G = {g:.3f}: {counts[True]} stable, {counts[False]} unstable random NDC gain sets, Routh = eigenvalues")
    assert counts[True] > 20 and counts[False] > 20


def test_ppi_eigenvalues_and_generic_routh_hurwitz():
    rng = np.random.default_rng(RNG_SEED + 4)
    counts = {True: 0, False: 0}
    for _ in range(200):
        gains = random_ppi(rng)
        c = rng.choice([0.0, rng.uniform(0, 0.05)])
        mine = ppi_matrix(gains["kpp"], gains["kvp"], gains["kvi"], c)
        eig = np.linalg.eigvals(mine)
        assert same_spectrum(eig, np.linalg.eigvals(closed_loop_matrix(PPI, gains, {"C": c})))
        if abs(np.max(eig.real)) > 1e-6:
            assert hurwitz(mine) == bool(np.max(eig.real) < 0)
            counts[bool(np.max(eig.real) < 0)] += 1
    assert counts[True] > 10 and counts[False] > 10


def test_routh_first_column_on_textbook_polynomials():
    assert np.all(routh_first_column(np.poly([-1, -2, -3])) > 0)
    assert not np.all(routh_first_column(np.poly([-1, 2, -3])) > 0)
    assert not np.all(routh_first_column(np.poly([-1, -1 + 2j, -1 - 2j, 0.5, -4])) > 0)
    assert np.all(routh_first_column(np.poly([-1, -1 + 2j, -1 - 2j, -0.5, -4])) > 0)


@pytest.mark.parametrize("h", [1e-4, 1e-3, 2e-3])
def test_sampled_matrix_matches_an_independent_zoh_discretisation(h):
    rng = np.random.default_rng(RNG_SEED + 5)
    for _ in range(20):
        gains = random_ndc(rng)
        a = ndc_matrix(0.0, 0.0, 0.0, 0.0)[:4, :4]  # the open-loop plant
        b = np.array([[0.0], [0.0], [0.0], [1.0 / JM]])
        phi, gam, *_ = cont2discrete((a, b, np.eye(4), np.zeros((4, 1))), h, method="zoh")
        f = np.array([[gains["Kp"], 0, 0, gains["Kd"] + gains["Kn"]]])  # τ = −F x + K_i z
        m = np.zeros((5, 5))
        m[:4, :4] = phi - gam @ f
        m[:4, 4:] = gam * gains["Ki"]
        m[4, 0], m[4, 4] = -h, 1.0  # forward Euler: z_{k+1} = z_k + h e_k
        assert np.allclose(sampled_matrix(NDC, gains, h), m, rtol=1e-9, atol=1e-12)


def test_sampled_matrix_predicts_the_fmus_linear_loop():
    """P-PI is linear: the FMU run of a step must follow x_{k+1} = M x_k in deviation variables."""
    exp = Experiment("step", horizon=0.3, amplitude=0.5)
    traj = simulate(PPI, TABLE_2[PPI], exp)
    m = sampled_matrix(PPI, TABLE_2[PPI], exp.h)
    x = np.array([-0.5, 0.0, -0.5, 0.0, 0.0])  # deviation from (A, 0, A, 0, ξ = 0)
    pred = [x]
    for _ in range(len(traj.t) - 1):
        x = m @ x
        pred.append(x)
    pred = np.array(pred)
    assert np.max(np.abs(pred[:, 0] + 0.5 - traj.theta_l)) < 1e-8
    assert np.max(np.abs(pred[:, 3] - traj.omega_m)) < 1e-6


def test_spectral_radius_tends_to_the_continuous_decay_rate():
    gains = TABLE_2[PPI]
    re = np.max(np.linalg.eigvals(closed_loop_matrix(PPI, gains)).real)
    h = 1e-6
    rho = np.max(np.abs(np.linalg.eigvals(sampled_matrix(PPI, gains, h))))
    assert math.log(rho) / h == pytest.approx(re, rel=1e-3)


def test_paper_gain_verdicts():
    step, sine = Experiment("step"), Experiment("sine")
    t2 = analyse(NDC, TABLE_2[NDC], step, long_factor=3)
    assert t2.routh == {"C1": True, "C2": True, "C3": False, "C4": False}
    assert t2.max_real_eig > 0 and not t2.stable and not t2.long_run["ok"]
    t3 = analyse(NDC, TABLE_3[NDC], sine, long_factor=None)
    assert all(t3.routh.values()) and t3.max_real_eig < 0
    assert t3.sampled_spectral_radius > 1.0  # 1 ms is too coarse for Table 3's NDC ...
    fine = analyse(NDC, TABLE_3[NDC], Experiment("sine", h=5e-4), long_factor=None)
    assert fine.sampled_spectral_radius < 1.0  # ... 0.5 ms is not
    p2 = analyse(PPI, TABLE_2[PPI], step, long_factor=3)
    assert p2.stable and p2.long_run["ok"] and p2.routh is None


def test_long_run_sees_a_slow_divergence_the_window_hides():
    # A slightly negative velocity-loop integral gain: the 2 s step looks fine, 20 s does not.
    gains = {**TABLE_2[PPI], "kvi": -0.2}
    exp = Experiment("step")
    short = simulate(PPI, gains, exp)
    assert abs(short.e[-1]) < 0.02
    lr = long_run(PPI, gains, exp, factor=10)
    assert not lr["ok"] and lr["final_abs_error"] > 1.0


def test_stability_command_line():
    args = "stability --controller ndc --gains-from table3 --experiment sine --long-factor 0".split()
    done = run_flexjoint(*args, timeout=60)
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout)
    assert out["routh"] == {"C1": True, "C2": True, "C3": True, "C4": True}
    assert out["sampled_spectral_radius"] > 1 and out["stable"] is False
