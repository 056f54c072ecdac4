"""Robust Nelder-Mead: the worst-case SSE over a fixed set of plants, stability required at all.

The robust cost of a gain set over the tuning set P (the 2^d corners of the box and a fixed
Latin-hypercube sample, uncertainty.UncertaintySet.tuning_plants):

    J(k) = max_{p ∈ P} SSE(k, p)                 if the loop at every p decays at least as exp(−σt)
                                                   (linearised, continuous and sampled at h)
    J(k) = PENALTY·SSE₀·(1 + max_p violation)    otherwise, without simulating
    J(k) = FAIL·SSE₀·(2 − t_fail/horizon)        if a run fails (FMI error, non-finite values)

with tuning.py's constants, margin σ and SSE₀ = N·A² (the SSE of a loop that stays at rest).

Why the worst case and not a CVaR: the set is a specification ("any payload from 0 to 1 kg, any
joint within ±20 %"), and what a gain set is signed off on is its worst plant there; a CVaR at
level α would let the worst (1 − α) of the payloads perform arbitrarily badly. The SSE here is
roughly monotone in payload and stiffness, so the maximum sits on or near a corner, which P
contains; the max is not smooth, which Nelder-Mead, using no derivatives, tolerates. The mean over
P is reported beside it, so the price of the worst case in typical performance is visible.

The stability screen and the runs are batches on the executor: one per worker, or fewer when
several tunings share the executor (``concurrent``: with as many tunings as workers, one batch an
evaluation). Each batch checks its plants' linear verdicts (a few 5×5 matrix exponentials each)
and runs them only if all have the margin; the cost is the penalty if any batch reports a
violation. (Runs of a batch whose plants pass are wasted when another batch's do not; that happens
only near the stability boundary.) A cost is a deterministic function of the gains, so a tuning's
path does not depend on the executor, the number of workers or the batches.
"""

from __future__ import annotations

import math
import threading
import time
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import minimize

from ..metrics import T_S
from ..tuning import FAIL, PENALTY, initial_simplex
from . import linear
from .evaluation import Case, make_batches, sort_records
from .uncertainty import ExperimentSpec


@dataclass
class TuneSpec:
    name: str  # the resulting gain set's name, e.g. "robust-from-paper"
    controller: str
    start_name: str
    start: dict  # every gain of the mode
    names: tuple  # the gains varied


@dataclass
class RobustTuneResult:
    name: str
    controller: str
    start_name: str
    start: dict
    gains: dict
    names: list
    start_cost: float
    cost: float  # the robust cost of `gains` (worst-case SSE over the tuning set when feasible)
    feasible: bool
    worst_sse: float | None
    mean_sse: float | None
    start_worst_sse: float | None
    nfev: int
    simulated: int
    nit: int
    elapsed_s: float
    message: str
    min_decay: float
    tuning_plants: int
    history: list = field(repr=False)
    best_history: list = field(repr=False)

    def to_dict(self, history: bool = False) -> dict:
        d = dict(self.__dict__)
        if not history:
            d.pop("history")
            d.pop("best_history")
        return d


class TuneProgress:
    """One progress bar over all the tunings of a study (they may run concurrently)."""

    def __init__(self, bar):
        self.bar, self.lock, self.done, self.best = bar, threading.Lock(), 0, {}

    def step(self, name: str, best: float) -> None:
        with self.lock:
            self.done += 1
            self.best[name] = best
            if self.bar is not None:
                text = "; ".join(f"{k} {v:.4g}" for k, v in sorted(self.best.items()))
                self.bar.update(self.done, extra=f"best cost {text}")

    def finished(self, budget_left: int) -> None:
        with self.lock:
            if self.bar is not None:
                self.bar.total -= budget_left


def rest_sse(exp: ExperimentSpec) -> float:
    n = int(math.floor(exp.horizon / T_S + 1e-9))
    rest = exp.amplitude if exp.kind == "step" else 0.0
    return n * max(rest**2, 0.5 * exp.amplitude**2)


class RobustCost:
    """J(k) of the module docstring, evaluated through an executor, with its bookkeeping."""

    def __init__(
        self,
        spec: TuneSpec,
        plants: list,
        exp: ExperimentSpec,
        ex,
        min_decay: float,
        progress: TuneProgress | None = None,
        concurrent: int = 1,
    ):
        self.spec, self.plants, self.exp, self.ex, self.min_decay = spec, plants, exp, ex, min_decay
        self.fixed = {k: v for k, v in spec.start.items() if k not in spec.names}
        self.sse0 = rest_sse(exp)
        self.progress = progress
        self.history: list[float] = []
        self.best_history: list[float] = []
        self.best = {"cost": math.inf, "gains": dict(spec.start), "worst": None, "mean": None, "feasible": False}
        self.simulated = 0
        self._cache: dict[tuple, tuple] = {}
        # Enough batches per evaluation to keep every worker busy, counting the other tunings that
        # share the executor: with as many tunings as workers, one task per evaluation (each task
        # costs a scheduler round trip and its own screen, so fewer is faster).
        split = max(1, math.ceil(max(1, ex.workers) / max(1, concurrent)))
        self._per_batch = max(1, math.ceil(len(plants) / split))

    def gains(self, x) -> dict:
        return {**self.fixed, **dict(zip(self.spec.names, map(float, x), strict=True))}

    def evaluate(self, gains: dict) -> tuple[float, float | None, float | None, bool]:
        """(cost, worst SSE, mean SSE, feasible) of a gain set; the stability screen and the runs
        are in the batches (evaluation.run_batch with ``screen``), one batch per worker."""
        exp, ctl = self.exp, self.spec.controller
        case = Case(0, self.spec.name, ctl, tuple(linear.full_gains(ctl, gains).items()))
        batches = make_batches([case], self.plants, exp, self._per_batch, screen=self.min_decay)
        results = self.ex.map_batches(batches)
        worst_violation = max(r["violation"] for r in results)
        if worst_violation > 0.0:
            return PENALTY * self.sse0 * (1.0 + min(worst_violation, 1e6)), None, None, False
        self.simulated += 1
        records = sort_records([rec for r in results for rec in r["records"]])
        sses = [r["sse"] for r in records]
        if all(math.isfinite(s) for s in sses):
            return float(max(sses)), float(max(sses)), float(np.mean(sses)), True
        failed = [r["failed_at"] or 0.0 for r in records if not math.isfinite(r["sse"])]
        return FAIL * self.sse0 * (2.0 - min(failed) / exp.horizon), None, None, False

    def __call__(self, x) -> float:
        gains = self.gains(x)
        key = tuple(gains.values())
        if key not in self._cache:  # Nelder-Mead asks for the start twice (here and in scipy)
            self._cache[key] = self.evaluate(gains)
        cost, worst, mean, feasible = self._cache[key]
        self.history.append(cost)
        if cost < self.best["cost"]:
            self.best = {"cost": cost, "gains": gains, "worst": worst, "mean": mean, "feasible": feasible}
        self.best_history.append(self.best["cost"])
        if self.progress is not None:
            self.progress.step(f"{linear.SHORT[self.spec.controller]}/{self.spec.start_name}", self.best["cost"])
        return cost


def robust_tune(
    spec: TuneSpec,
    plants: list,
    exp: ExperimentSpec,
    ex,
    *,
    maxfev: int = 300,
    min_decay: float = 0.1,
    progress: TuneProgress | None = None,
    concurrent: int = 1,
    xatol: float = 1e-6,
    fatol: float = 1e-6,
) -> RobustTuneResult:
    """Nelder-Mead on J from ``spec.start`` (tuning.py's initial simplex); the best gain set found."""
    t0 = time.perf_counter()
    cost = RobustCost(spec, plants, exp, ex, min_decay, progress, concurrent)
    x0 = np.array([float(spec.start[n]) for n in spec.names])
    g0 = cost.gains(x0)
    start_cost, start_worst, _, _ = cost._cache.setdefault(tuple(g0.values()), cost.evaluate(g0))
    res = minimize(
        cost,
        x0,
        method="Nelder-Mead",
        options={"maxfev": maxfev, "initial_simplex": initial_simplex(x0, spec.names), "xatol": xatol, "fatol": fatol},
    )
    if progress is not None:
        progress.finished(max(0, maxfev - len(cost.history)))
    best = cost.best
    return RobustTuneResult(
        name=spec.name,
        controller=spec.controller,
        start_name=spec.start_name,
        start=dict(spec.start),
        gains=linear.full_gains(spec.controller, best["gains"]),
        names=list(spec.names),
        start_cost=start_cost,
        cost=best["cost"],
        feasible=best["feasible"],
        worst_sse=best["worst"],
        mean_sse=best["mean"],
        start_worst_sse=start_worst,
        nfev=len(cost.history),
        simulated=cost.simulated,
        nit=int(res.nit),
        elapsed_s=time.perf_counter() - t0,
        message=str(res.message),
        min_decay=min_decay,
        tuning_plants=len(plants),
        history=cost.history,
        best_history=cost.best_history,
    )


__all__ = ["RobustCost", "RobustTuneResult", "TuneProgress", "TuneSpec", "rest_sse", "robust_tune"]
