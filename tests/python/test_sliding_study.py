"""The sliding-mode study (flexjoint.paper2): its own model against the independent
reference, its measures on signals with known answers, and a quick run (outputs and the key
findings, as far as they have been verified to be robust)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import arm2_reference as ref
from flexjoint import paper2 as study


def test_study_model_matches_the_independent_reference():
    """The linearisation is only as good as the study's model: compare its arm dynamics and law
    with arm2_reference (derived independently from the kinematics) at random states."""
    rng = np.random.default_rng(5)
    arm, p = study.Arm(), ref.ArmParams()
    for _ in range(30):
        y = rng.uniform(-2, 2, 8)
        u = rng.uniform(-5, 5, 2)
        np.testing.assert_allclose(arm.f(y, u), ref.rhs(p, y, u[0], u[1]), rtol=1e-12, atol=1e-9)
        gains = {
            "kp": float(rng.uniform(1, 100)),
            "kv": float(rng.uniform(1, 20)),
            "gamma0": 1.5,
            "gamma1": 0.3,
            "gamma2": 0.1,
            "phi": float(rng.choice([0.0, 0.4])),
            "K2": 7.0,
        }
        r = rng.uniform(-1, 1, 6)
        for model_based in (False, True):
            mine = study.arm_law(gains, y, r[0:2], r[2:4], r[4:6], model_based)
            theirs = ref.law(
                ref.Gains(model_based=model_based, **gains), r[0:2], r[2:4], r[4:6], y[0:2], y[2:4], y[6:8]
            )
            np.testing.assert_allclose(mine, theirs, rtol=1e-12, atol=1e-12)


def test_linearisation_trace_identity():
    """tr(A + BF) = −Σ K2/J_i: with K2 = 0 the eigenvalues sum to zero (no asymptotic stability)."""
    for k2 in (0.0, 10.0, 37.0):
        lin = study.linearise_arm({**study.ARM_GAINS, "K2": k2, "phi": 0.5})
        assert np.trace(lin.closed) == pytest.approx(-2 * k2 / 0.05, abs=1e-5)
    lin = study.linearise_arm({**study.ARM_GAINS, "K2": 0.0})
    assert lin.continuous_rate() > 0 and lin.sampled_rate() > 0
    link = study.linearise_link({**study.LINK_GAINS, "K2": 0.0})
    assert np.trace(link.closed) == pytest.approx(0.0, abs=1e-6) and link.continuous_rate() > 0


def test_chattering_measure_on_known_signals():
    h = 1e-4
    t = np.arange(20001) * h
    smooth = 3.0 + 2.0 * np.sin(np.pi * t)
    square = 0.5 * np.sign(np.sin(2 * np.pi * 200.0 * t + 0.1))
    # the floor for a smooth signal: the moving average's curvature error (T²/24)·τ'' (rms of a sine)
    floor = (0.0201**2 / 24) * 2.0 * math.pi**2 / math.sqrt(2)
    assert study.chattering(smooth, h)[0] == pytest.approx(floor, rel=0.05)
    # a ±0.5 square wave at 200 Hz has rms 0.5; the 20 ms moving average removes nearly none of it
    assert study.chattering(smooth + square, h)[0] == pytest.approx(0.5, rel=0.02)
    hf, peak = study.spectrum_above(np.column_stack([smooth, smooth + square]), h)
    assert hf[0] < 1e-3 and hf[1] == pytest.approx(0.5, rel=0.05) and peak[1] == pytest.approx(200.0, abs=1.0)


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    out = tmp_path_factory.mktemp("sliding_study")
    return out, study.run(out, quick=True)


def test_quick_run_writes_its_outputs(quick, report):
    out, res = quick
    md = (out / "sliding_study.md").read_text()
    assert md.startswith("## ") and "### 1." in md and "### 4." in md
    data = json.loads((out / "sliding_study.json").read_text())
    assert data["findings"] == json.loads(json.dumps(res["findings"]))
    pngs = sorted(out.glob("*.png"))
    assert len(pngs) >= 4 and all(p.stat().st_size > 10_000 for p in pngs)
    assert set(res["plots"]) == {p.name for p in pngs}
    report(f"quick study: {res['runtime_s']:.1f} s, {len(pngs)} plots")
    assert res["runtime_s"] < 60


def test_quick_run_key_findings(quick, report):
    _, res = quick
    f = res["findings"]
    report(
        f"chattering rms sgn {f['arm_chattering_sgn']} vs layer {f['arm_chattering_layer']} N.m (arm); "
        f"{f['link_chattering_sgn']} vs {f['link_chattering_layer']} N.m (link)"
    )
    # (1) sgn chatters, the (wide enough) boundary layer does not
    assert f["arm_sgn_chatters_more"] and f["link_sgn_chatters_more"]
    # (2) no fast-mode damping: every run diverges, at every stiffness tried; the default K2 holds
    assert f["arm_K2_0_all_diverged"] and f["link_K2_0_all_diverged"]
    assert f["arm_K2_10_none_diverged"] and f["link_K2_default_none_diverged"]
    assert f["arm_K2_0_linear_unstable_all_stiffness"] and abs(f["arm_K2_0_trace"]) < 1e-6
    assert f["fast_mode_damping_optional"] is False
    # (3) Theorem 1's kv > kp with the default K2 is linearly unstable
    assert f["arm_kv_gt_kp_default_K2_unstable"]


def test_linearisation_predicts_the_fmu_growth_rate(quick):
    """The eigenvalues used as evidence agree with the growth measured through the FMUs."""
    _, res = quick
    for row in res["arm2"]["undamped_growth"]:
        assert row["measured_rate"] == pytest.approx(row["predicted_sampled_rate"], rel=0.05), row
    g = res["single_link"]["undamped_growth"]
    assert g["measured_rate"] == pytest.approx(g["predicted_sampled_rate"], rel=0.08), g


def test_link_reference_is_the_cosine_rise():
    r = study.LinkRise(amplitude=0.5)
    t = np.array([0.0, 0.5, 1.0, 2.0])
    theta, omega = r(t)
    np.testing.assert_allclose(theta, [0.0, 0.5, 1.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(omega, [0.0, 0.5 * math.pi, 0.0, 0.0], atol=1e-14)
