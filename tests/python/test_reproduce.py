"""The main command end to end on the reduced setting, and the schema of results/summary.json."""

from __future__ import annotations

import csv
import json
import math
import time

import jsonschema
import pytest

from flexjoint import FmuError
from flexjoint.experiments import Experiment, simulate
from flexjoint.paper import ALL_GAIN_NAMES, NDC, PPI, TABLE_2
from helpers import run_flexjoint

NUMBER_OR_NULL = {"type": ["number", "null"]}
ROUTH = {
    "type": "object",
    "required": ["C1", "C2", "C3", "C4"],
    "additionalProperties": False,
    "properties": {k: {"type": "boolean"} for k in ("C1", "C2", "C3", "C4")},
}
SCHEMA = {
    "type": "array",
    "minItems": 1,
    "items": {
        "type": "object",
        "required": [
            "controller",
            "experiment",
            "gains",
            "h",
            "sse",
            "overshoot_pct",
            "settling_time_s",
            "max_real_eig",
            "routh",
            "sampled_spectral_radius",
            "stable",
        ],
        "properties": {
            "controller": {"enum": [NDC, PPI]},
            "experiment": {"enum": ["step", "sine"]},
            "gains": {"type": "object", "additionalProperties": {"type": "number"}},
            "h": {"type": "number", "exclusiveMinimum": 0},
            "sse": {"type": ["number", "null"], "minimum": 0},
            "overshoot_pct": {"type": ["number", "null"], "minimum": 0},
            "settling_time_s": {"type": ["number", "null"], "minimum": 0},
            "max_real_eig": {"type": "number"},
            "routh": {"oneOf": [ROUTH, {"type": "null"}]},
            "sampled_spectral_radius": {"type": "number", "minimum": 0},
            "stable": {"type": "boolean"},
        },
    },
}


def run_main(args, env=None, timeout=120):
    t0 = time.perf_counter()
    done = run_flexjoint("reproduce", *args, timeout=timeout, env=env)
    return done, time.perf_counter() - t0


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory, repo_root):
    for name in ("FlexibleJointPlant.fmu", "FlexibleJointController.fmu"):
        if not (repo_root / "dist" / name).is_file():
            pytest.fail(f"dist/{name} missing: run scripts/build-fmus.sh", pytrace=False)
    out = tmp_path_factory.mktemp("results")
    done, wall = run_main(["--quick", "--out", str(out)])
    assert done.returncode == 0, done.stderr[-3000:]
    return out, done, wall


def test_main_command_runs_end_to_end_quickly(quick_run, report):
    out, done, wall = quick_run
    report(f"reproduce --quick: {wall:.1f} s wall")
    assert wall < 60
    assert "evaluations, best SSE" in done.stderr  # progress while tuning
    for name in (
        "report.md",
        "summary.json",
        "sweeps.json",
        "tunings.json",
        "timing.json",
        "fig5_step.png",
        "fig6_sine.png",
        "cost_vs_evaluation.png",
        "sweep_damping.png",
    ):
        assert (out / name).is_file(), name
        assert (out / name).stat().st_size > 0, name
    text = (out / "report.md").read_text()
    for needle in ("Table 2", "Table 3", "11.4", "stability conditions 15–18", "ms", "Wall time"):
        assert needle in text


def test_summary_json_follows_its_schema(quick_run):
    out, _, _ = quick_run
    rows = json.loads((out / "summary.json").read_text())
    jsonschema.validate(rows, SCHEMA)
    keys = [(r["experiment"], r["controller"], r["gain_set"]) for r in rows]
    assert len(keys) == len(set(keys)), "one object per (experiment, gain set)"
    for exp in ("step", "sine"):
        for ctl in (NDC, PPI):
            assert (exp, ctl, "paper") in keys
            assert sum(1 for k in keys if k[:2] == (exp, ctl)) >= 5  # paper + 4 tunings
    for r in rows:
        assert set(r["gains"]) == set(ALL_GAIN_NAMES[r["controller"]])
        assert (r["routh"] is None) == (r["controller"] == PPI)
        assert (r["overshoot_pct"] is None) == (r["experiment"] == "sine")
        if r["stable"]:
            assert r["max_real_eig"] < 0 and r["sampled_spectral_radius"] < 1
        if r["routh"] is not None and r["settings"]["C"] == 0:
            assert all(r["routh"].values()) == (r["max_real_eig"] < 0)


def test_every_trajectory_is_a_csv(quick_run):
    out, _, _ = quick_run
    rows = json.loads((out / "summary.json").read_text())
    sweeps = json.loads((out / "sweeps.json").read_text())
    ids = [r["id"] for r in rows] + [r["id"] for g in sweeps.values() for r in g]
    for ident in ids:
        path = out / "trajectories" / f"{ident}.csv"
        assert path.is_file(), ident
    with open(out / "trajectories" / f"{rows[0]['id']}.csv") as f:
        reader = csv.reader(f)
        header = next(reader)
        first = next(reader)
    assert header[:8] == ["t", "theta_ref", "omega_ref", "theta_l", "omega_l", "theta_m", "omega_m", "tau_m"]
    assert float(first[0]) == 0.0


def test_timing_is_reported(quick_run):
    out, _, _ = quick_run
    timing = json.loads((out / "timing.json").read_text())
    b = timing["benchmark"]
    assert b["ms_per_run_state"] > 0 and b["ms_per_run_reset"] > 0
    assert b["faster"] in ("state", "reset")
    assert timing["evaluations_per_tuning"]["max"] <= 15
    assert timing["wall_before_report_s"] > 0


def test_environment_variable_selects_the_reduced_setting(tmp_path):
    done, wall = run_main(
        ["--out", str(tmp_path), "--workers", "1", "--no-figures", "--quiet"], env={"FLEXJOINT_QUICK": "1"}
    )
    assert done.returncode == 0, done.stderr[-3000:]
    assert wall < 60
    timing = json.loads((tmp_path / "timing.json").read_text())
    assert timing["maxfev"] == 15 and timing["workers"] == 1


def test_simulate_command_line(tmp_path):
    path = tmp_path / "run.csv"
    args = "simulate --controller ppi --experiment step --horizon 0.5 --long-factor 0".split()
    done = run_flexjoint(*args, "--csv", str(path), timeout=60)
    assert done.returncode == 0, done.stderr
    row = json.loads(done.stdout)
    assert row["gains"] == TABLE_2[PPI] and row["stable"] in (True, False)
    assert math.isfinite(row["sse"]) and path.is_file()


def test_fmi_error_carries_the_plant_log_message():
    # K_d = −5 makes the loop diverge until the plant's integrator gives up: the exception must
    # name the plant and carry the plant's own message (not the controller's, not an empty log).
    with pytest.raises(FmuError) as info:
        simulate(NDC, {**TABLE_2[NDC], "Kd": -5.0}, Experiment("step", horizon=1.0))
    err = info.value
    assert err.instance == "plant" and err.function == "fmi2DoStep"
    assert any("fmi2DoStep" in r.message for r in err.log)
    assert "no message logged" not in str(err)
