"""Timing of the co-simulation: one closed-loop evaluation, and fmi2Reset vs restoring a state."""

from __future__ import annotations

import statistics
import time

from .master import ClosedLoop
from .paper import NDC, TABLE_2
from .references import Step


def _time(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def benchmark(reps: int = 30, horizon: float = 2.0, h: float = 1e-3, restore_reps: int = 300) -> dict:
    """Milliseconds per `horizon` run (NDC, Table 2, step) with each reuse strategy, and the
    cost of bringing both FMUs back to t = 0 alone: fmi2SetFMUstate vs fmi2Reset + initialization.

    The two strategies run interleaved (so that a disturbance hits both alike); medians are reported.
    """
    loops = {reuse: ClosedLoop(reuse=reuse) for reuse in ("state", "reset")}
    try:
        runs = {reuse: [] for reuse in loops}
        for loop in loops.values():
            loop.configure(controller={"mode": NDC})
            loop.simulate(Step(1.0), horizon, h, TABLE_2[NDC])  # warm up
        for _ in range(reps):
            for reuse, loop in loops.items():
                runs[reuse].append(_time(lambda: loop.simulate(Step(1.0), horizon, h, TABLE_2[NDC])))
        state, reset = loops["state"], loops["reset"]
        saved = state._states

        def restore():
            state.plant.set_state(saved[0], 0.0)
            state.controller.set_state(saved[1], 0.0)

        back = {"state": [], "reset": []}
        for _ in range(restore_reps):
            back["state"].append(_time(restore))
            back["reset"].append(_time(reset._initialize))
    finally:
        for loop in loops.values():
            loop.close()
    out = {"horizon_s": horizon, "h": h, "reps": reps, "restore_reps": restore_reps}
    for reuse in loops:
        out[f"ms_per_run_{reuse}"] = 1e3 * statistics.median(runs[reuse])
        out[f"ms_per_run_{reuse}_min"] = 1e3 * min(runs[reuse])
    out["us_restore_state"] = 1e6 * statistics.median(back["state"])
    out["us_reset_initialize"] = 1e6 * statistics.median(back["reset"])
    out["faster"] = "state" if out["us_restore_state"] < out["us_reset_initialize"] else "reset"
    return out
