"""The robust-stability certifier (flexjoint.robust.certify): its bound, its soundness on a loop whose
stability region is known exactly, and its verdicts on the flexible-joint loop through the FMU.

The exact region: the double integrator x'' = u under zero-order hold at h with the sampled PD law
u_k = −k_p x_k − k_d v_k. Its loop matrix is

    M = [[1 − k_p h²/2, h − k_d h²/2], [−k_p h, 1 − k_d h]],  det M = 1 − k_d h + k_p h²/2,
    trace M = 2 − k_d h − k_p h²/2,

and Jury's conditions (|det| < 1, 1 ∓ trace + det > 0) reduce to k_p > 0, k_p h/2 < k_d < 2/h.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from flexjoint.robust import linear
from flexjoint.robust.certify import (
    Enclosure,
    LoopFamily,
    certify,
    expm_deviation,
    perron_upper,
    spectral_radius_bound,
)
from flexjoint.robust.interval import Interval, cos, tanh

H = 0.1


class SampledPD:
    """The family of the module doc over a box of (k_p, k_d)."""

    def __init__(self, low, high):
        self.low, self.high = np.array(low, float), np.array(high, float)

    @staticmethod
    def matrix(x) -> np.ndarray:
        kp, kd = x
        return np.array([[1 - kp * H * H / 2, H - kd * H * H / 2], [-kp * H, 1 - kd * H]])

    def rho(self, x) -> float:
        return float(np.max(np.abs(np.linalg.eigvals(self.matrix(x)))))

    def enclose(self, lo, hi) -> Enclosure:
        c = 0.5 * (np.asarray(lo) + np.asarray(hi))
        r = 0.5 * (np.asarray(hi) - np.asarray(lo))
        # M is affine in (k_p, k_d): |M(p) − M(c)| ≤ |∂M/∂k_p| r_p + |∂M/∂k_d| r_d, rounded up generously
        dm = np.array([[r[0] * H * H / 2, r[1] * H * H / 2], [r[0] * H, r[1] * H]]) * (1 + 1e-12) + 1e-15
        return Enclosure(self.matrix(c), dm)


def exactly_stable(kp: float, kd: float) -> bool:
    return kp > 0.0 and kp * H / 2 < kd < 2.0 / H


def test_the_jury_region_is_the_spectral_radius_region():
    rng = np.random.default_rng(1)
    family = SampledPD([0.0, 0.0], [300.0, 25.0])
    for kp, kd in rng.uniform([0.01, 0.0], [300.0, 25.0], size=(2000, 2)):
        if abs(kd - kp * H / 2) > 1e-6 and abs(kd - 2 / H) > 1e-6:
            assert (family.rho((kp, kd)) < 1.0) == exactly_stable(kp, kd), (kp, kd)


def test_the_bound_holds_for_every_matrix_of_the_enclosure():
    rng = np.random.default_rng(2)
    for _ in range(300):
        n = int(rng.integers(2, 6))
        mc = rng.normal(size=(n, n)) * rng.uniform(0.1, 1.0)
        dm = np.abs(rng.normal(size=(n, n))) * 10.0 ** rng.uniform(-6, -1)
        bound = spectral_radius_bound(mc, dm)
        for _ in range(20):
            m = mc + dm * rng.uniform(-1.0, 1.0, size=(n, n))
            assert np.max(np.abs(np.linalg.eigvals(m))) <= bound
        # and it tends to the centre's radius as the enclosure shrinks (where the eigenvectors are
        # well conditioned; the rounding terms grow with their condition number)
        rho = np.max(np.abs(np.linalg.eigvals(mc)))
        tight = spectral_radius_bound(mc, dm * 0.0)
        assert tight >= rho
        if np.linalg.cond(np.linalg.eig(mc)[1]) < 1e3:
            assert tight == pytest.approx(rho, rel=1e-9)


def test_the_bound_with_directions_holds_and_keeps_what_the_box_loses():
    # M = mc + Σ t_k J_k + R, t ∈ [−1, 1]^k, |R| ≤ dm: every such matrix is below the bound, which
    # is no looser than the box |M − mc| ≤ Σ|J_k| + dm that forgets how the entries move together
    rng = np.random.default_rng(8)
    tighter = 0
    for _ in range(200):
        n, k = int(rng.integers(2, 6)), int(rng.integers(1, 5))
        mc = rng.normal(size=(n, n)) * rng.uniform(0.1, 1.0)
        js = rng.normal(size=(k, n, n)) * 10.0 ** rng.uniform(-4, -1)
        dm = np.abs(rng.normal(size=(n, n))) * 10.0 ** rng.uniform(-8, -3)
        bound = spectral_radius_bound(mc, dm, tuple(js))
        for _ in range(20):
            t = rng.choice([-1.0, 1.0], size=k) if rng.uniform() < 0.5 else rng.uniform(-1, 1, size=k)
            m = mc + np.tensordot(t, js, axes=1) + dm * rng.uniform(-1.0, 1.0, size=(n, n))
            assert np.max(np.abs(np.linalg.eigvals(m))) <= bound
        box = spectral_radius_bound(mc, dm + np.abs(js).sum(axis=0))
        assert bound <= box * (1 + 1e-12)
        tighter += bound < box - 1e-9
    assert tighter > 100


def test_the_exponential_s_enclosure_encloses_the_centre_too():
    from scipy.linalg import expm

    from flexjoint.robust.certify import expm_enclosure

    rng = np.random.default_rng(9)
    for _ in range(50):
        z_c = rng.normal(size=(5, 5)) * rng.uniform(0.1, 3.0)
        d = np.abs(z_c) * 1e-4 + 1e-10
        c, eps, delta = expm_enclosure(z_c, d, np.abs(z_c) + d)
        assert np.all(np.abs(c - expm(z_c)) <= eps + 1e-15 * np.abs(c).max())
        z = z_c + d * rng.uniform(-1.0, 1.0, size=(5, 5))
        assert np.all(np.abs(expm(z) - c) <= delta + eps)


def test_a_stack_of_exponentials_is_enclosed_as_each_alone():
    """expm_enclosures squares each matrix as often as its own norm asks, not the stack's largest:
    the same bits as one matrix at a time, in a stack whose norms need 0 to 6 squarings."""
    from flexjoint.robust.certify import expm_enclosure, expm_enclosures

    rng = np.random.default_rng(4)
    z_c = np.stack([rng.normal(size=(10, 10)) * scale for scale in (0.001, 0.02, 0.3, 1.0, 3.0)])
    d = np.abs(z_c) * 1e-3 + 1e-9
    u = np.abs(z_c) + d
    stacked = expm_enclosures(z_c, d, u)
    for i in range(len(z_c)):
        for whole, alone in zip(stacked, expm_enclosure(z_c[i], d[i], u[i]), strict=True):
            assert np.array_equal(whole[i], alone)
    squarings = [max(0, math.ceil(math.log2(x.sum(axis=1).max() / 0.25))) for x in u]
    assert squarings[0] == 0 and squarings[-1] >= 6


def test_the_exponential_s_deviation_bound_holds_and_follows_the_centre():
    from scipy.linalg import expm

    rng = np.random.default_rng(6)
    for _ in range(100):
        # an oscillator-like Z of norm up to 10 (the loop's h·A is some 7.5 at h = 1 ms)
        w = rng.uniform(0.5, 8.0)
        z_c = np.zeros((5, 5))
        z_c[:4, :4] = rng.normal(size=(4, 4)) * 0.3
        z_c[0, 1], z_c[1, 0], z_c[2, 3], z_c[3, 2] = w, -w, w / 2, -w / 2
        d = np.abs(z_c) * 10.0 ** rng.uniform(-5, -2) + 1e-9
        u = np.abs(z_c) + d
        bound = expm_deviation(z_c, d, u)
        e_c = expm(z_c)
        for _ in range(30):
            z = z_c + d * rng.uniform(-1.0, 1.0, size=(5, 5))
            assert np.all(np.abs(expm(z) - e_c) <= bound)
        # far tighter than the one-step bound ∫ e^{(1−s)U} D e^{sU} ds, whose e^U grows as e^{|Z|}
        one_step = expm(np.block([[u, d], [np.zeros((5, 5)), u]]))[:5, 5:]
        assert bound.max() < one_step.max()


def test_perron_bound_is_an_upper_bound():
    rng = np.random.default_rng(3)
    for _ in range(200):
        n_mat = np.abs(rng.normal(size=(4, 4)))
        assert perron_upper(n_mat) >= np.max(np.abs(np.linalg.eigvals(n_mat)))


def test_intervals_contain_the_exact_values():
    rng = np.random.default_rng(4)
    for _ in range(500):
        a, b = sorted(rng.uniform(-3, 3, 2))
        c, d = sorted(rng.uniform(0.1, 3, 2))
        x, y = Interval(a, b), Interval(c, d)
        for _ in range(5):
            u, v = rng.uniform(a, b), rng.uniform(c, d)
            assert u + v in x + y and u - v in x - y and u * v in x * y and u / v in x / y
            assert u * u in x.square() and math.cos(u) in cos(x) and math.tanh(u) in tanh(x)
    with pytest.raises(ZeroDivisionError):
        Interval(1.0, 2.0) / Interval(-1.0, 1.0)


@pytest.mark.parametrize("cells", [256, 4096])
def test_certified_cells_lie_inside_the_exact_region(cells):
    family = SampledPD([1.0, 0.0], [300.0, 25.0])
    cert = certify(family, max_cells=cells, explore=True)
    assert cert.verdict == "counterexample"  # the box reaches beyond the region
    kp, kd = cert.counterexample["p0"], cert.counterexample["p1"]
    assert not exactly_stable(kp, kd) and family.rho((kp, kd)) >= 1.0
    certified = [c for c in cert.cells if c.status == "certified"]
    assert certified
    for c in certified:  # the region is convex: a cell is inside it when its corners are
        for corner in np.ndindex(2, 2):
            p = np.where(np.array(corner), c.high, c.low)
            assert exactly_stable(*p), (c.low, c.high)
    for c in cert.cells:
        if c.status == "counterexample":
            assert family.rho(0.5 * (c.low + c.high)) >= 1.0


def _certified_area(cells: int) -> float:
    family = SampledPD([1.0, 0.0], [300.0, 25.0])
    cert = certify(family, max_cells=cells, explore=True)
    return sum(float(np.prod(c.high - c.low)) for c in cert.cells if c.status == "certified")


def test_the_certified_set_approaches_the_exact_region():
    # exact area of {1 ≤ k_p ≤ 300, k_p h/2 < k_d < 2/h} inside the box: ∫ (20 − 0.05 k_p) dk_p
    exact = 20.0 * 299.0 - 0.025 * (300.0**2 - 1.0)
    areas = [_certified_area(n) for n in (64, 512, 4096, 16384)]
    assert all(a <= exact for a in areas)
    assert all(a < b for a, b in itertools.pairwise(areas)), areas
    assert areas[-1] >= 0.9 * exact, (areas, exact)  # 94 % at 16 384 cells


def test_a_box_inside_the_region_is_certified():
    cert = certify(SampledPD([50.0, 6.0], [100.0, 15.0]), max_cells=2000)
    assert cert.verdict == "certified" and cert.undecided_volume_fraction == 0.0
    rng = np.random.default_rng(5)
    family = SampledPD([50.0, 6.0], [100.0, 15.0])
    for kp, kd in rng.uniform([50.0, 6.0], [100.0, 15.0], size=(10_000, 2)):
        assert family.rho((kp, kd)) < 1.0


def test_a_budget_too_small_leaves_the_box_undecided():
    # a box inside the region but touching its edge closely: 3 cells cannot certify it
    cert = certify(SampledPD([1.0, 5.1], [100.0, 19.9]), max_cells=3)
    assert cert.verdict == "undecided" and 0.0 < cert.undecided_volume_fraction <= 1.0


# ---- the flexible-joint loop through the plant FMU --------------------------------------------

# The robust gains the study's tuner reaches (README, "Robust gains"; results/robust/tuning.json of
# the reduced study, robust-from-paper): inputs here, the gain sets whose certificates it reports.
ROBUST_PPI = {"kpp": 6.68, "kvp": 0.656, "kvi": 1.63}
ROBUST_NDC = {"Kp": 6.428084729475842, "Ki": 9.360293424793138, "Kd": -0.7244692833167763,
              "Kn": 1.1261296176689326, "beta": -125.8796483283383}  # fmt: skip


@pytest.fixture(scope="module")
def default_set(plant_fmu_path):
    from flexjoint import stability
    from flexjoint.robust import uncertainty

    stability.set_plant_fmu(plant_fmu_path)
    return uncertainty.load()


def _independent_rho(controller: str, gains: dict, plant: dict, theta_eq: float, h: float) -> float:
    """ρ of the sampled loop from docs/model.md §1 written out (not the FMU), for laws with an
    integrator (e* = 0): [[Φ − Γ F, g Γ], [h L, 1]], [Φ Γ] = top rows of exp(h [[A, B], [0, 0]])."""
    from scipy.linalg import expm

    from flexjoint.stability import controller_law, plant_matrices_closed_form

    a, b = plant_matrices_closed_form(plant, theta_eq)
    f, g, l_row = controller_law(controller, gains)
    z = np.zeros((5, 5))
    z[:4, :4], z[:4, 4:] = a * h, b * h
    e = expm(z)
    phi, gam = e[:4, :4], e[:4, 4:]
    m = np.block([[phi - gam @ f[None, :], gam * g], [h * l_row[None, :], np.ones((1, 1))]])
    return float(np.max(np.abs(np.linalg.eigvals(m))))


def _nominal(uset) -> np.ndarray:
    return np.array([p.nominal for p in uset.parameters], dtype=float)


def test_paper_table2_ndc_gets_a_counterexample_and_never_a_certificate(default_set):
    from flexjoint.paper import NDC, TABLE_2

    uset, e = default_set, default_set.experiment
    family = LoopFamily.of_study(NDC, TABLE_2[NDC], uset)
    cert = certify(family, max_cells=60, extra_points=[_nominal(uset)])
    assert cert.verdict == "counterexample"
    plant = cert.counterexample
    assert cert.counterexample_rho >= 1.0
    # recomputed, by the study's verdict and by the closed-form loop
    assert linear.verdict(NDC, TABLE_2[NDC], plant, e.theta_eq, e.h)["rho"] >= 1.0
    assert _independent_rho(NDC, TABLE_2[NDC], plant, e.theta_eq, e.h) >= 1.0
    # mapping the whole box instead of stopping at the first plant: still no certificate, and no
    # certified cell holds the nominal plant, where the gains are unstable already
    mapped = certify(family, max_cells=60, extra_points=[_nominal(uset)], explore=True)
    assert mapped.verdict == "counterexample"
    for c in mapped.cells:
        if c.status == "certified":
            assert not np.all((c.low <= _nominal(uset)) & (_nominal(uset) <= c.high))
        if c.status == "counterexample":
            assert family.rho(0.5 * (c.low + c.high)) >= 1.0


@pytest.mark.parametrize("law", ["robust P-PI", "robust NDC", "sliding study"])
def test_the_study_s_certified_gains_are_stable_at_10000_random_plants(default_set, law):
    # The robust gains and the sliding study's law are certified over the default box; ρ at 10 000
    # random plants of it: from the closed-form loop for the laws with an integrator, from the
    # study's own verdict for the sliding mode (whose equilibrium moves with the payload).
    from flexjoint.paper import NDC, PPI
    from flexjoint.robust.gainsets import SLIDING_STUDY_PHI

    uset, e = default_set, default_set.experiment
    controller, gains = {
        "robust P-PI": (PPI, ROBUST_PPI),
        "robust NDC": (NDC, ROBUST_NDC),
        "sliding study": (linear.SMC, {**linear.FMU_DEFAULTS[linear.SMC], "phi": SLIDING_STUDY_PHI}),
    }[law]
    family = LoopFamily.of_study(controller, gains, uset)
    cert = certify(family, max_cells=8000, extra_points=[_nominal(uset)])
    assert cert.verdict == "certified", (cert.verdict, cert.undecided_volume_fraction, cert.counterexample)
    assert cert.undecided_volume_fraction == 0.0
    # the certified cells tile the box
    volume = sum(float(np.prod(c.high - c.low)) for c in cert.cells if c.status == "certified")
    assert volume == pytest.approx(float(np.prod(family.high - family.low)), rel=1e-12)

    def rho(x):
        if family.integrator:
            return _independent_rho(controller, family.gains, family.plant(x), e.theta_eq, e.h)
        return linear.verdict(controller, gains, family.plant(x), e.theta_eq, e.h)["rho"]

    rng = np.random.default_rng(23)
    worst = max(rho(x) for x in rng.uniform(family.low, family.high, size=(10_000, len(family.low))))
    assert worst < 1.0


@pytest.mark.parametrize("law", ["robust P-PI", "sliding study"])
def test_every_cell_s_bound_holds_at_random_plants_inside_it(default_set, law):
    # the enclosure itself, checked where it matters: ρ at random plants of a cell ≤ its bound.
    # The P-PI's ρ from the closed-form loop; the sliding mode's (no integrator: the equilibrium
    # moves with the payload) from the study's own verdict.
    from flexjoint.paper import PPI
    from flexjoint.robust.gainsets import SLIDING_STUDY_PHI

    uset, e = default_set, default_set.experiment
    if law == "robust P-PI":
        family = LoopFamily.of_study(PPI, ROBUST_PPI, uset)

        def rho(x):
            return _independent_rho(PPI, family.gains, family.plant(x), e.theta_eq, e.h)
    else:
        gains = {**linear.FMU_DEFAULTS[linear.SMC], "phi": SLIDING_STUDY_PHI}
        family = LoopFamily.of_study(linear.SMC, gains, uset)
        assert family.why_not is None

        def rho(x):
            return linear.verdict(linear.SMC, gains, family.plant(x), e.theta_eq, e.h)["rho"]

    rng = np.random.default_rng(7)
    width = family.high - family.low
    for _ in range(20):
        size = width * 10.0 ** rng.uniform(-3, -0.5)
        lo = family.low + (width - size) * rng.uniform(size=len(width))
        hi = lo + size
        enc = family.enclose(lo, hi)
        bound = enc.bound()
        assert bound >= family.rho(0.5 * (lo + hi))
        for x in rng.uniform(lo, hi, size=(20, len(lo))):
            assert rho(x) <= bound, (lo, hi, x)


def test_cells_across_the_sliding_layer_s_edge_bound_both_sides(default_set):
    # With φ = 1 rad/s the sliding mode's linearisation jumps where the payload carries e* across
    # the layer's edge (m_link ≈ 0.076 kg here): a cell across it is enclosed piece by piece, and
    # its bound holds at plants on either side.
    from flexjoint.robust.gainsets import SLIDING_STUDY_PHI

    uset, e = default_set, default_set.experiment
    gains = {**linear.FMU_DEFAULTS[linear.SMC], "phi": SLIDING_STUDY_PHI}
    family = LoopFamily.of_study(linear.SMC, gains, uset)
    g = family.gains
    edge = g["phi"] * g["kv_s"] / g["kp_s"]  # e* at the edge: α e* = φ
    rng = np.random.default_rng(11)
    width = family.high - family.low
    sides = set()
    for _ in range(12):
        size = width * 10.0 ** rng.uniform(-3, -1.5)
        lo = family.low + (width - size) * rng.uniform(size=len(width))
        lo[0], size[0] = 0.074, 0.004  # across the edge in m_link
        hi = lo + size
        enc = family.enclose(lo, hi)
        assert enc.others, "a cell across the edge has a piece on each side"
        bound = enc.bound()
        for x in rng.uniform(lo, hi, size=(30, len(lo))):
            v = linear.verdict(linear.SMC, gains, family.plant(x), e.theta_eq, e.h)
            sides.add(v["e_eq"] > edge)
            assert v["rho"] <= bound, (lo, hi, x)
    assert sides == {False, True}, "plants on both sides were checked"


def test_the_kept_centre_loop_is_the_one_asked_for_and_a_copy(default_set):
    """LoopFamily.loop keeps its last point's matrix (each cell's centre is asked for twice): a
    repeated point gives the same matrix, a changed one its own, and changing a matrix it
    returned changes nothing it returns later."""
    from flexjoint.paper import PPI

    family = LoopFamily.of_study(PPI, ROBUST_PPI, default_set)
    x, y = family.low + 0.25 * (family.high - family.low), family.low + 0.75 * (family.high - family.low)
    first, _ = family.loop(x)
    fresh, _ = LoopFamily.of_study(PPI, ROBUST_PPI, default_set).loop(x)
    first[0, 0] += 1.0
    again, _ = family.loop(x)
    assert np.array_equal(again, fresh)
    other, _ = family.loop(y)
    assert not np.array_equal(other, fresh)
    assert np.array_equal(other, LoopFamily.of_study(PPI, ROBUST_PPI, default_set).loop(y)[0])
