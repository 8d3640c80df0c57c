"""Verdicts under each assumption set (pipeline/study/assumptions.py): a design verified against the
benchmark on the study's unseen realisations, once per set, with common random numbers.

The nominal set is the study's own verification, on its run store: stored runs are reused. Every
other set runs in a store of its own beside the study's (``DIR/assumptions/``) that reads the study's
first, so a set runs only what it changes (a wind variant leaves the runs of a no-wind case as they
are). A set's benchmark-relative constraints take the benchmark's training aggregate under that set.
"""

from __future__ import annotations

from pathlib import Path

from pipeline.study.assumptions import Assumptions, with_set
from pipeline.study.robust import evaluator, verify
from pipeline.study.sample import simulate_designs
from pipeline.study.store import RealisationRuns, RunStore
from pipeline.study.study import Study
from sampling.evaluator import LayeredStore


def side_store(study: Study, assumptions: Assumptions) -> RunStore:
    """The store of the runs assumption sets change, beside the study's."""
    store = RunStore(Path(study.store.root) / "assumptions")
    store.bind_config(f"{study.exp.name} under {assumptions.name}", study.loaded.config_hash, {}, {})
    return store


def verify_sets(study: Study, design: dict, assumptions: Assumptions, executor, log=print) -> dict:
    """``design`` (design units) against the benchmark under every set: per set the verification
    (pipeline/robust.verify: paired differences, constraints per seed, verdict) and the CPU seconds
    of the runs it simulated."""
    bench = study.space.as_dict(study.space.benchmark())
    simulate_designs(study, study.space.benchmark()[None, :], "benchmark", None, executor)
    side = None
    out = []
    try:
        for s in assumptions.sets:
            log(f"assumption set {s.name!r}: {s.sources}")
            if s.nominal:
                ver = verify(study, {"chosen": design, "benchmark": bench}, executor, bounded=study.bounded())
                cpu = ver.cost["cpu_s"]
            else:
                side = side or side_store(study, assumptions)
                under = Study(loaded=with_set(study.loaded, s), store=study.store, space=study.space)
                layered = LayeredStore(RealisationRuns(side), RealisationRuns(study.store))
                trained = evaluator(under, executor, layered).evaluate([bench], under.plan, "train")
                ver = verify(under, {"chosen": design, "benchmark": bench}, executor, store=layered,
                             bounded=under.bounded(trained.judged[0].metrics or {}))  # fmt: skip
                cpu = ver.cost["cpu_s"] + trained.cost["cpu_s"]
            out.append({"name": s.name, "variants": [v.name for v in s.variants], "sources": s.sources,
                        "verification": ver.to_dict(), "cpu_s": cpu})  # fmt: skip
    finally:
        if side is not None:
            side.close()
    return {"design": design, "assumptions": str(assumptions.path), "sets": out}


def summary(result: dict) -> dict:
    """The ``--json`` form: per set the verdict per metric {diff_pct, ci_low_pct, ci_high_pct, shown}
    and per constraint on how many unseen seeds each design met it."""
    sets = []
    for s in result["sets"]:
        ver = s["verification"]
        verdict = {
            k: None
            if m is None
            else {
                "diff_pct": m["mean_diff_pct"],
                "ci_low_pct": m["ci_low_pct"],
                "ci_high_pct": m["ci_high_pct"],
                "shown": m["verdict"] == "shown",
                "verdict": m["verdict"],
            }  # fmt: skip
            for k, m in ver["metrics"].items()
        }
        constraints = {
            name: {
                "chosen_met": c["chosen_met"],
                "benchmark_met": c["benchmark_met"],
                "n": c["n"],
                "bound": c["bound"],
            }  # fmt: skip
            for name, c in ver["constraints"].items()
        }
        sets.append({"name": s["name"], "variants": s["variants"], "sources": s["sources"], "verdict": verdict,
                     "constraints": constraints, "constraints_held": ver["constraints_held"],
                     "headline": ver["verdict"], "cpu_s": s["cpu_s"]})  # fmt: skip
    return {"design": result["design"], "assumptions": result["assumptions"], "sets": sets}
