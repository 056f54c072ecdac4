"""Throughput of the robust study's evaluations: serial, LocalCluster with 1 and 2 workers, and the
scheduler's per-task overhead (a benchmark to run by hand, ``python -m flexjoint robust bench``; no
test times anything).

The workload is the default set's first ``plants`` plants × the three baseline gain sets (paper's
NDC and P-PI, the sliding mode with a boundary layer): closed-loop runs of 2 s at h = 1 ms. Each
measurement is the best of ``reps`` after a warm-up that creates the FMU instances on every worker.
"""

from __future__ import annotations

import json
import os
import statistics
import time
from pathlib import Path

from ..paths import CONTROLLER_FMU, PLANT_FMU, RESULTS
from . import gainsets
from .evaluation import Case, FmuBundle, make_batches
from .execution import DaskExecutor, SerialExecutor
from .uncertainty import load


def _noop(i: int) -> int:
    return i


def _cases(kind: str) -> list[Case]:
    sets = []
    for name in ("paper", "sliding-study"):
        sets += gainsets.built_in(name, kind, None)[0]
    return [Case(i, s.name, s.controller, tuple(s.full().items())) for i, s in enumerate(sets)]


def _once(ex, batches, cpu: dict | None = None) -> float:
    """Wall time of the batches; adds the workers' CPU time and this process's (client and, for a
    LocalCluster, scheduler) CPU time to ``cpu``."""
    t0, c0 = time.perf_counter(), time.process_time()
    results = ex.map_batches(batches)
    wall = time.perf_counter() - t0
    if cpu is not None:
        cpu["client"] = cpu.get("client", 0.0) + time.process_time() - c0
        cpu["wall"] = cpu.get("wall", 0.0) + wall
        cpu["workers"] = cpu.get("workers", 0.0) + sum(r["cpu_s"] for r in results)
    return wall


def benchmark(
    plants: int = 400,
    reps: int = 3,
    out: str | None = None,
    quiet: bool = False,
    engine: str = "auto",
    batch_size: int = 32,
    tasks: int = 400,
) -> dict:
    """Serial, LocalCluster(1) and LocalCluster(2) measured interleaved (serial, 1, 2, serial, 1, 2,
    ...), so that a load from elsewhere on the machine hits all three alike; medians reported."""
    uset = load()
    all_plants = uset.evaluation_plants(max(0, plants - 1 - len(uset.corners())))[:plants]
    cases = _cases(uset.experiment.kind)
    exp = uset.experiment
    batches = make_batches(cases, all_plants, exp, batch_size)
    warm = make_batches(cases, all_plants[:2], exp, 2 * len(cases))
    n = len(cases) * len(all_plants)
    bundle = FmuBundle.from_files(PLANT_FMU, CONTROLLER_FMU, engine)
    say = (lambda s: None) if quiet else (lambda s: print(f"[robust bench] {s}", flush=True))
    res: dict = {
        "evaluations": n,
        "plants": len(all_plants),
        "cases": len(cases),
        "batch_size": batch_size,
        "tasks": len(batches),
        "horizon_s": exp.horizon,
        "h": exp.h,
        "cpu_count": os.cpu_count(),
        "engine": engine,
        "reps": reps,
        "load_average_before": os.getloadavg(),
    }
    serial = SerialExecutor(bundle)
    serial.map_batches(warm)
    res["engine_used"] = serial.map_batches(warm[:1])[0]["engine"]
    t0 = time.perf_counter()
    one = DaskExecutor(bundle, workers=1)
    start1 = time.perf_counter() - t0
    t0 = time.perf_counter()
    two = DaskExecutor(bundle, workers=2)
    start2 = time.perf_counter() - t0
    try:
        one.map_batches(warm)
        two.map_batches(warm * 4)  # FMU instances on both workers
        c0 = time.process_time()
        time.sleep(2.0)  # the clusters' own background work in this process (heartbeats, monitors)
        background = (time.process_time() - c0) / 2.0
        res["client_background_cpu_per_s"] = background
        times = {"serial": [], "local_1": [], "local_2": []}
        cpu = {k: {} for k in times}
        for r in range(reps):
            for name, ex in (("serial", serial), ("local_1", one), ("local_2", two)):
                times[name].append(_once(ex, batches, cpu[name]))
            say(f"rep {r + 1}/{reps}: " + ", ".join(f"{k} {n / v[-1]:.0f}/s" for k, v in times.items()))
        for name, t in times.items():
            med = statistics.median(t)
            res[name] = {
                "s_median": med,
                "s_all": t,
                "evaluations_per_s": n / med,
                "worker_cpu_ms_per_evaluation": 1e3 * cpu[name]["workers"] / (reps * n),
            }
            if name != "serial":
                busy = cpu[name]["client"] - background * cpu[name]["wall"]
                res[name]["client_scheduler_cpu_ms_per_task"] = 1e3 * max(0.0, busy) / (reps * len(batches))
        res["local_1"]["cluster_start_s"], res["local_2"]["cluster_start_s"] = start1, start2
        # per-task cost: the same evaluations one plant a task (3 evaluations), and empty tasks
        small = make_batches(cases, all_plants, exp, len(cases))
        t_small = _once(two, small)
        res["local_2"]["one_plant_per_task"] = {"tasks": len(small), "s": t_small, "evaluations_per_s": n / t_small}
        client = two.client
        t0 = time.perf_counter()
        client.gather(client.map(_noop, range(tasks), pure=False))
        res["local_2"]["empty_tasks"] = tasks
        res["local_2"]["overhead_per_task_ms"] = 1e3 * (time.perf_counter() - t0) / tasks
        lat = []
        for i in range(20):
            t0 = time.perf_counter()
            client.submit(_noop, i, pure=False).result()
            lat.append(time.perf_counter() - t0)
        res["local_2"]["round_trip_ms"] = 1e3 * statistics.median(lat)
    finally:
        one.close()
        two.close()
    res["load_average_after"] = os.getloadavg()
    r1, r2 = res["local_1"]["evaluations_per_s"], res["local_2"]["evaluations_per_s"]
    res["speedup_2_over_1"] = r2 / r1
    res["speedup_goal_met"] = r2 / r1 >= 1.8
    say(
        f"LocalCluster 2 workers / 1 worker: {r2 / r1:.2f}x; per-task overhead "
        f"{res['local_2']['overhead_per_task_ms']:.2f} ms"
    )
    # the full default study: what it evaluates, and the time the measured rates predict
    full_plants = 1 + len(uset.corners()) + uset.sampling.full_samples
    per_eval = 1.0 / r1  # s of one worker per evaluation, its share of the overhead included
    overhead = res["local_2"]["overhead_per_task_ms"] / 1e3
    res["full_study_arithmetic"] = {
        "plants": full_plants,
        "note": (
            "T(W) = E·t_e/W + (E/b)·t_o: E evaluations, t_e = 1/(rate of one worker), W workers, b evaluations "
            "a task, t_o the scheduler's cost per task (serial in the scheduler)"
        ),
        "t_e_ms": 1e3 * per_eval,
        "t_o_ms": 1e3 * overhead,
        "seconds_per_gain_set": {
            str(w): full_plants * per_eval / w + full_plants / batch_size * overhead for w in (1, 2, 4, 8, 16, 64)
        },
    }
    # On an otherwise idle 2-core machine: 1 worker takes E·t_cpu (the client and scheduler on the other
    # core); 2 workers share both cores with the client and scheduler, (E·t_cpu + T·c_s)/2 (c_s without
    # the background, which takes client_background_cpu_per_s of a core besides).
    t_cpu = res["local_2"]["worker_cpu_ms_per_evaluation"]
    c_s = res["local_2"]["client_scheduler_cpu_ms_per_task"]
    res["idle_machine_speedup_estimate"] = 2.0 / (1.0 + c_s * len(batches) / (t_cpu * n))
    path = Path(out) if out else RESULTS / "robust"
    path.mkdir(parents=True, exist_ok=True)
    (path / "bench.json").write_text(json.dumps(res, indent=1))
    return res


__all__ = ["benchmark"]
