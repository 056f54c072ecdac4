"""Sliding-mode study (paper 2, docs/model.md §2 and §4) through the FMUs.

    python -m flexjoint.sliding_study [--out results/sliding_study] [--quick]

writes ``sliding_study.md`` (a report section), PNG plots and ``sliding_study.json`` (every
number the section quotes). ``run(out_dir, quick=False)`` does the same from Python.

The task: track q_d = q0 + A (1 − cos πt) (q_d', q_d'' analytic) from the hanging pose
q0 = (−π/2, 0), A = (0.6, 0.4) rad, for 2 s with a communication step h = 0.1 ms, with the
two-link arm (FlexibleJointArm2 + FlexibleJointArm2Controller, coupled by flexjoint.arm2), and
the same shape (θ_d = A(1 − cos πt), A = 0.5 rad) with the single link (FlexibleJointPlant +
FlexibleJointController in mode SlidingMode, coupled by flexjoint.ClosedLoop).

1. sgn (φ = 0) versus a boundary layer φ > 0: chattering and tracking error.
2. K2 = 0 versus K2 > 0: is the fast-mode damping optional, as paper 2 says? At the default
   stiffness and at stiffer joints (the singular-perturbation argument).
3. Theorem 1's conditions for the gains used, and the eigenvalues of the linearised loop
   around the hanging pose (a Jacobian of this module's own model of arm and law, not of the
   FMUs), continuous and sampled (zero-order hold at h).
4. The same for the single link.

Chattering is measured as the high-frequency torque rms: τ minus its centred 20 ms moving
average, rms over the samples where the whole window fits in the run (`chattering_rms`); the
rms of the Hann-windowed spectrum above 25 Hz is reported beside it as a cross-check, with its
peak frequency (only where there is chattering to speak of).
"""

from __future__ import annotations

import argparse
import functools
import json
import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.linalg

from .arm2 import HANGING, Arm2Loop, Arm2Trajectory, CosineRise, Hold
from .fmu import FmuError
from .formatting import fmt_compact, json_default, json_round, markdown_table
from .jacobian import plant_jacobian
from .master import ClosedLoop
from .paths import ARM2_CONTROLLER_FMU, ARM2_FMU, CONTROLLER_FMU, PLANT_FMU, RESULTS

H = 1e-4
HORIZON = 2.0
WINDOW = 0.02  # s, the moving average that separates chattering from the commanded torque
F_CUT = 25.0  # Hz, the spectral cross-check (the relay's limit cycle is ≈ 42 Hz at 1000 N·m/rad)
A2 = (0.6, 0.4)
A1 = 0.5
DEFAULT_STIFFNESS = 1000.0
MAX_ERROR = 1.0  # rad: a run whose tracking error exceeds this is stopped and called diverged

# FMU defaults of FlexibleJointArm2Controller and of FlexibleJointController's SlidingMode.
ARM_LAYER = 1.0  # rad/s: the boundary layer compared with sgn (linearly stable with the defaults)
LINK_LAYER = 1.0
ARM_GAINS = {"kp": 100.0, "kv": 10.0, "gamma0": 1.0, "gamma1": 0.0, "gamma2": 0.0, "phi": 0.0, "K2": 10.0}
LINK_GAINS = {"kp_s": 2.0, "kv_s": 0.1, "gamma0": 0.05, "gamma1": 0.0, "gamma2": 0.0, "phi": 0.0, "K2": 0.1}


# =========================================================================== own models
# The study's own model of the plants and laws (docs/model.md §1, §2, §4), used for the
# linearisation; the simulations themselves run through the FMUs.


@dataclass(frozen=True)
class Arm:
    m: tuple = (1.0, 1.0)
    l1: float = 0.4
    lc: tuple = (0.2, 0.2)
    inertia: tuple = (0.4 * 0.4 / 12.0, 0.4 * 0.4 / 12.0)
    J: tuple = (0.05, 0.05)
    K: tuple = (1000.0, 1000.0)
    g: float = 9.81

    def M(self, q):
        (m1, m2), (lc1, lc2), (i1, i2), l1 = self.m, self.lc, self.inertia, self.l1
        c2 = math.cos(q[1])
        m22 = m2 * lc2**2 + i2
        m12 = m22 + m2 * l1 * lc2 * c2
        m11 = m1 * lc1**2 + i1 + m2 * (l1**2 + 2 * l1 * lc2 * c2) + m22
        return np.array([[m11, m12], [m12, m22]])

    def C(self, q, dq):
        hh = -self.m[1] * self.l1 * self.lc[1] * math.sin(q[1])
        return np.array([[hh * dq[1], hh * (dq[0] + dq[1])], [-hh * dq[0], 0.0]])

    def gravity(self, q):
        (m1, m2), (lc1, lc2) = self.m, self.lc
        g12 = m2 * lc2 * self.g * math.cos(q[0] + q[1])
        return np.array([(m1 * lc1 + m2 * self.l1) * self.g * math.cos(q[0]) + g12, g12])

    def f(self, y, u):
        q, dq, th, dth = y[0:2], y[2:4], y[4:6], y[6:8]
        spring = np.asarray(self.K) * (q - th)
        ddq = np.linalg.solve(self.M(q), -self.C(q, dq) @ dq - self.gravity(q) - spring)
        return np.concatenate([dq, ddq, dth, (u + spring) / np.asarray(self.J)])

    def equilibrium(self, q0=HANGING):
        return np.array([q0[0], q0[1], 0.0, 0.0, q0[0], q0[1], 0.0, 0.0])


def _switch(s, phi):
    return np.clip(s / phi, -1.0, 1.0) if phi > 0 else np.sign(s)


def arm_law(gains: dict, y, q_ref, dq_ref, ddq_ref, model_based: bool = False, nominal: Arm | None = None):
    """Paper 2 eqs. 3–8 (+ eq. 22): the law of FlexibleJointArm2Controller."""
    kp, kv = gains["kp"], gains["kv"]
    q, dq, dth = y[0:2], y[2:4], y[6:8]
    e, de = q_ref - q, dq_ref - dq
    alpha = kp / kv
    n1 = np.abs(e).sum() + np.abs(de).sum()
    rho = gains.get("gamma0", 0.0) + gains.get("gamma1", 0.0) * n1 + gains.get("gamma2", 0.0) * n1**2
    u = kp * e + kv * de + _switch(alpha * e + de, gains.get("phi", 0.0)) * rho
    if model_based:
        p = nominal or Arm()
        u = u + (p.M(q) + np.diag(p.J)) @ (ddq_ref + alpha * de) + p.C(q, dq) @ (dq_ref + alpha * e) + p.gravity(q)
    return u - gains.get("K2", 0.0) * (dth - dq)


@dataclass(frozen=True)
class Link:
    """Paper 1's single link (docs/model.md §1), FlexibleJointPlant's defaults."""

    J_m: float = 0.00143
    J_l: float = 0.00173
    K: float = 10.658
    C: float = 0.0
    G: float = 0.0  # m_link g d_link / 2

    def f(self, y, u):
        th_l, w_l, th_m, w_m = y
        shaft = self.K * (th_m - th_l) + self.C * (w_m - w_l)
        return np.array([w_l, (shaft - self.G * math.sin(th_l)) / self.J_l, w_m, (u[0] - shaft) / self.J_m])

    def equilibrium(self, theta0=0.0):
        return np.array([theta0, 0.0, theta0, 0.0])


def link_law(gains: dict, y, theta_ref, omega_ref):
    kp, kv = gains["kp_s"], gains["kv_s"]
    e, de = theta_ref - y[0], omega_ref - y[1]
    n1 = abs(e) + abs(de)
    rho = gains.get("gamma0", 0.0) + gains.get("gamma1", 0.0) * n1 + gains.get("gamma2", 0.0) * n1**2
    s = (kp / kv) * e + de
    return np.array(
        [kp * e + kv * de + float(_switch(s, gains.get("phi", 0.0))) * rho - gains.get("K2", 0.0) * (y[3] - y[1])]
    )


def jacobian(fun, x0, eps=1e-7):
    x0 = np.asarray(x0, dtype=float)
    cols = []
    for i in range(x0.size):
        d = np.zeros_like(x0)
        d[i] = eps
        cols.append((np.asarray(fun(x0 + d)) - np.asarray(fun(x0 - d))) / (2 * eps))
    return np.column_stack(cols)


@dataclass
class Linearisation:
    """The loop linearised about an equilibrium: continuous A + B F, sampled Φ + Γ F (ZOH)."""

    A: np.ndarray
    B: np.ndarray
    F: np.ndarray
    h: float

    @property
    def closed(self) -> np.ndarray:
        return self.A + self.B @ self.F

    def eigenvalues(self) -> np.ndarray:
        return np.linalg.eigvals(self.closed)

    def sampled_multipliers(self) -> np.ndarray:
        n, m = self.B.shape
        big = np.zeros((n + m, n + m))
        big[:n, :n], big[:n, n:] = self.A, self.B
        e = scipy.linalg.expm(big * self.h)
        return np.linalg.eigvals(e[:n, :n] + e[:n, n:] @ self.F)

    def continuous_rate(self) -> float:
        return float(self.eigenvalues().real.max())

    def sampled_rate(self) -> float:
        """ln(max |z|)/h: the growth rate (1/s) of the sampled loop; < 0 is stable."""
        return float(math.log(np.abs(self.sampled_multipliers()).max()) / self.h)


def _linear_gains(gains: dict) -> dict:
    """The switching term's linearisation: γ0/φ on s inside the layer; for sgn (φ = 0) the relay
    has no linearisation and is left out (a describing-function gain would only add to k_v)."""
    g = dict(gains)
    if g.get("phi", 0.0) <= 0.0:
        g["gamma0"] = g["gamma1"] = g["gamma2"] = 0.0
    return g


# The plants' A and B come from the plant FMUs' own exact Jacobians (flexjoint.jacobian), so that
# the verdicts are about the FMUs as shipped; the models above give the controllers' F and serve
# the tests as an oracle for A and B. One plant is linearised once per process.


@functools.lru_cache(maxsize=256)
def _arm_plant(arm: Arm) -> tuple[np.ndarray, np.ndarray]:
    y0 = arm.equilibrium()
    names = ("q1", "q2", "dq1", "dq2", "theta1", "theta2", "dtheta1", "dtheta2")
    parameters = {
        "m1": arm.m[0],
        "m2": arm.m[1],
        "l1": arm.l1,
        "lc1": arm.lc[0],
        "lc2": arm.lc[1],
        "I1": arm.inertia[0],
        "I2": arm.inertia[1],
        "J1": arm.J[0],
        "J2": arm.J[1],
        "Kj1": arm.K[0],
        "Kj2": arm.K[1],
        "g": arm.g,
        **{f"{n}_start": float(v) for n, v in zip(names, y0, strict=True)},
    }
    linear = plant_jacobian(ARM2_FMU).linear(parameters)
    if linear.states != names or linear.inputs != ("tau_m1", "tau_m2"):
        raise RuntimeError(f"{ARM2_FMU.name}: unexpected states {linear.states} or inputs {linear.inputs}")
    return linear.A, linear.B


@functools.lru_cache(maxsize=256)
def _link_plant(link: Link) -> tuple[np.ndarray, np.ndarray]:
    # G = m_link g d_link / 2 with the FMU's default d_link = 0.5 m and g = 9.81 m/s².
    parameters = {"J_m": link.J_m, "J_l": link.J_l, "K": link.K, "C": link.C, "m_link": link.G / (9.81 * 0.25)}
    linear = plant_jacobian(PLANT_FMU).linear(parameters)
    return linear.A, linear.B[:, :1]


def linearise_arm(gains: dict, arm: Arm = Arm(), h: float = H, model_based: bool = False) -> Linearisation:
    y0 = arm.equilibrium()
    zero = np.zeros(2)
    q0 = y0[0:2]
    lg = _linear_gains(gains)
    A, B = _arm_plant(arm)
    F = jacobian(lambda y: arm_law(lg, y, q0, zero, zero, model_based, arm), y0)
    return Linearisation(A, B, F, h)


def linearise_link(gains: dict, link: Link = Link(), h: float = H) -> Linearisation:
    y0 = link.equilibrium()
    lg = _linear_gains(gains)
    A, B = _link_plant(link)
    F = jacobian(lambda y: link_law(lg, y, 0.0, 0.0), y0)
    return Linearisation(A, B, F, h)


def min_stable_K2(linearise, gains: dict, key: str = "K2", upper: float = 1e4, tol: float = 1e-3) -> float | None:
    """Smallest K2 for which the sampled linearised loop is stable (bisection on the lower edge
    of the first stable interval found on a log grid); None if none up to `upper`."""
    grid = np.concatenate([[0.0], np.geomspace(1e-3, upper, 120)])
    stable = [linearise({**gains, key: float(k)}).sampled_rate() < 0 for k in grid]
    if not any(stable):
        return None
    i = stable.index(True)
    if i == 0:
        return 0.0
    lo, hi = grid[i - 1], grid[i]
    while hi - lo > tol * max(hi, 1e-6):
        mid = 0.5 * (lo + hi)
        if linearise({**gains, key: mid}).sampled_rate() < 0:
            hi = mid
        else:
            lo = mid
    return float(hi)


def max_stable_gain(linearise, gains: dict, key: str, lo: float, hi: float, tol: float = 1e-3) -> float | None:
    """The stability edge in `key` between a stable `lo` and an unstable `hi` (bisection)."""
    if linearise({**gains, key: lo}).sampled_rate() >= 0 or linearise({**gains, key: hi}).sampled_rate() < 0:
        return None
    while hi - lo > tol * hi:
        mid = 0.5 * (lo + hi)
        if linearise({**gains, key: mid}).sampled_rate() < 0:
            lo = mid
        else:
            hi = mid
    return float(lo)


# =========================================================================== metrics


def chattering(tau: np.ndarray, h: float, window: float = WINDOW) -> np.ndarray:
    """rms of τ − MA(τ), MA the centred moving average over `window` (odd number of samples),
    over the samples where the whole window fits; one value per column."""
    tau = np.atleast_2d(np.asarray(tau, dtype=float).T).T
    n = int(round(window / h)) | 1
    if tau.shape[0] < n + 1:
        return np.full(tau.shape[1], math.nan)
    c = np.cumsum(np.vstack([np.zeros((1, tau.shape[1])), tau]), axis=0)
    ma = (c[n:] - c[:-n]) / n
    centre = tau[n // 2 : n // 2 + ma.shape[0]]
    return np.sqrt(np.mean((centre - ma) ** 2, axis=0))


def spectrum_above(tau: np.ndarray, h: float, f_cut: float = F_CUT) -> tuple[np.ndarray, np.ndarray]:
    """(rms of the spectral content above f_cut, frequency of its largest line) per column.

    Hann window (the torque is not periodic over the run), power rescaled by the window's mean square."""
    tau = np.atleast_2d(np.asarray(tau, dtype=float).T).T
    x = tau - tau.mean(axis=0)
    n = x.shape[0]
    w = np.hanning(n)[:, None]
    spec = np.fft.rfft(x * w, axis=0)
    f = np.fft.rfftfreq(n, h)
    sel = f > f_cut
    power = 2.0 * np.abs(spec[sel]) ** 2 / n**2 / np.mean(w**2)
    peak = f[sel][np.argmax(np.abs(spec[sel]), axis=0)]
    return np.sqrt(power.sum(axis=0)), peak


def growth_rate(t: np.ndarray, signal: np.ndarray, window: float) -> float:
    """Slope of log(max |signal| per window) against time (1/s), skipping the first two windows."""
    n = max(1, int(round(window / (t[1] - t[0]))))
    m = len(signal) // n
    env = np.abs(signal[: m * n]).reshape(m, n).max(axis=1)
    tc = t[: m * n].reshape(m, n).mean(axis=1)
    keep = slice(2, None)
    return float(np.polyfit(tc[keep], np.log(env[keep]), 1)[0])


def arm_metrics(tr: Arm2Trajectory, gains: dict) -> dict:
    out = {"diverged": tr.diverged, "reason": tr.reason, "t_end": json_round(tr.t[-1], 6)}
    if tr.diverged:
        return out
    hf, peak = spectrum_above(tr.tau, tr.h)
    peak = np.where(hf > 1e-3 * np.abs(tr.tau).max(axis=0), peak, np.nan)
    s = (gains["kp"] / gains["kv"]) * tr.e + tr.de
    out.update(
        s_rms=json_round(np.sqrt(np.mean(s**2, axis=0))),
        chattering_rms=json_round(chattering(tr.tau, tr.h)),
        hf_fft_rms=json_round(hf),
        hf_peak_hz=json_round(peak),
        e_rms=json_round(np.sqrt(np.mean(tr.e**2, axis=0))),
        e_max=json_round(np.abs(tr.e).max(axis=0)),
        tau_max=json_round(np.abs(tr.tau).max(axis=0)),
        deflection_max=json_round(np.abs(tr.deflection).max(axis=0)),
    )
    return out


@dataclass(frozen=True)
class LinkRise:
    """θ_ref = A (1 − cos ωt), ω_ref = Aω sin ωt: the single-link reference (a callable for ClosedLoop)."""

    amplitude: float = A1
    omega: float = math.pi
    name: str = "cosine rise"

    def __call__(self, t):
        t = np.asarray(t, dtype=float)
        return self.amplitude * (1.0 - np.cos(self.omega * t)), self.amplitude * self.omega * np.sin(self.omega * t)


@dataclass(frozen=True)
class LinkHold:
    name: str = "hold"

    def __call__(self, t):
        t = np.asarray(t, dtype=float)
        return np.zeros_like(t), np.zeros_like(t)


def link_run(loop: ClosedLoop, gains: dict, reference=LinkRise(), horizon: float = HORIZON, h: float = H):
    """One single-link run; (trajectory or None, metrics)."""
    try:
        tr = loop.simulate(reference, horizon, h, gains=gains)
    except FmuError as error:
        return None, {"diverged": True, "reason": f"FMU error: {error}"}
    e = tr.e
    bad = ~np.isfinite(e) | (np.abs(e) > MAX_ERROR)
    if bad.any():
        k = int(np.argmax(bad))
        return tr, {
            "diverged": True,
            "reason": f"tracking error above {MAX_ERROR:g} rad at t = {tr.t[k]:.4f} s",
            "t_end": json_round(tr.t[k], 6),
        }
    hf, peak = spectrum_above(tr.tau_m, h)
    peak = np.where(hf > 1e-3 * np.abs(tr.tau_m).max(), peak, np.nan)
    s = (gains["kp_s"] / gains["kv_s"]) * e + (tr.omega_ref - tr.omega_l)
    return tr, {
        "s_rms": json_round(np.sqrt(np.mean(s**2))),
        "diverged": False,
        "chattering_rms": json_round(chattering(tr.tau_m, h)[0]),
        "hf_fft_rms": json_round(hf[0]),
        "hf_peak_hz": json_round(peak[0]),
        "e_rms": json_round(np.sqrt(np.mean(e**2))),
        "e_max": json_round(np.abs(e).max()),
        "tau_max": json_round(np.abs(tr.tau_m).max()),
        "deflection_max": json_round(np.abs(tr.theta_m - tr.theta_l).max()),
    }


# =========================================================================== the study


def _c0_lower_bound(arm: Arm, reference: CosineRise, h: float = 1e-3) -> float:
    """max over the path of ‖(M(q_d) + J) q_d'' + C(q_d, q_d') q_d' + g(q_d)‖₁: the torque the
    switching term alone must supply on the path (x = 0) without the model-based term; paper 2's
    c0 is at least this."""
    t = np.arange(int(round(HORIZON / h)) + 1) * h
    q, dq, ddq = reference(t)
    J = np.diag(arm.J)
    return float(
        max(
            np.abs((arm.M(a) + J) @ c + arm.C(a, b) @ b + arm.gravity(a)).sum()
            for a, b, c in zip(q, dq, ddq, strict=True)
        )
    )


def _inertia_bound(arm: Arm) -> float:
    """max over q2 of λ_max(M(q) + J) (M depends on q2 only)."""
    J = np.diag(arm.J)
    return float(max(np.linalg.eigvalsh(arm.M((0.0, q2)) + J).max() for q2 in np.linspace(-math.pi, math.pi, 361)))


def _eig_summary(lin: Linearisation) -> dict:
    ev = lin.eigenvalues()
    ev = ev[np.argsort(-ev.real)]
    return {
        "max_re_continuous": json_round(ev.real.max()),
        "sampled_rate": json_round(lin.sampled_rate()),
        "trace": json_round(np.trace(lin.closed)),
        "eigenvalues": [[json_round(z.real), json_round(z.imag)] for z in ev if z.imag >= -1e-9],
        "slowest_real": json_round(-np.abs(ev.real).min()),
    }


def study_arm(quick: bool, figures: dict) -> dict:
    ref = CosineRise(q0=HANGING, amplitude=A2)
    out: dict = {}
    phis = [0.0, 0.05, 0.2, ARM_LAYER, 3.0] if not quick else [0.0, ARM_LAYER]
    feedforwards = ["None", "ModelBased"]
    with Arm2Loop(ARM2_FMU, ARM2_CONTROLLER_FMU) as loop:
        # ---- (1) sgn versus boundary layer, default stiffness, FMU default gains
        rows = []
        keep = {}
        for ff in feedforwards:
            loop.configure(controller={"feedforward": ff})
            for phi in phis:
                gains = {**ARM_GAINS, "phi": phi}
                tr = loop.simulate(ref, HORIZON, H, gains=gains, max_error=MAX_ERROR)
                lin = linearise_arm(gains, model_based=ff == "ModelBased")
                rows.append(
                    {
                        "feedforward": ff,
                        "phi": phi,
                        **arm_metrics(tr, gains),
                        "linear_sampled_rate": json_round(lin.sampled_rate()),
                    }
                )
                if phi in (0.0, ARM_LAYER):
                    keep[(ff, phi)] = tr
        out["sgn_vs_layer"] = {"gains": ARM_GAINS, "stiffness": DEFAULT_STIFFNESS, "rows": rows}
        figures["arm_sgn_vs_layer"] = keep

        # Theorem-1-sized switching gain without the model term: γ0 above the c0 estimate
        c0 = _c0_lower_bound(Arm(), ref)
        big = math.ceil(c0)
        loop.configure(controller={"feedforward": "None"})
        rows_big = []
        for phi, k2 in (
            [(0.0, 10.0), (10.0, 10.0), (0.0, 40.0), (0.5, 40.0)] if not quick else [(0.0, 10.0), (0.0, 40.0)]
        ):
            gains = {**ARM_GAINS, "gamma0": float(big), "phi": phi, "K2": k2}
            tr = loop.simulate(ref, HORIZON, H, gains=gains, max_error=MAX_ERROR)
            rows_big.append(
                {
                    "gamma0": big,
                    "phi": phi,
                    "K2": k2,
                    **arm_metrics(tr, gains),
                    "linear_sampled_rate": json_round(linearise_arm(gains).sampled_rate()),
                }
            )
        out["theorem_sized_gamma0"] = {"c0_lower_bound": json_round(c0), "rows": rows_big}

        # ---- (2) fast-mode damping K2, stiffness 1e3 .. 1e5
        stiffnesses = [1e3, 1e4, 1e5] if not quick else [1e3, 1e5]
        k2s = [0.0, 2.0, 5.0, 8.0, 10.0, 20.0, 40.0] if not quick else [0.0, 10.0]
        rows = []
        keep = {}
        for K in stiffnesses:
            loop.configure(arm={"Kj1": K, "Kj2": K}, controller={"feedforward": "None"})
            arm = Arm(K=(K, K))
            for phi in (0.0, ARM_LAYER):
                for k2 in k2s:
                    gains = {**ARM_GAINS, "phi": phi, "K2": k2}
                    tr = loop.simulate(ref, HORIZON, H, gains=gains, max_error=MAX_ERROR)
                    lin = linearise_arm(gains, arm)
                    rows.append(
                        {
                            "stiffness": K,
                            "phi": phi,
                            "K2": k2,
                            **arm_metrics(tr, gains),
                            "linear_max_re": json_round(lin.continuous_rate()),
                            "linear_sampled_rate": json_round(lin.sampled_rate()),
                        }
                    )
                    if phi == ARM_LAYER and k2 in (0.0, 10.0):
                        keep[(K, k2)] = tr
        out["fast_mode_damping"] = {"gains": ARM_GAINS, "rows": rows}
        figures["arm_k2"] = keep

        # growth rate of the undamped fast mode: FMU run versus the linearisation
        rows = []
        for K in stiffnesses:
            q0 = HANGING
            loop.configure(arm={"Kj1": K, "Kj2": K, "theta1_start": q0[0] + 1e-7, "theta2_start": q0[1] + 1e-7})
            gains = {**ARM_GAINS, "gamma0": 0.0, "K2": 0.0}
            tr = loop.simulate(Hold(q0), 0.15, H, gains=gains)
            lin = linearise_arm(gains, Arm(K=(K, K)))
            rows.append(
                {
                    "stiffness": K,
                    "measured_rate": json_round(growth_rate(tr.t, np.abs(tr.deflection).sum(axis=1), 0.02)),
                    "predicted_sampled_rate": json_round(lin.sampled_rate()),
                    "predicted_continuous_rate": json_round(lin.continuous_rate()),
                    "diverged": tr.diverged,
                }
            )
        out["undamped_growth"] = rows

    # ---- (3) Theorem 1 and the linearised loop (own model)
    arm = Arm()
    gain_sets = {
        "FMU defaults": ARM_GAINS,
        "defaults, K2 = 0": {**ARM_GAINS, "K2": 0.0},
        "kv > kp, K2 = 10": {**ARM_GAINS, "kp": 100.0, "kv": 110.0},
        "kv > kp, K2 = 100": {**ARM_GAINS, "kp": 100.0, "kv": 110.0, "K2": 100.0},
        "kv > kp, small kp": {**ARM_GAINS, "kp": 5.0, "kv": 10.0},
    }
    m_bound = _inertia_bound(arm)
    theorem = []
    for name, g in gain_sets.items():
        lin = linearise_arm(g, arm)
        k2min = min_stable_K2(lambda gg: linearise_arm(gg, arm), g)
        theorem.append(
            {
                "name": name,
                "kp": g["kp"],
                "kv": g["kv"],
                "K2": g["K2"],
                "gamma0": g["gamma0"],
                "alpha": json_round(g["kp"] / g["kv"]),
                "kv_gt_kp": g["kv"] > g["kp"] > 0,
                "kv_gt_m2_half": g["kv"] > m_bound / 2,
                "K2_min": json_round(k2min),
                **_eig_summary(lin),
            }
        )
    # the K2 a given kv needs (ratio K2_min/kv) and the largest kv that K2 = 10 can damp
    ratios = [
        min_stable_K2(lambda gg: linearise_arm(gg, arm), {**ARM_GAINS, "kv": kv}) / kv for kv in (10.0, 50.0, 110.0)
    ]
    kv_max = max_stable_gain(lambda gg: linearise_arm(gg, arm), ARM_GAINS, "kv", ARM_GAINS["kv"], 200.0)
    k2_max = max_stable_gain(lambda gg: linearise_arm(gg, arm), ARM_GAINS, "K2", ARM_GAINS["K2"], 1e4)
    out["theorem1"] = {
        "inertia_bound_m2": json_round(m_bound),
        "c0_lower_bound": json_round(c0),
        "rows": theorem,
        "K2_min_over_kv": json_round(ratios),
        "kv_max_at_K2_10": json_round(kv_max),
        "K2_max_at_defaults": json_round(k2_max),
    }

    # stiffness sweep of the K2 = 0 loop (continuous and sampled at h)
    sweep = []
    for K in [1e3, 1e4, 1e5, 1e6]:
        lin = linearise_arm({**ARM_GAINS, "K2": 0.0}, Arm(K=(K, K)))
        lin10 = linearise_arm(ARM_GAINS, Arm(K=(K, K)))
        sweep.append(
            {
                "stiffness": K,
                "K2_0_max_re": json_round(lin.continuous_rate()),
                "K2_0_sampled_rate": json_round(lin.sampled_rate()),
                "K2_10_max_re": json_round(lin10.continuous_rate()),
                "K2_10_sampled_rate": json_round(lin10.sampled_rate()),
                "K2_min": json_round(min_stable_K2(lambda gg, K=K: linearise_arm(gg, Arm(K=(K, K))), ARM_GAINS)),
            }
        )
    out["stiffness_sweep"] = sweep

    # stability map over (kv, K2) for kp = 100, default stiffness, sampled at h
    kvs = np.linspace(2, 160, 40 if not quick else 12)
    k2s = np.linspace(0, 160, 41 if not quick else 12)
    lin0 = linearise_arm(ARM_GAINS, arm)
    rate = np.empty((k2s.size, kvs.size))
    for i, k2 in enumerate(k2s):
        for j, kv in enumerate(kvs):
            g = {**ARM_GAINS, "kv": float(kv), "K2": float(k2)}
            lin = Linearisation(
                lin0.A,
                lin0.B,
                jacobian(
                    lambda y, g=g: arm_law(_linear_gains(g), y, arm.equilibrium()[0:2], np.zeros(2), np.zeros(2)),
                    arm.equilibrium(),
                ),
                H,
            )
            rate[i, j] = lin.sampled_rate()
    figures["stability_map"] = (kvs, k2s, rate)
    return out


def study_link(quick: bool, figures: dict) -> dict:
    out: dict = {}
    ref = LinkRise()
    with ClosedLoop(PLANT_FMU, CONTROLLER_FMU) as loop:
        loop.configure(controller={"mode": "SlidingMode"})
        rows, keep = [], {}
        for phi in [0.0, 0.05, 0.2, 0.5, 1.0] if not quick else [0.0, 1.0]:
            gains = {**LINK_GAINS, "phi": phi}
            tr, m = link_run(loop, gains, ref)
            rows.append({"phi": phi, **m, "linear_sampled_rate": json_round(linearise_link(gains).sampled_rate())})
            if phi in (0.0, LINK_LAYER):
                keep[phi] = tr
        out["sgn_vs_layer"] = {"gains": LINK_GAINS, "rows": rows}
        figures["link_sgn_vs_layer"] = keep

        rows, keep = [], {}
        for K in [10.658, 1000.0] if not quick else [10.658]:
            loop.configure(plant={"K": K}, controller={"mode": "SlidingMode"})
            link = Link(K=K)
            for phi in (0.0, LINK_LAYER):
                for k2 in [0.0, 0.02, 0.05, 0.1, 0.2] if not quick else [0.0, 0.1]:
                    gains = {**LINK_GAINS, "phi": phi, "K2": k2}
                    tr, m = link_run(loop, gains, ref)
                    lin = linearise_link(gains, link)
                    rows.append(
                        {
                            "stiffness": K,
                            "phi": phi,
                            "K2": k2,
                            **m,
                            "linear_max_re": json_round(lin.continuous_rate()),
                            "linear_sampled_rate": json_round(lin.sampled_rate()),
                        }
                    )
                    if phi == LINK_LAYER and k2 in (0.0, 0.1) and K == 10.658:
                        keep[k2] = tr
        out["fast_mode_damping"] = {"gains": LINK_GAINS, "rows": rows}
        figures["link_k2"] = keep

        # growth of the undamped loop: FMU versus linearisation
        loop.configure(plant={"theta_m_start": 1e-7}, controller={"mode": "SlidingMode"})
        gains = {**LINK_GAINS, "gamma0": 0.0, "K2": 0.0}
        tr = loop.simulate(LinkHold(), 0.6, H, gains=gains)
        lin = linearise_link(gains)
        out["undamped_growth"] = {
            "measured_rate": json_round(growth_rate(tr.t, tr.theta_m - tr.theta_l, 0.1)),
            "predicted_sampled_rate": json_round(lin.sampled_rate()),
            "predicted_continuous_rate": json_round(lin.continuous_rate()),
        }

    link = Link()
    sets = {
        "FMU defaults": LINK_GAINS,
        "defaults, K2 = 0": {**LINK_GAINS, "K2": 0.0},
        "kv > kp, K2 = 0.1": {**LINK_GAINS, "kp_s": 2.0, "kv_s": 2.5},
        "kv > kp, K2 = 1.5": {**LINK_GAINS, "kp_s": 2.0, "kv_s": 2.5, "K2": 1.5},
    }
    rows = []
    for name, g in sets.items():
        lin = linearise_link(g, link)
        rows.append(
            {
                "name": name,
                "kp": g["kp_s"],
                "kv": g["kv_s"],
                "K2": g["K2"],
                "alpha": json_round(g["kp_s"] / g["kv_s"]),
                "kv_gt_kp": g["kv_s"] > g["kp_s"] > 0,
                "K2_min": json_round(min_stable_K2(lambda gg: linearise_link(gg, link), g)),
                **_eig_summary(lin),
            }
        )
    kv_max = max_stable_gain(lambda gg: linearise_link(gg, link), LINK_GAINS, "kv_s", LINK_GAINS["kv_s"], 10.0)
    out["theorem1"] = {
        "rows": rows,
        "inertia": link.J_m + link.J_l,
        "kv_max_at_default_K2": json_round(kv_max),
        "routh_K2_min": json_round(LINK_GAINS["kv_s"] * link.J_m / (link.J_m + link.J_l)),
    }
    sweep = []
    for K in [10.658, 1e2, 1e3, 1e4]:
        lin = linearise_link({**LINK_GAINS, "K2": 0.0}, Link(K=K))
        sweep.append(
            {
                "stiffness": K,
                "K2_0_max_re": json_round(lin.continuous_rate()),
                "K2_0_sampled_rate": json_round(lin.sampled_rate()),
                "K2_min": json_round(min_stable_K2(lambda gg, K=K: linearise_link(gg, Link(K=K)), LINK_GAINS)),
            }
        )
    out["stiffness_sweep"] = sweep
    return out


# =========================================================================== findings, plots, report


def findings(arm: dict, link: dict) -> dict:
    """The key conclusions as booleans/numbers (what the tests check)."""
    rows = arm["sgn_vs_layer"]["rows"]
    sgn = [r for r in rows if r["phi"] == 0.0 and not r["diverged"]]
    layer = [r for r in rows if r["phi"] == ARM_LAYER and not r["diverged"]]
    k2 = arm["fast_mode_damping"]["rows"]
    lrows = link["sgn_vs_layer"]["rows"]
    lk2 = link["fast_mode_damping"]["rows"]
    f = {
        "arm_chattering_sgn": [max(r["chattering_rms"]) for r in sgn],
        "arm_chattering_layer": [max(r["chattering_rms"]) for r in layer],
        "arm_K2_0_all_diverged": all(r["diverged"] for r in k2 if r["K2"] == 0.0),
        "arm_K2_10_none_diverged": all(not r["diverged"] for r in k2 if r["K2"] == 10.0),
        "arm_K2_0_linear_unstable_all_stiffness": all(s["K2_0_max_re"] > 0 for s in arm["stiffness_sweep"]),
        "arm_K2_0_trace": [r["trace"] for r in arm["theorem1"]["rows"] if r["name"] == "defaults, K2 = 0"][0],
        "arm_kv_gt_kp_default_K2_unstable": [
            r["sampled_rate"] > 0 for r in arm["theorem1"]["rows"] if r["name"] == "kv > kp, K2 = 10"
        ][0],
        "link_chattering_sgn": [r["chattering_rms"] for r in lrows if r["phi"] == 0.0][0],
        "link_chattering_layer": [r["chattering_rms"] for r in lrows if r["phi"] == LINK_LAYER][0],
        "link_K2_0_all_diverged": all(r["diverged"] for r in lk2 if r["K2"] == 0.0),
        "link_K2_default_none_diverged": all(not r["diverged"] for r in lk2 if r["K2"] == 0.1),
    }
    f["arm_sgn_chatters_more"] = bool(
        sgn and layer and min(f["arm_chattering_sgn"]) > 10 * max(f["arm_chattering_layer"])
    )
    f["link_sgn_chatters_more"] = bool(f["link_chattering_sgn"] > 10 * f["link_chattering_layer"])
    f["fast_mode_damping_optional"] = not (f["arm_K2_0_all_diverged"] and f["link_K2_0_all_diverged"])
    return f


def _plots(out_dir: Path, figures: dict) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = []

    def save(fig, name):
        fig.tight_layout()
        fig.savefig(out_dir / name, dpi=110)
        plt.close(fig)
        names.append(name)

    keep = figures["arm_sgn_vs_layer"]
    fig, ax = plt.subplots(3, 2, figsize=(11, 8), sharex="col")
    for col, ff in enumerate(["None", "ModelBased"]):
        for phi, style in (
            (0.0, dict(color="tab:red", lw=0.5, label="sgn (φ = 0)")),
            (ARM_LAYER, dict(color="tab:blue", lw=1.2, label=f"φ = {ARM_LAYER:g}")),
        ):
            tr = keep.get((ff, phi))
            if tr is None:
                continue
            for j in range(2):
                ax[j, col].plot(tr.t, tr.tau[:, j], **style)
            ax[2, col].plot(tr.t, np.abs(tr.e).max(axis=1), **style)
        ax[0, col].set_title(f"two-link arm, feedforward = {ff}")
        ax[0, col].set_ylabel("τ_m1 (N·m)")
        ax[1, col].set_ylabel("τ_m2 (N·m)")
        ax[2, col].set_ylabel("max_j |e_j| (rad)")
        ax[2, col].set_yscale("log")
        ax[2, col].set_xlabel("t (s)")
        ax[0, col].legend(loc="upper right", fontsize=8)
    save(fig, "arm_sgn_vs_layer.png")

    fig, ax = plt.subplots(1, 2, figsize=(11, 3.5))
    for (ff, phi), tr in keep.items():
        if ff != "None":
            continue
        sel = (tr.t >= 0.9) & (tr.t <= 1.0)
        ax[0 if phi == 0 else 1].plot(tr.t[sel], tr.tau[sel, 1], lw=0.8)
        ax[0 if phi == 0 else 1].set_title(f"τ_m2, 0.9–1.0 s, {'sgn' if phi == 0 else f'φ = {phi:g}'}")
        ax[0 if phi == 0 else 1].set_xlabel("t (s)")
    save(fig, "arm_torque_zoom.png")

    keep = figures["arm_k2"]
    fig, ax = plt.subplots(1, 2, figsize=(11, 3.8))
    for (K, k2), tr in sorted(keep.items()):
        a = ax[0] if k2 == 0.0 else ax[1]
        a.semilogy(tr.t, np.abs(tr.deflection).max(axis=1) + 1e-16, lw=0.8, label=f"K = {K:g} N·m/rad")
        a.set_title(
            f"joint deflection |θ − q|, K2 = {k2:g}, φ = {ARM_LAYER:g}"
            + (" (runs stop at divergence)" if k2 == 0 else "")
        )
        a.set_xlabel("t (s)")
        a.legend(fontsize=8)
    save(fig, "arm_fast_mode_damping.png")

    kvs, k2s, rate = figures["stability_map"]
    fig, ax = plt.subplots(figsize=(6.5, 5))
    lim = np.nanmax(np.abs(rate))
    mesh = ax.pcolormesh(kvs, k2s, np.clip(rate, -20, 20), cmap="RdBu_r", vmin=-20, vmax=20, shading="auto")
    ax.contour(kvs, k2s, rate, levels=[0.0], colors="k")
    ax.axvline(ARM_GAINS["kp"], color="k", ls="--", lw=1)
    ax.text(ARM_GAINS["kp"] + 2, k2s[-1] * 0.92, "kv = kp", fontsize=8)
    ax.plot([ARM_GAINS["kv"]], [ARM_GAINS["K2"]], "ko")
    ax.set_xlabel("k_v (N·m·s/rad)")
    ax.set_ylabel("K2 (N·m·s/rad)")
    ax.set_title(
        "two-link, kp = 100, K = 1000: growth rate ln|z|/h (1/s)\nblack line: stability boundary; dot: FMU defaults",
        fontsize=9,
    )
    fig.colorbar(mesh, ax=ax, label=f"clipped to ±20 (max |rate| {lim:.0f})")
    save(fig, "arm_stability_map.png")

    keep = figures["link_sgn_vs_layer"]
    keep2 = figures["link_k2"]
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.6))
    for phi, tr in keep.items():
        if tr is None:
            continue
        ax[0].plot(tr.t, tr.tau_m, lw=0.5 if phi == 0 else 1.2, label="sgn" if phi == 0 else f"φ = {phi:g}")
        ax[1].plot(tr.t, tr.e, lw=0.5 if phi == 0 else 1.2, label="sgn" if phi == 0 else f"φ = {phi:g}")
    ax[0].set_title("single link: τ_m (N·m)")
    ax[1].set_title("single link: e (rad)")
    for k2, tr in keep2.items():
        if tr is not None:
            with np.errstate(all="ignore"):
                ax[2].semilogy(tr.t, np.abs(tr.theta_m - tr.theta_l) + 1e-16, lw=0.8, label=f"K2 = {k2:g}")
    ax[2].set_title(f"single link: |θ_m − θ_l| (rad), φ = {LINK_LAYER:g}")
    for a in ax:
        a.set_xlabel("t (s)")
        a.legend(fontsize=8)
    save(fig, "link_sliding_mode.png")
    return names


def _outcome(r) -> str:
    return f"diverged ({r['reason']})" if r["diverged"] else "bounded"


def _row(rows, **match):
    for r in rows:
        if all(r.get(k) == v for k, v in match.items()):
            return r
    return None


def _get(rows, key, joint=None, **match):
    r = _row(rows, **match)
    if r is None or r.get(key) is None:
        return None
    v = r[key]
    return v[joint] if joint is not None and isinstance(v, list) else v


def _table(header: list[str], rows: list[list]) -> list[str]:
    cells = [[c if isinstance(c, str) else fmt_compact(c) for c in row] for row in rows]
    return [markdown_table(header, cells, escape=False)]


def _peak(arm: dict, stiffness: float):
    """Main chattering line of joint 1 in the sgn run with the default K2 at `stiffness`."""
    return _get(arm["fast_mode_damping"]["rows"], "hf_peak_hz", 0, stiffness=stiffness, phi=0.0, K2=ARM_GAINS["K2"])


def report_text(res: dict, plots: list[str]) -> str:
    arm, link, f = res["arm2"], res["single_link"], res["findings"]
    lines: list[str] = []
    w = lines.extend
    w(["## Sliding-mode control of the flexible joints (paper 2)", ""])
    w(
        [
            f"Task: q_d = q0 + A (1 − cos πt) from the hanging pose q0 = (−π/2, 0), A = (0.6, 0.4) rad, q_d' and q_d'' "
            f"analytic, 2 s, communication step h = {H * 1e3:g} ms. Two-link arm FlexibleJointArm2 with its defaults (1 kg, "
            f"0.4 m links, rotors 0.05 kg·m², joints 1000 N·m/rad) and FlexibleJointArm2Controller, coupled Gauss-Seidel by "
            f"`flexjoint.arm2` (docs/model.md §3). Gains are the controller's defaults kp = 100, kv = 10, γ0 = 1, γ1 = γ2 = 0, K2 = 10, "
            f"feedforward None, unless a row says otherwise. A run whose tracking error exceeds {MAX_ERROR:g} rad or whose "
            f"velocities exceed 1000 rad/s is stopped and reported as diverged.",
            "",
        ]
    )
    w(
        [
            f"**Chattering** is defined as the high-frequency torque rms: τ minus its centred {WINDOW * 1e3:g} ms moving average, "
            f"rms over the samples where the whole window lies in the run. As a cross-check the rms of the (Hann-windowed) "
            f"spectrum above {F_CUT:g} Hz is given, with the frequency of its largest line. Two numbers in a cell are joint 1 / "
            f"joint 2. s is the sliding variable αe + e'. The *linear rate* is ln max|z|/h of the sampled loop (zero-order hold at "
            f"h) linearised about the hanging pose with this study's own model and a numerical Jacobian; the switching term "
            f"enters as γ0/φ on s inside the layer and is left out for sgn (the relay has no linearisation). Negative is stable.",
            "",
        ]
    )

    # ---------------------------------------------------------------- 1
    w(["### 1. sgn versus boundary layer", ""])
    rows = arm["sgn_vs_layer"]["rows"]
    body = []
    for r in rows:
        if r["diverged"]:
            body.append([r["feedforward"], r["phi"], _outcome(r), "", "", "", "", "", "", r["linear_sampled_rate"]])
        else:
            body.append(
                [
                    r["feedforward"],
                    r["phi"],
                    r["chattering_rms"],
                    r["hf_fft_rms"],
                    r["hf_peak_hz"],
                    r["s_rms"],
                    r["e_rms"],
                    r["e_max"],
                    r["tau_max"],
                    r["linear_sampled_rate"],
                ]
            )
    w(
        _table(
            [
                "feedforward",
                "φ (rad/s)",
                "chattering rms (N·m)",
                f"> {F_CUT:g} Hz rms (N·m)",
                "peak (Hz)",
                "s rms (rad/s)",
                "e rms (rad)",
                "e max (rad)",
                "max τ (N·m)",
                "linear rate (1/s)",
            ],
            body,
        )
    )
    sg, bl = f["arm_chattering_sgn"], f["arm_chattering_layer"]
    thin = [r for r in rows if 0 < r["phi"] < ARM_LAYER and not r["diverged"]]
    w(
        [
            "",
            f"The pure switching law chatters: the larger joint's chattering rms is {fmt_compact(min(sg))}–{fmt_compact(max(sg))} N·m with "
            f"sgn against {fmt_compact(min(bl))}–{fmt_compact(max(bl))} N·m with φ = {ARM_LAYER:g} rad/s (both feedforward settings; a "
            f"few mN·m is the floor of the measure for a smooth torque, the moving average's error on the commanded torque's "
            f"curvature). The chattering is not at the sampling rate (a relay sampled at h could switch at up to 5 kHz) but a "
            f"limit cycle of the relay with the elastic joints: its main line is at "
            f"{fmt_compact(_get(rows, 'hf_peak_hz', 0, feedforward='None', phi=0.0))} Hz here (odd harmonics above) and moves to "
            f"{fmt_compact(_peak(arm, 1e4))} Hz and {fmt_compact(_peak(arm, 1e5))} Hz at 1e4 and 1e5 N·m/rad (section 2), i.e. with √K. The "
            f"oscillation keeps s away from zero (s rms {fmt_compact(_get(rows, 's_rms', feedforward='None', phi=0.0))} rad/s), so the "
            f"loop does not slide. A thin layer is no cure: "
            f"inside it the switching term is a gain γ0/φ on s, i.e. extra link-velocity feedback, and for "
            f"φ ≤ {fmt_compact(max(r['phi'] for r in thin)) if thin else '—'} the linearised loop is unstable (positive rate), so the "
            f"loop still oscillates on the elastic mode, bounded only by the saturation of the layer. The layer has to be wide "
            f"enough for the loop to be stable inside it (here kv + γ0/φ ≲ {fmt_compact(arm['theorem1']['kv_max_at_K2_10'])} at K2 = 10, "
            f"section 3). Tracking: without the model term the error is the PD's (gravity) error either way, slightly larger "
            f"with the layer (e rms joint 1 {fmt_compact(_get(rows, 'e_rms', 0, feedforward='None', phi=0.0))} → "
            f"{fmt_compact(_get(rows, 'e_rms', 0, feedforward='None', phi=ARM_LAYER))} rad) since the layer weakens the switching term "
            f"near s = 0; with the model-based term (eq. 22) the errors are ten times smaller and the layer improves joint 2 "
            f"({fmt_compact(_get(rows, 'e_max', 1, feedforward='ModelBased', phi=0.0))} → "
            f"{fmt_compact(_get(rows, 'e_max', 1, feedforward='ModelBased', phi=ARM_LAYER))} rad max).",
            "",
        ]
    )
    tb = arm["theorem_sized_gamma0"]
    body = []
    for r in tb["rows"]:
        if r["diverged"]:
            body.append([r["gamma0"], r["phi"], r["K2"], _outcome(r), "", "", "", "", r["linear_sampled_rate"]])
        else:
            body.append(
                [
                    r["gamma0"],
                    r["phi"],
                    r["K2"],
                    r["chattering_rms"],
                    r["s_rms"],
                    r["e_rms"],
                    r["e_max"],
                    r["tau_max"],
                    r["linear_sampled_rate"],
                ]
            )
    w(
        [
            f"A switching gain of Theorem 1's size: γ0 = {tb['rows'][0]['gamma0']} N·m, above the lower bound "
            f"c0 ≥ {fmt_compact(tb['c0_lower_bound'])} N·m (max over the path of ‖(M + J) q_d'' + C(q_d, q_d') q_d' + g(q_d)‖₁, the torque "
            f"the switching term alone must supply on the path when there is no model term), feedforward None:",
            "",
        ]
    )
    w(
        _table(
            [
                "γ0 (N·m)",
                "φ (rad/s)",
                "K2",
                "chattering rms (N·m)",
                "s rms (rad/s)",
                "e rms (rad)",
                "e max (rad)",
                "max τ (N·m)",
                "linear rate (1/s)",
            ],
            body,
        )
    )
    r10, r40 = _row(tb["rows"], phi=0.0, K2=10.0), _row(tb["rows"], phi=0.0, K2=40.0)
    if r10 and r40 and not (r10["diverged"] or r40["diverged"]):
        w(
            [
                "",
                f"With K2 = 10 the large relay only chatters harder ({fmt_compact(max(r10['chattering_rms']))} N·m) and tracks no better "
                f"than γ0 = 1: s rms {fmt_compact(r10['s_rms'])} rad/s, no sliding. With more fast-mode damping (K2 = 40) the same relay "
                f"does slide (s rms {fmt_compact(r40['s_rms'])}) and the error drops to {fmt_compact(r40['e_rms'])} rad rms, at "
                f"{fmt_compact(max(r40['chattering_rms']))} N·m of chattering; a boundary layer at K2 = 40 keeps most of that gain without "
                f"the chattering. The switching term and the fast-mode damping are not independent: the relay works only once K2 "
                f"has made the elastic mode well damped.",
                "",
            ]
        )

    # ---------------------------------------------------------------- 2
    w(["### 2. Is the fast-mode damping optional?", ""])
    body = []
    for r in arm["fast_mode_damping"]["rows"]:
        body.append(
            [
                r["stiffness"],
                r["phi"],
                r["K2"],
                _outcome(r),
                r.get("chattering_rms"),
                r.get("hf_peak_hz"),
                r.get("e_max"),
                r.get("deflection_max"),
                r["linear_max_re"],
                r["linear_sampled_rate"],
            ]
        )
    w(
        _table(
            [
                "stiffness (N·m/rad)",
                "φ",
                "K2",
                "outcome",
                "chattering rms (N·m)",
                "peak (Hz)",
                "e max (rad)",
                "max |θ − q| (rad)",
                "linear max Re λ (1/s)",
                "linear rate (1/s)",
            ],
            body,
        )
    )
    w(
        [
            "",
            "The linearised loop over a wider stiffness range (defaults; K2 = 0 and K2 = 10) and the smallest K2 that "
            "stabilises it at h:",
            "",
        ]
    )
    sw = arm["stiffness_sweep"]
    w(
        _table(
            [
                "stiffness (N·m/rad)",
                "K2 = 0: max Re λ",
                "K2 = 0: rate at h",
                "K2 = 10: max Re λ",
                "K2 = 10: rate at h",
                "smallest stable K2",
            ],
            [
                [
                    s["stiffness"],
                    s["K2_0_max_re"],
                    s["K2_0_sampled_rate"],
                    s["K2_10_max_re"],
                    s["K2_10_sampled_rate"],
                    s["K2_min"],
                ]
                for s in sw
            ],
        )
    )
    w(
        [
            "",
            "Check of the linearisation against the FMUs: growth of the undamped loop (K2 = 0, γ = 0, holding the hanging "
            "pose from a 1e-7 rad joint deflection) fitted to the FMU run, against the study's eigenvalues:",
            "",
        ]
    )
    w(
        _table(
            ["stiffness (N·m/rad)", "measured (1/s)", "predicted, sampled (1/s)", "predicted, continuous (1/s)"],
            [
                [r["stiffness"], r["measured_rate"], r["predicted_sampled_rate"], r["predicted_continuous_rate"]]
                for r in arm["undamped_growth"]
            ],
        )
    )
    re0 = [s["K2_0_max_re"] for s in sw]
    k2min = [s["K2_min"] for s in sw]
    unstable_bounded = [
        r for r in arm["fast_mode_damping"]["rows"] if not r["diverged"] and r["linear_sampled_rate"] > 0
    ]
    w(
        [
            "",
            f"**No, not for this arm, at any stiffness.** Every K2 = 0 run diverged, with sgn and with the layer, at "
            f"{', '.join(f'{s:g}' for s in sorted({r['stiffness'] for r in arm['fast_mode_damping']['rows']}))} N·m/rad "
            f"({'all' if f['arm_K2_0_all_diverged'] else 'NOT all'} of them; "
            f"{'none' if f['arm_K2_10_none_diverged'] else 'some'} of the K2 = 10 runs). Between K2 = 0 and the stability edge "
            f"(K2 ≈ {fmt_compact(min(k2min))}–{fmt_compact(max(k2min))}) runs either diverge or end on a large limit cycle"
            + (f" ({len(unstable_bounded)} bounded runs with a positive linear rate)" if unstable_bounded else "")
            + f". The reason is exact for the linearised loop: apart from −K2(θ' − q') the law feeds back link quantities only "
            f"and the arm has no damping of its own, so the trace of the closed-loop Jacobian is −Σ K2/J_i "
            f"(= {fmt_compact(f['arm_K2_0_trace'])} at K2 = 0). The eigenvalues then sum to zero: the rigid-body modes are damped by kv, "
            f"so the elastic modes must grow at the same total rate. That rate does not shrink as the joints stiffen "
            f"(max Re λ {fmt_compact(min(re0))}–{fmt_compact(max(re0))} 1/s from 1e3 to 1e6 N·m/rad), and neither does the K2 needed. "
            f"So the singular-perturbation argument does not rescue K2 = 0. Tikhonov's theorem needs an exponentially stable "
            f"boundary-layer system, and without K2 the fast subsystem is an undamped oscillator that the link-velocity feedback "
            f"pumps. A single-joint Routh test shows why stiffness drops out: with link inertia m and rotor J the characteristic "
            f"polynomial J m s⁴ + K2 m s³ + K(J + m) s² + K kv s + K kp needs K2 (J + m) > J kv (to leading order), a condition "
            f"without K. Paper 2's own proof chooses K2 so that eq. 15 is asymptotically stable. The remark that K2 can be zero "
            f"because η stays bounded does not hold here: η grows.",
            "",
        ]
    )

    # ---------------------------------------------------------------- 3
    th = arm["theorem1"]
    w(["### 3. Theorem 1's conditions and the linearised loop", ""])
    w(
        [
            f"Theorem 1 asks k_v > k_p > 0, k_v > m2/2, γ_i > c_i. The OCR loses the definitions of m2 and of c_i (eq. 18). Here "
            f"m2 is read as the upper bound of the inertia, max_q λ_max(M(q) + J) = {fmt_compact(th['inertia_bound_m2'])} kg·m², and "
            f"c0 ≥ {fmt_compact(th['c0_lower_bound'])} N·m as in section 1 (without the model term γ0 = 1 is below it). K2_min is "
            f"the smallest K2 for which the sampled linearised loop is stable; the slowest mode is the eigenvalue closest to "
            f"the imaginary axis.",
            "",
        ]
    )
    w(
        _table(
            [
                "gain set",
                "kp",
                "kv",
                "α = kp/kv (1/s)",
                "K2",
                "kv > kp > 0",
                "kv > m2/2",
                "max Re λ (1/s)",
                "rate at h (1/s)",
                "slowest mode (1/s)",
                "K2_min",
            ],
            [
                [
                    r["name"],
                    r["kp"],
                    r["kv"],
                    r["alpha"],
                    r["K2"],
                    r["kv_gt_kp"],
                    r["kv_gt_m2_half"],
                    r["max_re_continuous"],
                    r["sampled_rate"],
                    r["slowest_real"],
                    r["K2_min"],
                ]
                for r in th["rows"]
            ],
        )
    )
    w(["", "Eigenvalues of the continuous linearised loop (one of each conjugate pair):", ""])
    for r in th["rows"]:
        w(
            [
                f"- {r['name']}: "
                + ", ".join(
                    f"{a:g} {'+' if b >= 0 else '−'} {abs(b):g}j" if b else f"{a:g}" for a, b in r["eigenvalues"]
                )
            ]
        )
    r_bad = _row(th["rows"], name="kv > kp, K2 = 10")
    r_fix = _row(th["rows"], name="kv > kp, K2 = 100")
    r_small = _row(th["rows"], name="kv > kp, small kp")
    ratio = th["K2_min_over_kv"]
    w(
        [
            "",
            f"The FMU defaults violate k_v > k_p (10 < 100), yet the loop is stable: the conditions are sufficient, not "
            f"necessary. **Taken as raw SI numbers, k_v > k_p conflicts with stability for these inertias at the default "
            f"fast-mode damping.** k_p and k_v have different units (N·m/rad and N·m·s/rad), so the inequality only says "
            f"α = k_p/k_v < 1 1/s. A link-velocity gain needs K2 ≳ {fmt_compact(min(ratio), 2)}·k_v here (K2_min/k_v = "
            f"{' / '.join(fmt_compact(x, 3) for x in ratio)} for k_v = 10 / 50 / 110), so at K2 = 10 the loop is unstable for every "
            f"k_v above {fmt_compact(th['kv_max_at_K2_10'])}. With k_p = 100, Theorem 1 asks k_v > 100: at k_v = 110 the rate is "
            f"{fmt_compact(r_bad['sampled_rate'])} 1/s. Raising K2 to 100 stabilises it, but then the slowest mode is "
            f"{fmt_compact(r_fix['slowest_real'])} 1/s ≈ −α, a time constant above 1 s on a 2 s task. Keeping K2 = 10 and k_v > k_p "
            f"forces k_p < k_v < {fmt_compact(th['kv_max_at_K2_10'])}, as in the small-kp row (slowest mode "
            f"{fmt_compact(r_small['slowest_real'])} 1/s). That is a weak position loop against the ≈ {fmt_compact(th['c0_lower_bound'])} N·m "
            f"of gravity and inertia torque on this path. The stability map `arm_stability_map.png` shows the edge "
            f"K2 ≈ {fmt_compact(min(ratio), 2)} k_v, the line k_v = k_p, and a second edge at small k_v where K2 becomes too large "
            f"(for the defaults' k_v = 10 the sampled loop is stable for K2 from {fmt_compact(_row(th['rows'], name='FMU defaults')['K2_min'])} "
            f"to {fmt_compact(th['K2_max_at_defaults'])}: the default K2 = 10 sits just above the lower edge). With the model-based term and an exact nominal model, what "
            f"is left for the switching term is the elastic terms η + O(ε), which the paper bounds without a formula; "
            f"γ0 = 1 then works (section 1).",
            "",
        ]
    )

    # ---------------------------------------------------------------- 4
    w(["### 4. Single link (FlexibleJointController, mode SlidingMode)", ""])
    w(
        [
            f"Plant FlexibleJointPlant with its defaults (J_m = 0.00143, J_l = 0.00173 kg·m², K = 10.658 N·m/rad, no damping, "
            f"horizontal), θ_ref = {A1:g}(1 − cos πt) rad with ω_ref analytic, 2 s, h = {H * 1e3:g} ms, coupled by "
            f"`flexjoint.ClosedLoop`. Gains are the SlidingMode defaults kp_s = 2, kv_s = 0.1, γ0 = 0.05, K2 = 0.1 unless a row "
            f"says otherwise.",
            "",
        ]
    )
    body = []
    for r in link["sgn_vs_layer"]["rows"]:
        if r["diverged"]:
            body.append([r["phi"], _outcome(r), "", "", "", "", "", "", r["linear_sampled_rate"]])
        else:
            body.append(
                [
                    r["phi"],
                    r["chattering_rms"],
                    r["hf_fft_rms"],
                    r["hf_peak_hz"],
                    r["s_rms"],
                    r["e_rms"],
                    r["e_max"],
                    r["tau_max"],
                    r["linear_sampled_rate"],
                ]
            )
    w(
        _table(
            [
                "φ (rad/s)",
                "chattering rms (N·m)",
                f"> {F_CUT:g} Hz rms (N·m)",
                "peak (Hz)",
                "s rms (rad/s)",
                "e rms (rad)",
                "e max (rad)",
                "max τ (N·m)",
                "linear rate (1/s)",
            ],
            body,
        )
    )
    w([""])
    w(
        _table(
            [
                "stiffness (N·m/rad)",
                "φ",
                "K2",
                "outcome",
                "chattering rms (N·m)",
                "e max (rad)",
                "linear max Re λ (1/s)",
                "linear rate (1/s)",
            ],
            [
                [
                    r["stiffness"],
                    r["phi"],
                    r["K2"],
                    _outcome(r),
                    r.get("chattering_rms"),
                    r.get("e_max"),
                    r["linear_max_re"],
                    r["linear_sampled_rate"],
                ]
                for r in link["fast_mode_damping"]["rows"]
            ],
        )
    )
    ug = link["undamped_growth"]
    w(
        [
            "",
            f"Undamped growth (K2 = 0, γ = 0, holding θ = 0 from a 1e-7 rad deflection): measured {fmt_compact(ug['measured_rate'])} 1/s "
            f"in the FMU run, predicted {fmt_compact(ug['predicted_sampled_rate'])} 1/s (sampled) and "
            f"{fmt_compact(ug['predicted_continuous_rate'])} 1/s (continuous).",
            "",
        ]
    )
    w(
        _table(
            ["stiffness (N·m/rad)", "K2 = 0: max Re λ", "K2 = 0: rate at h", "smallest stable K2"],
            [[s["stiffness"], s["K2_0_max_re"], s["K2_0_sampled_rate"], s["K2_min"]] for s in link["stiffness_sweep"]],
        )
    )
    w([""])
    lt = link["theorem1"]
    w(
        _table(
            [
                "gain set",
                "kp_s",
                "kv_s",
                "α (1/s)",
                "K2",
                "kv > kp > 0",
                "max Re λ (1/s)",
                "rate at h (1/s)",
                "slowest mode (1/s)",
                "K2_min",
            ],
            [
                [
                    r["name"],
                    r["kp"],
                    r["kv"],
                    r["alpha"],
                    r["K2"],
                    r["kv_gt_kp"],
                    r["max_re_continuous"],
                    r["sampled_rate"],
                    r["slowest_real"],
                    r["K2_min"],
                ]
                for r in lt["rows"]
            ],
        )
    )
    lrows = link["sgn_vs_layer"]["rows"]
    w(
        [
            "",
            f"The single link shows the same things. sgn chatters ({fmt_compact(f['link_chattering_sgn'])} N·m rms against "
            f"{fmt_compact(f['link_chattering_layer'])} N·m with φ = {LINK_LAYER:g} rad/s), again as a limit cycle on the elastic "
            f"joint (main line {fmt_compact(_get(lrows, 'hf_peak_hz', phi=0.0))} Hz; the shaft resonance of the plant is 18.6 Hz), "
            f"and the thin layers (φ ≤ 0.2) are linearly unstable and chatter as well. K2 = 0 diverges "
            f"({'all' if f['link_K2_0_all_diverged'] else 'NOT all'} K2 = 0 runs) at the paper's stiffness and at 1000 N·m/rad. "
            f"The K2 needed does not fall with stiffness: the Routh bound K2 > kv_s·J_m/(J_m + J_l) = "
            f"{fmt_compact(lt['routh_K2_min'])} against the computed {fmt_compact(link['stiffness_sweep'][0]['K2_min'])}. The defaults "
            f"(kv_s = 0.1 < kp_s = 2) violate k_v > k_p. Taking k_v > k_p as SI numbers (kp_s = 2, kv_s = 2.5) is unstable at the "
            f"default K2 = 0.1 (which damps kv_s only up to {fmt_compact(lt['kv_max_at_default_K2'])}) and slow once K2 is raised "
            f"(slowest mode {fmt_compact(_row(lt['rows'], name='kv > kp, K2 = 1.5')['slowest_real'])} 1/s ≈ −α).",
            "",
        ]
    )
    w(
        [
            "Plots: " + ", ".join(f"`{p}`" for p in plots) + ".",
            "",
            f"Run time of the study: {res['runtime_s']:.1f} s.",
            "",
        ]
    )
    return "\n".join(lines)


def run(out_dir: str | Path = RESULTS / "sliding_study", quick: bool = False) -> dict:
    """Runs the study and writes sliding_study.md, sliding_study.json and the plots into out_dir."""
    start = time.perf_counter()
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    figures: dict = {}
    arm = study_arm(quick, figures)
    link = study_link(quick, figures)
    res = {
        "task": {
            "arm2": {"q0": list(HANGING), "amplitude": list(A2), "omega": math.pi},
            "single_link": {"amplitude": A1, "omega": math.pi},
            "horizon_s": HORIZON,
            "h_s": H,
        },
        "chattering_definition": f"rms of tau - centred moving average over {WINDOW:g} s (odd sample count), over samples "
        f"where the window fits; hf_fft_rms: rms of the spectrum above {F_CUT:g} Hz",
        "quick": quick,
        "arm2": arm,
        "single_link": link,
    }
    res["findings"] = findings(arm, link)
    plots = _plots(out_dir, figures)
    res["plots"] = plots
    res["runtime_s"] = time.perf_counter() - start
    (out_dir / "sliding_study.md").write_text(report_text(res, plots))
    (out_dir / "sliding_study.json").write_text(json.dumps(res, indent=1, default=json_default))
    return res


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m flexjoint.sliding_study", description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default=str(RESULTS / "sliding_study"), help="output folder")
    parser.add_argument("--quick", action="store_true", help="fewer runs (for tests)")
    args = parser.parse_args(argv)
    res = run(args.out, quick=args.quick)
    print(
        f"wrote {args.out}/sliding_study.md, sliding_study.json and {len(res['plots'])} plots in {res['runtime_s']:.1f} s"
    )
    for k, v in res["findings"].items():
        print(f"  {k}: {v}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
