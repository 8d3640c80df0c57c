"""The sample stage: designs planned in the store and simulated through the Evaluator (robust or not), the
benchmark and the Latin hypercube, and successive halving over the realisations."""

from __future__ import annotations

import json
import time

import numpy as np

from optimise.goals import Bounded
from pipeline.study.records import metric_array
from pipeline.study.robust import simulate_robust
from pipeline.study.study import Study
from sampling.evaluator import Evaluator, MemoryStore, judge
from sampling.lhs import latin_hypercube, quality
from sampling.realisations import Fidelity
from sim.metrics import METRIC_KEYS


def simulate_designs(
    study: Study,
    X: np.ndarray,
    origin: str,
    cycle: int | None,
    executor,
    progress=None,
    n_seeds: int | None = None,
    fidelity: Fidelity | None = None,
    screening: bool = False,
) -> list[int]:
    """Plan designs X (k, d) in the store and simulate those not already done (with a ``robust``
    section: each on every training seed, or on the first ``n_seeds``, at the study's fidelity or a
    cheaper one, aggregated, ``screening`` without the cases a race runs on promoted designs only;
    pipeline/study/robust.py)."""
    if study.robust is not None:
        return simulate_robust(study, X, origin, cycle, executor, progress, n_seeds=n_seeds, fidelity=fidelity,
                               screening=screening)  # fmt: skip
    ep, space = study.plan, study.space
    designs = []
    for x in np.atleast_2d(X):
        space.check(x)
        designs.append(space.as_dict(x))
    ids = study.store.plan([(ep.hash(space.to_si(space.vector(d))), d) for d in designs], origin, cycle)
    todo = {r["id"] for r in study.store.pending(ids)}
    if progress:
        progress.start(len(ids), already=len(ids) - len(todo))

    def on_design(i, results):
        result = judge(ep, results, space.to_si(space.vector(designs[i])))
        study.store.record(ids[i], result)
        if progress:
            progress.advance(result.ok)

    ev = Evaluator(MemoryStore(), executor, lambda d: space.to_si(space.vector(d, check_bounds=False)),
                   retries=study.exp.sampling.retries)  # fmt: skip
    ev.evaluate(designs, ep, "train", on_design=on_design, skip={i for i, rid in enumerate(ids) if rid not in todo})
    if progress:
        progress.stop()
    return ids


def stage_sample(study: Study, executor, n: int | None = None, progress=None) -> dict:
    """Benchmark design plus an n-point optimised Latin hypercube, all simulated."""
    t0 = time.perf_counter()
    s = study.exp.sampling
    n = n or s.n_initial
    X = latin_hypercube(study.space, n, seed=s.seed, optimization=s.lhs_optimization)
    q = quality(study.space, X)
    study.store.set_meta("lhs_quality", q)
    study.store.set_meta("cases", case_fidelities(study))
    simulate_designs(study, study.space.benchmark()[None, :], "benchmark", None, executor)
    bounded = study.bounded()  # the constraints need the benchmark's metrics: refused here, before the sample's work
    rungs = study.robust.sample_rungs if study.robust is not None else None
    if rungs:
        ids, _, record = race(study, X, "lhs", None, executor, rungs, bounded, progress=progress)
        study.store.set_meta("halving", record)
    else:
        ids = simulate_designs(study, X, "lhs", None, executor, progress=progress)
    rows = study.store.by_ids(ids)
    before = json.loads(study.store.get_meta("sample_wall_s") or "0")  # a resumed stage adds its own time
    study.store.set_meta("sample_wall_s", before + time.perf_counter() - t0)
    return {
        "planned": len(ids),
        "ok": sum(r["status"] == "ok" for r in rows),
        "failed": sum(r["status"] not in ("ok", "pending") for r in rows),
        "lhs_quality": q,
    }


def case_fidelities(study: Study) -> dict:
    """Each load case's fidelity as the status reports it: role, step [ms], simulated time [s], the
    training realisations it runs on, and race 'promoted' where a race runs it on promoted designs only."""
    seeds = dict(study.loaded.case_seeds)
    n = study.n_training_realisations
    out = {
        name: {
            "role": "other discipline" if name in study.loaded.own else "safety",
            "step_ms": sc.solver.step * 1e3,
            "end_time_s": sc.solver.end_time,
            "training_realisations": seeds.get(name, n),
        }
        for name, sc in study.cases
    }
    for name in study.loaded.promoted:  # run on the designs a race promotes past its first rung only
        out[name]["race"] = "promoted"
    return out


def race(
    study: Study,
    X: np.ndarray,
    origin: str,
    cycle: int | None,
    executor,
    rungs: tuple[int, ...],
    bounded: Bounded,
    progress=None,
) -> tuple[list[int], np.ndarray, dict]:
    """Successive halving over the training realisations (Jamieson & Talwalkar, "Non-stochastic best
    arm identification and hyperparameter optimization", AISTATS 2016), the realisations as the
    resource: every design X (k, d) on the first ``rungs[0]`` realisations, then at each further rung
    the best ``keep_fraction`` of the rung before (:func:`promoted`, the constraints ``bounded``
    resolved) on the first ``rungs[i]``. The rungs before the last run at
    ``robust.screening_fidelity`` when one is given (a cheaper step that ranks the designs as the
    study's does: benchmarks/bench_fidelity.py), the last on every realisation at the study's
    fidelity. The first rung leaves out the load cases the config runs on promoted designs only
    (``race: promoted``: the other disciplines' cases, run from the second rung on). Returns each
    design's row id on the most realisations it received, which designs stand on every one, and the
    race's record {"rungs", "designs" per rung, "fidelity"}."""
    rob = study.robust
    fid = rob.screening_fidelity
    ids = simulate_designs(study, X, origin, cycle, executor, progress, n_seeds=rungs[0], fidelity=fid,
                           screening=True)  # fmt: skip
    latest = np.array(ids)
    alive = np.arange(len(latest))
    sizes = [len(alive)]
    for i, n in enumerate(rungs[1:], start=1):
        alive = alive[promoted(study, study.store.by_ids(latest[alive].tolist()), rob.keep_fraction, bounded)]
        sizes.append(len(alive))
        if not len(alive):
            break
        last = i == len(rungs) - 1
        latest[alive] = simulate_designs(study, X[alive], origin, cycle, executor, progress,
                                         n_seeds=None if last else n, fidelity=None if last else fid)  # fmt: skip
    full = np.zeros(len(latest), bool)
    if len(sizes) == len(rungs):
        full[alive] = True
    record = {"rungs": list(rungs), "designs": sizes, "fidelity": fid.label if fid else None}
    return latest.tolist(), full, record


def promoted(study: Study, rows: list[dict], fraction: float, bounded: Bounded) -> np.ndarray:
    """Successive halving's rung: of designs aggregated on the first realisations (``rows``), the
    ⌈fraction · n⌉ that go on to more realisations, best first by (no constraint broken, non-dominated
    rank of the five metrics ÷ limits, worst ratio); a failed design goes no further, and a constraint
    not measured yet (its case runs on promoted designs only) counts as unbroken. Sorted indices into
    ``rows``."""
    from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting

    Y = metric_array(rows, study.outputs)
    ok = np.all(np.isfinite(Y[:, : len(METRIC_KEYS)]), axis=1)
    k = min(int(np.ceil(fraction * len(rows))), int(ok.sum()))
    if k == 0:
        return np.zeros(0, int)
    idx = np.flatnonzero(ok)
    R = Y[idx, : len(METRIC_KEYS)] / study.limits
    rank = np.empty(len(idx), int)
    for level, front in enumerate(NonDominatedSorting().do(R)):
        rank[front] = level
    broken = bounded.broken(Y[idx]) if len(bounded) else np.zeros(len(idx), bool)
    order = np.lexsort((R.max(axis=1), rank, broken))
    return np.sort(idx[order[:k]])
