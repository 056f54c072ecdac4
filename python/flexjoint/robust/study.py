"""The robust study: evaluate gain sets over an uncertainty set, tune robust gains, write it all.

``run(Options(...), tune=False)`` is ``python -m flexjoint robust evaluate``; ``tune=True`` with
``evaluate_sets=False`` is ``robust tune`` (the starts and the tuned sets are evaluated over the
evaluation sample); both is ``robust run``, the main command's part. Every input is read and checked
(set file, controller modes against the FMU, gains, FMU files, scheduler address) before any
evaluation starts.
"""

from __future__ import annotations

import concurrent.futures
import json
import math
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..paths import CONTROLLER_FMU, PLANT_FMU, RESULTS
from . import gainsets, linear
from .certify import CertifySpec, certify_task, verdict_text
from .evaluation import Case, FmuBundle, make_batches, sort_records
from .execution import ProgressBar, executor
from .tuner import TuneProgress, TuneSpec, robust_tune
from .uncertainty import load


@dataclass
class Options:
    set_file: str | None = None  # default: python/flexjoint/data/uncertainty-default.toml
    full: bool = False  # the file's full_samples / full_tune_samples and full_maxfev
    samples: int | None = None  # overrides the file's sample size
    tune_samples: int | None = None
    horizon: float | None = None  # overrides of the file's experiment
    h: float | None = None
    controllers: tuple = ("ndc", "ppi", "smc")  # evaluated
    gain_sets: tuple = ("paper", "nominal-tuned", "sliding-study")
    gains_file: str | None = None
    nominal_from: str = str(RESULTS / "summary.json")
    tune_controllers: tuple = ("ndc", "ppi")
    starts: tuple = ("paper", "nominal-tuned")
    maxfev: int | None = None  # default 200, --full 600
    min_decay: float = 0.1
    batch_size: int = 32  # evaluations per task
    out: str = str(RESULTS / "robust")
    figures: bool = True
    quiet: bool = False
    engine: str = "auto"
    scheduler: str | None = None
    workers: int | None = None
    serial: bool = False
    connect_timeout: float = 10.0
    plant_fmu: str = str(PLANT_FMU)
    controller_fmu: str = str(CONTROLLER_FMU)
    on_batch: object = None  # called with each finished evaluation batch (tests, monitoring)
    certify: bool = True  # certify every evaluated gain set over the whole box (certify.py)
    certify_cells: int = 8000  # the certifier's budget of cells per gain set
    tuned_from: str | None = None  # robust certify: a study's tuning.json (default <out>/tuning.json)

    @property
    def budget(self) -> int:
        return self.maxfev if self.maxfev is not None else (600 if self.full else 200)


def _log(o: Options, text: str) -> None:
    if not o.quiet:
        print(text, file=sys.stderr, flush=True)


# ---- statistics -----------------------------------------------------------------------------------


def percentile(values, q: float) -> float:
    """The q-th percentile (linear interpolation between order statistics), inf-aware: a
    percentile that falls among diverged runs is inf."""
    v = np.sort(np.asarray(values, dtype=float))
    if v.size == 0:
        return math.nan
    pos = q / 100.0 * (v.size - 1)
    lo, hi = int(math.floor(pos)), int(math.ceil(pos))
    if not math.isfinite(v[hi]) or not math.isfinite(v[lo]):
        return math.inf
    return float(v[lo] + (pos - lo) * (v[hi] - v[lo]))


def summarize(case: Case, records: list[dict]) -> dict:
    """Nominal SSE, and over the set (corners + sample): worst, mean, 95th percentile, CVaR 95 %,
    fraction stable, worst overshoot / settling / peak torque, largest ρ."""
    mine = [r for r in records if r["case"] == case.index]
    nominal = next((r for r in mine if r["plant_kind"] == "nominal"), None)
    rest = [r for r in mine if r["plant_kind"] != "nominal"]
    sse = np.array([r["sse"] for r in rest], dtype=float)
    finite = np.isfinite(sse)
    n = len(rest)
    tail = np.sort(sse)[-max(1, int(math.ceil(0.05 * n))) :] if n else np.array([])
    overshoots = [r["overshoot_pct"] for r in rest if r["overshoot_pct"] is not None]
    settled = [r["settling_time_s"] for r in rest]
    worst = rest[int(np.argmax(np.where(finite, sse, math.inf)))] if n else None
    return {
        "case": case.index,
        "gain_set": case.gain_set,
        "controller": case.controller,
        "gains": case.gains_dict,
        "plants": n,
        "nominal_sse": None if nominal is None else nominal["sse"],
        "nominal_stable": None if nominal is None else nominal["stable"],
        "worst_sse": float(np.max(sse)) if n else None,
        "worst_plant": None if worst is None else worst["plant"],
        "mean_sse": float(np.mean(sse)) if n else None,
        "p95_sse": percentile(sse, 95.0) if n else None,
        "cvar95_sse": float(np.mean(tail)) if n else None,
        "fraction_stable": float(np.mean([r["stable"] for r in rest])) if n else None,
        "unstable": int(sum(not r["stable"] for r in rest)),
        "failed_runs": int(np.sum(~finite)),
        "worst_overshoot_pct": max(overshoots) if overshoots else None,
        "not_settled": int(sum(s is None for s in settled)),
        "worst_settling_time_s": (
            max(s for s in settled if s is not None) if any(s is not None for s in settled) else None
        ),
        "max_peak_torque": max((r["peak_torque"] for r in rest if r["peak_torque"] is not None), default=None),
        "max_rho": max(r["rho"] for r in rest) if n else None,
        "max_re": max(r["max_re"] for r in rest) if n else None,
    }


# ---- the study ----------------------------------------------------------------------------------------


def prepare(o: Options, tune: bool, evaluate_sets: bool) -> dict:
    """Reads and checks every input; no FMU is run. Raises ValueError / OSError with the reason."""
    uset = load(o.set_file)
    changes = {k: v for k, v in (("horizon", o.horizon), ("h", o.h)) if v is not None}
    if changes:
        uset = uset.with_experiment(**changes)
    for name, value in (
        ("samples", o.samples),
        ("tune_samples", o.tune_samples),
        ("workers", o.workers),
        ("maxfev", o.maxfev),
    ):
        if value is not None and value < (1 if name in ("workers", "maxfev") else 0):
            raise ValueError(
                f"--{name.replace('_', '-')} must be ≥ {1 if name in ('workers', 'maxfev') else 0}, got {value}"
            )
    if o.batch_size < 1:
        raise ValueError(f"--batch must be ≥ 1, got {o.batch_size}")
    if o.certify_cells < 1:
        raise ValueError(f"--certify-cells must be ≥ 1, got {o.certify_cells}")
    if o.engine not in ("auto", "native", "python"):
        raise ValueError(f"--engine must be auto, native or python, not {o.engine!r}")
    for f in (o.plant_fmu, o.controller_fmu):
        if not Path(f).is_file():
            raise FileNotFoundError(f"{f}: no such FMU (build them with scripts/build-fmus.sh)")
    kind = uset.experiment.kind
    controllers = gainsets.check_modes(list(o.controllers), o.controller_fmu) if evaluate_sets else ()
    tune_controllers = gainsets.check_modes(list(o.tune_controllers), o.controller_fmu) if tune else ()
    sets, notes = (
        gainsets.resolve(list(o.gain_sets), controllers, kind, o.nominal_from, o.gains_file, o.controller_fmu)
        if evaluate_sets
        else ([], [])
    )
    starts: list = []
    if tune:
        starts, start_notes = gainsets.resolve(
            list(o.starts), tune_controllers, kind, o.nominal_from, None, o.controller_fmu
        )
        notes += [n for n in start_notes if n not in notes]
        if not starts:
            raise ValueError(
                f"no start gain set for the tuning ({', '.join(o.starts)} for "
                f"{', '.join(tune_controllers)}): {'; '.join(start_notes) or 'none defined'}"
            )
    if evaluate_sets and not sets:
        raise ValueError(
            f"no gain set to evaluate ({', '.join(o.gain_sets)} for {', '.join(controllers)})"
            + (f": {'; '.join(notes)}" if notes else "")
        )
    samples = o.samples if o.samples is not None else (uset.sampling.full_samples if o.full else uset.sampling.samples)
    tune_samples = (
        o.tune_samples
        if o.tune_samples is not None
        else (uset.sampling.full_tune_samples if o.full else uset.sampling.tune_samples)
    )
    bundle = FmuBundle.from_files(o.plant_fmu, o.controller_fmu, o.engine)
    return {
        "set": uset,
        "sets": sets,
        "starts": starts,
        "notes": notes,
        "bundle": bundle,
        "plants": uset.evaluation_plants(samples),
        "tuning_plants": uset.tuning_plants(tune_samples) if tune else [],
    }


def _tune_all(o: Options, p: dict, ex, starts: list) -> list:
    exp = p["set"].experiment
    specs = [
        TuneSpec(f"robust-from-{s.name}", s.controller, s.name, s.full(), linear.TUNED_GAINS[s.controller])
        for s in starts
    ]
    bar = ProgressBar("robust tune", o.budget * len(specs), unit="evaluations", enabled=not o.quiet)
    progress = TuneProgress(bar)
    _log(
        o,
        f"[robust] tuning {len(specs)} gain sets over {len(p['tuning_plants'])} plants "
        f"(corners + a fixed sample), at most {o.budget} evaluations each",
    )

    together = 1 if ex.kind == "serial" else len(specs)

    def one(spec):
        return robust_tune(
            spec,
            p["tuning_plants"],
            exp,
            ex,
            maxfev=o.budget,
            min_decay=o.min_decay,
            progress=progress,
            concurrent=together,
        )

    if together == 1:
        results = [one(s) for s in specs]
    else:  # concurrent tunings keep every worker busy; each is deterministic on its own
        with concurrent.futures.ThreadPoolExecutor(max_workers=len(specs)) as threads:
            results = list(threads.map(one, specs))
    bar.close()
    return results


def _cases(sources: list) -> tuple[list[Case], dict[int, str]]:
    """Cases from (name, controller, gains, source), each name × controller once, in order; and
    each case's source."""
    cases, case_sources, seen = [], {}, set()
    for name, ctl, gains, source in sources:
        if (name, ctl) not in seen:
            seen.add((name, ctl))
            cases.append(Case(len(cases), name, ctl, tuple(linear.full_gains(ctl, gains).items())))
            case_sources[len(cases) - 1] = source
    return cases, case_sources


def _certify_all(o: Options, p: dict, ex, cases: list) -> list[dict]:
    """certificate.json's records, one per case in case order (one task per gain set)."""
    specs = [CertifySpec(c.index, c.gain_set, c.controller, c.gains, p["set"], o.certify_cells) for c in cases]
    _log(o, f"[robust] certifying {len(specs)} gain sets over the whole box (at most {o.certify_cells} cells each)")
    out = ex.map_tasks(certify_task, specs)
    for c in out:
        _log(o, f"[robust]   {c['gain_set']}/{linear.SHORT[c['controller']]}: {verdict_text(c)} ({c['wall_s']:.1f} s)")
    return out


def run(o: Options, tune: bool = False, evaluate_sets: bool = True) -> dict:
    """The study; writes its files under o.out and returns what it wrote and measured."""
    from .report import write

    t0 = time.perf_counter()
    p = prepare(o, tune, evaluate_sets)
    timing = {"prepare_s": time.perf_counter() - t0}
    for note in p["notes"]:
        _log(o, f"[robust] note: {note}")
    ex = executor(
        p["bundle"], serial=o.serial, address=o.scheduler, workers=o.workers, connect_timeout=o.connect_timeout
    )
    try:
        timing["executor_start_s"] = time.perf_counter() - t0 - timing["prepare_s"]
        info = ex.describe()
        _log(
            o,
            f"[robust] {info['executor']} executor, {info['workers']} worker(s)"
            + (f" at {info['address']}" if info.get("address") else ""),
        )
        tunings = []
        if tune:
            t1 = time.perf_counter()
            tunings = _tune_all(o, p, ex, p["starts"])
            timing["tune_s"] = time.perf_counter() - t1
        # the cases: evaluated sets, then the starts and the tuned sets (each name × controller once)
        sources = [(s.name, s.controller, s.full(), s.source) for s in p["sets"] + p["starts"]]
        sources += [(r.name, r.controller, r.gains, f"robust Nelder-Mead from {r.start_name}") for r in tunings]
        cases, case_sources = _cases(sources)
        plants = p["plants"]
        batches = make_batches(cases, plants, p["set"].experiment, o.batch_size)
        n_eval = len(cases) * len(plants)
        _log(
            o,
            f"[robust] evaluating {len(cases)} gain sets × {len(plants)} plants = {n_eval} closed-loop runs "
            f"in {len(batches)} tasks",
        )
        t2 = time.perf_counter()
        bar = ProgressBar("robust evaluate", len(batches), enabled=not o.quiet)
        results = ex.map_batches(batches, bar, on_result=o.on_batch)
        bar.close()
        timing["evaluate_s"] = time.perf_counter() - t2
        timing["evaluations"] = n_eval
        timing["evaluations_per_s"] = n_eval / timing["evaluate_s"] if timing["evaluate_s"] > 0 else None
        timing["tasks"] = len(batches)
        timing["engines"] = sorted({r["engine"] for r in results})
        timing["task_workers"] = sorted({r["host"] for r in results})
        certificates = []
        if o.certify:
            t3 = time.perf_counter()
            certificates = _certify_all(o, p, ex, cases)
            timing["certify_s"] = time.perf_counter() - t3
            timing["certify_cells"] = sum(c["cells_evaluated"] for c in certificates)
    finally:
        ex.close()
    records = sort_records([rec for res in results for rec in res["records"]])
    summaries = [summarize(c, records) for c in cases]
    for s in summaries:
        s["source"] = case_sources[s["case"]]
    timing["total_s"] = time.perf_counter() - t0
    verdicts = {c["case"]: c["verdict"] for c in certificates}
    for s in summaries:
        s["certificate"] = verdicts.get(s["case"])
    out = write(Path(o.out), p, cases, records, summaries, tunings, info, timing, o, certificates)
    _log(o, f"[robust] done in {timing['total_s']:.1f} s; report in {out['report']}")
    return {
        "records": records,
        "summaries": summaries,
        "tunings": tunings,
        "timing": timing,
        "executor": info,
        "files": out,
        "cases": cases,
        "plants": plants,
        "certificates": certificates,
    }


def _tuned_sets(path: Path, controllers: tuple) -> list:
    """The robust sets of a study's tuning.json, as gain sets."""
    try:
        rows = json.loads(path.read_text())
        sets = [
            gainsets.GainSet(r["name"], r["controller"], dict(r["gains"]), f"robust Nelder-Mead from {r['start_name']}")
            for r in rows
        ]
    except (KeyError, TypeError, ValueError) as error:
        raise ValueError(f"{path}: not a robust study's tuning.json ({error})") from error
    return [s for s in sets if s.controller in controllers]


def certify_only(o: Options) -> dict:
    """``robust certify``: the certifier alone, on the gain sets named (as ``robust evaluate``)
    and a study's robust sets (its tuning.json); writes certificate.json and the partition figure
    under o.out, no co-simulation."""
    from .report import certificate_markdown, write_certificates

    t0 = time.perf_counter()
    p = prepare(o, tune=False, evaluate_sets=True)
    for note in p["notes"]:
        _log(o, f"[robust] note: {note}")
    tuned = Path(o.tuned_from) if o.tuned_from else Path(o.out) / "tuning.json"
    controllers = gainsets.check_modes(list(o.controllers), o.controller_fmu)
    sets = list(p["sets"])
    if tuned.is_file():
        sets += _tuned_sets(tuned, controllers)
    elif o.tuned_from:
        raise FileNotFoundError(f"{tuned}: no such file (a robust study's tuning.json)")
    cases, _ = _cases([(s.name, s.controller, s.full(), s.source) for s in sets])
    ex = executor(
        p["bundle"], serial=o.serial, address=o.scheduler, workers=o.workers, connect_timeout=o.connect_timeout
    )
    try:
        info = ex.describe()
        t1 = time.perf_counter()
        certificates = _certify_all(o, p, ex, cases)
        timing = {
            "certify_s": time.perf_counter() - t1,
            "certify_cells": sum(c["cells_evaluated"] for c in certificates),
        }
    finally:
        ex.close()
    out = Path(o.out)
    out.mkdir(parents=True, exist_ok=True)
    figures = write_certificates(out, certificates, o.figures)
    (out / "certificate.md").write_text(certificate_markdown(certificates, timing, figures))
    timing["total_s"] = time.perf_counter() - t0
    _log(o, f"[robust] certified in {timing['total_s']:.1f} s; {out / 'certificate.json'}")
    return {"certificates": certificates, "timing": timing, "executor": info, "files": {"dir": str(out)}}


__all__ = ["Options", "certify_only", "percentile", "prepare", "run", "summarize"]
