"""The project's co-simulation master: plant and controller FMUs coupled Gauss-Seidel.

At each communication point t_k = k·h (MODEL.md §3): read the plant outputs, set the
controller inputs with θ_ref(t_k) and ω_ref(t_k), read τ_m (direct feedthrough), set it on the
plant, then step both FMUs from t_k to t_k + h. The plant holds τ_m over the step.

Two engines run that loop, to the bit alike: ``"native"`` (the default) hands the FMUs that fmpy
loaded and initialized to the Rust library of native.py; ``"python"`` makes the same calls from
Python (``ClosedLoop._run``), the reference the tests compare against.
"""

from __future__ import annotations

import ctypes
from ctypes import CFUNCTYPE, c_double, c_int, c_size_t, c_void_p
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .fmu import FmuError, Slave
from .native import FMU_ERROR, NativeLoop, resolve_engine
from .paths import CONTROLLER_FMU, PLANT_FMU

_ROW = 8  # doubles per communication point in the hot loop's buffer

# Prototypes taking plain integers (addresses) instead of fmpy's typed pointers: the same C
# functions FMU2Slave loaded, but ctypes converts an int far faster than a ctypes array.
_GET_SET = CFUNCTYPE(c_int, c_void_p, c_void_p, c_size_t, c_void_p)
_DO_STEP = CFUNCTYPE(c_int, c_void_p, c_double, c_double, c_int)


def _raw(slave: Slave, name: str):
    cache = slave.__dict__.setdefault("_raw_functions", {})
    if name not in cache:
        proto = _DO_STEP if name == "fmi2DoStep" else _GET_SET
        cache[name] = proto(ctypes.cast(getattr(slave.fmu.dll, name), c_void_p).value)
    return cache[name]


@dataclass
class Trajectory:
    """Samples at t_k = k·h, k = 0..N (τ_m is the torque held over [t_k, t_k + h])."""

    t: np.ndarray
    theta_ref: np.ndarray
    omega_ref: np.ndarray
    theta_l: np.ndarray
    omega_l: np.ndarray
    theta_m: np.ndarray
    omega_m: np.ndarray
    tau_m: np.ndarray

    @property
    def e(self) -> np.ndarray:
        return self.theta_ref - self.theta_l

    def columns(self) -> dict[str, np.ndarray]:
        return {
            k: getattr(self, k)
            for k in ("t", "theta_ref", "omega_ref", "theta_l", "omega_l", "theta_m", "omega_m", "tau_m")
        }


class ClosedLoop:
    """A plant and a controller instance, created once and reused for many runs.

    ``configure`` fixes what can only change before initialization (the controller's mode and
    velocity feedback, the plant's parameters) and stores both FMU states at t = 0; each
    ``simulate`` restores them (or, with ``reuse="reset"``, resets and re-initializes) and sets
    the tunable gains. Restoring is the faster of the two (see the benchmark in the report).

    ``engine``: ``"native"``, ``"python"`` or ``"auto"`` (see native.py); None: ``$FLEXJOINT_ENGINE``,
    else ``"native"``. It can be changed between runs (``loop.engine = "python"``).
    """

    def __init__(
        self,
        plant_fmu: str | Path = PLANT_FMU,
        controller_fmu: str | Path = CONTROLLER_FMU,
        reuse: str = "state",
        engine: str | None = None,
    ):
        if reuse not in ("state", "reset"):
            raise ValueError("reuse must be 'state' or 'reset'")
        self.engine = engine  # checked (and the library loaded) before any FMU is
        self.plant = Slave(plant_fmu, "plant")
        self.controller = Slave(controller_fmu, "controller")
        self.reuse = reuse
        # Value-reference arrays of the hot loop, in the order of a row (see simulate).
        self._vrs = (
            self.plant.port("theta_l", "omega_l", "omega_m", "theta_m").vrs,
            self.controller.port("theta_ref", "omega_ref", "theta_l", "omega_l", "omega_m").vrs,
            self.controller.port("tau_m").vrs,
            self.plant.port("tau_m").vrs,
        )
        self._native: NativeLoop | None = None
        self._fixed: tuple[dict, dict] | None = None
        self._states = None
        self._initialized = False
        self.runs = 0
        self.failed_at: float | None = None  # time of the FMI error that ended the last run, if any

    @property
    def engine(self) -> str:
        return self._engine

    @engine.setter
    def engine(self, engine: str | None) -> None:
        self._engine = resolve_engine(engine)

    def _native_loop(self) -> NativeLoop:
        """The wiring of ``_run`` for the native library: the same calls on the same row layout."""
        if self._native is None:
            self._native = NativeLoop(
                (self.plant, self.controller),
                [
                    ("get", 0, ("theta_l", "omega_l", "omega_m", "theta_m"), 2),
                    ("set", 1, ("theta_ref", "omega_ref", "theta_l", "omega_l", "omega_m"), 0),
                    ("get", 1, ("tau_m",), 6),
                    ("set", 0, ("tau_m",), 6),
                ],
                row_ops=3,
                row_len=_ROW,
            )
        return self._native

    def configure(
        self, plant: dict | None = None, controller: dict | None = None, tolerance: float | None = None
    ) -> None:
        """Parameters set at initialization: plant parameters, controller mode and others."""
        self._fixed = (dict(plant or {}), dict(controller or {}), tolerance)
        if self._states is not None:
            self.plant.free_state(self._states[0])
            self.controller.free_state(self._states[1])
            self._states = None
        self._initialize()
        self._states = (self.plant.get_state(), self.controller.get_state())

    def _initialize(self) -> None:
        plant, controller, tolerance = self._fixed
        if self._initialized:
            self.plant.reset()
            self.controller.reset()
        self._initialized = True
        self.plant.initialize(tolerance=tolerance, **plant)
        self.controller.initialize(**controller)

    def simulate(self, reference, horizon: float, h: float = 1e-3, gains: dict | None = None) -> Trajectory:
        """Runs the closed loop over [0, horizon] with communication step h."""
        if self._fixed is None:
            self.configure()
        if self.reuse == "state" and self._states is not None:
            self.plant.set_state(self._states[0], 0.0)
            self.controller.set_state(self._states[1], 0.0)
        elif self.runs:
            self._initialize()
        self.runs += 1
        if gains:
            self.controller.set(**gains)
        n = int(round(horizon / h))
        t = np.arange(n + 1) * h
        theta_ref, omega_ref = reference(t)
        # One row per communication point, laid out so that each FMI call reads or writes a
        # contiguous slice of it: [theta_ref, omega_ref | theta_l, omega_l, omega_m, theta_m | tau_m, -].
        # The controller's inputs are row[0:5], the plant's outputs land in row[2:6], tau_m in row[6].
        rows = np.zeros((n + 1, _ROW))
        rows[:, 0], rows[:, 1] = theta_ref, omega_ref
        if self._engine == "native":
            self._run_native(rows, t, n, h)
        else:
            self._run(rows, t.tolist(), n, h)
        self.plant.time = self.controller.time = float(t[-1])
        return Trajectory(
            t,
            theta_ref,
            omega_ref,
            rows[:, 2].copy(),
            rows[:, 3].copy(),
            rows[:, 5].copy(),
            rows[:, 4].copy(),
            rows[:, 6].copy(),
        )

    def _run(self, rows: np.ndarray, times: list, n: int, h: float) -> None:
        """The hot loop: the FMUs' C functions called with raw addresses into ``rows``.

        Any status above fmi2Warning becomes an FmuError carrying that FMU's log; the time of the
        communication point where it happened is kept in ``failed_at``.
        """
        plant, ctrl = self.plant, self.controller
        p_get, p_set, p_step = (_raw(plant, f) for f in ("fmi2GetReal", "fmi2SetReal", "fmi2DoStep"))
        c_get, c_set, c_step = (_raw(ctrl, f) for f in ("fmi2GetReal", "fmi2SetReal", "fmi2DoStep"))
        pc, cc = plant.component, ctrl.component
        p_out, c_in, c_out, p_in = (ctypes.addressof(a) for a in self._vrs)
        stride = rows.strides[0]
        row = rows.ctypes.data
        self.failed_at = None
        k = 0
        try:
            for k in range(n + 1):
                if (status := p_get(pc, p_out, 4, row + 16)) > 1:
                    plant._check("fmi2GetReal", status)
                if (status := c_set(cc, c_in, 5, row)) > 1:
                    ctrl._check("fmi2SetReal", status)
                if (status := c_get(cc, c_out, 1, row + 48)) > 1:
                    ctrl._check("fmi2GetReal", status)
                if k == n:
                    break
                if (status := p_set(pc, p_in, 1, row + 48)) > 1:
                    plant._check("fmi2SetReal", status)
                tk = times[k]
                if (status := p_step(pc, tk, h, 1)) > 1:
                    plant._check("fmi2DoStep", status)
                if (status := c_step(cc, tk, h, 1)) > 1:
                    ctrl._check("fmi2DoStep", status)
                row += stride
        except FmuError:
            self.failed_at = times[k]
            raise

    def _run_native(self, rows: np.ndarray, t: np.ndarray, n: int, h: float) -> None:
        """``_run`` in the native library: same calls, same errors, same ``failed_at``."""
        native = self._native_loop()
        self.failed_at = None
        result = native.run(rows, t, np.full(n, h))
        if result.outcome == FMU_ERROR:
            self.failed_at = result.time
            native.raise_fmu_error(result)

    def close(self) -> None:
        self.plant.close()
        self.controller.close()

    def __enter__(self) -> ClosedLoop:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
