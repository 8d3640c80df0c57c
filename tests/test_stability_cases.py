"""Stability judged as EN 14363 judges it: cases over the conicity range, their own aggregate over
realisations, margins with units, and a decision that recommends only what verification confirms."""

import numpy as np
import pytest

from optimise.goals import GoalError, parse_constraint
from pipeline.errors import ConfigError
from pipeline.study.config import load
from sampling.realisations import CaseAggregate, RealisationError, RobustSpec

from .conftest import CONFIGS, scenario


def test_margins_carry_units_converted_to_the_metrics_own():
    c = parse_constraint("critical.critical_speed_kmh", ">= 1.1 * 350 km/h")
    assert (c.sense, c.factor, c.reference) == (">=", pytest.approx(385.0), None)
    assert parse_constraint("critical.critical_speed_kmh", ">= 100 m/s").factor == pytest.approx(360.0)
    assert parse_constraint("stability.stability_sum_y_rms_ratio", "<= 0.5").factor == 0.5
    with pytest.raises(GoalError, match="is a force, expected a speed"):
        parse_constraint("critical.critical_speed_kmh", ">= 3 kN")
    with pytest.raises(GoalError, match="dimensionless"):
        parse_constraint("ride.sperling_lateral", "<= 2 km/h")
    with pytest.raises(GoalError, match="a factor multiplies"):
        parse_constraint("critical.critical_speed_kmh", ">= 1.1 * 350")


def test_a_case_aggregate_reads_its_text_and_knows_how_many_realisations_it_needs():
    assert CaseAggregate.parse("max") == CaseAggregate("max")
    q = CaseAggregate.parse("quantile 0.9")
    assert (q.aggregate, q.level, q.minimum_realisations()) == ("quantile", 0.9, 10)
    for bad in ("worst", "max 2", "quantile", "quantile x"):
        with pytest.raises(RealisationError, match="aggregate"):
            CaseAggregate.parse(bad)


def _stability_study(tmp_path, case_extra: str) -> str:
    p = tmp_path / "study.yaml"
    p.write_text(
        f"extends: {CONFIGS / 'quick_robust.yaml'}\n"
        "load_cases:\n  - name: crosswind\n  - name: stability\n    safety: false\n"
        f"    set: {{scenario.wind.scale: 0}}\n{case_extra}"
    )
    return str(p)


def test_a_quantile_on_too_few_realisations_is_refused_naming_the_minimum(tmp_path):
    with pytest.raises(ConfigError, match=r"stability\): aggregate 'quantile 0.9' on 3 realisation\(s\).*at least 10"):
        load(_stability_study(tmp_path, "    aggregate: quantile 0.9\n"))
    with pytest.raises(ConfigError, match=r"aggregate: .*'worst'.*allowed"):
        load(_stability_study(tmp_path, "    aggregate: worst\n"))


def test_a_stability_case_is_held_on_its_worst_realisation_the_safety_case_on_the_mean():
    from sampling.plan import EvaluationPlan
    from sim.result import SimResult

    sc = scenario()
    worst = (("stability", CaseAggregate("max")),)
    plan = EvaluationPlan((("crosswind", sc), ("stability", sc)), RobustSpec((1, 2, 3), "mean"),
                          own=frozenset({"stability"}), case_aggregates=worst)  # fmt: skip

    def res(qp, ratio=None):
        m = {"derailment_coefficient": qp} if ratio is None else {"stability_sum_y_rms_ratio": ratio}
        return SimResult("ok", metrics=m, max_location={k: {} for k in m}, simulated_time_s=1.0, wall_time_s=1.0)

    out = plan.judge([res(0.2), res(None, 0.1), res(0.4), res(None, 0.95), res(0.3), res(None, 0.2)])
    assert out.metrics["derailment_coefficient"] == pytest.approx(0.3)  # the mean over the seeds
    assert out.metrics["stability.stability_sum_y_rms_ratio"] == pytest.approx(0.95)  # the worst seed
    assert out.max_location["stability.stability_sum_y_rms_ratio"]["realisation"] == 2


def test_a_run_down_on_ideal_track_is_one_run_on_every_realisation():
    from sampling.plan import EvaluationPlan
    from sim.simulate import model_hash

    rough = scenario()
    ideal = scenario("scenario.track.irregularity={kind: none}", "scenario.wind.scale=0")
    plan = EvaluationPlan((("crosswind", rough), ("critical", ideal)), RobustSpec((1, 2, 3)),
                          own=frozenset({"critical"}))  # fmt: skip
    hashes = {r.case: set() for r in plan.runs()}
    for r in plan.runs():
        hashes[r.case].add(model_hash(r.scenario))
    assert len(hashes["crosswind"]) == 3 and len(hashes["critical"]) == 1
    assert plan.fixed("critical") and not plan.fixed("crosswind")
    assert plan.on_seeds((101, 102)).fixed("critical")


def test_a_track_claiming_a_conicity_its_profiles_do_not_give_is_refused():
    from sim.model import equivalent_conicity_of

    assert 0.15 < equivalent_conicity_of(scenario()) < 0.22  # the new S1002/UIC60 pair at 1435 mm, 1:40
    narrow = scenario("scenario.track.track_gauge=1431 mm", "scenario.track.conicity_claim={min: 0.30, max: 0.40}")
    assert 0.30 <= equivalent_conicity_of(narrow) <= 0.40  # the worn-wheel end of service claimed by the config
    with pytest.raises(
        ConfigError, match=r"conicity_claim: tan γe at 3 mm is 0.18\d.*outside the claimed \[0.3, 0.4\]"
    ):
        load(CONFIGS / "quick.yaml", ["scenario.track.conicity_claim={min: 0.30, max: 0.40}"])


def test_the_worn_stability_cases_conicity_is_the_range_their_config_claims():
    loaded = load(CONFIGS / "paper_severe_disciplines.yaml")
    from sim.model import equivalent_conicity_of

    for name in ("stability_worn", "critical_worn", "stability", "critical"):
        sc = dict(loaded.scenarios)[name]
        claim = sc.track.conicity_claim
        assert claim is not None and claim.min <= equivalent_conicity_of(sc, claim.amplitude) <= claim.max


def _decision(name: str):
    from optimise.decision import Decision

    return Decision(cycle=0, design={"x": float(name)}, predicted={}, simulated={}, status="ok",
                    simulation_id=int(name), from_front=True, origin="candidate", method="min_worst_ratio", confirm=3,
                    score_simulated=0.5, front_path=None, raw_front_path=None, n_polished=None)  # fmt: skip


def _verification(broken_seeds: dict):
    from optimise.verified import Verification

    n = 4
    return Verification(seeds=(101, 102, 103, 104), paired_seeds=(101, 102, 103, 104), failed={}, metrics={},
                        constraints={}, constraints_held={"met": n - len(broken_seeds), "n": n, "broken": broken_seeds},
                        verdict="improvement shown in 5 of 5 metrics", chosen={}, benchmark={})  # fmt: skip


def test_the_decision_recommends_the_first_design_verification_confirms():
    from optimise.verified import first_verified

    outcomes = {1.0: {"101": ["stability.stability_sum_y_rms_ratio <= 0.5"]}, 2.0: {}, 3.0: {}}
    asked = []

    def verify(design):
        asked.append(design["x"])
        return _verification(outcomes[design["x"]])

    out = first_verified([_decision("1"), _decision("1"), _decision("2"), _decision("3")], verify, 3, log=lambda _: 0)
    assert out.recommended and out.design == {"x": 2.0} and asked == [1.0, 2.0]  # the repeat of 1 is not verified again
    assert out.tried[0]["dropped"] == "stability.stability_sum_y_rms_ratio <= 0.5 broken on 1 of 4 unseen seeds"


def test_when_nothing_verified_passes_nothing_is_recommended_within_the_budget():
    from optimise.verified import first_verified

    bad = {"102": ["critical.critical_speed_kmh >= 385"]}
    asked = []

    def verify(design):
        asked.append(design["x"])
        return _verification(bad)

    out = first_verified([_decision(str(i)) for i in range(1, 6)], verify, 2, log=lambda _: 0)
    assert out.recommended is False and out.design == {"x": 1.0} and asked == [1.0, 2.0]
    assert len(out.tried) == 2 and out.verification.constraints_held["met"] == 3


def test_the_verdict_says_on_how_many_unseen_seeds_every_constraint_held():
    from pipeline.study.robust import verdict

    m = {"derailment_coefficient": {"verdict": "shown"}, "vertical_force_kN": {"verdict": "not shown"}}
    assert verdict(m, {"met": 10, "n": 10}).endswith("meets every constraint on 10 of 10 unseen seeds")
    assert verdict(m, {"met": 8, "n": 10}).endswith("meets every constraint on 8 of 10 unseen seeds only")
    assert np.isfinite(len(verdict(m)))


def test_a_benchmark_relative_constraint_is_judged_against_the_benchmark_on_the_same_unseen_seed():
    """'<= 1.1 * benchmark' on unseen track compares with the benchmark on that realisation, not with its
    training value; an absolute bound stays as resolved."""
    from types import SimpleNamespace

    from optimise.goals import Bounded
    from pipeline.study.robust import seeds_meeting_constraints
    from sim.result import SimResult

    cons = (parse_constraint("curve.wear_number_N", "<= 1.1 * benchmark"), parse_constraint("ride.sperling_lateral",
                                                                                            "<= 2.5"))  # fmt: skip
    study = SimpleNamespace(constraints=cons, outputs=["curve.wear_number_N", "ride.sperling_lateral"])
    bounded = Bounded((0, 1), ("<=", "<="), (110.0, 2.5), tuple(c.text for c in cons))  # training benchmark: 100

    def res(wear, w):
        return SimResult("ok", metrics={"curve.wear_number_N": wear, "ride.sperling_lateral": w})

    chosen = {1: res(130.0, 2.0), 2: res(130.0, 2.6), 3: res(115.0, 2.0)}
    bench = {1: res(120.0, 2.0), 2: res(120.0, 2.0), 3: res(100.0, 2.0)}  # the benchmark wears more on seeds 1, 2
    held = seeds_meeting_constraints(study, chosen, (1, 2, 3), bounded, bench)
    assert held["met"] == 1 and set(held["broken"]) == {"2", "3"}
    assert held["broken"]["2"] == ["ride.sperling_lateral <= 2.5"]  # 130 <= 1.1 x 120 there
    assert held["broken"]["3"] == ["curve.wear_number_N <= 1.1 * benchmark"]  # 115 > 1.1 x 100


def test_a_verified_decision_reads_back_as_it_was_stored():
    import json

    from optimise.decision import Decision
    from optimise.verified import first_verified

    out = first_verified([_decision("1"), _decision("2")], lambda d: _verification({}), 2, log=lambda _: 0)
    back = Decision.from_dict(json.loads(json.dumps(out.to_dict())))
    assert back == out and back.verification.passes and back.recommended
