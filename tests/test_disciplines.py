"""Constraints across load cases: the other disciplines' metrics held to bounds while the crosswind
safety metrics are optimised (config, parsing, the optimiser's constraint handling, end to end)."""

import json

import numpy as np
import pytest

from optimise.goals import Bounded, GoalError, parse_constraint
from optimise.loop import fitted_by
from pipeline.errors import ConfigError
from pipeline.study.config import load

from .conftest import CONFIGS
from .test_optimise import MemoryRecorder

CASES = (
    "load_cases:\n  - name: crosswind\n  - name: ride\n    safety: false\n    realisations: 1\n"
    "    set: {scenario.wind.scale: 0}\n"
)


def _write(tmp_path, text, cases=CASES):
    p = tmp_path / "disc.yaml"
    p.write_text(f"extends: {CONFIGS / 'quick_robust.yaml'}\nname: disc\n" + cases + text)
    return p


def test_constraint_expressions_read_as_bounds():
    c = parse_constraint("ride.sperling_lateral", "<= 2.5")
    assert (c.sense, c.factor, c.reference, c.bound()) == ("<=", 2.5, None, 2.5)
    r = parse_constraint("curve400.wear_number_N", "<= 1.1 * benchmark")
    assert r.reference == "benchmark" and r.bound(benchmark=200.0) == pytest.approx(220.0)
    assert parse_constraint("x.wheelset_lateral_force_kN", ">= 0.5*limit").bound(limit=55.5) == pytest.approx(27.75)
    for bad in ("< 2", "<= two", "2.5", "<= 2 * 3", "== 1"):
        with pytest.raises(GoalError, match="allowed forms"):
            parse_constraint("ride.sperling_lateral", bad)
    with pytest.raises(GoalError, match="benchmark's value"):
        r.bound()


def test_bounded_constraints_are_scaled_by_their_bound_and_a_nan_row_is_not_met():
    b = Bounded(columns=(1, 2), senses=("<=", ">="), bounds=(2.0, 0.5), names=("a", "b"))
    Y = np.array([[9.0, 1.0, 1.0], [9.0, 3.0, 1.0], [9.0, 1.0, 0.25], [9.0, np.nan, 1.0]])
    g = b.g(Y)
    assert g[0] == pytest.approx([-0.5, -1.0]) and g[1][0] == pytest.approx(0.5) and g[2][1] == pytest.approx(0.5)
    assert b.met(Y).tolist() == [True, False, False, False]


@pytest.mark.parametrize(
    "text, cases, message",
    [
        ("constraints: {walk.sperling_lateral: '<= 2.5'}\n", CASES, r"'walk' is not a load case"),
        ("constraints: {ride.comfort: '<= 2.5'}\n", CASES, r"'comfort' is not a metric the model produces; allowed"),
        ("constraints: {ride.sperling_lateral: 'below 2.5'}\n", CASES, r"ride\.sperling_lateral: .*allowed forms"),
        ("constraints: {sperling_lateral: '<= 2.5'}\n", CASES, r"name the case the metric is measured in"),
        ("constraints: {ride.sperling_lateral: '<= limit'}\n", CASES, r"'limit' refers to a safety limit"),
        ("", "load_cases:\n  - name: a.b\n", r"load_cases\[0\]: name 'a.b'"),
        ("", "load_cases:\n  - name: a\n  - name: b\n    realisations: 1\n", r"only a case of another discipline"),
        ("", "load_cases:\n  - name: a\n  - name: b\n    safety: maybe\n", r"safety = 'maybe': expected true or false"),
        ("", "load_cases:\n  - name: a\n  - name: b\n    safety: false\n    realisations: 0\n", r"realisations = 0"),
        ("", "load_cases:\n  - name: a\n    safety: false\n", r"at least one must be a safety case"),
        ("", CASES + "    race: later\n", r"\(ride\): race = 'later': expected one of \['every', 'promoted'\]"),
        ("", "load_cases:\n  - name: a\n  - name: b\n    race: promoted\n", r"race = 'promoted' with safety: true"),
        ("", CASES + "    race: promoted\n", r"\[1\] \(ride\): race = 'promoted': the study races no designs"),
    ],
)  # fmt: skip
def test_bad_constraints_and_cases_are_refused_naming_the_field(tmp_path, text, cases, message):
    with pytest.raises(ConfigError, match=message):
        load(_write(tmp_path, text, cases))


def test_the_disciplines_study_config_is_valid_and_its_constraints_name_its_cases():
    loaded = load(CONFIGS / "paper_severe_disciplines.yaml")
    names = [n for n, _ in loaded.scenarios]
    assert names == ["crosswind", "stability", "stability_worn", "critical", "critical_worn", "ride", "curve400",
                     "curve7000"]  # fmt: skip
    assert set(loaded.own) == set(names) - {"crosswind"}
    sc = dict(loaded.scenarios)
    assert sc["stability"].speed == pytest.approx(385 / 3.6) and sc["stability"].wind.scale == 0
    assert sc["stability"].track.lateral_kick is not None
    assert sc["critical"].run_down.end_speed < sc["critical"].speed
    assert sc["curve400"].track.layout.radius == pytest.approx(400.0)
    # EN 14363 test zone 4 at its cant-deficiency speed: I = V² S/(g R) − h ≈ 145 mm
    c = sc["curve400"]
    deficiency = c.speed**2 * c.track.layout.cant_base / (9.81 * c.track.layout.radius) - c.track.layout.cant
    assert 0.13 < deficiency < 0.16
    plan = loaded.plan()
    runs = plan.runs()
    # three realisations of the crosswind case, of both stability cases and of the R 400 m curve; ride and
    # the R 7000 m curve on the first only; a run-down on ideal track is one run, the same on every realisation
    assert len(runs) == 3 * 6 + 2
    from sim.simulate import model_hash

    assert len({model_hash(r.scenario) for r in runs}) == 3 * 4 + 2 + 2
    # the race screens on the crosswind case alone; the other disciplines run on the promoted designs
    assert set(loaded.promoted) == set(loaded.own)
    assert [n for n, _ in plan.first(1).screening().cases] == ["crosswind"]
    assert [n for n, _ in plan.cases if plan.fixed(n)] == ["critical", "critical_worn"]
    assert dict(plan.case_aggregates)["stability"].aggregate == "max"


def test_nsga3_keeps_the_front_inside_a_constraint_on_another_output():
    """Two objectives and a third output held to a bound: every front design meets it on the model."""
    from optimise.loop import LoopSettings, optimise_on
    from sampling.designspace import DesignSpace, Variable

    space = DesignSpace(tuple(Variable(n, "-", 0.0, 1.0, 0.5) for n in ("a", "b")))

    class Model:
        def predict(self, X):
            X = np.atleast_2d(X)
            return np.column_stack([X[:, 0] + 0.1, 1.1 - X[:, 0] + X[:, 1], 1.0 - X[:, 0]]), None

    s = LoopSettings(population=40, generations=40, partitions=8, seed=1, infill_k=2, infill_strategy="random",
                     criterion_pct=35, max_cycles=1, max_simulations=10, constraints=False,
                     decision_method="min_worst_ratio", decision_weights=())  # fmt: skip
    limits = np.array([2.0, 2.0])
    free = optimise_on(Model(), space, limits, s, 0)
    held = optimise_on(Model(), space, limits, s, 0, constraints=Bounded((2,), ("<=",), (0.6,), ("c <= 0.6",)))
    assert free.X[:, 0].min() < 0.3  # without the constraint the front reaches small a
    assert len(held) and np.all(1.0 - held.X[:, 0] <= 0.6 + 1e-9)  # with it, none has c > 0.6
    assert held.F.shape[1] == 2


@pytest.mark.slow
def test_a_study_with_a_discipline_constraint_runs_end_to_end(tmp_path):
    """Sample → optimise → verify → report with a ride case on the first realisation only and a
    constraint on its Sperling index relative to the benchmark's."""
    from pipeline.errors import StageError
    from pipeline.report import build_report
    from pipeline.study.opening import open_study
    from pipeline.study.optimise import stage_optimise
    from pipeline.study.records import status, training_data
    from pipeline.study.sample import stage_sample
    from sampling.executors import LocalPool

    short = _write(tmp_path, "scenario: {solver: {end_time: 2 s}}\nconstraints: {crosswind.gauge_roll_deg: '<= 1.5'}\n")
    with pytest.raises(StageError, match=r"does not produce them.*gauge 2 s"):  # 2 s leaves too little for gauge
        stage_sample(open_study(load(short), tmp_path / "short"), LocalPool(workers=1))
    cfg = _write(
        tmp_path,
        "scenario: {solver: {end_time: 3 s}}\n"
        "robust: {track_seeds: [11, 12], verify_seeds: [21, 22]}\n"
        "constraints: {ride.sperling_lateral: '<= 1.3 * benchmark', crosswind.gauge_roll_deg: '<= 1.5'}\n"
        "sampling: {n_initial: 8}\n"
        "surrogate: {ensemble_size: 2, epochs: 200}\n"
        "optimiser: {population: 20, generations: 10, max_cycles: 1, infill_k: 2, max_simulations: 14,"
        " decision: {method: min_worst_ratio, confirm: 2, include_simulated: true}}\n",
    )
    study = open_study(load(cfg), tmp_path / "run")
    ex = LocalPool(workers=2)
    stage_sample(study, ex)
    X, Y = training_data(study)
    assert study.outputs[5:] == ["ride.sperling_lateral", "crosswind.gauge_roll_deg"] and Y.shape[1] == 7
    bench = study.benchmark_metrics()
    assert {"ride.sperling_lateral", "crosswind.derailment_coefficient", "derailment_coefficient"} <= set(bench)
    assert bench["derailment_coefficient"] == pytest.approx(bench["crosswind.derailment_coefficient"])
    b = study.bounded()
    assert b.bounds[0] == pytest.approx(1.3 * bench["ride.sperling_lateral"]) and b.bounds[1] == 1.5
    rows = study.store.db.execute("SELECT load_case, seed, role FROM realisations").fetchall()
    assert {(c, s) for c, s, r in rows if r == "train"} == {("crosswind", 11), ("crosswind", 12), ("ride", 11)}
    log = []
    stage_optimise(study, ex, log=log.append)
    chosen = json.loads(study.store.get_meta("chosen") or "null")
    assert chosen is not None, log
    assert set(chosen["predicted"]) == set(study.outputs)
    if chosen["score_simulated"] is not None:  # chosen on its simulation: it meets every constraint
        assert b.met(np.array([[chosen["simulated"][study.outputs[c]] for c in range(len(study.outputs))]]))[0]
    rows = study.store.db.execute("SELECT load_case, seed, role FROM realisations WHERE role = 'verify'").fetchall()
    assert {(c, s) for c, s, _ in rows} >= {("ride", 21), ("ride", 22), ("crosswind", 21), ("crosswind", 22)}
    ver = chosen["verification"]["constraints"]
    assert set(ver) == set(b.names) and all(v["n"] == 2 for v in ver.values())
    st = status(tmp_path / "run")
    assert st["chosen"]["simulated"]["ride.sperling_lateral"] > 0
    acc = st["accounting"]
    ride = {"role": "other discipline", "step_ms": 2.0, "end_time_s": 3.0, "training_realisations": 1}
    assert acc["cases"]["ride"] == ride
    assert acc["cases"]["crosswind"]["training_realisations"] == 2 and acc["sample_wall_s"] > 0
    stored = [r for r in study.store.simulations() if r["origin"] != "single"]
    assert acc["realisation_runs"]["train / ride"]["runs"] == len(stored)
    cycles = study.store.dataframe("cycles")
    assert len(cycles) == len(study.store.cycles()) and "quality.r2.ride.sperling_lateral" in cycles.columns
    assert cycles["criterion_pct"].tolist() == [c["criterion_pct"] for c in study.store.cycles()]
    page = build_report(study)
    assert "Disciplines: constraints across the load cases" in page.read_text()
    assert (page.parent / "disciplines.csv").exists() and (page.parent / "discipline_fronts.png").exists()
    study.store.close()


def test_verify_needs_unseen_realisations(tmp_path):
    from .test_cli import cli

    r = cli("verify", str(CONFIGS / "quick.yaml"), "--run-dir", str(tmp_path / "run"), "--design", "benchmark")
    assert r.returncode == 2 and "verify needs robust.verify_seeds" in r.stderr


def test_the_loop_judges_the_objectives_by_the_papers_criterion_and_reports_the_constraints_errors():
    """A surrogate exact in the two objectives and 50 % high in the constrained output: the paper's
    criterion (over the objectives) is ~0, the constrained output's error is reported as 50 %, and
    every re-simulated design met the constraint on the model."""
    from optimise.loop import LoopSettings, run_loop
    from sampling.designspace import DesignSpace, Variable

    space = DesignSpace(tuple(Variable(n, "-", 0.0, 1.0, 0.5) for n in ("a", "b")))

    def truth(X):
        X = np.atleast_2d(X)
        return np.column_stack([X[:, 0] + 0.1, 1.1 - X[:, 0] + X[:, 1], 1.0 - 0.5 * X[:, 0]])

    class Biased:
        def fit(self, X, Y, weights=None):
            return self

        def predict(self, X):
            return truth(X) * np.array([1.0, 1.0, 1.5]), None

    X0 = np.random.default_rng(0).uniform(0, 1, (10, 2))
    rec = MemoryRecorder(X0, truth(X0))
    seen = []

    def evaluator(X, *, origin, cycle):
        seen.append(X)
        return truth(X)

    s = LoopSettings(population=30, generations=20, partitions=6, seed=1, infill_k=4, infill_strategy="random",
                     criterion_pct=35, max_cycles=1, max_simulations=50, constraints=False,
                     decision_method="min_worst_ratio", decision_weights=())  # fmt: skip
    bound = Bounded((2,), ("<=",), (1.2,), ("c <= 1.2",))
    out = run_loop(evaluator=evaluator, recorder=rec, train=fitted_by(Biased), space=space, limits=np.array([2.0, 2.0]),
                   settings=s, constraints=bound)  # fmt: skip
    c0 = rec.cycles[0]
    assert out.converged and c0["criterion_pct"] == pytest.approx(0.0, abs=1e-9)
    assert c0["per_metric_pct"][:2] == pytest.approx([0.0, 0.0], abs=1e-9)
    assert c0["per_metric_pct"][2] == pytest.approx(50.0)
    assert np.all(1.5 * truth(seen[0])[:, 2] <= 1.2 + 1e-9)  # NSGA-III held the model's prediction to the bound
