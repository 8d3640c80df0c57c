"""Robust objectives: aggregates over track realisations, their bad input, the paired
verification statistics, and a small robust study end to end on the real model."""

import json

import numpy as np
import pytest

from pipeline.errors import ConfigError
from pipeline.study.config import load
from sampling.realisations import RobustSpec, aggregate, aggregate_values, cvar, paired_difference, with_track_seed

from .conftest import CONFIGS, scenario


def test_aggregates_of_known_samples():
    v = np.array([1.0, 2.0, 3.0, 4.0])
    assert aggregate_values(v, RobustSpec((1,), "mean")) == pytest.approx(2.5)
    assert aggregate_values(v, RobustSpec((1,), "max")) == 4.0
    assert aggregate_values(v, RobustSpec((1,), "mean_plus_k_sigma", k=2.0)) == pytest.approx(2.5 + 2 * v.std(ddof=1))
    assert aggregate_values(v, RobustSpec((1,), "cvar", level=0.5)) == pytest.approx(3.5)  # mean of the worst half
    # the boundary sample carries its fractional weight: worst third of [1, 2, 3] = 3 with 1/3, 2 with 1/6 of 1/2
    assert cvar(np.array([1.0, 2.0, 3.0]), 0.5) == pytest.approx((3 / 3 + 2 / 6) / 0.5)
    assert cvar(v, 0.75) == 4.0 and cvar(v, 0.01) == pytest.approx(np.mean(v), rel=0.02)
    # worse when smaller (Nadal margin): the lower side
    assert aggregate_values(v, RobustSpec((1,), "max"), lower_is_worse=True) == 1.0
    assert aggregate_values(v, RobustSpec((1,), "cvar", level=0.5), lower_is_worse=True) == pytest.approx(1.5)


def test_a_design_is_ok_only_when_every_realisation_is_and_says_which_set_each_maximum():
    spec = RobustSpec((7, 8, 9), "mean")

    from sim.result import SimResult

    def res(qp, status="ok"):
        return SimResult(status, reason=None if status == "ok" else "wheelset 2 climbed", metrics={
            "derailment_coefficient": qp, "nadal_margin": 1 - qp}, max_location={
            "derailment_coefficient": {"where": "wheelset 2 left"}, "nadal_margin": {"where": "x"}})  # fmt: skip

    out = aggregate([(7, res(0.2)), (8, res(0.5)), (9, res(0.3))], spec)
    assert out.status == "ok" and out.metrics["derailment_coefficient"] == pytest.approx(1 / 3)
    assert out.max_location["derailment_coefficient"] == {"where": "wheelset 2 left", "realisation": 8}
    assert out.max_location["nadal_margin"]["realisation"] == 8  # the smallest margin
    assert set(out.realisations) == {"7", "8", "9"}
    bad = aggregate([(7, res(0.2)), (8, res(0.9, "flange_climb")), (9, res(0.3))], spec)
    assert bad.status == "flange_climb" and bad.metrics is None
    assert bad.reason == "track realisation (seed 8): wheelset 2 climbed"


def test_paired_difference_matches_a_t_interval_and_says_the_verdict():
    from scipy import stats

    b = np.array([10.0, 12.0, 11.0, 13.0, 10.5, 12.5, 11.5, 9.5])
    c = b * np.array([0.97, 0.98, 0.96, 0.97, 0.99, 0.975, 0.965, 0.98])
    m = paired_difference(c, b)
    d = 100 * (c - b) / b
    half = stats.t.ppf(0.975, 7) * d.std(ddof=1) / np.sqrt(8)
    assert m["mean_diff_pct"] == pytest.approx(d.mean()) and m["ci_high_pct"] == pytest.approx(d.mean() + half)
    assert m["verdict"] == "shown" and m["n"] == 8
    assert paired_difference(b * 1.02, b)["verdict"] == "worse"
    assert paired_difference(b, b)["verdict"] == "not shown"  # identical designs: nothing shown
    noisy = b * np.array([0.9, 1.1, 0.95, 1.05, 0.9, 1.1, 1.0, 1.0])
    assert paired_difference(noisy, b)["verdict"] == "not shown"


@pytest.mark.parametrize(
    "override, message",
    [
        ("robust.track_seeds=[]", "give at least one seed"),
        ("robust.track_seeds=[1, 1]", "seeds must be distinct"),
        ("robust.verify_seeds=[2, 9]", r"verify_seeds \[2\] are also training seeds"),
        ("robust.aggregate=median", "aggregate 'median' is not one of"),
        ("robust.k=-1", "k must be >= 0"),
        ("robust.level=1.5", r"level must lie in \(0, 1\)"),
        ("robust.alpha=0.9", r"robust.alpha = 0.9: renamed, write robust.level \(the quantile and cvar level"),
        ("robust.seeds=[1]", "seeds"),
        ("robust.initial_seeds=0", "initial_seeds 0: give at least 1 and fewer than the 2 track_seeds"),
        ("robust.initial_seeds=2", "initial_seeds 2: give at least 1 and fewer than the 2 track_seeds"),
        ("robust.keep_fraction=0", r"keep_fraction must lie in \(0, 1\]"),
        ("robust={track_seeds: [1, 2], initial_seeds: 1, aggregate: max}", "estimates the mean without bias"),
        (
            "robust={track_seeds: [1, 2, 3, 4], aggregate: quantile, level: 0.8}",
            r"4 realisations cannot estimate the quantile at level 0.8 \(an exceedance probability of 0.2\); give at "
            "least 5",
        ),
        ("robust.sources=[track, gusts]", r"sources \['track', 'gusts'\]: give one or more of"),
        ("robust.rungs=[2, 1]", r"rungs \[2, 1\]: give the realisations of each rung, at least two, increasing"),
        ("robust.rungs=[1]", r"rungs \[1\]: give the realisations of each rung, at least two"),
        ("robust.rungs=[0, 2]", r"rungs \[0, 2\]: .* from >= 1 to the 2 track_seeds"),
        ("robust.infill_rungs=[1, 3]", r"infill_rungs \[1, 3\]: .* to the 2 track_seeds"),
        ("robust={track_seeds: [1, 2], rungs: [1, 2], initial_seeds: 1}", "give one"),
        ("robust={track_seeds: [1, 2], infill_rungs: [1, 2], aggregate: cvar}", "estimates the mean without bias"),
        ("robust.screening_fidelity={step: 2 ms}", "runs a race's rungs before the last; give rungs"),
        (
            "robust={track_seeds: [1, 2], rungs: [1, 2], screening_fidelity: {step: 20 ms}}",
            r"screening_fidelity.step must lie in \(0, 10 ms\], got 20 ms",
        ),
        (
            "robust={track_seeds: [1, 2], rungs: [1, 2], screening_fidelity: {step: 1 ms}}",
            "screening_fidelity.step 1 ms is finer than load case 'scenario''s step 2 ms",
        ),
    ],
)
def test_bad_robust_settings_are_refused_before_any_work(override, message):
    base = ["robust.track_seeds=[1, 2]", "robust.verify_seeds=[3, 4]"]
    with pytest.raises(ConfigError, match=message) as err:
        load(CONFIGS / "quick.yaml", [*base, override])
    assert "robust" in str(err.value) and "quick.yaml" in str(err.value)


def test_a_race_with_a_gaussian_process_is_refused():
    with pytest.raises(ConfigError, match="robust.rungs with surrogate.kind gp"):
        load(CONFIGS / "quick.yaml", ["robust.track_seeds=[1, 2]", "robust.rungs=[1, 2]", "surrogate.kind=gp"])


def test_track_seeds_need_a_random_irregularity():
    with pytest.raises(ConfigError, match=r"robust.track_seeds.*kind 'none' has no random realisations"):
        load(CONFIGS / "quick.yaml", ["robust.track_seeds=[1]", "scenario.track=tracks/straight_smooth.yaml"])


def test_a_track_seed_changes_only_the_irregularitys_seed():
    from sim.simulate import model_hash

    sc = scenario()
    a, b = with_track_seed(sc, 1), with_track_seed(sc, 2)
    assert a.track.irregularity.seed == 1 and b.track.irregularity.seed == 2
    assert a.model_dump(exclude={"track"}) == sc.model_dump(exclude={"track"})
    assert model_hash(with_track_seed(sc, sc.track.irregularity.seed)) == model_hash(sc)
    assert len({model_hash(a), model_hash(b), model_hash(sc)}) == 3


ROBUST_SMALL = [
    "scenario.solver.end_time=1 s",
    "sampling.n_initial=4",
    "optimiser.population=20",
    "optimiser.generations=10",
    "optimiser.partitions=2",
    "optimiser.max_cycles=1",
    "optimiser.infill_k=2",
    "surrogate.epochs=200",
    "surrogate.cv_folds=2",
    "robust.track_seeds=[11, 12]",
    "robust.verify_seeds=[21, 22, 23]",
]


class Counting:
    """An executor that counts the tasks it is given."""

    def __init__(self, inner):
        self.inner, self.n = inner, 0

    def run(self, fn, queue):
        self.n += len(queue)
        yield from self.inner.run(fn, queue)


@pytest.mark.slow
@pytest.mark.numerics
def test_a_robust_study_stores_every_realisation_aggregates_verifies_and_resumes(tmp_path):
    import json

    from pipeline.study.opening import make_executor, open_study
    from pipeline.study.optimise import stage_optimise
    from pipeline.study.records import status
    from pipeline.study.sample import stage_sample
    from sim.metrics import METRIC_KEYS
    from sim.simulate import model_hash, simulate

    loaded = load(CONFIGS / "quick.yaml", ROBUST_SMALL)
    study = open_study(loaded, tmp_path)
    ex = Counting(make_executor(study, workers=2))
    stage_sample(study, ex)
    assert ex.n == 2 * 5  # benchmark + 4 LHS designs, each on 2 seeds: one task per realisation
    designs = [r for r in study.store.simulations() if r["status"] == "ok"]
    runs = study.store.realisations()
    assert len(designs) == 5 and len(runs) == 10 and all(r["status"] == "ok" for r in runs)
    sc = study.scenario
    for d in designs:
        si = study.space.to_si(study.space.vector(d["design"]))
        mine = {r["model_hash"]: r for r in runs}
        per = [mine[model_hash(with_track_seed(sc, s), si)] for s in (11, 12)]
        for k in METRIC_KEYS:  # the design's metric is the mean over its realisations (aggregate: mean)
            assert d["metrics"][k] == pytest.approx(np.mean([r["metrics"][k] for r in per]), rel=1e-12)
            worst = max(per, key=lambda r: r["metrics"][k])
            assert d["max_location"][k]["realisation"] == worst["seed"]
    # common random numbers: the benchmark's realisation is the plain run on that track seed
    bench = next(d for d in designs if d["origin"] == "benchmark")
    plain = simulate(with_track_seed(sc, 12), study.space.to_si(study.space.vector(bench["design"])))
    stored = next(r for r in runs if r["seed"] == 12 and r["design"] == bench["design"])
    assert stored["metrics"] == pytest.approx(plain.metrics, rel=1e-9)
    assert bench["metrics"]["derailment_coefficient"] != pytest.approx(plain.metrics["derailment_coefficient"])

    # a run killed after one realisation finished: only the missing one is simulated again
    lost = runs[3]
    with study.store.transaction() as db:
        db.execute("UPDATE realisations SET status = 'pending', metrics = NULL WHERE id = ?", (lost["id"],))
        owner = next(d for d in designs if d["design"] == lost["design"])
        db.execute("UPDATE simulations SET status = 'pending', metrics = NULL WHERE id = ?", (owner["id"],))
    ex.n = 0
    stage_sample(study, ex)
    assert ex.n == 1
    again = next(r for r in study.store.simulations() if r["id"] == owner["id"])
    assert again["status"] == "ok" and again["metrics"] == pytest.approx(owner["metrics"], rel=1e-12)

    stage_optimise(study, ex, log=lambda m: None)
    chosen = json.loads(study.store.get_meta("chosen"))
    study.store.close()
    ver = chosen["verification"]
    assert ver["seeds"] == [21, 22, 23] and ver["paired_seeds"] == [21, 22, 23]
    verify_runs = [r for r in _realisation_rows(tmp_path) if r["role"] == "verify"]
    assert len(verify_runs) == 6 or (chosen["design"] == bench["design"] and len(verify_runs) == 3)
    acc = status(tmp_path)["accounting"]
    assert acc["realisations_per_design"] == {"min": 2, "median": 2.0, "max": 2}  # seeds 11 and 12
    assert acc["realisation_runs"]["verify / scenario"]["runs"] == len(verify_runs)
    train = acc["realisation_runs"]["train / scenario"]
    assert train["runs"] == len([r for r in _realisation_rows(tmp_path) if r["role"] == "train"])
    assert train["simulated_s"] == pytest.approx(train["runs"] * 1.0, rel=0.05)  # 1 s simulated each
    assert 0 < train["cpu_s"] <= 1.5 * train["wall_s"]  # each run's worker CPU seconds, its cost
    st = status(tmp_path)["chosen"]
    from .test_cli import cli

    exp = cli("export", str(tmp_path), "--table", "realisations")
    assert exp.returncode == 0, exp.stderr
    table = __import__("pandas").read_csv(tmp_path / "realisations.csv")
    assert len(table) == len(_realisation_rows(tmp_path)) and {"seed", "role", "load_case"} <= set(table.columns)
    assert set(table["seed"]) >= {11, 12, 21, 22, 23} and "metric.derailment_coefficient" in table.columns
    stored = {r["id"]: r for r in _realisation_rows(tmp_path)}  # the rows read back are the store's
    for row in table.to_dict("records"):
        r = stored[row["id"]]
        assert (row["seed"], row["role"], row["load_case"], row["status"]) == (r["seed"], r["role"], r["load_case"],
                                                                                r["status"])  # fmt: skip
        for k, v in (r["metrics"] or {}).items():
            assert row[f"metric.{k}"] == pytest.approx(v, rel=1e-12)
    assert set(st["verification"]) == set(METRIC_KEYS)
    for m in st["verification"].values():
        assert m["n"] == 3 and m["ci_low_pct"] <= m["mean_diff_pct"] <= m["ci_high_pct"]
        assert m["verdict"] in ("shown", "not shown", "worse")


def _realisation_rows(path):
    from pipeline.study.store import RunStore

    st = RunStore(path, writer=False, create=False)
    try:
        return st.realisations()
    finally:
        st.close()


def test_load_cases_and_realisations_combine_worst_case_per_seed_then_aggregate():
    """Each seed's result is the worst over the load cases (naming the case); the design's metric is
    the aggregate of those per-seed worst values; a metric only one case measures is that case's."""
    from sampling.plan import EvaluationPlan
    from sim.result import SimResult

    sc = scenario()
    plan = EvaluationPlan((("straight", sc), ("curve", sc)), RobustSpec((1, 2), "mean"))
    runs = plan.runs()
    assert [(r.case, r.seed) for r in runs] == [("straight", 1), ("curve", 1), ("straight", 2), ("curve", 2)]
    assert runs[2].scenario.track.irregularity.seed == 2

    def res(qp, extra=None):
        m = {"derailment_coefficient": qp, **(extra or {})}
        return SimResult("ok", metrics=m, max_location={k: {} for k in m}, simulated_time_s=1.0, wall_time_s=1.0)

    results = [res(0.2), res(0.5, {"wear_number_N": 80.0}), res(0.4), res(0.3, {"wear_number_N": 120.0})]
    per = plan.per_realisation(results)
    assert [s for s, _ in per] == [1, 2]
    assert [r.metrics["derailment_coefficient"] for _, r in per] == [0.5, 0.4]
    assert per[0][1].max_location["derailment_coefficient"]["case"] == "curve"
    out = plan.judge(results)
    assert out.metrics["derailment_coefficient"] == pytest.approx(0.45)
    assert out.max_location["derailment_coefficient"] == {"case": "curve", "realisation": 1}
    assert out.metrics["wear_number_N"] == pytest.approx(100.0)  # measured by the curve case only
    assert out.max_location["wear_number_N"] == {"case": "curve", "realisation": 2}


def test_a_plan_on_seeds_needs_a_random_track():
    from sampling.plan import EvaluationPlan, PlanError

    smooth = scenario("scenario.track.irregularity={kind: none}")
    with pytest.raises(PlanError, match="no random realisations"):
        EvaluationPlan((("a", smooth),), RobustSpec((1, 2)))
    assert EvaluationPlan((("a", smooth),)).runs()[0].scenario is smooth  # the track as configured


def test_the_report_sets_the_other_disciplines_beside_the_verdict(tmp_path):
    """The chosen design's stability, ride, wear and gauge measures on the verification seeds, paired
    against the benchmark's (a table the report writes when the runs carry them)."""
    from types import SimpleNamespace

    from pipeline.report.document import Doc
    from pipeline.report.verdict import other_disciplines

    seeds = [21, 22, 23]
    bench = {
        str(s): {"stability_sum_y_rms_ratio": 0.20 + 0.01 * i, "sperling_lateral": 2.6} for i, s in enumerate(seeds)
    }
    chosen = {
        str(s): {"stability_sum_y_rms_ratio": 0.10 + 0.01 * i, "sperling_lateral": 2.6} for i, s in enumerate(seeds)
    }
    from optimise.verified import Verification

    ver = Verification(seeds=tuple(seeds), paired_seeds=tuple(seeds), failed={}, metrics={}, constraints={},
                       constraints_held=None, verdict="", chosen=chosen, benchmark=bench)  # fmt: skip
    doc = Doc(tmp_path)
    other_disciplines(doc, SimpleNamespace(verification=ver))
    md = "".join(doc.md)
    assert "Other disciplines" in md and "EN 14363" in md and "Sperling W lateral" in md
    rows = (tmp_path / "other_disciplines.csv").read_text().splitlines()
    stab = next(r for r in rows if "EN 14363" in r)
    expected = 100 * np.mean([-0.10 / (0.20 + 0.01 * i) for i in range(3)])  # paired, relative to the benchmark
    assert f"{expected:+.1f} %" in stab
    assert stab.endswith("shown")


@pytest.mark.slow
def test_successive_halving_races_the_sample_on_one_realisation_and_resumes(tmp_path):
    """robust.initial_seeds 1, keep_fraction 1/3: every sample design on the first seed, the best
    third (non-dominated on the five metrics ÷ limits) on both; the surrogate sees each design once,
    weighted by its realisations; a second run simulates nothing."""
    from pipeline.study.opening import open_study
    from pipeline.study.records import training_data, training_weights
    from pipeline.study.sample import stage_sample
    from sampling.executors import LocalPool

    # a race's targets stand on unequal realisations, which only the networks' weighted loss takes
    sets = ["scenario.solver.end_time=1 s", "robust.track_seeds=[11, 12]", "robust.verify_seeds=[21]",
            "robust.initial_seeds=1", "sampling.n_initial=6", "surrogate.kind=ensemble"]  # fmt: skip
    study = open_study(load(CONFIGS / "quick_robust.yaml", sets), tmp_path)
    ex = LocalPool(workers=2)
    out = stage_sample(study, ex)
    runs = study.store.db.execute("SELECT design, seed FROM realisations WHERE role = 'train'").fetchall()
    seeds = {}
    for design, seed in runs:
        seeds.setdefault(design, set()).add(seed)
    lhs = [r for r in study.store.simulations() if r["origin"] == "lhs"]
    assert len({json.dumps(r["design"], sort_keys=True) for r in lhs}) == 6
    both = [d for d, s in seeds.items() if s == {11, 12}]
    assert len(both) == 1 + 2  # the benchmark and ceil(6 / 3) sample designs
    assert sum(s == {11} for s in seeds.values()) == 4
    X, Y = training_data(study)
    w = training_weights(study)
    assert len(X) == 7 and sorted(w.tolist()) == [0.5] * 4 + [1.0] * 3
    assert study.store.get_meta("halving") is not None and out["planned"] == 6
    before = len(study.store.db.execute("SELECT id FROM realisations").fetchall())
    stage_sample(study, ex)
    assert len(study.store.db.execute("SELECT id FROM realisations").fetchall()) == before
    study.store.close()


class _KilledAfter:
    """An executor that is killed (KeyboardInterrupt) after ``n`` results, as a study is by Ctrl-C."""

    def __init__(self, inner, n: int):
        self.inner, self.left = inner, n

    def run(self, fn, items):
        for out in self.inner.run(fn, items):
            if self.left == 0:
                raise KeyboardInterrupt
            self.left -= 1
            yield out


@pytest.mark.slow
def test_a_race_in_rungs_at_a_screening_fidelity_resumes_without_rerunning_a_realisation(tmp_path):
    """robust.rungs [1, 2, 3], keep 1/3, screening_fidelity 4 ms: 9 sample designs on the first seed
    and the best 3 on two at 4 ms (role 'screen'), the best 1 on all three at the study's 2 ms. The
    surrogate takes each design once, its row at the study's fidelity first, weighted by its share
    of the realisations. Killed mid-race, the study resumes with every stored realisation kept."""
    from pipeline.study.opening import open_study
    from pipeline.study.records import training_data, training_weights
    from pipeline.study.sample import stage_sample
    from sampling.executors import LocalPool

    sets = ["scenario.solver.end_time=1 s", "robust.track_seeds=[11, 12, 13]", "robust.verify_seeds=[21]",
            "robust.rungs=[1, 2, 3]", "robust.screening_fidelity={step: 4 ms}", "sampling.n_initial=9",
            "surrogate.kind=ensemble"]  # fmt: skip
    study = open_study(load(CONFIGS / "quick_robust.yaml", sets), tmp_path)
    ex = LocalPool(workers=2)
    with pytest.raises(KeyboardInterrupt):
        stage_sample(study, _KilledAfter(ex, 8))  # the benchmark's 3 runs, then 5 of the first rung's 9
    db = study.store.db
    before = dict(db.execute("SELECT model_hash, finished_at FROM realisations WHERE status != 'pending'").fetchall())
    assert len(before) == 8
    stage_sample(study, ex)
    runs = db.execute("SELECT model_hash, design, seed, role, finished_at FROM realisations").fetchall()
    assert all(before[h] == t for h, _, _, _, t in runs if h in before)  # nothing stored was run again
    seeds: dict[tuple[str, str], set] = {}
    for _, design, seed, role, _ in runs:
        seeds.setdefault((design, role), set()).add(seed)
    per_role = {role: sorted(len(s) for (_, r), s in seeds.items() if r == role) for role in ("screen", "train")}
    assert per_role["screen"] == [1] * 6 + [2] * 3  # every design on one, the best third on two, at 4 ms
    assert per_role["train"] == [3, 3]  # the benchmark and the best of the three, on all three at 2 ms
    assert json.loads(study.store.get_meta("halving")) == {"rungs": [1, 2, 3], "designs": [9, 3, 1],
                                                           "fidelity": "step 4 ms"}  # fmt: skip
    X, _ = training_data(study)
    w = training_weights(study)
    assert len(X) == 10 and sorted(np.round(w, 6).tolist()) == [round(1 / 3, 6)] * 6 + [round(2 / 3, 6)] * 2 + [1.0] * 2
    fid = {r["fidelity"] for r in study.store.simulations() if r["origin"] == "lhs" and r["n_realisations"] == 3}
    assert fid == {None}  # the design on every realisation is judged at the study's fidelity
    n = len(runs)
    stage_sample(study, ex)
    assert len(db.execute("SELECT id FROM realisations").fetchall()) == n
    study.store.close()
