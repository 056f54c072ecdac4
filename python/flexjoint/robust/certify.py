"""Stability of a gain set certified over the whole uncertainty box (docs/certificate.md).

The study's linear verdict (linear.py) is about one plant: ρ(M(p)) < 1 for the loop sampled at h,
linearised at its equilibrium. This module decides it for every plant p of the box at once, by
branch and bound over sub-boxes (cells):

- at the centre c of a cell, the loop matrix M_c = M(c) is the study's (the FMU's Jacobian);
- over the cell, ``LoopFamily.enclose`` bounds |M(p) − M_c| entry by entry (``dM``): interval
  arithmetic on the plant's closed-form Jacobian (docs/model.md §1, checked against the FMU's at
  every centre), the zero-order hold's exponential bounded through Van Loan's integral, the law's
  linearisation over the cell's range of equilibria;
- ``spectral_radius_bound(M_c, dM)`` is an upper bound of ρ(M) for every M with |M − M_c| ≤ dM:
  with M_c = V Λ V⁻¹, ρ(M) ≤ ρ(|V⁻¹ M V|) ≤ ρ(|Λ| + |V⁻¹| dM |V|) (Perron–Frobenius), evaluated
  with every rounding error bounded;
- a cell whose bound is < 1 is certified; a cell whose centre has ρ ≥ 1 gives a counterexample;
  any other cell is halved along the parameter that moves the bound most, until a budget of cells
  is spent. What is left is open.

Verdicts: ``certified`` (every cell certified: ρ < 1 on the whole box), ``counterexample`` (a plant
of the box with ρ ≥ 1, its parameters given), ``undecided`` (the open cells' share of the box
volume is reported).
"""

from __future__ import annotations

import functools
import itertools
import math
import time
from collections import deque
from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import expm

from ..paper import NDC, PLANT, PPI
from ..stability import bordered, plant_matrices
from . import linear
from .interval import Dual, Interval, tanh

EPS = np.finfo(float).eps
# The assumed accuracy of the centre's loop matrix (the FMU's Jacobian, scipy's expm): every entry
# within CENTRE_SLACK × max |M_c| of the exact one. Both are accurate to a few ulps of the largest
# entry here (the matrices are 5 × 5 with ||Z|| < 10); the slack is some 10⁴ times that.
CENTRE_SLACK = 1e-12
METHOD = "branch-and-bound over sub-boxes; entrywise enclosure of the sampled loop matrix; Perron bound of ρ"


# ---- the bound ------------------------------------------------------------------------------------


def _gamma(k: int) -> float:
    """γ_k = k·u/(1 − k·u) with u = eps (a generous unit: doubles round to eps/2)."""
    return k * EPS / (1.0 - k * EPS)


def perron_upper(n_mat: np.ndarray) -> float:
    """An upper bound of the spectral radius of a non-negative matrix (Collatz–Wielandt: for every
    x > 0, ρ(N) ≤ max_i (N x)_i / x_i), rounding errors included."""
    n = n_mat.shape[0]
    if not np.all(np.isfinite(n_mat)):
        return math.inf
    # x: the Perron vector of N + δ𝟙𝟙ᵀ, which is positive, so that no tiny component of x
    # divides a coupling of N (the bound is then at most ρ(N + δ𝟙𝟙ᵀ) ≤ ρ(N) + nδ)
    delta = 1e-10 * max(float(n_mat.max()), 1e-300)
    lam, vec = np.linalg.eig(n_mat + delta)
    x = np.abs(vec[:, int(np.argmax(np.abs(lam)))])
    x = np.maximum(x, 1e-300)
    ratio = float(np.max((n_mat @ x) / x))
    return ratio * (1.0 + _gamma(n + 2))


@dataclass(frozen=True)
class Eigenbasis:
    """What ``spectral_radius_bound`` needs of mc alone: V, W = fl(V⁻¹), |W|, |V|, |mc|, the
    rounding unit g, q = ||(I − W V)||_∞ bounded, and W mc V (see there); one per matrix, however
    many bounds are taken about it."""

    v: np.ndarray
    w: np.ndarray
    aw: np.ndarray
    av: np.ndarray
    amc: np.ndarray
    g: float
    q: float
    centre: np.ndarray


def eigenbasis(mc: np.ndarray) -> Eigenbasis | None:
    """mc's basis for ``spectral_radius_bound``, or None where its eigenvectors are too
    ill-conditioned to give a bound."""
    n = mc.shape[0]
    try:
        _, v = np.linalg.eig(mc)
        w = np.linalg.inv(v)
    except np.linalg.LinAlgError:
        return None
    aw, av, amc = np.abs(w), np.abs(v), np.abs(mc)
    g = _gamma(8 * n + 8)
    e = np.abs(w @ v - np.eye(n)) + g * (aw @ av)
    q = float(np.max(e.sum(axis=1))) * (1.0 + g)
    if not q < 0.5:
        return None
    return Eigenbasis(v, w, aw, av, amc, g, q, w @ mc @ v)


def spectral_radius_bound(mc: np.ndarray, dm: np.ndarray, directions=(), basis: Eigenbasis | None = None) -> float:
    """An upper bound of ρ(M) for every real M = mc + Σ_k t_k J_k + R with t_k ∈ [−1, 1] and
    |R| ≤ dm entrywise (``directions`` the J_k; none: the box |M − mc| ≤ dm); math.inf if the
    eigenvectors of mc are too ill-conditioned to give one.

    With V the computed eigenvectors of mc and W its computed inverse, E = W V − I:
    V⁻¹ = (I + E)⁻¹ W, so |V⁻¹ M V| ≤ (I − |E|)⁻¹ |W M V| and
    |W M V| ≤ max over the vertices t ∈ {−1, 1}^k of |W (mc + Σ t_k J_k) V| + |W| dm |V|
    (each entry of W (mc + Σ t_k J_k) V is affine in t, so its modulus, convex, is largest at a
    vertex); (I − X)⁻¹ ≤ I + q/(1 − q)·𝟙𝟙ᵀ for X ≥ 0 with q = ||X||_∞ < 1. The Perron root is
    monotone in the entries of a non-negative matrix, and ρ(M) ≤ ρ(|V⁻¹ M V|). Every floating-point
    product is bounded by the standard |fl(AB) − AB| ≤ γ_k |A||B| (a generous k for complex
    arithmetic). The directions keep what an entrywise box loses: how the entries move together.

    With ``basis`` (mc's ``eigenbasis``, taken once for several bounds about the same mc) the
    decomposition is not repeated."""
    n = mc.shape[0]
    basis = basis if basis is not None else eigenbasis(mc)
    if basis is None:
        return math.inf
    v, w, aw, av, amc, g, q, centre = (basis.v, basis.w, basis.aw, basis.av, basis.amc, basis.g, basis.q, basis.centre)
    if len(directions):
        js = np.asarray(directions, dtype=float)
        k = js.shape[0]
        d = w @ js @ v  # (k, n, n): V⁻¹-coordinates of each direction
        if k <= 12:
            vertices = np.array(list(itertools.product((-1.0, 1.0), repeat=k)))
            linear_part = np.max(np.abs(centre[None] + np.tensordot(vertices, d, axes=1)), axis=0)
        else:  # too many vertices: the triangle inequality
            linear_part = np.abs(centre) + np.abs(d).sum(axis=0)
        rounding = 2.0 * g * (aw @ (amc + np.abs(js).sum(axis=0)) @ av) + (k + 1) * g * (
            np.abs(centre) + np.abs(d).sum(axis=0)
        )
    else:
        linear_part, rounding = np.abs(centre), 2.0 * g * (aw @ amc @ av)
    core = linear_part + rounding + (aw @ dm @ av) * (1.0 + g)
    inverse = np.eye(n) + q / (1.0 - q) * (1.0 + g)
    return perron_upper((inverse @ core) * (1.0 + g))


def _upper_blocks(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """[[a, b_i], [0, a]] for each b_i of a stack (k, n, n), a square (n, n)."""
    k, n, _ = b.shape
    out = np.zeros((k, 2 * n, 2 * n))
    out[:, :n, :n] = out[:, n:, n:] = a
    out[:, :n, n:] = b
    return out


def expm_deviation(z_c: np.ndarray, d: np.ndarray, u: np.ndarray) -> np.ndarray:
    """An entrywise bound of |e^Z − e^{Z_c}| for every Z with |Z − Z_c| ≤ d and |Z| ≤ u (u ≥ |Z_c|)."""
    return expm_enclosure(z_c, d, u)[2]


def expm_enclosure(z_c: np.ndarray, d: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(C, ε, Δ): C a computed e^{Z_c} with |C − e^{Z_c}| ≤ ε, and |e^Z − e^{Z_c}| ≤ Δ for every Z with
    |Z − Z_c| ≤ d and |Z| ≤ u (u ≥ |Z_c|), all entrywise; so |e^Z − C| ≤ Δ + ε.

    With N = 2^s such that ||u||/N ≤ 1/4: at the base step, e^{Z/N} − e^{Z_c/N} =
    ∫₀¹ e^{(1−t)Z/N} (Z − Z_c)/N e^{tZ_c/N} dt, bounded by ∫₀¹ e^{(1−t)u/N} d/N e^{tu/N} dt, the
    upper-right block of exp([[u, d], [0, u]]/N) (Van Loan 1978). Then squaring s times:
    with T_k = e^{kZ_c/N} and C_k its computed value, |C_k − T_k| ≤ ε_k and Δ_k ≥ |e^{kZ/N} − T_k|,
    e^{2kZ/N} − T_{2k} = (e^{kZ/N} − T_k) e^{kZ/N} + T_k (e^{kZ/N} − T_k) gives
    Δ_{2k} ≤ Δ_k (|T_k| + Δ_k) + |T_k| Δ_k, with |T_k| ≤ |C_k| + ε_k, and C_{2k} = fl(C_k C_k) gives
    ε_{2k} ≤ ε_k |C_k| + (|C_k| + ε_k) ε_k + γ |C_k|². Unlike e^u (for the whole step), which grows
    as the exponential of |Z|, this follows the centre's own, oscillating powers.

    Assumed, not proven: scipy's expm of the base step (||·|| ≤ 1/4) accurate to 10⁻¹² of its
    largest entry, and of the Van Loan block (non-negative) to a relative 10⁻¹⁰ (docs/certificate.md)."""
    c, eps, delta = expm_enclosures(z_c[None], d[None], u[None])
    return c[0], eps[0], delta[0]


def expm_enclosures(z_c: np.ndarray, d: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``expm_enclosure`` of each matrix of a stack (k, n, n), in one pass of numpy calls: the
    same operations on each matrix, so the same bits as k calls (a cell's directions are one
    stack; one call each cost more in numpy's per-call overhead than in arithmetic). Each matrix
    keeps its own number of squarings s: matrix i is squared only while i's s is not reached."""
    k, n, _ = z_c.shape
    norm = u.sum(axis=2).max(axis=1)
    s = np.array([max(0, math.ceil(math.log2(x / 0.25))) if x > 0.0 else 0 for x in norm.tolist()])
    scale = np.ldexp(1.0, -s)[:, None, None]  # 2^-s, exact
    block = np.zeros((k, 2 * n, 2 * n))
    block[:, :n, :n] = block[:, n:, n:] = u * scale
    block[:, :n, n:] = d * scale
    delta = expm(block)[:, :n, n:] * (1.0 + 1e-10) + 1e-300
    c = expm(z_c * scale)
    eps = np.broadcast_to(1e-12 * np.abs(c).max(axis=(1, 2))[:, None, None], c.shape).copy()
    g = 1.0 + 2.0 * _gamma(4 * n)  # fl(AB) ≥ (1 − γ)AB for AB ≥ 0: (1 + 2γ)(1 − γ) ≥ 1
    for step in range(int(s.max(initial=0))):
        i = np.flatnonzero(s > step)  # the matrices still to square
        ci, ei, di = c[i], eps[i], delta[i]
        ac = np.abs(ci)
        t_abs = ac + ei
        delta[i] = (di @ (t_abs + di) + t_abs @ di) * g
        eps[i] = (ei @ ac + (ac + ei) @ ei + _gamma(n) * (ac @ ac)) * g
        c[i] = ci @ ci
    return c, eps, delta


# ---- the flexible-joint loop over a box -----------------------------------------------------------


@dataclass(frozen=True)
class Enclosure:
    """Every loop matrix of the cell is mc + Σ_k t_k J_k + R with t_k ∈ [−1, 1], |R| ≤ dm (the J_k:
    ``directions``; none: |M(p) − mc| ≤ dm), or one of ``others``'s; mc is the loop matrix at its
    centre. ``spread``, where given: per uncertain parameter, how far that parameter alone moves the
    entries (for the split)."""

    mc: np.ndarray
    dm: np.ndarray
    directions: tuple = ()
    spread: tuple | None = None
    others: tuple = ()  # the enclosures of the cell's other pieces (where the law jumps), if any

    @functools.cached_property
    def basis(self) -> Eigenbasis | None:
        return eigenbasis(self.mc)

    def bound(self) -> float:
        own = spectral_radius_bound(self.mc, self.dm, self.directions, self.basis)
        return max([own, *(o.bound() for o in self.others)])


class LoopFamily:
    """The study's sampled, linearised loop of one gain set, as a function of the uncertain plant
    parameters (``names``, over [low, high])."""

    def __init__(self, controller: str, gains: dict, uset, theta_eq: float, h: float, velocity_feedback: str):
        self.controller = controller
        self.gains = linear.full_gains(controller, gains)
        self.uset = uset
        self.theta_eq = float(theta_eq)
        self.h = float(h)
        self.vf = velocity_feedback
        self.names = uset.names
        self.low = np.array([p.low for p in uset.parameters], dtype=float)
        self.high = np.array([p.high for p in uset.parameters], dtype=float)
        self.integrator = linear.has_integrator(controller, self.gains)
        self.why_not = self._monotone_equilibrium()
        self._last_loop: tuple | None = None

    @classmethod
    def of_study(cls, controller: str, gains: dict, uset) -> LoopFamily:
        e = uset.experiment
        return cls(controller, gains, uset, e.theta_eq, e.h, e.velocity_feedback)

    def plant(self, x) -> dict:
        return self.uset.plant_parameters(dict(zip(self.names, (float(v) for v in x), strict=True)))

    def loop(self, x) -> tuple[np.ndarray | None, float | None]:
        """(the study's sampled loop matrix, e*) at the plant with these uncertain values. The last
        point's is kept: the branch and bound asks for each cell's centre twice (ρ, then the
        enclosure), and it costs an FMU Jacobian and an exponential."""
        key = tuple(float(v) for v in x)
        if self._last_loop is None or self._last_loop[0] != key:
            _, m, e_star = linear.matrices(self.controller, self.gains, self.plant(x), self.theta_eq, self.h, self.vf)
            self._last_loop = (key, m, e_star)
        _, m, e_star = self._last_loop
        return (None if m is None else m.copy()), e_star

    def rho(self, x) -> float:
        m, _ = self.loop(x)
        return math.inf if m is None else float(np.max(np.abs(np.linalg.eigvals(m))))

    # -- the equilibrium ---------------------------------------------------------------------------

    def _monotone_equilibrium(self) -> str | None:
        """None when e* is monotone in the gravity torque G (so its range over a cell is given by
        the cell's extreme G); else why the method does not apply. For a law without integrator,
        f(e, G) = T(e) − G sin(θ_eq − e) with a non-decreasing T and T(0) = 0 has, for
        0 < θ_eq ≤ π/2 and G > 0, exactly one root in (0, θ_eq) (f(0) < 0 < f(θ_eq), ∂f/∂e ≥
        G cos(θ_eq − e) > 0 there) and none below 0 within (θ_eq − π, 0] (f < 0); the root grows
        with G (∂f/∂G = −sin(θ_eq − e) < 0)."""
        if self.integrator:
            return None
        g = self.gains
        if not (0.0 < self.theta_eq <= math.pi / 2):
            return f"θ_eq = {self.theta_eq:g} outside (0, π/2] for a law without integrator"
        if self.controller == NDC and not g["Kp"] > 0.0:
            return "K_p ≤ 0 without integrator"
        if self.controller == PPI and not g["kvp"] * g["kpp"] > 0.0:
            return "k_vp·k_pp ≤ 0 without integrator"
        if self.controller == linear.SMC and not (
            g["kp_s"] > 0.0
            and g["kv_s"] > 0.0
            and min(g["gamma0"], g["gamma1"], g["gamma2"]) >= 0.0
            and g["phi"] >= 0.0
        ):
            return "a sliding-mode law whose static torque is not monotone (k_p, k_v > 0, γ ≥ 0, φ ≥ 0 needed)"
        return None

    def _e_star(self, big_g: float) -> float:
        # linear.equilibrium_error reads G = m_link·g·d_link/2 only: pass G itself.
        e = linear.equilibrium_error(
            self.controller, self.gains, {"m_link": big_g, "g": 1.0, "d_link": 2.0}, self.theta_eq
        )
        if e is None:
            raise ArithmeticError("no equilibrium")
        return e

    # -- the enclosure -----------------------------------------------------------------------------

    def _duals(self, lo, hi, radius, slot: dict, nv: int) -> dict[str, Dual]:
        """The plant's parameters over the cell as Duals in the normalised variables t ∈ [−1, 1]^nv:
        parameter k is x_k = c_k + r_k t_{slot[k]} (its gradient r_k in its slot)."""
        base = {**PLANT, **dict(self.uset.fixed)}
        p = {k: Dual.constant(v, nv) for k, v in base.items()}
        zero = Interval.point(0.0)
        for k, (name, a, b) in enumerate(zip(self.names, lo, hi, strict=True)):
            grad = [zero] * nv
            if k in slot:
                grad[slot[k]] = Interval.point(float(radius[k]))
            p[name] = Dual(Interval(float(a), float(b)), tuple(grad))
        if self.uset.payload_inertia == "point-mass":
            half = p["d_link"] * 0.5
            p["J_l"] = p["m_link"] * (half * half) + self.uset.J_l0
        p["G"] = p["m_link"] * p["g"] * p["d_link"] * 0.5
        return p

    def _law_parts(self, e: Interval) -> tuple[list[tuple[Interval, list[Interval]]], float]:
        """The law's F row (τ = −F x + gain·q) over the equilibria e, in pieces on which it is
        continuous: [(the piece of e, F over it)], and the integrator's gain. Every e of the
        interval is in a piece whose F holds there."""
        g = self.gains
        f_c, gain, _ = linear.law_matrices(self.controller, g, e.mid, self.vf)
        if self.controller in (NDC, PPI):
            f = [Interval.point(v) for v in f_c]
            if self.controller == NDC and not self.integrator:
                f[3] = g["Kd"] + g["Kn"] * (1.0 + tanh((-g["beta"]) * e.square()))
            return [(e, f)], gain
        # the sliding mode, for e ≥ 0 (s = αe ≥ 0): inside the layer (s ≤ φ), outside it (s > φ)
        # and, for the relay (φ = 0), s = 0, where linear.py takes no switching term. Its
        # linearisation jumps at the layer's edge: the two sides are separate pieces.
        kp, kv, phi, k2 = g["kp_s"], g["kv_s"], g["phi"], g["K2"]
        alpha = Interval.point(kp) / kv
        parts = []

        def rho(x: Interval) -> Interval:
            return g["gamma0"] + g["gamma1"] * x + g["gamma2"] * x.square()

        def drho(x: Interval) -> Interval:
            return g["gamma1"] + 2.0 * g["gamma2"] * x

        if phi > 0.0:
            edge = phi / alpha  # e at the layer's edge, enclosed: e ≤ edge.hi inside, ≥ edge.lo outside
            if e.lo <= edge.hi:
                x = Interval(e.lo, min(e.hi, edge.hi))
                parts.append((x, alpha / phi * rho(x) + alpha * x / phi * drho(x), rho(x) / phi))
            if e.hi >= edge.lo:
                x = Interval(max(e.lo, edge.lo), e.hi)
                parts.append((x, drho(x), Interval.point(0.0)))
        else:
            if e.hi > 0.0:
                parts.append((e, drho(e), Interval.point(0.0)))
            if e.lo <= 0.0:
                parts.append((Interval(e.lo, min(e.hi, 0.0)), Interval.point(0.0), Interval.point(0.0)))
        return [
            (x, [kp + d_e, kv + d_ed - k2, Interval.point(0.0), Interval.point(k2)]) for x, d_e, d_ed in parts
        ], gain

    def enclose(self, lo, hi) -> Enclosure | None:
        """The cell's enclosure, or None where the method does not apply (see why_not).

        A mean-value form: with x = (the uncertain parameters, e*) = x_c + r ⊙ t, t ∈ [−1, 1]^nv,
        e^{Z(x)} − e^{Z(x_c)} = Σ_k t_k ∫₀¹ ∂e^Z/∂t_k (x_c + s r ⊙ t) ds, and each ∂e^Z/∂t_k over
        the cell is the upper-right block of exp([[Z, ∂Z/∂t_k], [0, Z]]) (Van Loan), enclosed by
        expm_enclosure about its value at the centre, E_k. So the loop matrix is
        M_c + Σ_k t_k J_k + R: J_k the centre's first-order change (the directions), R what the
        derivatives vary over the cell and the law's change with e* (docs/certificate.md)."""
        lo, hi = np.asarray(lo, float), np.asarray(hi, float)
        xc = 0.5 * (lo + hi)
        mc, e_c = self.loop(xc)
        if mc is None or self.why_not is not None:
            return None
        # the equilibria over the cell: e* = 0 with an integrator, else [e*(G_lo), e*(G_hi)]
        g_range = (self._dual_free_g(lo, hi)) if not self.integrator else None
        if self.integrator or g_range.hi == 0.0 or self.theta_eq == 0.0:
            e = Interval.point(0.0 if e_c is None else float(e_c))
        else:
            try:
                e_lo = 0.0 if g_range.lo <= 0.0 else self._e_star(g_range.lo)
                e_hi = self._e_star(g_range.hi)
            except ArithmeticError:
                return None
            # brentq's root is within 4 ulps + 1e-15 of the exact one; widen by far more
            e = Interval(max(0.0, e_lo - 1e-12 - 1e-9 * e_lo), min(self.theta_eq, e_hi + 1e-12 + 1e-9 * e_hi))
            if not (e.lo <= e_c <= e.hi):
                raise AssertionError(f"the centre's equilibrium {e_c} is outside the cell's range [{e.lo}, {e.hi}]")
        parts, gain = self._law_parts(e)
        pieces = [self._enclose_piece(lo, hi, xc, mc, e_c, piece, f, gain) for piece, f in parts]
        if len(pieces) > 1:  # the worst piece leads (its spread chooses the split)
            pieces.sort(key=lambda enc: -enc.bound())
        return Enclosure(pieces[0].mc, pieces[0].dm, pieces[0].directions, pieces[0].spread, tuple(pieces[1:]))

    def _enclose_piece(self, lo, hi, xc, mc, e_c, e: Interval, f: list[Interval], gain: float) -> Enclosure:
        """The enclosure over the cell's plants whose equilibrium lies in e, where the law's F is f.
        Its anchor is the centre's plant at the point of e nearest its equilibrium (the centre
        itself when e holds it): any point of the (plant, e*) box serves the mean-value form."""
        e_a = min(max(float(e_c), e.lo), e.hi)
        f_c, _, l_row = linear.law_matrices(self.controller, self.gains, e_a, self.vf)
        if e_a != e_c or not all(fi.lo <= v <= fi.hi for fi, v in zip(f, f_c, strict=True)):
            # the loop matrix at (centre, e_a) with F at the middle of this piece's (the law at e_a
            # itself may be the other side's), assembled as linear.matrices does
            f_c = np.array([fi.mid for fi in f])
            a_c, b_c = plant_matrices(self.plant(xc), self.theta_eq - e_a)
            z = np.zeros((5, 5))
            z[:4, :4], z[:4, 4:] = a_c, b_c
            ez = expm(z * self.h)
            top = ez[:4, :4] - ez[:4, 4:] @ f_c[None, :]
            mc = top if gain == 0.0 else bordered(top, ez[:4, 4:] * gain, self.h * l_row, 1.0)
        e_c = e_a
        # the normalised variables: the parameters of non-zero width, then e* if it moves
        radius = np.maximum(hi - xc, xc - lo) * (1.0 + 4 * EPS)
        slot = {k: i for i, k in enumerate(k for k in range(len(xc)) if radius[k] > 0.0)}
        r_e = max(e.hi - e_c, e_c - e.lo) * (1.0 + 4 * EPS) if e.hi > e.lo else 0.0
        nv = len(slot) + (r_e > 0.0)
        p = self._duals(lo, hi, radius, slot, nv)
        e_grad = [Interval.point(0.0)] * nv
        if r_e > 0.0:
            e_grad[-1] = Interval.point(r_e)
        cq = (self.theta_eq - Dual(e, tuple(e_grad))).cos()
        jl, jm, k, c = p["J_l"], p["J_m"], p["K"], p["C"]
        zero, one = Dual.constant(0.0, nv), Dual.constant(1.0, nv)
        a_rows = [
            [zero, one, zero, zero],
            [-(k + p["G"] * cq) / jl, -(c / jl), k / jl, c / jl],
            [zero, zero, zero, one],
            [k / jm, c / jm, -(k / jm), -(c / jm)],
        ]
        b_col = [zero, zero, zero, one / jm]
        # Z = h [[A, B], [0, 0]] and ∂Z/∂t_k over the cell, as interval matrices (lo, hi)
        z_iv = np.zeros((1 + nv, 2, 5, 5))
        for i in range(4):
            for j, entry in enumerate([*a_rows[i], b_col[i]]):
                scaled = entry * self.h
                z_iv[0, :, i, j] = scaled.value.lo, scaled.value.hi
                for v, gk in enumerate(scaled.grad):
                    z_iv[1 + v, :, i, j] = gk.lo, gk.hi
        z_lo, z_hi = z_iv[0]
        # the centre's plant matrices as linear.matrices takes them (the FMU's Jacobian)
        a_c, b_c = plant_matrices(self.plant(xc), self.theta_eq - e_c)
        z_c = np.zeros((5, 5))
        z_c[:4, :4], z_c[:4, 4:] = a_c * self.h, b_c * self.h
        scale = np.maximum(np.abs(z_lo), np.abs(z_hi))
        if np.any(z_c < z_lo - 1e-12 * scale - 1e-300) or np.any(z_c > z_hi + 1e-12 * scale + 1e-300):
            raise RuntimeError(
                "the plant FMU's Jacobian at the cell centre lies outside the closed-form enclosure "
                "(docs/model.md §1): the FMU and the documented model disagree"
            )
        d_z = np.maximum(np.maximum(z_hi - z_c, z_c - z_lo), 0.0) * (1.0 + 4 * EPS)
        u_z = np.maximum(np.maximum(np.abs(z_lo), np.abs(z_hi)), np.abs(z_c))
        # per variable: E_k (5×5, the derivative of e^Z at the centre) and its spread, all the
        # variables' Van Loan blocks enclosed in one stack
        zk_lo, zk_hi = z_iv[1:, 0], z_iv[1:, 1]
        zk_c = 0.5 * (zk_lo + zk_hi)
        d_k = np.maximum(np.maximum(zk_hi - zk_c, zk_c - zk_lo), 0.0) * (1.0 + 4 * EPS)
        u_k = np.maximum(np.abs(zk_lo), np.abs(zk_hi))
        firsts, rests = [], []
        if nv:
            big, eps, delta = expm_enclosures(
                _upper_blocks(z_c, zk_c), _upper_blocks(d_z, d_k), _upper_blocks(u_z, u_k)
            )
            firsts, rests = list(big[:, :5, 5:]), list((eps + delta)[:, :5, 5:])
        a_fc = np.abs(f_c)
        d_f = np.array([max(fi.hi - fc, fc - fi.lo, 0.0) for fi, fc in zip(f, f_c, strict=True)]) * (1.0 + 4 * EPS)
        n = mc.shape[0]
        g_round = _gamma(8)
        directions, spreads = [], []
        gam_dev = np.zeros(4)  # max |ΔΓ| over the cell
        for e_k, r_k in zip(firsts, rests, strict=True):
            j = np.zeros((n, n))
            r = np.zeros((n, n))
            j[:4, :4] = e_k[:4, :4] - np.outer(e_k[:4, 4], f_c)
            r[:4, :4] = r_k[:4, :4] + np.outer(r_k[:4, 4], a_fc) + g_round * np.outer(np.abs(e_k[:4, 4]), a_fc)
            if n == 5:
                j[:4, 4] = e_k[:4, 4] * gain
                r[:4, 4] = r_k[:4, 4] * abs(gain) + g_round * np.abs(e_k[:4, 4] * gain)
            directions.append(j)
            spreads.append(r)
            gam_dev += np.abs(e_k[:4, 4]) + r_k[:4, 4]
        e_zc = expm(z_c)
        gam_c = np.abs(e_zc[:4, 4]) + CENTRE_SLACK * float(np.abs(e_zc).max())
        law = np.zeros((n, n))
        law[:4, :4] = np.outer((gam_c + gam_dev) * (1.0 + 1e-10), d_f)
        dm = (sum(spreads, np.zeros((n, n))) + law) * (1.0 + 16 * EPS) + CENTRE_SLACK * float(np.abs(mc).max())
        # per uncertain parameter, how much it alone widens the enclosure (e* and the law's change
        # with it belong to the parameters that move the gravity torque)
        spread = []
        for k in range(len(xc)):
            if k not in slot:
                spread.append(None)
                continue
            s_k = np.abs(directions[slot[k]]) + spreads[slot[k]]
            if p["G"].grad[slot[k]].mag() > 0.0:
                s_k = s_k + law + (np.abs(directions[-1]) + spreads[-1] if r_e > 0.0 else 0.0)
            spread.append(s_k)
        return Enclosure(mc, dm, tuple(directions), tuple(spread))

    def _dual_free_g(self, lo, hi) -> Interval:
        """The gravity torque G = m_link·g·d_link/2 over the cell, in interval arithmetic."""
        base = {**PLANT, **dict(self.uset.fixed)}
        p = {k: Interval.point(v) for k, v in base.items()}
        for name, a, b in zip(self.names, lo, hi, strict=True):
            p[name] = Interval(float(a), float(b))
        return p["m_link"] * p["g"] * p["d_link"] * 0.5


# ---- branch and bound -----------------------------------------------------------------------------


@dataclass
class Cell:
    low: np.ndarray
    high: np.ndarray
    depth: int = 0
    status: str = "open"  # certified, open, counterexample
    bound: float = math.inf


@dataclass
class Certificate:
    verdict: str
    cells: list = field(default_factory=list)
    counterexample: dict | None = None
    counterexample_rho: float | None = None
    undecided_volume_fraction: float = 0.0
    evaluated: int = 0
    max_depth: int = 0
    wall_s: float = 0.0
    note: str | None = None


def _volume_fraction(cell: Cell, low: np.ndarray, high: np.ndarray) -> float:
    width = high - low
    frac = np.where(width > 0.0, (cell.high - cell.low) / np.where(width > 0.0, width, 1.0), 1.0)
    return float(np.prod(frac))


def certify(family, max_cells: int = 4000, max_depth: int = 40, extra_points=(), explore: bool = False) -> Certificate:
    """Branch and bound over the family's box (``family.low``, ``family.high``; ``family.rho(x)``,
    ``family.enclose(lo, hi)``). Breadth first, so that a budget that runs out leaves the coarsest
    cells open. ``extra_points`` (the nominal plant) and the box's corners are checked for ρ ≥ 1
    first. The search stops at the first counterexample, unless ``explore``: then it maps the whole
    box (cells whose centre has ρ ≥ 1 are marked and not split) and reports the first one found."""
    t0 = time.perf_counter()
    low, high = np.asarray(family.low, float), np.asarray(family.high, float)
    d = len(low)
    found = None
    for x in [*extra_points, *(np.where(np.array(bits), high, low) for bits in np.ndindex(*(2,) * d))]:
        r = family.rho(x)
        if not r < 1.0:
            found = (np.asarray(x, float), r)
            if not explore:
                return _counterexample(family, x, r, [], 0, 0, t0)
            break
    queue: deque[Cell] = deque([Cell(low.copy(), high.copy())])
    done: list[Cell] = []
    evaluated = deepest = 0
    while queue:
        cell = queue.popleft()
        deepest = max(deepest, cell.depth)
        centre = 0.5 * (cell.low + cell.high)
        r = family.rho(centre)
        evaluated += 1
        if not r < 1.0:
            cell.status = "counterexample"
            if not explore:
                return _counterexample(family, centre, r, [*done, cell, *queue], evaluated, deepest, t0)
            found = found or (centre, r)
            enclosure = None  # split on (it may hold stable plants too), by the widest share
        else:
            enclosure = family.enclose(cell.low, cell.high)
            cell.bound = math.inf if enclosure is None else enclosure.bound()
            if cell.bound < 1.0:
                cell.status = "certified"
                done.append(cell)
                continue
            if enclosure is None:  # the method does not apply here: splitting will not change that
                done.append(cell)
                continue
        if cell.depth >= max_depth or evaluated + len(queue) + 2 > max_cells:
            done.append(cell)
            continue
        k = _split_axis(family, cell, enclosure) if enclosure is not None else _widest_axis(family, cell)
        mid = 0.5 * (cell.low[k] + cell.high[k])
        left_high, right_low = cell.high.copy(), cell.low.copy()
        left_high[k], right_low[k] = mid, mid
        queue.append(Cell(cell.low.copy(), left_high, cell.depth + 1))
        queue.append(Cell(right_low, cell.high.copy(), cell.depth + 1))
    if found is not None:
        return _counterexample(family, found[0], found[1], done, evaluated, deepest, t0)
    open_fraction = sum(_volume_fraction(c, low, high) for c in done if c.status == "open")
    verdict = "certified" if open_fraction == 0.0 else "undecided"
    return Certificate(
        verdict=verdict,
        cells=done,
        undecided_volume_fraction=open_fraction,
        evaluated=evaluated,
        max_depth=deepest,
        wall_s=time.perf_counter() - t0,
        note=getattr(family, "why_not", None),
    )


def _split_axis(family, cell: Cell, enclosure: Enclosure) -> int:
    """The parameter whose range, alone, moves the cell's bound most (ties: the widest share): read
    off the enclosure's per-parameter spread where it has one, else from one enclosure per
    parameter with the others held at the centre."""
    centre = 0.5 * (cell.low + cell.high)
    width = family.high - family.low
    best, best_key = 0, (-math.inf, -math.inf)
    for k in range(len(centre)):
        if cell.high[k] <= cell.low[k]:
            continue
        if enclosure.spread is not None:
            s_k = enclosure.spread[k]
            b = math.inf if s_k is None else spectral_radius_bound(enclosure.mc, s_k, basis=enclosure.basis)
        else:
            lo, hi = centre.copy(), centre.copy()
            lo[k], hi[k] = cell.low[k], cell.high[k]
            one = family.enclose(lo, hi)
            b = math.inf if one is None else one.bound()
        share = (cell.high[k] - cell.low[k]) / width[k] if width[k] > 0 else 0.0
        key = (b if math.isfinite(b) else 1e300, share)
        if key > best_key:
            best, best_key = k, key
    return best


def _widest_axis(family, cell: Cell) -> int:
    width = np.where(family.high > family.low, family.high - family.low, np.inf)
    return int(np.argmax((cell.high - cell.low) / width))


def _counterexample(family, x, r, cells, evaluated, deepest, t0) -> Certificate:
    plant = family.plant(x) if hasattr(family, "plant") else {f"p{i}": float(v) for i, v in enumerate(x)}
    return Certificate(
        verdict="counterexample",
        cells=cells,
        counterexample={k: float(v) for k, v in plant.items()},
        counterexample_rho=float(r),
        undecided_volume_fraction=0.0,
        evaluated=evaluated,
        max_depth=deepest,
        wall_s=time.perf_counter() - t0,
    )


# ---- in the study ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class CertifySpec:
    """One gain set to certify over the study's box (a task: serial or on a Dask worker)."""

    case: int
    gain_set: str
    controller: str
    gains: tuple  # ((name, value), ...), every gain of the mode
    uset: object  # the UncertaintySet
    max_cells: int = 4000


def certify_task(bundle, spec: CertifySpec) -> dict:
    """The record of certificate.json for one gain set; the plant Jacobian from the bundle's FMU."""
    from .evaluation import _fmu_files

    _fmu_files(bundle)  # this process's copy of the FMUs; points the Jacobian at its plant
    family = LoopFamily.of_study(spec.controller, dict(spec.gains), spec.uset)
    nominal = np.array([p.nominal for p in spec.uset.parameters], dtype=float)
    cert = certify(family, max_cells=spec.max_cells, extra_points=[nominal])
    return {
        "case": spec.case,
        "gain_set": spec.gain_set,
        "controller": spec.controller,
        "gains": dict(spec.gains),
        "verdict": cert.verdict,
        "box": {name: [float(a), float(b)] for name, a, b in zip(family.names, family.low, family.high, strict=True)},
        "plant": {
            "fixed": dict(spec.uset.fixed),
            "J_l": "J_l0 + m_link*(d_link/2)^2" if spec.uset.payload_inertia == "point-mass" else "fixed",
            "J_l0": spec.uset.J_l0,
        },
        "loop": {
            "theta_eq": family.theta_eq,
            "h": family.h,
            "velocity_feedback": family.vf,
            "equilibrium": "e* = 0 (integrator)" if family.integrator else "e* from T(e*) = G sin(theta_eq - e*)",
        },
        "experiment": {
            "kind": spec.uset.experiment.kind,
            "amplitude": spec.uset.experiment.amplitude,
            "frequency": spec.uset.experiment.frequency,
            "horizon": spec.uset.experiment.horizon,
        },
        "nominal_plant": family.plant(nominal),
        "counterexample": cert.counterexample,
        "counterexample_rho": cert.counterexample_rho,
        "undecided_volume_fraction": cert.undecided_volume_fraction,
        "method": METHOD,
        "limitation": cert.note,
        "cells_evaluated": cert.evaluated,
        "cells": {
            "certified": sum(c.status == "certified" for c in cert.cells),
            "open": sum(c.status == "open" for c in cert.cells),
            "counterexample": sum(c.status == "counterexample" for c in cert.cells),
        },
        "max_depth": cert.max_depth,
        "wall_s": cert.wall_s,
        "partition": [[c.low.tolist(), c.high.tolist(), c.status] for c in cert.cells],
    }


def verdict_text(record: dict) -> str:
    """A record's verdict in words: "certified", "counterexample, ρ = … at m_link = …, …" or
    "undecided, … % of the box open"."""
    if record["verdict"] == "counterexample":
        plant = ", ".join(f"{k} = {record['counterexample'][k]:.5g}" for k in record["box"])
        return f"counterexample, ρ = {record['counterexample_rho']:.6g} at {plant}"
    if record["verdict"] == "undecided":
        return f"undecided, {100 * record['undecided_volume_fraction']:.3g} % of the box open"
    return record["verdict"]


__all__ = [
    "Certificate",
    "CertifySpec",
    "Enclosure",
    "LoopFamily",
    "certify",
    "certify_task",
    "expm_deviation",
    "expm_enclosure",
    "expm_enclosures",
    "perron_upper",
    "spectral_radius_bound",
    "verdict_text",
]
