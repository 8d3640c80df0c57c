"""Robust objectives over the run store: every design on the same track seeds, verification on unseen ones.

With a ``robust`` section a design's stored row (table ``simulations``) holds the aggregate of its
metrics over the training seeds; each (design, seed, load case) is a separate simulation task,
stored in table ``realisations`` with its own status and maxima, deduplicated by model hash and
resumed one by one. A design's row is completed (aggregated) the moment its last realisation
finishes, so a killed study resumes at the realisation it stopped at.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json

import numpy as np

from optimise.verified import Verification
from pipeline.study.store import RealisationRuns
from pipeline.study.study import Study
from sampling.evaluator import Evaluator
from sampling.plan import EvaluationPlan
from sampling.realisations import Fidelity, RobustSpec, paired_difference
from sim.metrics import METRIC_KEYS, metric
from sim.result import SimResult


def evaluator(study: Study, executor, store=None) -> Evaluator:
    """The study's Evaluator over its run store's realisation runs (or over ``store``)."""
    space = study.space

    def to_si(design: dict) -> dict:
        return space.to_si(space.vector(design, check_bounds=False))

    return Evaluator(store or RealisationRuns(study.store), executor, to_si, retries=study.exp.sampling.retries)


def robust_hash(spec: RobustSpec, keys: list, plan: EvaluationPlan | None = None) -> str:
    """Hash of a design's aggregate: the aggregate settings (and the load cases' own), and every
    training run's model hash (``keys``: the Evaluator's run keys)."""
    head = {"aggregate": spec.aggregate, "k": spec.k, "alpha": spec.level}  # key as first stored: hashes hold
    if plan is not None and plan.case_aggregates:
        head["cases"] = {name: how.text for name, how in plan.case_aggregates}
    head = json.dumps(head, sort_keys=True)
    return hashlib.sha256("|".join([head, *(f"{k.case}:{k.seed}:{k.model_hash}" for k in keys)]).encode()).hexdigest()[
        :24
    ]


def simulate_robust(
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
    """Plan designs X (k, d) and simulate each on every training seed (or the first ``n_seeds``) ×
    load case (``screening``: a race's first rung, without the cases it runs on promoted designs
    only), at the study's fidelity or a cheaper one (its runs' role 'screen'); a design's row gets
    the aggregate of its per-seed metrics (each worst over the load cases), the number of
    realisations it stands on and its fidelity."""
    spec, space, store = study.robust, study.space, study.store
    ep = (study.plan if n_seeds is None else study.plan.first(n_seeds)).at(fidelity)
    if screening:
        ep = ep.screening()
    role = "train" if fidelity is None else "screen"
    ev = evaluator(study, executor)
    designs, plan = [], []
    for x in np.atleast_2d(X):
        space.check(x)
        designs.append(space.as_dict(x))
        plan.append((robust_hash(spec, ev.keys(designs[-1], ep, role)[0], ep), designs[-1]))
    label = None if fidelity is None else fidelity.label
    ids = store.plan(plan, origin, cycle, n_realisations=len(ep.seeds), fidelity=label)
    todo = {r["id"] for r in store.pending(ids)}
    if progress:
        progress.start(len(ids), already=len(ids) - len(todo))

    def on_design(i, results):
        result = ep.judge(results)
        store.record(ids[i], result)
        if progress:
            progress.advance(result.ok)

    ev.evaluate(designs, ep, role, on_design=on_design, skip={i for i, rid in enumerate(ids) if rid not in todo})
    if progress:
        progress.stop()
    return ids


def verify(study: Study, designs: dict[str, dict], executor, *, bounded, store=None) -> Verification:
    """``designs`` {"chosen": design, "benchmark": design} (design units) on every verification seed
    × load case (unseen track): per metric the paired difference chosen − benchmark [%] with a 95 %
    confidence interval over the seeds both completed, and its verdict; each constraint met on how
    many seeds. ``store``: the Evaluator's results store (default the study's run store);
    ``bounded``: the constraints resolved (the study's, or under an assumption set its own)."""
    spec = study.robust
    ep = study.plan.on_seeds(spec.verify_seeds)
    names = list(designs)
    got = evaluator(study, executor, store).evaluate([designs[n] for n in names], ep, "verify")
    per = dict(zip(names, got.per_seed, strict=True))
    out = paired_verdict(study, per["chosen"], per["benchmark"], spec.verify_seeds, bounded)
    return dataclasses.replace(out, cost=got.cost)


def paired_verdict(study: Study, chosen: dict, bench: dict, seeds, bounded) -> Verification:
    """The verification's figures from each design's per-seed results {seed: SimResult}: paired
    differences of the five metrics, the constraints per seed, the verdict."""
    both = [s for s in seeds if chosen[s].ok and bench[s].ok]
    failed = {
        f"{name} seed {s}": f"{r[s].status}: {r[s].reason}"
        for name, r in (("chosen", chosen), ("benchmark", bench))
        for s in seeds
        if not r[s].ok
    }
    metrics = {}
    for k in METRIC_KEYS:
        c = np.array([chosen[s].metrics[k] for s in both])
        b = np.array([bench[s].metrics[k] for s in both])
        metrics[k] = paired_difference(c, b) if len(both) else None
    held = seeds_meeting_constraints(study, chosen, seeds, bounded, bench)
    return Verification(
        seeds=tuple(seeds),
        paired_seeds=tuple(both),
        failed=failed,
        metrics=metrics,
        constraints=constraint_verification(study, chosen, bench, both, bounded),
        constraints_held=held,
        verdict=verdict(metrics, held if len(bounded) else None),
        chosen={str(s): chosen[s].metrics for s in both},
        benchmark={str(s): bench[s].metrics for s in both},
    )


def seed_bounds(study: Study, bounded, bench: SimResult | None) -> np.ndarray:
    """Each constraint's bound on one unseen seed: a benchmark-relative one ('<= 1.1 * benchmark')
    against the benchmark on that same seed (the comparison the constraint states, paired like every
    verdict here: the benchmark's training value stands on other realisations), the others as
    resolved (``bounded``). NaN where the benchmark's run on the seed has no value."""
    out = np.array(bounded.bounds, float)
    for j, c in enumerate(study.constraints):
        if c.reference == "benchmark":
            v = (bench.metrics or {}).get(c.metric) if bench is not None and bench.ok else None
            out[j] = c.bound(benchmark=v) if v is not None else np.nan
    return out


def _met(bounded, j: int, value: float, bound: float) -> bool:
    one = type(bounded)((0,), (bounded.senses[j],), (float(bound),), (bounded.names[j],))
    return bool(np.isfinite(bound) and one.met(np.array([[value]]))[0])


def constraint_verification(study: Study, chosen: dict, bench: dict, seeds: list, bounded) -> dict:
    """Per constraint (``bounded``, optimise.goals) on the unseen seeds both designs completed: the bound,
    the paired difference chosen − benchmark of its metric, and on how many seeds each design meets it
    (a benchmark-relative bound against the benchmark on the same seed, :func:`seed_bounds`)."""
    out = {}
    for j, (name, col) in enumerate(zip(bounded.names, bounded.columns, strict=True)):
        metric = study.outputs[col]
        have = [s for s in seeds if metric in chosen[s].metrics and metric in bench[s].metrics]
        c = np.array([chosen[s].metrics[metric] for s in have])
        b = np.array([bench[s].metrics[metric] for s in have])
        bounds = [seed_bounds(study, bounded, bench[s])[j] for s in have]
        out[name] = {
            "metric": metric,
            "bound": bounded.bounds[j],
            "paired": paired_difference(c, b) if len(have) else None,
            "chosen_met": sum(_met(bounded, j, v, bd) for v, bd in zip(c, bounds, strict=True)),
            "benchmark_met": sum(_met(bounded, j, v, bd) for v, bd in zip(b, bounds, strict=True)),
            "n": len(have),
        }
    return out


def seeds_meeting_constraints(study: Study, chosen: dict, seeds, bounded, bench: dict | None = None) -> dict:
    """On how many of ``seeds`` the chosen design ran and met every constraint (``bounded``; one
    relative to the benchmark against ``bench`` on the same seed) at once ({"met", "n", "broken":
    {seed: [constraint names]}}); a seed whose run failed counts as broken."""
    broken = {}
    for s in seeds:
        r = chosen.get(s)
        if r is None or not r.ok:
            broken[str(s)] = ["the run did not finish: " + (r.status if r is not None else "missing")]
            continue
        bounds = seed_bounds(study, bounded, (bench or {}).get(s))
        bad = [name for j, (name, col) in enumerate(zip(bounded.names, bounded.columns, strict=True))
               if not _met(bounded, j, r.metrics.get(study.outputs[col], np.nan), bounds[j])]  # fmt: skip
        if bad:
            broken[str(s)] = bad
    return {"met": len(seeds) - len(broken), "n": len(seeds), "broken": broken}


def verdict(metrics: dict, held: dict | None = None) -> str:
    """One sentence: in how many metrics an improvement is shown, where it is worse, and (``held``)
    on how many unseen seeds every constraint held."""
    shown = [metric(k).axis for k, m in metrics.items() if m and m["verdict"] == "shown"]
    worse = [metric(k).axis for k, m in metrics.items() if m and m["verdict"] == "worse"]
    if not any(metrics.values()):
        return "not verified: no verification seed completed for both designs"
    head = f"improvement shown in {len(shown)} of {len(metrics)} metrics" + (f" ({', '.join(shown)})" if shown else "")
    tail = f"; significantly WORSE in {', '.join(worse)}" if worse else "; not significantly worse in any"
    if held is not None:
        only = "" if held["met"] == held["n"] else " only"
        tail += f"; meets every constraint on {held['met']} of {held['n']} unseen seeds{only}"
    return head + tail
