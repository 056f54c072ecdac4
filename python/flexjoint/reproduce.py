"""Reproduction of paper 1: the paper's gains, Nelder-Mead tunings and a damping sweep.

Every piece of work is a job (evaluate a gain set, or tune one and evaluate the result); jobs
run in a pool of processes, each with its own FMU instances created once and reused.
"""

from __future__ import annotations

import math
import multiprocessing
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field, replace

import numpy as np

from .cosim import plant_stepping
from .experiments import Experiment, simulate
from .fmu import FmuError
from .metrics import metrics
from .paper import ALL_GAIN_NAMES, CONTROLLERS, GENERIC, NDC, PAPER, PAPER_TABLE, PPI, SHORT
from .paths import RESULTS
from .stability import analyse


def gamma(gains: dict, e: np.ndarray) -> np.ndarray:
    """The NDC's damping modulation Γ(e) = 1 + tanh(−β e²)."""
    return 1.0 + np.tanh(-gains["beta"] * e * e)


def full_gains(controller: str, gains: dict) -> dict:
    """Every gain of the controller (the paper's Table 2 values fill the ones not given)."""
    return {**PAPER["step"][controller], **{k: float(v) for k, v in gains.items()}}


def evaluate(controller: str, gains: dict, exp: Experiment, long_factor: float | None = 10.0) -> tuple[dict, dict]:
    """Metrics and stability verdict of one gain set on one experiment; also its trajectory."""
    gains = full_gains(controller, gains)
    gains = {k: gains[k] for k in ALL_GAIN_NAMES[controller]}
    try:
        traj = simulate(controller, gains, exp)
        m = metrics(traj, exp.kind, exp.amplitude, frequency=exp.frequency)
        columns = {**traj.columns(), "e": traj.e}
        if controller == NDC:
            columns["gamma"] = gamma(gains, traj.e)
        failure = None
    except FmuError as error:
        m, columns, failure = {"sse": math.inf}, {}, str(error)
    verdict = analyse(controller, gains, exp, long_factor)
    row = {
        "controller": controller,
        "experiment": exp.kind,
        "gains": gains,
        "h": exp.h,
        "sse": m.get("sse"),
        "overshoot_pct": m.get("overshoot_pct"),
        "rise_time_s": m.get("rise_time_s"),
        "settling_time_s": m.get("settling_time_s"),
        "steady_state_error": m.get("steady_state_error"),
        "peak_torque": m.get("peak_torque"),
        "rms_error": m.get("rms_error"),
        "max_abs_error_late": m.get("max_abs_error_late"),
        "max_real_eig": verdict.max_real_eig,
        "routh": verdict.routh,
        "sampled_spectral_radius": verdict.sampled_spectral_radius,
        "stable": verdict.stable,
        "stability": verdict.to_dict(),
        "settings": exp.describe(),
        "plant_stepping": plant_stepping(exp.plant),
        "run_error": failure,
    }
    return row, columns


@dataclass
class Job:
    id: str
    controller: str
    exp: Experiment
    gain_set: str
    group: str = "main"  # "main" (summary.json) or "sweep"
    gains: dict | None = None  # evaluate these, or
    start: dict | None = None  # tune from here
    start_label: str = ""
    stability_aware: bool = False
    names: tuple | None = None
    tune_options: dict = field(default_factory=dict)
    long_factor: float | None = 10.0

    @property
    def weight(self) -> float:
        """Rough cost, to start the longest jobs first."""
        evaluations = self.tune_options.get("maxfev", 0) if self.start is not None else 0
        return (evaluations + 2 + (self.long_factor or 0)) * self.exp.horizon / self.exp.h


def run_job(job: Job) -> dict:
    """Runs in a worker process: tunes (if asked), then evaluates; returns plain data."""
    from .tuning import tune

    t0 = time.perf_counter()
    tuning = None
    gains = job.gains
    if job.start is not None:
        result = tune(
            job.controller,
            job.exp,
            job.start,
            names=job.names,
            stability_aware=job.stability_aware,
            start_label=job.start_label,
            **job.tune_options,
        )
        tuning = result.to_dict()
        gains = result.gains
    row, columns = evaluate(job.controller, gains, job.exp, job.long_factor)
    row.update(
        id=job.id,
        gain_set=job.gain_set,
        group=job.group,
        tuning=None if tuning is None else {k: v for k, v in tuning.items() if "history" not in k},
    )
    return {"row": row, "columns": columns, "tuning": tuning, "elapsed_s": time.perf_counter() - t0, "pid": os.getpid()}


@dataclass
class Settings:
    """Everything the reproduction depends on; the defaults are the README's main command."""

    out: str = str(RESULTS)
    maxfev: int = 600
    workers: int = 2
    step_horizon: float = 2.0
    sine_horizon: float = 4.0
    amplitude: float = 1.0
    frequency: float = 1.0
    h: float = 1e-3
    C: float = 0.0
    m_link: float = 0.0
    long_factor: float = 10.0
    min_decay: float = 0.1
    sweep_C: tuple = (0.0, 0.001, 0.002, 0.003, 0.005, 0.01, 0.02, 0.05)
    sweep_h: tuple = (1e-3, 5e-4, 2e-4, 1e-4)
    rest_h: tuple = (1e-3, 5e-4)  # Table 3's gains after a small step, at these communication steps
    rest_amplitude: float = 0.01
    rest_horizon: float = 20.0
    bench_reps: int = 30
    figures: bool = True
    quiet: bool = False
    sliding_study: str = "full"  # paper 2's study (paper2/): "full", "quick" or "off"

    @classmethod
    def quick(cls, **overrides) -> Settings:
        """A reduced run for tests and CI: few evaluations, short horizons, small sweeps."""
        base = dict(
            maxfev=15,
            step_horizon=0.3,
            sine_horizon=0.5,
            long_factor=3.0,
            sweep_C=(0.0, 0.01),
            sweep_h=(1e-3, 5e-4),
            rest_h=(1e-3,),
            rest_horizon=1.0,
            bench_reps=3,
            sliding_study="quick",
        )
        return cls(**{**base, **overrides})

    def experiment(self, kind: str, **changes) -> Experiment:
        horizon = self.step_horizon if kind == "step" else self.sine_horizon
        return replace(
            Experiment(kind, self.amplitude, self.frequency, horizon, self.h, self.C, self.m_link), **changes
        )


def jobs(s: Settings) -> list[Job]:
    """The paper's gains, the tunings, the damping and step-size sweeps of the paper's gains."""
    out: list[Job] = []
    options = {"maxfev": s.maxfev, "min_decay": s.min_decay, "progress": not s.quiet}
    for kind in ("step", "sine"):
        exp = s.experiment(kind)
        for ctl in CONTROLLERS:
            base = f"{kind}_{SHORT[ctl]}"
            paper = PAPER[kind][ctl]
            out.append(Job(f"{base}_paper", ctl, exp, "paper", gains=paper, long_factor=s.long_factor))
            tunings = [
                (f"nm-{label}" + ("-stable" if aware else ""), start, label, aware, None)
                for label, start in (("paper", paper), ("generic", GENERIC[ctl]))
                for aware in (False, True)
            ]
            if ctl == PPI and kind == "sine":  # the paper's P-PI also tunes its velocity feedforward here
                tunings.append(("nm-paper-stable-kvff", paper, "paper", True, ("kpp", "kvp", "kvi", "kvff")))
            for gs, start, label, aware, names in tunings:
                out.append(
                    Job(
                        f"{base}_{gs}",
                        ctl,
                        exp,
                        gs,
                        start=start,
                        start_label=label,
                        stability_aware=aware,
                        names=names,
                        tune_options=options,
                        long_factor=s.long_factor,
                    )
                )
            # the paper's gains over the damping C and over the step h (no long run for the h sweep)
            for name, values, long_factor in (("C", s.sweep_C, s.long_factor), ("h", s.sweep_h, None)):
                for v in values:
                    out.append(
                        Job(
                            f"sweep{name}_{base}_{name}{v:g}",
                            ctl,
                            s.experiment(kind, **{name: v}),
                            "paper",
                            group=f"sweep-{name}",
                            gains=paper,
                            long_factor=long_factor,
                        )
                    )
    # Table 3's gains near rest (a small step, a long horizon): what the regulation point does.
    for h in s.rest_h:
        rest = replace(s.experiment("step", h=h), amplitude=s.rest_amplitude, horizon=s.rest_horizon)
        for ctl in CONTROLLERS:
            out.append(
                Job(
                    f"rest_{SHORT[ctl]}_table3_h{h:g}",
                    ctl,
                    rest,
                    "paper",
                    group="rest",
                    gains=PAPER["sine"][ctl],
                    long_factor=None,
                )
            )
    return out


def _log(s: Settings, text: str) -> None:
    if not s.quiet:
        print(text, file=sys.stderr, flush=True)


def run_jobs(job_list: list[Job], workers: int, s: Settings, pool=None) -> list[dict]:
    """The jobs in `workers` processes (longest first), on ``pool`` if given; results in the order
    of `job_list`."""
    results: dict[str, dict] = {}
    order = sorted(job_list, key=lambda j: -j.weight)
    t0 = time.perf_counter()
    if pool is None and workers <= 1:
        for i, job in enumerate(order, 1):
            results[job.id] = run_job(job)
            _log(s, f"[reproduce] {i}/{len(order)} {job.id} done ({time.perf_counter() - t0:.1f} s)")
        return [results[j.id] for j in job_list]
    futures = {pool.submit(run_job, job): job for job in order}
    for i, future in enumerate(as_completed(futures), 1):
        job = futures[future]
        results[job.id] = future.result()
        row = results[job.id]["row"]
        _log(
            s,
            f"[reproduce] {i}/{len(order)} {job.id}: SSE {row['sse']:.6g}, "
            f"{'stable' if row['stable'] else 'NOT stable'} ({time.perf_counter() - t0:.1f} s)",
        )
    return [results[j.id] for j in job_list]


def reproduce(s: Settings | None = None) -> dict:
    """Runs everything and writes the report under s.out; returns the timing figures.

    With more than one worker, paper 2's study is the pool's first task: it runs beside paper 1's
    jobs and report (it needs neither), and its summary is appended to report.md when both are done.
    """
    from .bench import benchmark
    from .report import write_report

    s = s or Settings()
    t0 = time.perf_counter()
    _log(s, f"[reproduce] benchmark ({s.bench_reps} runs per mode)")
    bench = benchmark(reps=s.bench_reps, horizon=2.0, h=s.h, restore_reps=max(10, 10 * s.bench_reps))
    job_list = jobs(s)
    _log(s, f"[reproduce] {len(job_list)} jobs on {s.workers} processes, {s.maxfev} evaluations per tuning")
    pool = None
    if s.workers > 1:
        pool = ProcessPoolExecutor(max_workers=s.workers, mp_context=multiprocessing.get_context("spawn"))
    try:
        sliding = None
        if pool is not None and s.sliding_study != "off":
            _log(s, "[reproduce] paper 2: the sliding-mode study, beside paper 1")
            sliding = pool.submit(sliding_study, s.out, s.sliding_study == "quick")
        results = run_jobs(job_list, s.workers, s, pool)
        t_jobs = time.perf_counter() - t0
        timing = {
            "benchmark": bench,
            "jobs_wall_s": t_jobs,
            "workers": s.workers,
            "cpu_count": os.cpu_count(),
            "maxfev": s.maxfev,
        }
        write_report(s, results, timing, t0)
        if s.sliding_study != "off":
            if sliding is None:
                _log(s, "[reproduce] paper 2: the sliding-mode study")
                findings = sliding_study(s.out, s.sliding_study == "quick")
            else:
                findings = sliding.result()
            _append_sliding_study(s, findings)
    finally:
        if pool is not None:
            pool.shutdown(cancel_futures=True)
    timing["total_wall_s"] = time.perf_counter() - t0
    _log(s, f"[reproduce] done in {timing['total_wall_s']:.1f} s; report in {s.out}/report.md")
    return timing


def sliding_study(out: str, quick: bool) -> dict:
    """Paper 2's study (paper2/) into <out>/sliding_study; its findings."""
    from pathlib import Path

    from .paper2 import run

    return run(Path(out) / "sliding_study", quick=quick)["findings"]


def _append_sliding_study(s: Settings, f: dict) -> None:
    """Points report.md at paper 2's study (in <out>/sliding_study), with its findings ``f``."""
    from pathlib import Path

    optional = "optional" if f["fast_mode_damping_optional"] else "**not** optional"
    lines = [
        "",
        "## Paper 2: sliding-mode control and fast-mode damping",
        "",
        "The study of the variable-structure controller (2-link arm FlexibleJointArm2 and the single link's "
        "SlidingMode) is in [sliding_study/sliding_study.md](sliding_study/sliding_study.md). In short: the pure "
        "switching law chatters (high-frequency torque rms of the arm's worse joint "
        + " and ".join(f"{x:.3g}" for x in f["arm_chattering_sgn"])
        + f" N·m, without and with the model-based term; {f['link_chattering_sgn']:.3g} N·m on the single link) "
        "where a wide enough boundary layer does not ("
        + " and ".join(f"{x:.3g}" for x in f["arm_chattering_layer"])
        + f"; {f['link_chattering_layer']:.3g} N·m); with the joints' finite stiffness the fast-mode damping K2 is "
        f"{optional}: every K2 = 0 run diverged.",
    ]
    if "arm3_chattering_sgn" in f:
        three = "every K2 = 0 run diverged" if f["arm3_K2_0_all_diverged"] else "not every K2 = 0 run diverged"
        lines.append(
            "The 3-link arm (FlexibleJointArm3, the study's section 5) behaves alike: the switching law chatters ("
            + " and ".join(f"{x:.3g}" for x in f["arm3_chattering_sgn"])
            + " N·m) where the boundary layer does not ("
            + " and ".join(f"{x:.3g}" for x in f["arm3_chattering_layer"])
            + f" N·m, the model-based run's start-up included), and {three}."
        )
    lines.append("")
    with open(Path(s.out) / "report.md", "a", encoding="utf-8") as report:
        report.write("\n".join(lines))


__all__ = ["Job", "Settings", "evaluate", "jobs", "reproduce", "run_job", "PAPER_TABLE"]
