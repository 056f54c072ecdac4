"""The robust study's inputs: the uncertainty-set file, the plants it gives, the linear verdict, and
clear errors before any work for bad input (python -m flexjoint robust ...)."""

from __future__ import annotations

import json
import math
import socket
import time

import numpy as np
import pytest

from flexjoint.cli import main
from flexjoint.paper import NDC, PLANT, PPI, TABLE_2, TABLE_3
from flexjoint.robust import gainsets, linear
from flexjoint.robust.uncertainty import DEFAULT_FILE, UncertaintyError, from_dict, load
from flexjoint.stability import closed_loop_matrix, sampled_matrix
from helpers import uncertainty_set

SMALL = uncertainty_set(m_link=0.3, k_relative=0.1, horizon=0.3, seed=3, samples=2, tune_samples=1)


def test_default_set_is_the_issue_s_set():
    u = load()
    assert u.source == str(DEFAULT_FILE)
    by = {p.name: p for p in u.parameters}
    assert (by["m_link"].low, by["m_link"].high) == (0.0, 1.0)
    assert by["K"].low == pytest.approx(0.8 * 10.658) and by["K"].high == pytest.approx(1.2 * 10.658)
    assert by["J_m"].low == pytest.approx(0.9 * 0.00143) and by["J_m"].high == pytest.approx(1.1 * 0.00143)
    assert (by["C"].low, by["C"].high) == (0.0, 0.01)
    assert dict(u.fixed) == {"d_link": 0.5, "g": 9.81}
    plants = u.evaluation_plants()
    assert len(plants) == 1 + 16 + 240 and plants[0].kind == "nominal"
    assert [p.kind for p in plants[1:17]] == ["corner"] * 16
    for p in plants:
        q = p.fmu_parameters
        # the payload is a point mass at d/2: J_l = J_l0 + m (d/2)^2
        assert q["J_l"] == 0.00173 + q["m_link"] * 0.25**2
        for par in u.parameters:
            assert par.low <= q[par.name] <= par.high
    # a Latin hypercube: each parameter's sample has one point in each of the n strata
    sample = np.array([[p.value(n) for n in u.names] for p in plants[17:]])
    for j, par in enumerate(u.parameters):
        strata = np.floor((sample[:, j] - par.low) / (par.high - par.low) * len(sample))
        assert sorted(strata) == list(range(len(sample)))


def test_sample_is_seeded_and_the_tuning_sample_is_another():
    u = load()
    a, b = u.evaluation_plants(20), u.evaluation_plants(20)
    assert a == b
    tune = u.tuning_plants(5)
    assert tune[:16] == a[1:17]  # the corners are shared
    assert {p.values for p in tune[16:]}.isdisjoint({p.values for p in a[17:]})


def _set(**changes) -> dict:
    base = {"parameters": {"m_link": {"range": [0.0, 1.0]}, "K": {"relative": 0.2}}}
    for k, v in changes.items():
        base[k] = v
    return base


@pytest.mark.parametrize(
    "data, words",
    [
        (_set(parameters={"mass": {"range": [0, 1]}}), ["unknown plant parameter", "'mass'"]),
        (_set(parameters={"m_link": {"range": [0.5, 0.5]}}), ["parameters.m_link.range", "empty range"]),
        (_set(parameters={"m_link": {"range": [1.0, 0.0]}}), ["parameters.m_link.range", "inverted"]),
        (_set(parameters={"m_link": {"range": [0.0, math.inf]}}), ["parameters.m_link.range", "finite"]),
        (_set(parameters={"K": {"relative": math.nan}}), ["parameters.K.relative", "finite"]),
        (_set(parameters={"K": {"range": [-1.0, 2.0]}}), ["K must be > 0"]),
        (_set(parameters={"K": {"range": [1.0, 2.0], "relative": 0.1}}), ["exactly one of"]),
        (_set(parameters={"K": {"range": [1.0, 2.0], "spread": 3}}), ["unknown key", "'spread'"]),
        (_set(parameters={"K": {"range": [1.0, 2.0], "nominal": 3.0}}), ["outside the range"]),
        (_set(parameters={"J_l": {"relative": 0.1}}), ["follows the payload"]),
        (_set(plant={"g": math.inf}), ["plant.g", "finite"]),
        (_set(experiment={"kind": "ramp"}), ["experiment.kind", "'ramp'"]),
        (_set(experiment={"h": 0.0}), ["experiment.h", "> 0"]),
        (_set(experiment={"horizon": 1.0005, "h": 0.001}), ["whole number of steps"]),
        (_set(sampling={"samples": 2.5}), ["sampling.samples", "integer"]),
        (_set(sampling={"method": "sobol"}), ["sampling.method"]),
        (_set(extra={}), ["unknown key", "'extra'"]),
    ],
)
def test_bad_sets_are_refused_with_the_key_and_the_reason(data, words):
    with pytest.raises(UncertaintyError) as info:
        from_dict(data, "test.toml")
    text = str(info.value)
    assert text.startswith("test.toml: ")
    for w in words:
        assert w in text


def test_json_files_and_non_finite_json_values(tmp_path):
    good = tmp_path / "set.json"
    good.write_text(json.dumps(_set()))
    assert load(good).names == ("m_link", "K")
    bad = tmp_path / "bad.json"
    bad.write_text('{"parameters": {"m_link": {"range": [0.0, NaN]}}}')
    with pytest.raises(UncertaintyError, match="finite"):
        load(bad)
    toml = tmp_path / "bad.toml"
    toml.write_text("[parameters.m_link]\nrange = [0.0, inf]\n")
    with pytest.raises(UncertaintyError, match="finite"):
        load(toml)
    with pytest.raises(UncertaintyError, match="does not parse"):
        (tmp_path / "broken.toml").write_text("[parameters\n")
        load(tmp_path / "broken.toml")
    with pytest.raises(UncertaintyError, match="unknown format"):
        (tmp_path / "set.yaml").write_text("a: 1\n")
        load(tmp_path / "set.yaml")


def test_normal_distribution_is_truncated_to_its_range():
    u = from_dict(
        {
            "parameters": {"K": {"range": [9.0, 12.0], "nominal": 10.658, "distribution": "normal", "std": 0.5}},
            "sampling": {"samples": 200},
        }
    )
    k = np.array([p.value("K") for p in u.evaluation_plants()[3:]])
    assert k.min() >= 9.0 and k.max() <= 12.0
    assert abs(np.median(k) - 10.658) < 0.15


# ---- the linear verdict --------------------------------------------------------------------------


def test_verdict_with_an_integrator_is_the_reproduction_s():
    plant = {**PLANT, "m_link": 0.7, "J_l": 0.00173 + 0.7 * 0.0625, "K": 9.3, "C": 0.004}
    for ctl, gains in ((NDC, TABLE_2[NDC]), (PPI, TABLE_2[PPI]), (NDC, TABLE_3[NDC])):
        a, m, e_star = linear.matrices(ctl, gains, plant, 1.0, 1e-3)
        assert e_star == 0.0
        assert np.array_equal(a, closed_loop_matrix(ctl, linear.full_gains(ctl, gains), plant, 1.0))
        assert np.array_equal(m, sampled_matrix(ctl, linear.full_gains(ctl, gains), 1e-3, plant, 1.0))


def test_sliding_mode_verdict_matches_the_sliding_study_and_its_equilibrium_holds_gravity():
    from flexjoint.paper2 import Link, linearise_link

    gains = {**linear.FMU_DEFAULTS[linear.SMC], "phi": 1.0, "gamma1": 0.02}
    lin = linearise_link(gains, Link(), 1e-3)  # its own finite-difference Jacobian, no gravity
    v = linear.verdict(linear.SMC, gains, PLANT, 0.0, 1e-3)
    assert math.log(v["rho"]) / 1e-3 == pytest.approx(lin.sampled_rate(), abs=1e-6)
    assert v["max_re"] == pytest.approx(lin.continuous_rate(), abs=1e-6)
    # with gravity the loop settles where the static law holds m g d/2 sin(theta)
    plant = {**PLANT, "m_link": 0.8, "J_l": 0.00173 + 0.8 * 0.0625}
    g = linear.full_gains(linear.SMC, gains)
    e = linear.verdict(linear.SMC, gains, plant, 1.0, 1e-3)["e_eq"]
    assert 0.0 < e < 1.0
    hold = 0.8 * 9.81 * 0.25 * math.sin(1.0 - e)
    assert float(linear.static_torque(linear.SMC, g, e)) == pytest.approx(hold, rel=1e-12)
    # and the linearisation there agrees with a finite-difference one of the study's own model
    link = Link(G=0.8 * 9.81 * 0.25, J_l=plant["J_l"])
    from flexjoint.paper2 import jacobian, link_law

    y0 = np.array([1.0 - e, 0.0, 1.0 - e + hold / PLANT["K"], 0.0])
    f = jacobian(lambda y: link_law(gains, y, 1.0, 0.0), y0)
    a = jacobian(lambda y: link.f(y, np.zeros(1)), y0) + jacobian(lambda u: link.f(y0, u), np.zeros(1)) @ f
    assert np.max(np.linalg.eigvals(a).real) == pytest.approx(
        linear.verdict(linear.SMC, gains, plant, 1.0, 1e-3)["max_re"], rel=1e-5
    )


# ---- clear errors before any work -------------------------------------------------------------------


def _robust(args, capsys):
    code = main(["robust", *args])
    return code, capsys.readouterr().err


@pytest.mark.parametrize(
    "args, words",
    [
        (
            ["evaluate", "--controllers", "ndc,hinf"],
            ["'hinf'", "no such mode", "NonlinearDamping, CascadePPI, SlidingMode"],
        ),
        (["tune", "--tune-controllers", "LQR"], ["'LQR'", "no such mode"]),
        (["evaluate", "--gain-sets", "lucky"], ["unknown gain set 'lucky'"]),
        (["evaluate", "--samples", "-3"], ["--samples must be ≥ 0"]),
        (["certify", "--certify-cells", "0"], ["--certify-cells must be ≥ 1"]),
        (["certify", "--tuned-from", "no/such/tuning.json"], ["no/such/tuning.json: no such file"]),
        (["evaluate", "--scheduler", "localhost:8786"], ["not a scheduler address"]),
    ],
)
def test_bad_command_lines_fail_before_any_work(args, words, tmp_path, capsys):
    out = tmp_path / "out"
    code, err = _robust([*args, "--out", str(out), "--quiet"], capsys)
    assert code == 1
    for w in words:
        assert w in err
    assert not out.exists()


def test_bad_files_fail_before_any_work(tmp_path, capsys):
    out = tmp_path / "out"
    bad_set = tmp_path / "set.toml"
    bad_set.write_text("[parameters.stiffness]\nrange = [1.0, 2.0]\n")
    code, err = _robust(["evaluate", "--set", str(bad_set), "--out", str(out)], capsys)
    assert code == 1 and "unknown plant parameter 'stiffness'" in err
    gains = tmp_path / "gains.toml"
    for text, word in (
        ('[a]\ncontroller = "ndc"\nKq = 1.0\n', "'Kq' is not a gain of NonlinearDamping"),
        ('[a]\ncontroller = "ndc"\nKp = nan\n', "must be a finite number"),
        ('[a]\ncontroller = "H2"\nKp = 1.0\n', "no such mode"),
        ('[a]\ncontroller = "smc"\nkv_s = 0.0\n', "kv_s must be > 0"),
    ):
        gains.write_text(text)
        code, err = _robust(["evaluate", "--gains", str(gains), "--out", str(out)], capsys)
        assert code == 1 and word in err, err
    assert not out.exists()


def test_an_unreachable_scheduler_fails_at_once_before_any_work(tmp_path, capsys):
    with socket.socket() as s:  # a loopback port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    set_file = tmp_path / "set.toml"
    set_file.write_text(SMALL)
    out = tmp_path / "out"
    t0 = time.perf_counter()
    code, err = _robust(
        [
            "evaluate",
            "--set",
            str(set_file),
            "--scheduler",
            f"tcp://127.0.0.1:{port}",
            "--connect-timeout",
            "2",
            "--out",
            str(out),
            "--quiet",
        ],
        capsys,
    )
    assert code == 1
    assert f"the Dask scheduler at tcp://127.0.0.1:{port} cannot be reached within 2 s" in err
    assert time.perf_counter() - t0 < 30
    assert not out.exists()


def test_controller_modes_come_from_the_fmu(controller_fmu_path):
    assert gainsets.fmu_modes(controller_fmu_path) == ("NonlinearDamping", "CascadePPI", "SlidingMode")
    assert gainsets.check_modes(["ndc", "P-PI", "SlidingMode", "smc"], controller_fmu_path) == (NDC, PPI, linear.SMC)
