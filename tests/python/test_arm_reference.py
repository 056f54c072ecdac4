"""The n-link flexible-joint arm FMUs (dist/FlexibleJointArm2.fmu, dist/FlexibleJointArm3.fmu)
against an independent symbolic reference, through Model Exchange.

What is independent: the reference does not reuse the FMUs' recursive algorithms (articulated-body,
composite-rigid-body, Newton-Euler on planar spatial vectors, dual numbers) or any hand-expanded
formula. Its equations come from sympy.physics.mechanics: Lagrange's equations of the chain built
from ReferenceFrames, Points and RigidBodies (q1 from the horizontal, q_i relative to link i-1, the
centre of mass of link i at lc_i along it, gravity g along -y), with each rotor a body spinning at
theta_i' alone (Spong's assumption, kinetic energy J_i theta_i'^2 / 2), the joint springs as the
potential energy Kj_i (q_i - theta_i)^2 / 2 and the motor torques tau_m_i acting on the rotors.
Its Jacobian is sympy's symbolic one of the residual M(q) a - forcing; the implicit function
theorem gives d(state derivative)/d(state, input) from it with one linear solve.

What is checked, at 24 pseudo-random states and inputs (fixed seed) and non-default values of every
link's m, l, lc, I, J, Kj and of g:
- fmi2GetDerivatives against the reference derivatives, to 1e-10 relative (|error| / max(1, |value|));
- fmi2GetDirectionalDerivative (unknowns: the derivatives; knowns: the states and the tau_m inputs,
  one column at a time) against the reference Jacobian, to 1e-9 relative, element by element;
- the same two through FMI 3.0 for the family FlexibleJointArmN (dist/fmi3/) at the sizes no
  fixed-n FMU has (n = 1, 4, 5), set in Configuration Mode: fmi3GetContinuousStateDerivatives and
  fmi3GetDirectionalDerivative with whole arrays as value references (a seed of n values picks
  one element of a state array), parameters set as arrays.
"""

from __future__ import annotations

import functools
import math

import fmpy
import numpy as np
import pytest
import sympy as sp
import sympy.physics.mechanics as me
from fmpy.fmi2 import fmi2Real
from fmpy.fmi3 import FMU3Model, fmi3Float64

from conftest import DIST_DIR, required_fmu
from helpers import MeInstance

ARMS = [("FlexibleJointArm2", 2), ("FlexibleJointArm3", 3)]
N_POINTS = 24
SEED = 20261224
DERIVATIVE_TOL = 1e-10
JACOBIAN_TOL = 1e-9

# Non-default, deliberately unequal links (the defaults are equal 1 kg, 0.4 m rods); lc < l, and
# I is not m l^2 / 12. The last link's length does not enter the dynamics but is set all the same.
LINKS = {
    "m": (1.35, 0.8, 0.55, 0.43, 0.31),
    "l": (0.47, 0.36, 0.29, 0.26, 0.21),
    "lc": (0.21, 0.17, 0.11, 0.14, 0.09),
    "I": (0.027, 0.0093, 0.0041, 0.0026, 0.0012),
    "J": (0.063, 0.037, 0.022, 0.017, 0.011),
    "Kj": (1250.0, 830.0, 610.0, 540.0, 470.0),
}
G = 9.72


def parameters(n: int) -> dict[str, float]:
    """The FMU's parameter names (m1.., l1.., lc1.., I1.., J1.., Kj1.., g) and their test values."""
    values = {f"{name}{i + 1}": float(per_link[i]) for name, per_link in LINKS.items() for i in range(n)}
    values["g"] = G
    return values


def state_names(n: int) -> list[str]:
    """The ME continuous states, in order: [q1..qn, dq1..dqn, theta1..thetan, dtheta1..dthetan]."""
    return [f"{base}{i + 1}" for base in ("q", "dq", "theta", "dtheta") for i in range(n)]


# --------------------------------------------------------------------------- the symbolic reference


@functools.cache  # = lru_cache(maxsize=None): one derivation per n
def reference(n: int):
    """(f, jac) for the n-link arm, both taking (x, tau, p): x the 4n states in the FMU's order,
    tau the n motor torques, p the parameter values in the order of `parameters(n)`.

    f(x, tau, p) is the state derivative (4n), jac(x, tau, p) its Jacobian with respect to
    (x, tau), 4n x 5n."""
    q = me.dynamicsymbols(f"q1:{n + 1}")
    theta = me.dynamicsymbols(f"theta1:{n + 1}")
    m, length, lc, inertia, J, Kj = (sp.symbols(f"{name}1:{n + 1}", real=True) for name in LINKS)
    g = sp.Symbol("g", real=True)
    tau = sp.symbols(f"tau_m1:{n + 1}", real=True)

    world = me.ReferenceFrame("N")
    origin = me.Point("O")
    origin.set_vel(world, 0)
    bodies, loads = [], []
    frame, joint = world, origin
    for i in range(n):
        link = frame.orientnew(f"A{i + 1}", "Axis", (q[i], frame.z))  # q_i relative to the previous link
        centre = joint.locatenew(f"G{i + 1}", lc[i] * link.x)
        centre.v2pt_theory(joint, world, link)
        body = me.RigidBody(f"link{i + 1}", centre, link, m[i], (me.inertia(link, 0, 0, inertia[i]), centre))
        body.potential_energy = m[i] * g * (centre.pos_from(origin) & world.y)  # gravity along -y
        bodies.append(body)
        # The rotor: its own spin theta_i' only (Spong), driven by the motor torque.
        spin = world.orientnew(f"R{i + 1}", "Axis", (theta[i], world.z))
        bodies.append(me.RigidBody(f"rotor{i + 1}", origin, spin, 0, (me.inertia(spin, 0, 0, J[i]), origin)))
        loads.append((spin, tau[i] * world.z))
        next_joint = joint.locatenew(f"P{i + 2}", length[i] * link.x)
        next_joint.v2pt_theory(joint, world, link)
        frame, joint = link, next_joint
    springs = sum(Kj[i] * (q[i] - theta[i]) ** 2 for i in range(n)) / 2
    lagrangian = me.Lagrangian(world, *bodies) - springs
    method = me.LagrangesMethod(lagrangian, list(q) + list(theta), forcelist=loads, frame=world)
    method.form_lagranges_equations()

    # Plain symbols for the lambdified functions: positions, velocities, accelerations.
    coords = list(q) + list(theta)
    pos = sp.symbols(f"x0:{2 * n}", real=True)
    vel = sp.symbols(f"v0:{2 * n}", real=True)
    acc = sp.symbols(f"a0:{2 * n}", real=True)
    t = me.dynamicsymbols._t
    to_plain = {c.diff(t, 2): a for c, a in zip(coords, acc, strict=True)}
    to_plain |= {c.diff(t): v for c, v in zip(coords, vel, strict=True)}
    to_plain |= {c: s for c, s in zip(coords, pos, strict=True)}
    mass = method.mass_matrix.xreplace(to_plain)  # mass * coords'' = forcing
    forcing = method.forcing.xreplace(to_plain)
    assert not (mass.free_symbols | forcing.free_symbols) & set(acc)

    # The states in the FMU's order: q, dq, theta, dtheta.
    x = list(pos[:n]) + list(vel[:n]) + list(pos[n:]) + list(vel[n:])
    p = [*m, *length, *lc, *inertia, *J, *Kj, g]
    residual = mass * sp.Matrix(acc) - forcing
    d_residual = residual.jacobian(x + list(tau))  # at fixed accelerations a

    args = (x, tau, p)
    mass_f = sp.lambdify(args, mass, modules="numpy", cse=True)
    forcing_f = sp.lambdify(args, forcing, modules="numpy", cse=True)
    d_residual_f = sp.lambdify((*args, acc), d_residual, modules="numpy", cse=True)

    def accelerations(x_, tau_, p_):
        return np.linalg.solve(np.asarray(mass_f(x_, tau_, p_), float), np.ravel(forcing_f(x_, tau_, p_)))

    def f(x_, tau_, p_):
        a = accelerations(x_, tau_, p_)
        return np.concatenate([x_[n : 2 * n], a[:n], x_[3 * n :], a[n:]])

    def jac(x_, tau_, p_):
        a = accelerations(x_, tau_, p_)
        # residual(x, tau, a(x, tau)) = 0, so da/d(x, tau) = -mass^-1 d(residual)/d(x, tau).
        da = -np.linalg.solve(np.asarray(mass_f(x_, tau_, p_), float), np.asarray(d_residual_f(x_, tau_, p_, a), float))
        out = np.zeros((4 * n, 5 * n))
        out[:n, n : 2 * n] = np.eye(n)  # der(q) = dq
        out[2 * n : 3 * n, 3 * n : 4 * n] = np.eye(n)  # der(theta) = dtheta
        out[n : 2 * n] = da[:n]
        out[3 * n : 4 * n] = da[n:]
        return out

    return f, jac


def test_reference_of_one_link_is_the_pendulum_with_an_elastic_joint():
    """A check of the derivation's conventions on the closed form of n = 1."""
    f, jac = reference(1)
    m, length, lc, i_, J, K, g = 1.3, 0.5, 0.2, 0.02, 0.04, 900.0, 9.8
    x = np.array([0.7, -1.1, 0.73, 0.4])
    tau = np.array([1.5])
    dx = f(x, tau, [m, length, lc, i_, J, K, g])
    expected_ddq = (-m * g * lc * math.cos(x[0]) - K * (x[0] - x[2])) / (i_ + m * lc**2)
    expected_ddtheta = (tau[0] + K * (x[0] - x[2])) / J
    np.testing.assert_allclose(dx, [x[1], expected_ddq, x[3], expected_ddtheta], rtol=1e-14)
    d_ddq_dq = (m * g * lc * math.sin(x[0]) - K) / (i_ + m * lc**2)
    np.testing.assert_allclose(jac(x, tau, [m, length, lc, i_, J, K, g])[1], [d_ddq_dq, 0, K / (i_ + m * lc**2), 0, 0])


# --------------------------------------------------------------------------- the FMUs through ME


class ArmMe(MeInstance):
    """An ME instance of the arm FMU at `values` (its fixed parameters), in Continuous-Time Mode."""

    def __init__(self, path, unzip_dir, values):
        super().__init__(path, fixed=values, name="reference", unzip_dir=unzip_dir)
        self.inputs = [self.vr[f"tau_m{i + 1}"] for i in range(self.n // 4)]
        self.read_back = self.get(values)
        self.continuous_time()

    def set_point(self, x, tau):
        self.fmu.setContinuousStates((fmi2Real * self.n)(*x), self.n)
        self.fmu.setReal(self.inputs, list(tau))

    def jacobian(self):
        """d(derivatives)/d(states, tau_m): one fmi2GetDirectionalDerivative per known."""
        knowns = self.states + self.inputs
        return np.column_stack([self.directional(self.derivatives, [k], [1.0]) for k in knowns])


def points(n: int):
    """N_POINTS (x, tau): q in [-pi, pi], velocities in [-2, 2], theta - q in [-0.05, 0.05], tau in [-5, 5]."""
    rng = np.random.default_rng(SEED + n)
    out = []
    for _ in range(N_POINTS):
        q = rng.uniform(-math.pi, math.pi, n)
        dq = rng.uniform(-2.0, 2.0, n)
        theta = q + rng.uniform(-0.05, 0.05, n)
        dtheta = rng.uniform(-2.0, 2.0, n)
        out.append((np.concatenate([q, dq, theta, dtheta]), rng.uniform(-5.0, 5.0, n)))
    return out


@pytest.fixture(scope="module", params=ARMS, ids=[identifier for identifier, _ in ARMS])
def arm(request, tmp_path_factory):
    """(ArmMe at the non-default parameters, n)."""
    identifier, n = request.param
    path = required_fmu(identifier)
    unzip_dir = tmp_path_factory.mktemp(identifier)
    fmpy.extract(str(path), unzipdir=str(unzip_dir))
    instance = ArmMe(path, unzip_dir, parameters(n))
    try:
        assert instance.state_names == state_names(n)
        assert instance.read_back == parameters(n), instance.messages
        yield instance, n
    finally:
        instance.close()


def relative_error(got, expected) -> float:
    return float(np.max(np.abs(got - expected) / np.maximum(1.0, np.abs(expected))))


def compare_at_points(instance, n: int, what: str, tol: float) -> tuple[float, float]:
    """The instance's `what` ("derivatives" or "jacobian": d(derivatives)/d(states, tau_m)) at
    every point of points(n) against the sympy reference, each within `tol` relative; the worst
    relative error and the largest reference entry."""
    f, jac = reference(n)
    expected_of, got_of = (f, instance.state_derivative) if what == "derivatives" else (jac, instance.jacobian)
    p = list(parameters(n).values())
    worst, largest = 0.0, 0.0
    for x, tau in points(n):
        instance.set_point(x, tau)
        got, expected = got_of(), expected_of(x, tau, p)
        err = relative_error(got, expected)
        assert err <= tol, (what, x.tolist(), tau.tolist(), float(np.abs(got - expected).max()))
        worst, largest = max(worst, err), max(largest, float(np.max(np.abs(expected))))
    return worst, largest


def test_derivatives_match_the_symbolic_reference(arm, report):
    instance, n = arm
    worst, largest = compare_at_points(instance, n, "derivatives", DERIVATIVE_TOL)
    report(f"fmi2GetDerivatives vs sympy: worst {worst:.1e} relative at {N_POINTS} points (|der| up to {largest:.0f})")


def test_directional_derivatives_match_the_symbolic_jacobian(arm, report):
    instance, n = arm
    worst, largest = compare_at_points(instance, n, "jacobian", JACOBIAN_TOL)
    report(
        f"fmi2GetDirectionalDerivative vs sympy jacobian: worst {worst:.1e} relative at {N_POINTS} points "
        f"(entries up to {largest:.0f})"
    )


# --------------------------------------------------------------------------- the family through FMI 3.0

FAMILY = "FlexibleJointArmN"
FAMILY_SIZES = [1, 4, 5]  # n = 2 and 3 run bit for bit as the editions above (test_fmi3_family.py)


class FamilyMe:
    """FlexibleJointArmN as an FMI 3.0 ME instance through fmpy's FMU3Model: n set in Configuration
    Mode, the parameters of `parameters(n)` set as arrays, then in Continuous-Time Mode."""

    def __init__(self, path, unzip_dir, n: int):
        md = fmpy.read_model_description(str(path), validate=False)
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.n, self.nx = n, 4 * n
        self.messages: list[str] = []
        self.fmu = FMU3Model(
            guid=md.guid, unzipDirectory=str(unzip_dir), modelIdentifier=FAMILY, instanceName="reference"
        )
        self.fmu.instantiate(loggingOn=True, logMessage=lambda env, status, category, message: self.log(message))
        self.fmu.enterConfigurationMode()
        self.fmu.setUInt64([self.vr["n"]], [n])
        self.fmu.exitConfigurationMode()
        values = parameters(n)
        for name in LINKS:
            array = "K" if name == "Kj" else name
            self.fmu.setFloat64([self.vr[array]], [values[f"{name}{i + 1}"] for i in range(n)])
        self.fmu.setFloat64([self.vr["g"]], [values["g"]])
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        assert not self.fmu.updateDiscreteStates()[0]
        self.fmu.enterContinuousTimeMode()
        self.states = [self.vr[name] for name in ("q", "dq", "theta", "dtheta")]
        self.derivatives = [self.vr[f"der({name})"] for name in ("q", "dq", "theta", "dtheta")]

    def log(self, message: bytes):
        self.messages.append(message.decode())

    def set_point(self, x, tau):
        self.fmu.setContinuousStates((fmi3Float64 * self.nx)(*x), self.nx)
        self.fmu.setFloat64([self.vr["tau_m"]], list(tau))

    def state_derivative(self):
        dx = (fmi3Float64 * self.nx)()
        self.fmu.getContinuousStateDerivatives(dx, self.nx)
        return np.array(dx)

    def jacobian(self):
        """d(derivatives)/d(states, tau_m): one column per element, a unit seed over its array."""
        columns = []
        for known in self.states + [self.vr["tau_m"]]:
            for j in range(self.n):
                seed = [1.0 if k == j else 0.0 for k in range(self.n)]
                columns.append(self.fmu.getDirectionalDerivative(self.derivatives, [known], seed, self.nx))
        return np.column_stack(columns)


@pytest.fixture(scope="module", params=FAMILY_SIZES, ids=[f"n{n}" for n in FAMILY_SIZES])
def family(request, tmp_path_factory):
    """(FamilyMe at the non-default parameters, n)."""
    n = request.param
    path = DIST_DIR / "fmi3" / f"{FAMILY}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} not found (scripts/build-fmus.sh writes it)", pytrace=False)
    unzip_dir = tmp_path_factory.mktemp(f"{FAMILY}-{n}")
    fmpy.extract(str(path), unzipdir=str(unzip_dir))
    instance = FamilyMe(path, unzip_dir, n)
    try:
        got = instance.fmu.getFloat64([instance.vr["m"]], nValues=n)
        assert got == [parameters(n)[f"m{i + 1}"] for i in range(n)], instance.messages
        yield instance, n
    finally:
        instance.fmu.terminate()
        instance.fmu.freeInstance()


def test_the_family_at_other_sizes_has_the_symbolic_derivatives(family, report):
    instance, n = family
    worst_f, _ = compare_at_points(instance, n, "derivatives", DERIVATIVE_TOL)
    worst_jac, _ = compare_at_points(instance, n, "jacobian", JACOBIAN_TOL)
    report(
        f"{FAMILY} at n = {n} vs sympy: derivatives worst {worst_f:.1e}, directional derivatives worst "
        f"{worst_jac:.1e} relative at {N_POINTS} points"
    )
