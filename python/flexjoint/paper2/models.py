"""Paper 2's own model of the plants and laws (docs/model.md §1, §2, §4), used for the
linearisation (linear.py); the simulations themselves run through the FMUs."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..arm2 import HANGING
from ..paper import PLANT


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


def switch(s, phi):
    """The switching function: sgn(s) for φ = 0, else the saturation s/φ clipped to ±1 (the boundary layer)."""
    return np.clip(s / phi, -1.0, 1.0) if phi > 0 else np.sign(s)


def arm_law(gains: dict, y, q_ref, dq_ref, ddq_ref, model_based: bool = False, nominal: Arm | None = None):
    """Paper 2 eqs. 3–8 (+ eq. 22): the law of FlexibleJointArm2Controller."""
    kp, kv = gains["kp"], gains["kv"]
    q, dq, dth = y[0:2], y[2:4], y[6:8]
    e, de = q_ref - q, dq_ref - dq
    alpha = kp / kv
    n1 = np.abs(e).sum() + np.abs(de).sum()
    rho = gains.get("gamma0", 0.0) + gains.get("gamma1", 0.0) * n1 + gains.get("gamma2", 0.0) * n1**2
    u = kp * e + kv * de + switch(alpha * e + de, gains.get("phi", 0.0)) * rho
    if model_based:
        p = nominal or Arm()
        u = u + (p.M(q) + np.diag(p.J)) @ (ddq_ref + alpha * de) + p.C(q, dq) @ (dq_ref + alpha * e) + p.gravity(q)
    return u - gains.get("K2", 0.0) * (dth - dq)


@dataclass(frozen=True)
class Link:
    """Paper 1's single link (docs/model.md §1), FlexibleJointPlant's defaults."""

    J_m: float = PLANT["J_m"]
    J_l: float = PLANT["J_l"]
    K: float = PLANT["K"]
    C: float = PLANT["C"]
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
        [kp * e + kv * de + float(switch(s, gains.get("phi", 0.0))) * rho - gains.get("K2", 0.0) * (y[3] - y[1])]
    )
