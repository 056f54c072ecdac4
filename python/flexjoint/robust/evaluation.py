"""One evaluation = one gain set × one plant, through the FMUs; a batch = many, on one worker.

``run_batch(bundle, batch)`` is the task function (serial or on a Dask worker). It writes the
FMUs it is given as bytes (``FmuBundle``) once per process, creates the plant and controller
instances once per thread (a ``ClosedLoop``) and reuses them for every later batch: per plant
one ``configure`` (the fixed parameters: K, J_m, J_l, the controller's mode), then per gain set a
``simulate``, which restores the FMU states saved at t = 0. Nothing else is carried from one run
to the next, so a record depends only on its inputs: the study's results do not depend on how the
evaluations are grouped into batches, on the worker or on the order (the tests check this against
a serial run, to the bit).

A record holds the metrics of the run (SSE eq. 8, overshoot, 2 % settling time, peak |τ_m|,
steady-state error) and the linear verdict at that plant (max Re λ, spectral radius ρ of the loop
sampled at h, linear.py); ``stable`` = linearly stable and the run completed with finite values.
A batch of the robust tuner (``screen`` = its margin σ) first checks the verdicts of all its
evaluations and runs none if one misses the margin: it returns by how much (``violation``).
"""

from __future__ import annotations

import atexit
import functools
import hashlib
import inspect
import math
import os
import shutil
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..fmu import FmuError
from ..metrics import metrics
from ..paper import PPI
from ..stability import set_plant_fmu
from . import linear
from .uncertainty import ExperimentSpec

RECORD_KEYS = (
    "case",
    "gain_set",
    "controller",
    "plant",
    "plant_kind",
    "sse",
    "overshoot_pct",
    "settling_time_s",
    "peak_torque",
    "steady_state_error",
    "max_re",
    "rho",
    "e_eq",
    "linear_stable",
    "stable",
    "failed_at",
    "run_error",
)


@dataclass(frozen=True)
class FmuBundle:
    """The two FMUs as bytes, shipped by the client: the workers need no files of the project."""

    plant_name: str
    plant: bytes = field(repr=False)
    controller_name: str
    controller: bytes = field(repr=False)
    engine: str = "auto"  # "auto": the native loop where its library loads on the worker, else Python
    # The client's native loop library (dist/libcosim_loop.so), shipped like the FMUs; b"": none built.
    native: bytes = field(default=b"", repr=False)

    @classmethod
    def from_files(cls, plant: str | Path, controller: str | Path, engine: str = "auto") -> FmuBundle:
        """The bundle of two FMU files. ``engine="auto"`` is ``$FLEXJOINT_ENGINE`` when it is set
        here, on the client (the workers' environment may differ), else "auto"."""
        plant, controller = Path(plant), Path(controller)
        for p in (plant, controller):
            if not p.is_file():
                raise FileNotFoundError(f"{p}: no such FMU (build them with scripts/build-fmus.sh)")
        if engine == "auto":
            engine = os.environ.get("FLEXJOINT_ENGINE", "") or "auto"
        from ..native import find_library

        library = find_library() if engine != "python" else None
        native = library.read_bytes() if library is not None else b""
        return cls(plant.name, plant.read_bytes(), controller.name, controller.read_bytes(), engine, native)

    @functools.cached_property
    def digest(self) -> str:
        """The bundle's identity (a hash of the three files), computed once: every batch asks for
        it, and hashing the 0.7 MB took about a millisecond each time."""
        h = hashlib.sha256(self.plant)
        h.update(self.controller)
        h.update(self.native)
        return h.hexdigest()[:16]


@dataclass(frozen=True)
class Case:
    """One gain set of one controller mode, as the study names it."""

    index: int
    gain_set: str
    controller: str
    gains: tuple  # ((name, value), ...): every gain of the mode

    @property
    def gains_dict(self) -> dict:
        return dict(self.gains)


@dataclass(frozen=True)
class Batch:
    """Evaluations of one controller mode: every case × every plant listed."""

    index: int
    controller: str
    cases: tuple  # of Case
    plants: tuple  # of uncertainty.Plant
    experiment: ExperimentSpec
    screen: float | None = None  # the tuner's margin σ: simulate only if every evaluation of the batch has it

    @property
    def size(self) -> int:
        return len(self.cases) * len(self.plants)


# ---- worker side --------------------------------------------------------------------------------

_FILES: dict[str, tuple[Path, Path]] = {}
_FILES_LOCK = threading.Lock()
_LOCAL = threading.local()


def _fmu_files(bundle: FmuBundle) -> tuple[Path, Path]:
    """This process's copy of the bundle's FMUs (written once, removed at exit)."""
    with _FILES_LOCK:
        if bundle.digest not in _FILES:
            folder = Path(tempfile.mkdtemp(prefix=f"flexjoint-fmus-{bundle.digest}-"))
            atexit.register(shutil.rmtree, folder, True)
            plant, controller = folder / bundle.plant_name, folder / bundle.controller_name
            plant.write_bytes(bundle.plant)
            controller.write_bytes(bundle.controller)
            if bundle.native:
                from ..native import LIBRARY_NAME, use_library

                library = folder / LIBRARY_NAME
                library.write_bytes(bundle.native)
                use_library(library)
            _FILES[bundle.digest] = (plant, controller)
            # The linear verdicts take the plant's Jacobian from the FMU: this process's copy.
            set_plant_fmu(plant)
        return _FILES[bundle.digest]


def resolve_engine(engine: str) -> str | None:
    """The engine ClosedLoop is asked for (None: ClosedLoop has no engine choice)."""
    from ..master import ClosedLoop

    if "engine" not in inspect.signature(ClosedLoop.__init__).parameters:
        return None
    if engine == "auto":
        try:
            from ..native import NativeLibraryMissing, library
        except ImportError:
            return "python"
        try:
            library()
        except NativeLibraryMissing:
            return "python"
        return "native"
    return engine


def closed_loop(bundle: FmuBundle):
    """This thread's ClosedLoop for the bundle, created on first use and reused."""
    from ..master import ClosedLoop

    loops = getattr(_LOCAL, "loops", None)
    if loops is None:
        loops = _LOCAL.loops = {}
    key = (bundle.digest, bundle.engine)
    if key not in loops:
        plant, controller = _fmu_files(bundle)
        engine = resolve_engine(bundle.engine)
        loop = ClosedLoop(plant, controller, **({} if engine is None else {"engine": engine}))
        atexit.register(loop.close)
        loops[key] = loop
    return loops[key]


def evaluate_one(loop, case: Case, plant, exp: ExperimentSpec, v: dict | None = None) -> dict:
    """The record of one run (the loop already configured for this plant and mode)."""
    gains = case.gains_dict
    run_error, failed_at = "", None
    try:
        traj = loop.simulate(exp.reference(), exp.horizon, exp.h, gains)
        m = metrics(traj, exp.kind, exp.amplitude, frequency=exp.frequency)
        finite = bool(np.all(np.isfinite(traj.theta_l)) and math.isfinite(m["sse"]))
    except FmuError as error:
        m, finite = {"sse": math.inf}, False
        failed_at = loop.failed_at
        run_error = str(error).splitlines()[0][:300]
    if v is None:
        v = linear.verdict(case.controller, gains, plant.fmu_parameters, exp.theta_eq, exp.h, exp.velocity_feedback)
    return {
        "case": case.index,
        "gain_set": case.gain_set,
        "controller": case.controller,
        "plant": plant.index,
        "plant_kind": plant.kind,
        "sse": m["sse"],
        "overshoot_pct": m.get("overshoot_pct"),
        "settling_time_s": m.get("settling_time_s"),
        "peak_torque": m.get("peak_torque"),
        "steady_state_error": m.get("steady_state_error"),
        "max_re": v["max_re"],
        "rho": v["rho"],
        "e_eq": v["e_eq"],
        "linear_stable": v["linear_stable"],
        "stable": bool(v["linear_stable"] and finite),
        "failed_at": failed_at,
        "run_error": run_error,
    }


def run_batch(bundle: FmuBundle, batch: Batch) -> dict:
    """The task: every record of the batch (plant-major, case order), and where it ran."""
    t0, c0 = time.perf_counter(), time.thread_time()
    loop = closed_loop(bundle)
    exp = batch.experiment
    settings = {"mode": batch.controller}
    if batch.controller == PPI:
        settings["velocity_feedback"] = exp.velocity_feedback
    verdicts = {
        (c.index, p.index): linear.verdict(
            c.controller, c.gains_dict, p.fmu_parameters, exp.theta_eq, exp.h, exp.velocity_feedback
        )
        for p in batch.plants
        for c in batch.cases
    }
    violation = 0.0
    if batch.screen is not None:  # the robust tuner's stability screen: no run unless all pass
        violation = max(linear.violation(v, exp.h, batch.screen) for v in verdicts.values())
    records = []
    if violation == 0.0:
        for plant in batch.plants:
            loop.configure(plant=plant.fmu_parameters, controller=settings)
            for case in batch.cases:
                records.append(evaluate_one(loop, case, plant, exp, verdicts[case.index, plant.index]))
    return {
        "batch": batch.index,
        "records": records,
        "violation": violation,
        "pid": os.getpid(),
        "host": _worker_name(),
        "engine": getattr(loop, "engine", "python"),
        "elapsed_s": time.perf_counter() - t0,
        "cpu_s": time.thread_time() - c0,
    }


def _worker_name() -> str:
    try:
        from distributed import get_worker

        return get_worker().address
    except (ImportError, ValueError):
        return "serial"


def make_batches(
    cases: list[Case],
    plants: list,
    exp: ExperimentSpec,
    batch_size: int,
    first_index: int = 0,
    screen: float | None = None,
) -> list[Batch]:
    """Groups the evaluations: per controller mode, consecutive plants with all the mode's cases,
    about ``batch_size`` evaluations a batch (at least one plant)."""
    out = []
    by_mode: dict[str, list[Case]] = {}
    for c in cases:
        by_mode.setdefault(c.controller, []).append(c)
    for mode, mode_cases in by_mode.items():
        per = max(1, batch_size // max(1, len(mode_cases)))
        for i in range(0, len(plants), per):
            out.append(Batch(first_index + len(out), mode, tuple(mode_cases), tuple(plants[i : i + per]), exp, screen))
    return out


def sort_records(records: list[dict]) -> list[dict]:
    """The study's order, whatever order the batches finished in: by case, then by plant."""
    return sorted(records, key=lambda r: (r["case"], r["plant"]))


__all__ = [
    "Batch",
    "Case",
    "FmuBundle",
    "RECORD_KEYS",
    "closed_loop",
    "evaluate_one",
    "make_batches",
    "run_batch",
    "sort_records",
]
