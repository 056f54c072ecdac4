"""The robust tuner lowers the worst-case cost from the paper's gains on a small set, and every gain
set it returns is stable at every plant of the set, checked independently of the tuner: by the
reproduction's own verdict (stability.analyse: linearised loop, Routh–Hurwitz, sampled loop at h and
a long run through the FMUs, on its own FMU instances)."""

from __future__ import annotations

import math

import pytest

from flexjoint.experiments import Experiment
from flexjoint.paper import NDC, PPI, TABLE_2
from flexjoint.robust.study import Options, run
from flexjoint.stability import analyse
from helpers import uncertainty_set

SET = uncertainty_set(m_link=0.3, k_relative=0.1, horizon=0.5, seed=3, samples=4, tune_samples=2)


@pytest.fixture(scope="module")
def tuned(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("robust-tune")
    (tmp / "set.toml").write_text(SET)
    o = Options(
        set_file=str(tmp / "set.toml"),
        out=str(tmp / "out"),
        serial=True,
        quiet=True,
        figures=False,
        tune_controllers=("ndc", "ppi"),
        starts=("paper",),
        maxfev=40,
        nominal_from="",
    )
    result = run(o, tune=True, evaluate_sets=False)
    result["set_file"] = tmp / "set.toml"
    return result


def test_worst_case_cost_goes_down_from_the_paper_s_gains(tuned):
    results = {t.controller: t for t in tuned["tunings"]}
    assert set(results) == {NDC, PPI}
    for ctl, t in results.items():
        assert t.start == {**t.start, **TABLE_2[ctl]}
        assert t.feasible, ctl
        assert t.cost < t.start_cost, ctl
        assert t.worst_sse == t.cost and math.isfinite(t.cost)
        assert t.nfev <= 40 and t.tuning_plants == 4 + 2
    # the paper's NDC is not stable even at the nominal plant: its start is a penalty, the result is not
    assert results[NDC].start_worst_sse is None
    summaries = {(s["gain_set"], s["controller"]): s for s in tuned["summaries"]}
    for ctl in (NDC, PPI):
        assert summaries[("robust-from-paper", ctl)]["worst_sse"] < summaries[("paper", ctl)]["worst_sse"]


def test_every_returned_gain_set_is_stable_at_every_plant_of_the_set(tuned):
    from flexjoint.robust.uncertainty import load

    uset = load(tuned["set_file"])
    plants = uset.tuning_plants() + uset.evaluation_plants()
    assert len(plants) == 6 + 9
    for t in tuned["tunings"]:
        for p in plants:
            q = p.fmu_parameters
            exp = Experiment(
                "step",
                1.0,
                horizon=0.5,
                h=1e-3,
                C=q["C"],
                m_link=q["m_link"],
                extra_plant=tuple((k, q[k]) for k in ("J_m", "J_l", "K", "d_link", "g")),
            )
            v = analyse(t.controller, t.gains, exp, long_factor=20.0)
            assert v.stable, (t.controller, p.values, v.max_real_eig, v.sampled_spectral_radius, v.long_run)
            assert v.hurwitz_stable and v.sampled_spectral_radius < 1.0


class _Recording:
    """The serial executor, claiming `workers` workers, that records the batches it is given."""

    kind = "serial"

    def __init__(self, inner, workers: int):
        self.inner, self.workers, self.batches = inner, workers, []

    def map_batches(self, batches, progress=None, on_result=None):
        self.batches.append(len(batches))
        return self.inner.map_batches(batches, progress, on_result)


def test_the_tuning_path_does_not_depend_on_the_batches(tmp_path):
    """One batch per worker, or one per evaluation when as many tunings share the executor: the
    same costs at every evaluation, so the same path."""
    from flexjoint.paths import CONTROLLER_FMU, PLANT_FMU
    from flexjoint.robust import linear
    from flexjoint.robust.evaluation import FmuBundle
    from flexjoint.robust.execution import SerialExecutor
    from flexjoint.robust.tuner import TuneSpec, robust_tune
    from flexjoint.robust.uncertainty import load

    (tmp_path / "set.toml").write_text(SET)
    uset = load(tmp_path / "set.toml")
    plants = uset.tuning_plants()
    bundle = FmuBundle.from_files(PLANT_FMU, CONTROLLER_FMU)
    spec = TuneSpec("robust-from-paper", PPI, "paper", linear.full_gains(PPI, TABLE_2[PPI]), linear.TUNED_GAINS[PPI])
    runs = {}
    for concurrent in (1, 3):
        ex = _Recording(SerialExecutor(bundle), workers=3)
        result = robust_tune(spec, plants, uset.experiment, ex, maxfev=25, concurrent=concurrent)
        runs[concurrent] = (result.history, result.gains, set(ex.batches))
    assert runs[1][2] == {3} and runs[3][2] == {1}  # 6 plants: 3 batches of 2, or 1 of 6
    assert runs[1][0] == runs[3][0] and len(runs[1][0]) >= 25
    assert runs[1][1] == runs[3][1]
