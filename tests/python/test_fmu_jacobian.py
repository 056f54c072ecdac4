"""The plant matrices of the stability analyses come from the plant FMUs' own Jacobians
(fmi2GetDirectionalDerivative, flexjoint.jacobian); here they are checked against matrices written
out by hand from docs/model.md §1 and §4, which stay only as this oracle."""

from __future__ import annotations

import math

import numpy as np
import pytest

from flexjoint import paper2, stability
from flexjoint.paper import PLANT

CASES = [
    ("horizontal", {}, 0.0),
    ("damped", {"C": 0.01}, 0.0),
    ("gravity at 0.3 rad", {"m_link": 0.5}, 0.3),
    ("gravity at 1 rad, heavy", {"m_link": 1.0, "C": 0.005}, 1.0),
    ("soft joint", {"K": 8.5, "J_m": 0.0013}, -0.7),
]


def _close(a, b, rel=1e-12):
    scale = max(1.0, float(np.abs(b).max()))
    return float(np.abs(a - b).max()) <= rel * scale


@pytest.mark.parametrize("label,plant,theta", CASES, ids=[c[0] for c in CASES])
def test_single_link_jacobian_from_the_fmu_equals_the_closed_form(label, plant, theta):
    a, b = stability.plant_matrices(plant, theta)
    a0, b0 = stability.plant_matrices_closed_form(plant, theta)
    assert a.shape == (4, 4) and b.shape == (4, 1)
    assert _close(a, a0) and _close(b, b0), (
        f"{label}: max |ΔA| {np.abs(a - a0).max():.3g}, |ΔB| {np.abs(b - b0).max():.3g}"
    )
    print(f"{label}: max |ΔA| = {np.abs(a - a0).max():.2e}, max |ΔB| = {np.abs(b - b0).max():.2e}")


def _arm_closed_form(arm: paper2.Arm):
    """A, B of the arm at its equilibrium y0 (dq = dθ = 0, M(q)q'' = −g(q) − K(q − θ) = 0):
    there the Coriolis terms and the derivative of M(q)⁻¹ drop out."""
    y0 = arm.equilibrium()
    q = y0[0:2]
    (m1, m2), (lc1, lc2), l1, g = arm.m, arm.lc, arm.l1, arm.g
    s1, s12 = math.sin(q[0]), math.sin(q[0] + q[1])
    dg = np.array(
        [
            [-(m1 * lc1 + m2 * l1) * g * s1 - m2 * lc2 * g * s12, -m2 * lc2 * g * s12],
            [-m2 * lc2 * g * s12, -m2 * lc2 * g * s12],
        ]
    )
    k, j = np.diag(arm.K), np.diag(arm.J)
    minv = np.linalg.inv(arm.M(q))
    a = np.zeros((8, 8))
    a[0:2, 2:4] = np.eye(2)
    a[2:4, 0:2] = minv @ (-dg - k)
    a[2:4, 4:6] = minv @ k
    a[4:6, 6:8] = np.eye(2)
    a[6:8, 0:2] = np.linalg.solve(j, k)
    a[6:8, 4:6] = -np.linalg.solve(j, k)
    b = np.zeros((8, 2))
    b[6:8, :] = np.linalg.inv(j)
    return a, b


@pytest.mark.parametrize(
    "arm",
    [paper2.Arm(), paper2.Arm(K=(300.0, 300.0)), paper2.Arm(m=(1.5, 0.7))],
    ids=["default", "soft joints", "other masses"],
)
def test_arm_jacobian_from_the_fmu_equals_the_closed_form(arm):
    a, b = paper2.arm_plant(arm)
    a0, b0 = _arm_closed_form(arm)
    assert _close(a, a0, 1e-11) and _close(b, b0, 1e-11), f"max |ΔA| {np.abs(a - a0).max():.3g}"
    # and the study's former finite differences of its own model agree to their accuracy
    y0 = arm.equilibrium()
    fd = paper2.jacobian(lambda y: arm.f(y, np.zeros(2)), y0)
    assert _close(a, fd, 1e-6)
    print(
        f"arm {arm.K}: max |ΔA| vs closed form {np.abs(a - a0).max():.2e}, "
        f"vs finite differences {np.abs(a - fd).max():.2e}"
    )


def test_link_study_uses_the_plant_fmu():
    link = paper2.Link(G=0.8)
    a, b = paper2.link_plant(link)
    a0, b0 = stability.plant_matrices_closed_form({"m_link": 0.8 / (9.81 * 0.25)}, 0.0)
    assert _close(a, a0) and _close(b, b0)


def test_unknown_parameter_is_refused_with_its_name():
    from flexjoint.jacobian import plant_jacobian

    with pytest.raises(KeyError, match="no_such_thing"):
        plant_jacobian(stability.PLANT_FMU).linear({"no_such_thing": 1.0, **PLANT})
