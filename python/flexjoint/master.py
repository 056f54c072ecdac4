"""The project's co-simulation master: plant and controller FMUs coupled Gauss-Seidel.

At each communication point t_k = k·h (MODEL.md §3): read the plant outputs, set the
controller inputs with θ_ref(t_k) and ω_ref(t_k), read τ_m (direct feedthrough), set it on the
plant, then step both FMUs from t_k to t_k + h. The plant holds τ_m over the step.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .fmu import Slave

ROOT = Path(__file__).resolve().parents[2]
DIST = ROOT / "dist"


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
        return {k: getattr(self, k) for k in ("t", "theta_ref", "omega_ref", "theta_l", "omega_l", "theta_m", "omega_m", "tau_m")}


class ClosedLoop:
    """A plant and a controller instance, created once and reused for many runs.

    ``configure`` fixes what can only change before initialization (the controller's mode and
    velocity feedback, the plant's parameters) and stores both FMU states at t = 0; each
    ``simulate`` restores them (or, with ``reuse="reset"``, resets and re-initializes) and sets
    the tunable gains. Restoring is the faster of the two (see the benchmark in the report).
    """

    def __init__(self, plant_fmu: str | Path = DIST / "FlexibleJointPlant.fmu",
                 controller_fmu: str | Path = DIST / "FlexibleJointController.fmu", reuse: str = "state"):
        if reuse not in ("state", "reset"):
            raise ValueError("reuse must be 'state' or 'reset'")
        self.plant = Slave(plant_fmu, "plant")
        self.controller = Slave(controller_fmu, "controller")
        self.reuse = reuse
        self._plant_out = self.plant.port("theta_l", "omega_l", "theta_m", "omega_m")
        self._ctrl_in = self.controller.port("theta_ref", "omega_ref", "theta_l", "omega_l", "omega_m")
        self._ctrl_out = self.controller.port("tau_m")
        self._plant_in = self.plant.port("tau_m")
        self._fixed: tuple[dict, dict] | None = None
        self._states = None
        self.runs = 0

    def configure(self, plant: dict | None = None, controller: dict | None = None, tolerance: float | None = None) -> None:
        """Parameters set at initialization: plant parameters, controller mode and others."""
        self._fixed = (dict(plant or {}), dict(controller or {}), tolerance)
        self._initialize()
        self._states = (self.plant.get_state(), self.controller.get_state())

    def _initialize(self) -> None:
        plant, controller, tolerance = self._fixed
        for slave in (self.plant, self.controller):
            if slave.time != 0.0 or self.runs:
                slave.reset()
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
        out = np.empty((n + 1, 4))
        tau = np.empty(n + 1)
        # The hot loop calls the FMUs' C functions directly with preallocated arrays; any
        # status above fmi2Warning is turned into an FmuError carrying the FMU's log.
        plant, ctrl = self.plant, self.controller
        pc, cc = plant.component, ctrl.component
        p_get, p_set, p_step = (plant._f[f] for f in ("fmi2GetReal", "fmi2SetReal", "fmi2DoStep"))
        c_get, c_set, c_step = (ctrl._f[f] for f in ("fmi2GetReal", "fmi2SetReal", "fmi2DoStep"))
        p_out, c_in, c_out, p_in = self._plant_out, self._ctrl_in, self._ctrl_out, self._plant_in
        y, x, u = p_out.values, c_in.values, c_out.values
        for k in range(n + 1):
            if (status := p_get(pc, p_out.vrs, 4, y)) > 1:
                plant._check("fmi2GetReal", status)
            out[k] = y
            x[0], x[1], x[2], x[3], x[4] = theta_ref[k], omega_ref[k], y[0], y[1], y[3]
            if (status := c_set(cc, c_in.vrs, 5, x)) > 1:
                ctrl._check("fmi2SetReal", status)
            if (status := c_get(cc, c_out.vrs, 1, u)) > 1:
                ctrl._check("fmi2GetReal", status)
            tau[k] = u[0]
            if k == n:
                break
            if (status := p_set(pc, p_in.vrs, 1, u)) > 1:
                plant._check("fmi2SetReal", status)
            tk = t[k]
            if (status := p_step(pc, tk, h, 1)) > 1:
                plant._check("fmi2DoStep", status)
            if (status := c_step(cc, tk, h, 1)) > 1:
                ctrl._check("fmi2DoStep", status)
        plant.time = ctrl.time = float(t[-1])
        return Trajectory(t, theta_ref, omega_ref, out[:, 0], out[:, 1], out[:, 2], out[:, 3], tau)

    def close(self) -> None:
        self.plant.close()
        self.controller.close()

    def __enter__(self) -> "ClosedLoop":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
