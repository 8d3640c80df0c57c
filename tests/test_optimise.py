import numpy as np
import pytest

from optimise.accuracy import accuracy_criterion
from optimise.front import Front
from optimise.infill import select
from optimise.loop import LoopSettings, fitted_by, run_loop
from optimise.preference import hypervolume, shortlist
from surrogate.model import Settings, create

from .testproblems import ShiftedProblem

# results pass through trained networks: CI runs these again under other SIMD kernels (.ci/run)
pytestmark = pytest.mark.numerics


def test_criterion_on_hand_made_numbers():
    o = np.array([[1.1, 2.0], [0.9, 2.2]])
    y = np.array([[1.0, 2.0], [1.0, 2.0]])
    # row 1: 10 % + 0 %; row 2: 10 % + 10 % -> mean of sums = 15 %
    c = accuracy_criterion(o, y)
    assert c["criterion_pct"] == pytest.approx(15.0)
    assert c["per_metric_pct"] == pytest.approx([10.0, 5.0])
    # y = 0 is guarded by the floor instead of dividing by zero
    assert np.isfinite(accuracy_criterion([[1e-3]], [[0.0]], floor=1.0)["criterion_pct"])


def test_infill_strategies_pick_k_distinct_rows():
    F = np.random.default_rng(1).uniform(size=(50, 5))
    for strat in ("random", "spread"):
        idx = select(F, 10, strat, seed=3)
        assert len(set(idx.tolist())) == 10
    idx = select(F, 10, "uncertainty", seed=3, std=np.linspace(0, 1, 50)[:, None] * np.ones((1, 5)))
    assert 49 in idx


def test_decision_and_hypervolume():
    F = np.array([[0.5, 0.5], [0.1, 0.9], [0.9, 0.1]])
    assert shortlist(F, np.ones(2), "min_worst_ratio", None, 1)[0] == 0
    assert hypervolume(np.array([[0.5, 0.5]]), np.ones(2)) == pytest.approx(0.25)
    assert hypervolume(np.array([[1.5, 0.5]]), np.ones(2)) == 0.0


def test_decision_scores_choose_as_pymoo_does():
    """The shortlist's first is the argmin of scores(); for asf and pseudo_weights that is pymoo's own choice."""
    from pymoo.decomposition.asf import ASF
    from pymoo.mcdm.pseudo_weights import PseudoWeights

    rng = np.random.default_rng(4)
    limits = np.array([0.8, 160e3, 0.9, 60e3, 0.8])
    w = np.array([0.1, 0.3, 0.2, 0.25, 0.15])
    for _ in range(20):
        F = rng.uniform(0.2, 1.2, size=(40, 5)) * limits
        R = F / limits
        Z = (R - R.min(axis=0)) / (R.max(axis=0) - R.min(axis=0))
        assert shortlist(F, limits, "asf", w, 1)[0] == int(ASF().do(Z, 1.0 / w).argmin())
        assert shortlist(F, limits, "pseudo_weights", w, 1)[0] == int(PseudoWeights(w).do(R))
        assert shortlist(F, limits, "min_worst_ratio", None, 1)[0] == int(np.argmin(R.max(axis=1)))


def test_decision_confirmed_on_simulations_picks_the_best_simulated_design():
    """The shortlist is the best predicted rows; the choice is the best simulated one, failed
    simulations excluded; with confirm 1 it is the best predicted row (the paper)."""
    from optimise.decision import decide

    limits = np.ones(2)
    F = np.array([[0.50, 0.50], [0.52, 0.40], [0.45, 0.55], [0.9, 0.1], [0.6, 0.6]])  # worst ratios .5 .52 .55 .9 .6
    front = Front(X=np.arange(10.0).reshape(5, 2), F=F)
    truth = {0: [0.70, 0.5], 1: [np.nan, np.nan], 2: [0.56, 0.3], 4: [0.58, 0.1]}  # row 1 fails
    evaluate = lambda X: np.array([truth.get(int(x[0]) // 2, [1.0, 1.0]) for x in X])  # noqa: E731
    base = dict(
        population=10, generations=1, partitions=2, seed=0, infill_k=2, infill_strategy="random",
        criterion_pct=35.0, max_cycles=1, max_simulations=10, constraints=False,
        decision_method="min_worst_ratio", decision_weights=(0.5, 0.5),
    )  # fmt: skip
    one = decide(front, limits, LoopSettings(**base), evaluate)
    assert one.index == 0 and list(one.shortlist) == [0]
    four = decide(front, limits, LoopSettings(**base, decision_confirm=4), evaluate)
    assert list(four.shortlist) == [0, 1, 2, 4]  # best predicted first
    assert four.index == 2  # 0.56 simulated beats 0.58 and 0.70; the failed row 1 is excluded
    assert np.isnan(four.score_simulated[1]) and four.score_simulated[four.pick] == pytest.approx(0.56)
    every_fails = decide(
        front, limits, LoopSettings(**base, decision_confirm=2), lambda X: np.full((len(X), 2), np.nan)
    )
    assert every_fails.index == 0  # nothing simulated: the best prediction is kept (its failure is reported)
    data = (np.array([[50.0, 51.0], [52.0, 53.0], [4.0, 5.0]]), np.array([[0.57, 0.2], [0.55, 0.1], [0.56, 0.3]]))
    ignored = decide(front, limits, LoopSettings(**base, decision_confirm=4), evaluate, data)
    assert ignored.index == 2 and ignored.data_index is None  # include_simulated off: data not considered
    both = LoopSettings(**base, decision_confirm=4, decision_include_simulated=True)
    better = decide(front, limits, both, evaluate, data)
    assert better.index is None and better.data_index == 1 and list(better.x) == [52.0, 53.0]
    assert better.score == pytest.approx(0.55)
    tie = decide(front, limits, both, evaluate, (data[0][[0, 2]], data[1][[0, 2]]))  # 0.56 = the shortlist's best
    assert tie.index == 2 and tie.data_index is None  # a tie keeps the shortlisted front design


class MemoryRecorder:
    def __init__(self, X, Y):
        self.X, self.Y, self.cycles, self.models, self.fronts = list(X), list(Y), {}, {}, {}

    def add(self, X, Y):
        for x, y in zip(X, Y, strict=True):
            if np.all(np.isfinite(y)):
                self.X.append(x)
                self.Y.append(y)

    def training_data(self):
        return np.array(self.X), np.array(self.Y)

    def training_weights(self):
        return None

    def n_simulations(self):
        return len(self.X)

    def get_cycle(self, c):
        return self.cycles.get(c)

    def save_cycle(self, c, **f):
        self.cycles.setdefault(c, {}).update(f)

    def load_surrogate(self, c):
        return self.models.get(c)

    def save_surrogate(self, c, m):
        self.models[c] = m
        return f"m{c}"

    def load_front(self, c):
        return self.fronts.get(c)

    def save_front(self, c, f):
        self.fronts[c] = f
        return f"f{c}"


def _setup(max_cycles=6, fail_every=0):
    prob = ShiftedProblem("dtlz2", n_var=9, n_obj=5)
    rng = np.random.default_rng(0)
    X0 = rng.uniform(prob.lower, prob.upper, (60, 9))
    rec = MemoryRecorder(X0, prob(X0))
    calls = {"n": 0}

    def evaluator(X, *, origin, cycle):
        Y = prob(X)
        calls["n"] += 1
        if fail_every:
            Y[::fail_every] = np.nan
        rec.add(X, Y)
        return Y

    s = LoopSettings(
        population=60,
        generations=40,
        partitions=3,
        seed=1,
        infill_k=6,
        infill_strategy="random",
        criterion_pct=35.0,
        max_cycles=max_cycles,
        max_simulations=400,
        constraints=False,
        decision_method="min_worst_ratio",
        decision_weights=(0.2,) * 5,
    )
    names = [f"m{i}" for i in range(5)]

    def make():
        st = Settings(
            kind="paper_mlp", hidden=[32, 24], activations=["tanh", "softplus"], epochs=800, seed=2, output_scales={}
        )
        return create(st, prob.space.names, names, prob.space.cube)

    return prob, rec, evaluator, s, make


def _loop(prob, rec, evaluator, s, make, limit=3.0, **kw):
    kw.setdefault("train", fitted_by(make))
    return run_loop(
        evaluator=evaluator,
        recorder=rec,
        space=prob.space,
        limits=np.full(5, limit),
        settings=s,
        **kw,
    )


@pytest.mark.slow
def test_loop_converges_on_shifted_dtlz2():
    """The paper-style MLP loop meets its 35 % criterion on a smooth 9-variable problem. Which cycle
    depends on the SIMD kernels torch picks (measured: cycle 7 on an AVX-512 machine, 13 with
    ATEN_CPU_CAPABILITY=avx2, 15 with =default; the criterion of 6 random re-simulations scatters by
    ±15 points from cycle to cycle), so the budget is 25 cycles, not the cycle."""
    prob, rec, evaluator, s, make = _setup(max_cycles=25)
    out = _loop(prob, rec, evaluator, s, make)
    assert out.converged, rec.cycles
    last = rec.cycles[out.final_cycle]
    assert last["criterion_pct"] <= 35.0 and last["n_front"] > 0


def test_failed_resimulations_are_excluded_not_fatal():
    prob, rec, evaluator, s, make = _setup(max_cycles=1, fail_every=2)
    run_loop(
        evaluator=evaluator,
        recorder=rec,
        train=fitted_by(make),
        space=prob.space,
        limits=np.full(5, 3.0),
        settings=s,
    )
    c = rec.cycles[0]
    assert np.isfinite(c["criterion_pct"]) and c["n_failed"] == 3


def test_a_raced_cycle_judges_its_criterion_on_the_designs_on_every_realisation():
    """With re-simulations raced over the realisations (optimise.loop.Simulated), a design left on
    fewer realisations carries their scatter as well as the surrogate's error: the criterion is the
    paper's over the designs on every realisation only. A wild estimate on one realisation (×3)
    leaves it where the exact re-simulations put it."""
    from optimise.loop import Simulated

    crit = {}
    for label, wild in (("exact", False), ("raced", True)):
        prob, rec, _, s, make = _setup(max_cycles=1)

        def evaluator(X, *, origin, cycle, wild=wild, prob=prob, rec=rec):
            Y = prob(X)
            rec.add(X, Y)
            full = np.ones(len(X), bool)
            if wild:
                full[::2] = False
                Y = Y.copy()
                Y[::2] *= 3.0  # what one realisation might read
            return Simulated(Y, full) if wild else Y

        _loop(prob, rec, evaluator, s, make)
        crit[label] = rec.cycles[0]["criterion_pct"]
    prob, rec, _, s, make = _setup(max_cycles=1)

    def evaluator_half(X, *, origin, cycle):  # the exact values of the designs on every realisation only
        Y = prob(X)
        rec.add(X, Y)
        keep = np.ones(len(X), bool)
        keep[::2] = False
        return Simulated(np.where(keep[:, None], Y, np.nan), keep)

    _loop(prob, rec, evaluator_half, s, make)
    assert crit["raced"] == pytest.approx(rec.cycles[0]["criterion_pct"], rel=1e-9)
    assert np.isfinite(crit["raced"]) and crit["raced"] != pytest.approx(crit["exact"], rel=1e-3)


def test_resume_mid_loop_gives_the_same_result():
    prob, rec, evaluator, s, make = _setup(max_cycles=2)
    kw = dict(train=fitted_by(make), space=prob.space, limits=np.full(5, 1.2))
    run_loop(evaluator=evaluator, recorder=rec, settings=s, **kw)  # uninterrupted, 2 cycles
    full = {c: dict(v) for c, v in rec.cycles.items()}
    prob2, rec2, evaluator2, s2, _ = _setup(max_cycles=2)
    from dataclasses import replace

    run_loop(evaluator=evaluator2, recorder=rec2, settings=replace(s2, max_cycles=1), **kw)  # "killed" after 1
    run_loop(evaluator=evaluator2, recorder=rec2, settings=s2, **kw)  # resumed
    for c in full:
        assert rec2.cycles[c]["criterion_pct"] == pytest.approx(full[c]["criterion_pct"], rel=1e-12)


def test_loop_stops_when_every_resimulation_fails():
    prob, rec, evaluator, s, make = _setup(max_cycles=4, fail_every=1)
    out = _loop(prob, rec, evaluator, s, make)
    assert not out.converged and "failed" in out.reason and list(rec.cycles) == [0]


def test_min_cv_r2_refuses_a_criterion_met_by_a_poor_surrogate():
    from dataclasses import replace

    for r2_m1, converged, n_cycles in ((0.1, False, 2), (0.6, True, 1)):
        prob, rec, evaluator, s, make = _setup(max_cycles=2)
        out = _loop(
            prob,
            rec,
            evaluator,
            replace(s, criterion_pct=1e9, min_cv_r2=0.5),
            make,
            train=lambda X, Y, w=None, r=r2_m1, m=make: (m().fit(X, Y, weights=w), {"r2": {"m0": 0.9, "m1": r}}),
        )
        assert out.converged is converged and len(rec.cycles) == n_cycles


def test_trust_region_keeps_the_front_near_the_simulated_designs():
    from optimise.loop import optimise_on, trust_radius

    prob, rec, evaluator, s, make = _setup()
    X = np.random.default_rng(3).uniform(0.0, 0.3, (60, 9))  # data only in a corner of the box
    model = make().fit(X, prob(X))
    from dataclasses import replace

    s = replace(s, trust_radius_factor=1.0, population=40, generations=30)
    front = optimise_on(model, prob.space, np.full(5, 3.0), s, 0, X_train=X)
    r = trust_radius(X, prob.space, 1.0)
    d = np.sqrt(((front.X[:, None, :] - X[None, :, :]) ** 2).sum(axis=2)).min(axis=1)
    assert len(front.X) > 0 and np.all(d <= r + 1e-9)
    free = optimise_on(model, prob.space, np.full(5, 3.0), replace(s, trust_radius_factor=None), 0)
    assert np.sqrt(((free.X[:, None, :] - X[None, :, :]) ** 2).sum(axis=2)).min(axis=1).max() > r


def test_output_floor_keeps_predictions_within_reach_of_the_simulations():
    from dataclasses import replace

    from optimise.loop import optimise_on

    prob, rec, evaluator, s, make = _setup()
    X = np.random.default_rng(4).uniform(0.0, 1.0, (60, 9))
    Y = prob(X)
    model = make().fit(X, Y)
    s = replace(s, population=40, generations=30)
    free = optimise_on(model, prob.space, np.full(5, 3.0), s, 0)
    floor = Y.min(axis=0) - 0.05 * np.ptp(Y, axis=0)
    assert (free.F < floor - 1e-9).any()  # unguarded, NSGA-III finds predictions beyond any data
    guarded = optimise_on(
        model, prob.space, np.full(5, 3.0), replace(s, output_floor_margin=0.05), 0, X_train=X, Y_train=Y
    )
    assert len(guarded.F) > 0 and np.all(guarded.F >= floor - 1e-9)


@pytest.mark.slow
def test_polish_moves_front_points_onto_the_true_front_of_an_exact_model():
    """DTLZ2's front needs the distance variables x5..x9 at 0.5 (g = 0); a front with them
    off 0.5 is dominated by the same angles with g = 0, and polishing on the exact function
    finds that: g falls, and every moved point dominates its start."""
    from optimise.polish import polish_front

    prob = ShiftedProblem("dtlz2", 9, 5)
    rng = np.random.default_rng(4)
    X = np.hstack([rng.uniform(0.1, 0.9, (30, 4)), rng.uniform(0.25, 0.75, (30, 5))])
    F = prob(X)

    def exact(Z):
        return prob(Z), None

    g0 = ((X[:, 4:] - 0.5) ** 2).sum(axis=1)
    Xp, Fp, moved = polish_front(exact, X, F, prob.space)
    g1 = ((Xp[:, 4:] - 0.5) ** 2).sum(axis=1)
    assert moved >= 25
    assert np.median(g1) < 0.1 * np.median(g0)
    assert np.all(Fp <= F + 1e-12)
    np.testing.assert_allclose(Fp, prob(Xp))
    # a constraint that refuses every new point leaves the front as it was
    Xr, Fr, moved_r = polish_front(exact, X, F, prob.space, feasible=lambda Z: np.zeros(len(Z), bool))
    assert moved_r == 0 and np.array_equal(Xr, X) and np.array_equal(Fr, F)
    # with simulated designs, no point ends farther from its nearest one than it started;
    # a front made of simulated designs stays where it is
    data = np.random.default_rng(6).uniform(0.0, 1.0, (40, 9))

    def nearest(Z):
        return np.sqrt(((Z[:, None, :] - data[None, :, :]) ** 2).sum(axis=2)).min(axis=1)

    Xd, Fd, moved_d = polish_front(exact, X, F, prob.space, data=data)
    assert 0 < moved_d < moved
    assert np.all(nearest(Xd) <= nearest(X) + 1e-12)
    assert np.all(Fd <= F + 1e-12)
    cut = ~np.all(np.isclose(Xd, X), axis=1) & ~np.all(np.isclose(Xd, Xp), axis=1)
    assert cut.any()  # some moves were cut back part of the way rather than dropped
    Xs, _, moved_s = polish_front(exact, X, F, prob.space, data=X)
    assert moved_s == 0 and np.array_equal(Xs, X)


def test_optimistic_infill_takes_half_from_the_lower_confidence_bound_pool():
    """Half the picks come from NSGA-III on mean − β·std: designs where the ensemble disagrees
    (std larger than on its own front), re-simulated and judged by the mean prediction."""
    from dataclasses import replace

    prob, rec, evaluator, s, make = _setup(max_cycles=1)

    def make_ens():
        st = Settings(
            kind="ensemble",
            hidden=[32, 24],
            activations=["tanh", "softplus"],
            epochs=400,
            seed=2,
            output_scales={},
            ensemble_size=3,
        )
        return create(st, prob.space.names, [f"m{i}" for i in range(5)], prob.space.cube)

    s = replace(s, infill_strategy="optimistic", infill_k=6, population=40, generations=30)
    _loop(prob, rec, evaluator, s, make_ens)
    front, c = rec.fronts[0], rec.cycles[0]
    n_pool = len(front.pool_X)
    idx = np.array(c["infill_index"])
    assert n_pool > 0 and (idx < n_pool).sum() == 3 and (idx >= n_pool).sum() == 3
    model = rec.models[0]
    mean, std = model.predict(front.pool_X)
    np.testing.assert_allclose(front.pool_F, mean)
    np.testing.assert_allclose(front.pool_lcb, mean - 2.0 * std)
    # the pool looks where the ensemble is less sure than on its own front
    rel = lambda sd, m: np.median((sd / m).sum(axis=1))  # noqa: E731
    assert rel(std, mean) > rel(front.std, front.F)
    # the re-simulated designs are the candidates picked, in the training data now
    from optimise.infill import candidates

    Xc, _ = candidates(front)
    Xtr, _ = rec.training_data()
    np.testing.assert_allclose(Xtr[-6:], Xc[idx])
    with pytest.raises(ValueError, match="optimistic infill needs"):
        _loop(*_setup(max_cycles=1)[:3], s, make)  # a single network has no std


@pytest.mark.slow
def test_final_polish_improves_predictions_within_the_trust_region():
    from dataclasses import replace

    from optimise.loop import decision_front, optimise_on, trust_radius

    prob, rec, evaluator, s, make = _setup()
    X = np.random.default_rng(5).uniform(0.0, 1.0, (60, 9))
    Y = prob(X)
    model = make().fit(X, Y)
    s = replace(s, population=40, generations=20, trust_radius_factor=1.0, polish="final")
    limits = np.full(5, 3.0)
    front = optimise_on(model, prob.space, limits, s, 0, X_train=X, Y_train=Y)
    out = decision_front(model, front, prob.space, limits, s, X, Y)
    assert out.n_polished > 0
    assert np.all(out.F <= front.F + 1e-12)  # no predicted metric got worse
    np.testing.assert_allclose(out.F, model.predict(out.X)[0])
    r = trust_radius(X, prob.space, 1.0)
    d = np.sqrt(((out.X[:, None, :] - X[None, :, :]) ** 2).sum(axis=2)).min(axis=1)
    assert np.all(d <= r + 1e-9)
    assert decision_front(model, front, prob.space, limits, replace(s, polish="off"), X, Y) is front


def test_a_surrogate_that_cannot_be_fitted_stops_the_loop_with_the_reason():
    from surrogate.model import SurrogateFitError

    prob, rec, evaluator, s, make = _setup(max_cycles=3)

    class Unfittable:
        def fit(self, X, Y, weights=None):
            raise SurrogateFitError("output 'm0': kernel matrix singular")

    out = _loop(prob, rec, evaluator, s, lambda: Unfittable())
    assert not out.converged and out.final_cycle is None
    assert "could not be fitted to 60 simulations" in out.reason and "singular" in out.reason
