"""The single-link closed loop: FlexibleJointPlant + FlexibleJointController, coupled Gauss-Seidel.

At each communication point t_k = k·h (docs/model.md §3): read the plant outputs, set the
controller inputs with θ_ref(t_k) and ω_ref(t_k), read τ_m (direct feedthrough), set it on the
plant, then step both FMUs from t_k to t_k + h. The plant holds τ_m over the step.

The loop itself is cosim.GaussSeidel with the wiring cosim.SINGLE_LINK; this module gives it the
single link's reference signals and trajectory. Two engines run it, to the bit alike:
``"native"`` (the default, native.py) and ``"python"`` (the reference the tests compare against).
Either FMI edition of the FMUs runs it (``fmi=2``: dist/*.fmu, ``fmi=3``: dist/fmi3/*.fmu), on either
engine, with the same numbers.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .cosim import SINGLE_LINK, CosimLoop, GaussSeidel, open_loop
from .paths import SINGLE_LINK_IDS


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


class ClosedLoop(CosimLoop):
    """A plant and a controller instance, created once and reused for many runs.

    ``configure`` fixes what can only change before initialization (the controller's mode and
    velocity feedback, the plant's parameters) and stores both FMU states at t = 0; each
    ``simulate`` restores them (or, with ``reuse="reset"``, resets and re-initializes) and sets
    the tunable gains. Restoring is the faster of the two (see the benchmark in the report).

    ``engine``: ``"native"``, ``"python"`` or ``"auto"`` (see native.py); None: ``$FLEXJOINT_ENGINE``,
    else ``"native"``. It can be changed between runs (``loop.engine = "python"``).

    ``fmi``: 2 or 3, the edition of the FMUs (None: ``$FLEXJOINT_FMI``, else 2) loaded from dist/ when
    no archive is given (cosim.open_loop); both run on either engine.
    """

    def __init__(
        self,
        plant_fmu: str | Path | None = None,
        controller_fmu: str | Path | None = None,
        reuse: str = "state",
        engine: str | None = None,
        fmi: int | None = None,
    ):
        if reuse not in ("state", "reset"):
            raise ValueError("reuse must be 'state' or 'reset'")
        engine, self.plant, self.controller = open_loop(
            SINGLE_LINK_IDS, (plant_fmu, controller_fmu), ("plant", "controller"), fmi, engine
        )
        self.cosim = GaussSeidel(self.plant, self.controller, SINGLE_LINK, engine=engine, reuse=reuse)

    @property
    def reuse(self) -> str:
        return self.cosim.reuse

    @property
    def failed_at(self) -> float | None:
        """Time of the communication point whose FMI error ended the last run, if any."""
        failure = self.cosim.failure
        return None if failure is None else failure.time

    def configure(
        self, plant: dict | None = None, controller: dict | None = None, tolerance: float | None = None
    ) -> None:
        """Parameters set at initialization: plant parameters, controller mode and others."""
        self.cosim.configure(plant, controller, tolerance)

    def simulate(self, reference, horizon: float, h: float = 1e-3, gains: dict | None = None) -> Trajectory:
        """Runs the closed loop over [0, horizon] with communication step h.

        Any status above Warning becomes an FmuError carrying that FMU's log; ``failed_at``
        keeps the time of the communication point where it happened.
        """
        n = int(round(horizon / h))
        t = np.arange(n + 1) * h
        theta_ref, omega_ref = reference(t)
        signals = np.empty((n + 1, 2))
        signals[:, 0], signals[:, 1] = theta_ref, omega_ref
        run = self.cosim.run(signals, h, gains)
        rows, col = run.rows, self.cosim.layout.column
        return Trajectory(
            t,
            theta_ref,
            omega_ref,
            *(rows[:, col[name]].copy() for name in ("theta_l", "omega_l", "theta_m", "omega_m", "tau_m")),
        )
