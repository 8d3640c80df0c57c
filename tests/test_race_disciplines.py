"""A race that screens on the safety cases alone: the other disciplines' cases run on the designs it
promotes past its first rung (``race: promoted``), their constraints judged where measured, and the
surrogate learning each constrained metric from the designs it was measured on."""

import json

import numpy as np
import pytest

from optimise.goals import Bounded
from pipeline.study.config import load

from .conftest import CONFIGS, ROOT

CASES = (
    "load_cases:\n  - name: crosswind\n  - name: ride\n    safety: false\n    race: promoted\n"
    "    set: {scenario.wind.scale: 0}\n"
)


def _plan():
    from sampling.plan import EvaluationPlan
    from sampling.realisations import RobustSpec

    sc = load(ROOT / "configs" / "quick.yaml").experiment.build_scenario()  # a random (spectrum) track
    spec = RobustSpec(track_seeds=(1, 2, 3), verify_seeds=(7, 8))
    return EvaluationPlan((("crosswind", sc), ("ride", sc)), spec, own=frozenset({"ride"}),
                          promoted=frozenset({"ride"}))  # fmt: skip


def test_the_screening_plan_leaves_out_the_promoted_cases_and_keeps_the_case_names():
    from sim.result import SimResult

    plan = _plan()
    first = plan.first(1).screening()
    assert [(r.case, r.seed) for r in first.runs()] == [("crosswind", 1)]
    r = first.judge([SimResult("ok", metrics={"derailment_coefficient": 0.4, "gauge_roll_deg": 1.2})])
    # the kept case's metrics under its own name, as in the whole plan, so its constraints are judged
    assert r.metrics["crosswind.gauge_roll_deg"] == pytest.approx(1.2)
    assert r.metrics["derailment_coefficient"] == pytest.approx(0.4)
    assert not any(k.startswith("ride.") for k in r.metrics)
    # later rungs and the verification run every case
    assert [(r.case, r.seed) for r in plan.first(2).runs()] == [("crosswind", 1), ("ride", 1), ("crosswind", 2),
                                                                ("ride", 2)]  # fmt: skip
    assert {r.case for r in plan.on_seeds((7, 8)).runs()} == {"crosswind", "ride"}
    assert plan.first(2).screening().hash({}) != plan.first(2).hash({})


def test_only_a_case_of_another_discipline_may_skip_the_first_rung():
    from sampling.plan import EvaluationPlan, PlanError

    plan = _plan()
    with pytest.raises(PlanError, match=r"load case 'ride': race: promoted: only a case of another discipline"):
        EvaluationPlan(plan.cases, plan.robust, promoted=frozenset({"ride"}))


def test_a_constraint_not_measured_breaks_none_but_is_not_met():
    b = Bounded(columns=(1, 2), senses=("<=", "<="), bounds=(2.0, 1.0), names=("a", "b"))
    Y = np.array([[0.0, 1.0, np.nan], [0.0, 3.0, np.nan], [0.0, 1.0, 0.5], [0.0, 1.0, 2.0]])
    assert b.broken(Y).tolist() == [False, True, False, True]
    assert b.met(Y).tolist() == [False, False, True, False]  # met needs every constraint measured


def _data(n=40, missing=0.6, seed=3):
    """Two outputs of two inputs, a smooth one measured everywhere and one measured on a share only."""
    rng = np.random.default_rng(seed)
    X = rng.uniform(0.0, 1.0, (n, 2))
    Y = np.column_stack([1.0 + X[:, 0] + 0.5 * X[:, 1], 2.0 + np.sin(2.0 * X[:, 0]) - X[:, 1]])
    Ymiss = Y.copy()
    Ymiss[rng.uniform(size=n) < missing, 1] = np.nan
    return X, Y, Ymiss


def _model(kind: str):
    from sampling.designspace import DesignSpace, Variable
    from surrogate.model import Settings, create

    space = DesignSpace((Variable("a", "-", 0.0, 1.0, 0.5), Variable("b", "-", 0.0, 1.0, 0.5)))
    s = Settings(kind=kind, hidden=(16, 16), activations=("tanh", "tanh"), epochs=400, patience=400,
                 learning_rate=0.01, standardise_outputs=True, seed=5)  # fmt: skip
    return create(s, ["a", "b"], ["y0", "y1"], space.cube)


def test_a_gaussian_process_learns_an_output_from_the_samples_it_was_measured_on_only():
    X, _, Ym = _data()
    have = np.isfinite(Ym[:, 1])
    both = _model("gp").fit(X, Ym)
    alone = _model("gp").fit(X[have], Ym[have])  # the same output, trained on its measured samples alone
    Xt = np.random.default_rng(9).uniform(0.0, 1.0, (15, 2))
    m_both, s_both = both.predict(Xt)
    m_alone, s_alone = alone.predict(Xt)
    assert np.all(np.isfinite(m_both)) and np.all(np.isfinite(s_both))
    np.testing.assert_allclose(m_both[:, 1], m_alone[:, 1], rtol=1e-6, atol=1e-9)


def test_a_network_leaves_unmeasured_targets_out_of_its_loss():
    X, Y, Ym = _data(n=60)
    model = _model("paper_mlp").fit(X, Ym)
    Xt = np.random.default_rng(9).uniform(0.05, 0.95, (20, 2))
    mean, _ = model.predict(Xt)
    truth = np.column_stack([1.0 + Xt[:, 0] + 0.5 * Xt[:, 1], 2.0 + np.sin(2.0 * Xt[:, 0]) - Xt[:, 1]])
    assert np.all(np.isfinite(mean))
    # the NaN targets did not poison the fit: both outputs follow their functions on unseen designs
    from surrogate.quality import r2

    assert np.all(r2(mean, truth) > 0.9)
    st = model.outputs.steps[-1]
    assert st.mean[1] == pytest.approx(np.nanmean(Ym[:, 1]))  # standardised on the measured values


def test_cross_validation_scores_each_output_on_the_samples_it_was_measured_on():
    from surrogate.quality import cross_validate

    X, _, Ym = _data()
    q = cross_validate(lambda: _model("gp"), X, Ym, folds=4, seed=1)
    assert q["n_measured"] == {"y0": 40, "y1": int(np.isfinite(Ym[:, 1]).sum())}
    assert all(np.isfinite(v) and v > 0.9 for v in q["r2"].values())
    assert np.isfinite(q["criterion_pct_held_out"])


@pytest.mark.slow
def test_a_race_runs_the_other_disciplines_on_the_promoted_designs_only(tmp_path):
    """robust.rungs [1, 2], keep 1/3, a ride case raced 'promoted': 6 sample designs on the crosswind
    case at the first rung, the best 2 on both cases; the training data have the ride metric on
    those and the benchmark only, and the surrogate fits on it."""
    from pipeline.study.opening import open_study
    from pipeline.study.records import training_data
    from pipeline.study.sample import stage_sample
    from pipeline.study.train import make_surrogate
    from sampling.executors import LocalPool

    p = tmp_path / "race.yaml"
    p.write_text(f"extends: {CONFIGS / 'quick_robust.yaml'}\nname: race\n" + CASES + "    realisations: 1\n"
                 "constraints: {ride.sperling_lateral: '<= 1.3 * benchmark'}\n")  # fmt: skip
    sets = ["scenario.solver.end_time=3 s", "robust.track_seeds=[11, 12]", "robust.verify_seeds=[21]",
            "robust.rungs=[1, 2]", "sampling.n_initial=6", "surrogate.kind=paper_mlp",
            "surrogate.epochs=50"]  # fmt: skip
    study = open_study(load(p, sets), tmp_path / "run")
    stage_sample(study, LocalPool(workers=2))
    runs = study.store.db.execute("SELECT design, load_case, seed FROM realisations").fetchall()
    ride = {d for d, case, _ in runs if case == "ride"}
    crosswind = {d for d, case, _ in runs if case == "crosswind"}
    assert len(crosswind) == 7 and len(ride) == 3  # the benchmark and the 2 promoted of the 6
    assert all(seed == 11 for _, case, seed in runs if case == "ride")  # realisations: 1
    assert json.loads(study.store.get_meta("halving"))["designs"] == [6, 2]
    assert json.loads(study.store.get_meta("cases"))["ride"]["race"] == "promoted"
    X, Y = training_data(study)
    j = study.outputs.index("ride.sperling_lateral")
    assert len(X) == 7 and np.isfinite(Y[:, j]).sum() == 3
    assert np.all(np.isfinite(np.delete(Y, j, axis=1)))  # the safety metrics of every design
    w = np.ones(len(X))
    mean, _ = make_surrogate(study).fit(X, Y, weights=w).predict(X)
    assert np.all(np.isfinite(mean))
    study.store.close()
