"""Co-simulation master of the two-link arm: FlexibleJointArm2 + FlexibleJointArm2Controller.

Gauss-Seidel at each communication point t_k = k·h (MODEL.md §3): read the arm's outputs, set
the controller's inputs (q_ref, dq_ref, ddq_ref at t_k and the measured q, q', θ'), read
tau_m1/2 (direct feedthrough), set them on the arm, then step both FMUs from t_k to t_k + h.
The arm holds the torques over the step (zero-order hold).

The two instances are created once: ``configure`` initializes them with the parameters that
are fixed after initialization (the arm's physics and start state, the controller's
``feedforward``) and stores both FMU states; every ``simulate`` restores those states and then
sets the tunable gains.

A run that leaves the workspace (a tracking error above ``max_error``, a velocity above
``max_velocity``, a non-finite value, or an integrator failure of the arm) is stopped early and
flagged ``diverged``: unstable gain sets are part of what the sliding-mode study looks at.

As in master.ClosedLoop, ``engine="native"`` (the default) runs the loop in the Rust library of
native.py (the divergence check is a callback on the same blocks of rows) and ``"python"`` in
``Arm2Loop._run``; both give the same trajectories, stops and errors.
"""

from __future__ import annotations

import ctypes
import math
from collections.abc import Callable
from ctypes import CFUNCTYPE, c_double, c_int, c_size_t, c_void_p
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .fmu import FmuError, Slave
from .native import FMU_ERROR, FN_DO_STEP, STOPPED, NativeLoop, resolve_engine
from .paths import ARM2_CONTROLLER_FMU, ARM2_FMU

HANGING = (-math.pi / 2, 0.0)

# Layout of one row of the hot loop's buffer (one row per communication point), chosen so that
# every FMI call reads or writes one contiguous slice:
#   [0:6]   q_ref1, q_ref2, dq_ref1, dq_ref2, ddq_ref1, ddq_ref2   (controller inputs ...)
#   [6:12]  q1, q2, dq1, dq2, dtheta1, dtheta2                     (... arm outputs, same slots)
#   [12:14] theta1, theta2                                         (arm outputs, not fed back)
#   [14:16] tau_m1, tau_m2                                         (controller → arm)
_ROW = 16
CONTROLLER_INPUTS = (
    "q_ref1",
    "q_ref2",
    "dq_ref1",
    "dq_ref2",
    "ddq_ref1",
    "ddq_ref2",
    "q1",
    "q2",
    "dq1",
    "dq2",
    "dtheta1",
    "dtheta2",
)
ARM_OUTPUTS = ("q1", "q2", "dq1", "dq2", "dtheta1", "dtheta2", "theta1", "theta2")
TORQUES = ("tau_m1", "tau_m2")

_GET_SET = CFUNCTYPE(c_int, c_void_p, c_void_p, c_size_t, c_void_p)
_DO_STEP = CFUNCTYPE(c_int, c_void_p, c_double, c_double, c_int)

Reference = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]]


def _c_function(slave: Slave, name: str):
    """The FMU's C function `name`, with a prototype that takes raw addresses (fast to call)."""
    proto = _DO_STEP if name == "fmi2DoStep" else _GET_SET
    return proto(ctypes.cast(getattr(slave.fmu.dll, name), c_void_p).value)


@dataclass(frozen=True)
class CosineRise:
    """q_d(t) = q0 + A (1 − cos ωt), with q_d' = Aω sin ωt and q_d'' = Aω² cos ωt (analytic).

    With ω = π (the default) the joints rise from q0 to q0 + 2A at t = 1 s and return at 2 s.
    """

    q0: tuple[float, float] = HANGING
    amplitude: tuple[float, float] = (0.6, 0.4)
    omega: float = math.pi

    def __call__(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        t = np.asarray(t, dtype=float)[:, None]
        a, w = np.asarray(self.amplitude, dtype=float), self.omega
        return (
            np.asarray(self.q0, dtype=float) + a * (1.0 - np.cos(w * t)),
            a * w * np.sin(w * t),
            a * w * w * np.cos(w * t),
        )


@dataclass(frozen=True)
class Hold:
    """q_d = q0 for all t (regulation), zero velocity and acceleration."""

    q0: tuple[float, float] = HANGING

    def __call__(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        n = np.asarray(t).size
        return np.tile(np.asarray(self.q0, dtype=float), (n, 1)), np.zeros((n, 2)), np.zeros((n, 2))


@dataclass
class Arm2Trajectory:
    """Samples at t_k = k·h; arrays of shape (N + 1, 2). ``tau`` is the torque held over [t_k, t_k + h].

    When the run ``diverged`` the arrays end at the last communication point reached
    (``t[-1]``) and ``reason`` says why.
    """

    t: np.ndarray
    q_ref: np.ndarray
    dq_ref: np.ndarray
    ddq_ref: np.ndarray
    q: np.ndarray
    dq: np.ndarray
    theta: np.ndarray
    dtheta: np.ndarray
    tau: np.ndarray
    h: float
    horizon: float
    diverged: bool = False
    reason: str = ""
    gains: dict = field(default_factory=dict)

    @property
    def e(self) -> np.ndarray:
        return self.q_ref - self.q

    @property
    def de(self) -> np.ndarray:
        return self.dq_ref - self.dq

    @property
    def deflection(self) -> np.ndarray:
        """θ − q, the joints' elastic deflection."""
        return self.theta - self.q

    def states(self) -> np.ndarray:
        """(N + 1, 8): q1, q2, q1', q2', θ1, θ2, θ1', θ2' (the arm's state order)."""
        return np.column_stack([self.q, self.dq, self.theta, self.dtheta])


class Arm2Loop:
    """An arm and a controller instance, created once and reused for many runs.

    ``engine``: ``"native"``, ``"python"`` or ``"auto"`` (see native.py); None: ``$FLEXJOINT_ENGINE``,
    else ``"native"``; it can be changed between runs.
    """

    def __init__(
        self,
        arm_fmu: str | Path = ARM2_FMU,
        controller_fmu: str | Path = ARM2_CONTROLLER_FMU,
        engine: str | None = None,
    ):
        self.engine = engine
        self.arm = Slave(arm_fmu, "arm2")
        self.controller = Slave(controller_fmu, "arm2_controller")
        self._vrs = (
            self.arm.port(*ARM_OUTPUTS).vrs,
            self.controller.port(*CONTROLLER_INPUTS).vrs,
            self.controller.port(*TORQUES).vrs,
            self.arm.port(*TORQUES).vrs,
        )
        self._functions = {
            "arm": tuple(_c_function(self.arm, f) for f in ("fmi2GetReal", "fmi2SetReal", "fmi2DoStep")),
            "controller": tuple(_c_function(self.controller, f) for f in ("fmi2GetReal", "fmi2SetReal", "fmi2DoStep")),
        }
        self._native: NativeLoop | None = None
        self._fixed: tuple[dict, dict, float | None] | None = None
        self._states = None
        self._initialized = False
        self.runs = 0

    @property
    def engine(self) -> str:
        return self._engine

    @engine.setter
    def engine(self, engine: str | None) -> None:
        self._engine = resolve_engine(engine)

    # ---- set-up -----------------------------------------------------------------------------

    def configure(
        self, arm: dict | None = None, controller: dict | None = None, tolerance: float | None = None
    ) -> None:
        """Parameters set during initialization (arm physics and start values, controller
        ``feedforward`` and any gains); the states at t = 0 are stored for every later run."""
        self._fixed = (dict(arm or {}), dict(controller or {}), tolerance)
        if self._states is not None:
            self.arm.free_state(self._states[0])
            self.controller.free_state(self._states[1])
            self._states = None
        if self._initialized:
            self.arm.reset()
            self.controller.reset()
        self._initialized = True
        arm_values, controller_values, tol = self._fixed
        self.arm.initialize(tolerance=tol, **arm_values)
        self.controller.initialize(**controller_values)
        self._states = (self.arm.get_state(), self.controller.get_state())

    # ---- one run ----------------------------------------------------------------------------

    def simulate(
        self,
        reference: Reference,
        horizon: float,
        h: float = 1e-4,
        gains: dict | None = None,
        max_error: float = 2.0 * math.pi,
        max_velocity: float = 1e3,
        check_every: int = 100,
    ) -> Arm2Trajectory:
        """Runs the closed loop over [0, horizon] with communication step h (gains: tunable
        controller parameters by name, set after restoring the stored states)."""
        if self._fixed is None:
            self.configure()
        self.arm.set_state(self._states[0], 0.0)
        self.controller.set_state(self._states[1], 0.0)
        self.runs += 1
        if gains:
            self.controller.set(**gains)
        n = int(round(horizon / h))
        t = np.arange(n + 1) * h
        q_ref, dq_ref, ddq_ref = (np.asarray(x, dtype=float).reshape(n + 1, 2) for x in reference(t))
        rows = np.zeros((n + 1, _ROW))
        rows[:, 0:2], rows[:, 2:4], rows[:, 4:6] = q_ref, dq_ref, ddq_ref
        every = max(1, int(check_every))
        if self._engine == "native":
            last, reason = self._run_native(rows, t, n, h, max_error, max_velocity, every)
        else:
            last, reason = self._run(rows, t.tolist(), n, h, max_error, max_velocity, every)
        rows = rows[: last + 1]
        self.arm.time = self.controller.time = float(t[last])
        return Arm2Trajectory(
            t=t[: last + 1].copy(),
            q_ref=rows[:, 0:2].copy(),
            dq_ref=rows[:, 2:4].copy(),
            ddq_ref=rows[:, 4:6].copy(),
            q=rows[:, 6:8].copy(),
            dq=rows[:, 8:10].copy(),
            theta=rows[:, 12:14].copy(),
            dtheta=rows[:, 10:12].copy(),
            tau=rows[:, 14:16].copy(),
            h=h,
            horizon=horizon,
            diverged=bool(reason),
            reason=reason,
            gains=dict(gains or {}),
        )

    def _run(self, rows, times, n, h, max_error, max_velocity, check_every) -> tuple[int, str]:
        """The hot loop; returns the index of the last complete row and why it stopped early ('' if not)."""
        arm, ctrl = self.arm, self.controller
        a_get, a_set, a_step = self._functions["arm"]
        c_get, c_set, c_step = self._functions["controller"]
        ac, cc = arm.component, ctrl.component
        a_out, c_in, c_out, a_in = (ctypes.addressof(v) for v in self._vrs)
        stride = rows.strides[0]
        base = rows.ctypes.data
        k0 = 0
        for k in range(n + 1):
            row = base + k * stride
            if (status := a_get(ac, a_out, 8, row + 48)) > 1:
                arm._check("fmi2GetReal", status)
            if (status := c_set(cc, c_in, 12, row)) > 1:
                ctrl._check("fmi2SetReal", status)
            if (status := c_get(cc, c_out, 2, row + 112)) > 1:
                ctrl._check("fmi2GetReal", status)
            if k == n or (k - k0 + 1) >= check_every:
                why = self._diverged(rows[k0 : k + 1], max_error, max_velocity)
                if why:
                    bad = k0 + int(np.argmax(~self._healthy(rows[k0 : k + 1], max_error, max_velocity)))
                    return max(bad - 1, 0), f"{why} at t = {times[bad]:.4f} s"
                k0 = k + 1
            if k == n:
                break
            if (status := a_set(ac, a_in, 2, row + 112)) > 1:
                arm._check("fmi2SetReal", status)
            tk = times[k]
            if (status := a_step(ac, tk, h, 1)) > 1:
                try:
                    arm._check("fmi2DoStep", status)
                except FmuError as error:
                    return k, f"the arm's integrator failed at t = {tk:.4f} s ({error})"
            if (status := c_step(cc, tk, h, 1)) > 1:
                ctrl._check("fmi2DoStep", status)
        return n, ""

    def _run_native(self, rows, t, n, h, max_error, max_velocity, check_every) -> tuple[int, str]:
        """``_run`` in the native library: the ops of ``_run``, and its divergence check as a callback
        on the same blocks of rows; the same early stops, flags and errors."""
        if self._native is None:
            self._native = NativeLoop(
                (self.arm, self.controller),
                [
                    ("get", 0, ARM_OUTPUTS, 6),
                    ("set", 1, CONTROLLER_INPUTS, 0),
                    ("get", 1, TORQUES, 14),
                    ("set", 0, TORQUES, 14),
                ],
                row_ops=3,
                row_len=_ROW,
            )
        stop: list[tuple[int, str]] = []

        def check(first: int, last: int) -> bool:
            block = rows[first : last + 1]
            why = self._diverged(block, max_error, max_velocity)
            if why:
                bad = first + int(np.argmax(~self._healthy(block, max_error, max_velocity)))
                stop.append((max(bad - 1, 0), f"{why} at t = {float(t[bad]):.4f} s"))
            return bool(why)

        result = self._native.run(rows, t, np.full(n, h), check, check_every)
        if result.outcome == STOPPED:
            return stop[0]
        if result.outcome == FMU_ERROR:
            if result.fmu == 0 and result.function == FN_DO_STEP:  # the arm's fmi2DoStep: a diverged run, not an error
                try:
                    self._native.raise_fmu_error(result)
                except FmuError as error:
                    return result.point, f"the arm's integrator failed at t = {result.time:.4f} s ({error})"
            self._native.raise_fmu_error(result)
        return n, ""

    @staticmethod
    def _healthy(block: np.ndarray, max_error: float, max_velocity: float) -> np.ndarray:
        finite = np.all(np.isfinite(block), axis=1)
        error = np.max(np.abs(block[:, 0:2] - block[:, 6:8]), axis=1) <= max_error
        velocity = np.max(np.abs(block[:, 8:12]), axis=1) <= max_velocity
        return finite & error & velocity

    @classmethod
    def _diverged(cls, block: np.ndarray, max_error: float, max_velocity: float) -> str:
        if not np.all(np.isfinite(block)):
            return "non-finite values"
        if np.max(np.abs(block[:, 0:2] - block[:, 6:8])) > max_error:
            return f"tracking error above {max_error:g} rad"
        if np.max(np.abs(block[:, 8:12])) > max_velocity:
            return f"velocity above {max_velocity:g} rad/s"
        return ""

    def close(self) -> None:
        self.arm.close()
        self.controller.close()

    def __enter__(self) -> Arm2Loop:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
