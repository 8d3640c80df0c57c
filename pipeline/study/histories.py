"""Time histories of the benchmark and the chosen design, for the report.

The optimise stage simulates them once, after the decision (:func:`simulate_histories`), on the
first load case and, for a robust study, the first training realisation, and keeps them in
DIR/histories/ with the design they belong to (and, for a train, each car's metrics). The report
only reads them (:func:`load_history`): it never simulates.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from pipeline.study.study import Study
from sampling.evaluator import Evaluator, InlineExecutor, MemoryStore
from sampling.plan import EvaluationPlan
from sampling.realisations import with_track_seed

NAMES = ("benchmark", "chosen")


def _path(root: Path, name: str) -> Path:
    return Path(root) / "histories" / f"{name}.npz"


def load_history(root: Path, name: str, design: np.ndarray | None = None) -> dict | None:
    """The stored history ``name`` of the run in ``root`` (None if there is none, or if it belongs
    to another design than ``design``, in design units)."""
    path = _path(root, name)
    if not path.exists():
        return None
    with np.load(path) as d:
        h = {k: d[k] for k in d.files}
    stored = h.pop("design", None)
    if design is not None and (stored is None or not np.allclose(stored, design, rtol=1e-12, atol=0.0)):
        return None
    if "per_car_json" in h:  # a train: each car's metrics
        h["per_car"] = json.loads(str(h.pop("per_car_json")))
    return h


def simulate_histories(study: Study, chosen_design: dict[str, float] | None, executor=None, log=print) -> list[str]:
    """Simulate and store the benchmark's and the chosen design's ({name: value}, design units)
    histories that are not stored yet for these designs, in one batch on ``executor`` (the study's
    pool; in this process when None); returns the names simulated."""
    sp = study.space
    designs = {"benchmark": sp.benchmark()}
    if chosen_design:
        designs["chosen"] = sp.vector(chosen_design, check_bounds=False)
    todo = {n: x for n, x in designs.items() if load_history(study.store.root, n, x) is None}
    if not todo:
        return []
    sc = study.cases[0][1]
    if study.robust is not None:  # the first training realisation
        sc = with_track_seed(sc, study.robust.track_seeds[0], study.robust.sources)
    log(f"simulating the time histories for the report: {', '.join(todo)}")
    ev = Evaluator(MemoryStore(), executor or InlineExecutor(),
                   lambda d: sp.to_si(sp.vector(d, check_bounds=False)), retries=0, history=True)  # fmt: skip
    plan = EvaluationPlan(((study.cases[0][0], sc),))
    judged = ev.evaluate([sp.as_dict(x) for x in todo.values()], plan, "history").judged
    done = []
    for (name, x), r in zip(todo.items(), judged, strict=True):
        if not r.ok:
            log(f"{name}: no histories ({r.status}: {r.reason})")
            continue
        h = {k: v for k, v in r.history.items() if not k.endswith("_solver") and isinstance(v, np.ndarray)}
        if r.per_car:
            h["per_car_json"] = np.array(json.dumps(r.per_car))
        study.store.subdir("histories")
        np.savez(_path(study.store.root, name), design=np.asarray(x, dtype=float), **h)
        done.append(name)
    return done
