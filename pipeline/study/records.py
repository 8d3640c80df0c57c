"""The one read API over a study's run store that the stages and the report share: stored rows as designs
and metric arrays, which stand on every realisation, the training data, stored fronts, and where a run stands."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from optimise.decision import Decision
from optimise.front import Front
from pipeline.study.store import RunStore
from pipeline.study.study import Study
from sim.metrics import METRIC_KEYS


def metric_array(rows: list[dict], names: list[str] | tuple[str, ...] = METRIC_KEYS) -> np.ndarray:
    """Metrics ``names`` (default the five safety metrics; their units) of stored simulation rows as
    an (n, m) array: NaN rows where not 'ok', NaN where a metric was not measured (a load case a race
    runs on promoted designs only)."""

    def row(r):
        m = r["metrics"] or {}
        if r["status"] != "ok":
            return [np.nan] * len(names)
        return [m.get(k, np.nan) for k in names]

    return np.array([row(r) for r in rows], dtype=float).reshape(-1, len(names))


def successful_rows(study: Study) -> list[dict]:
    """The store's successful simulations of this study's designs, in simulation order; a design
    aggregated on several realisation sets (robust.initial_seeds: first on a few, then on all) once,
    its row on the most."""
    rows = [r for r in study.store.simulations(status="ok") if r["origin"] != "single"]
    best: dict[str, dict] = {}

    def standing(r):  # the study's own fidelity first, then the most realisations
        return (r.get("fidelity") is None, realisations_of(study, r))

    for r in rows:
        key = design_key(r)
        if key not in best or standing(r) > standing(best[key]):
            best[key] = r
    keep = {id(r) for r in best.values()}
    return [r for r in rows if id(r) in keep]


def evaluated_cycles(store: RunStore) -> list[dict]:
    """The loop's cycles whose re-simulated candidates have been evaluated, in order."""
    return [c for c in store.cycles() if c["stage"] == "evaluated"]


def design_key(row: dict) -> str:
    """A stored row's design as a key: the same design under any origin or realisation set."""
    return json.dumps(row["design"], sort_keys=True)


def realisations_of(study: Study, row: dict) -> int:
    """The training realisations a stored design's aggregate stands on (all of them unless stored fewer)."""
    return int(row.get("n_realisations") or study.n_training_realisations)


def on_every_realisation(study: Study, row: dict) -> bool:
    """Whether a stored design's aggregate stands on every training realisation at the study's fidelity."""
    return row.get("fidelity") is None and realisations_of(study, row) == study.n_training_realisations


def training_weights(study: Study, rows: list[dict] | None = None) -> np.ndarray | None:
    """Each training row's weight, its realisations ÷ all training realisations; None when every row
    stands on all of them (every sample alike)."""
    rows = successful_rows(study) if rows is None else rows
    full = study.n_training_realisations
    n = np.array([realisations_of(study, r) for r in rows], dtype=float)
    return None if not len(n) or np.all(n == full) else n / full


def training_data(study: Study, rows: list[dict] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Designs X (n, d) and outputs Y (n, m) (:attr:`Study.outputs`: the five safety metrics, then the
    constrained metrics) of the successful simulations (or of ``rows``)."""
    rows = successful_rows(study) if rows is None else rows
    X = np.array([study.space.vector(r["design"], check_bounds=False) for r in rows]).reshape(-1, study.space.dim)
    return X, metric_array(rows, study.outputs)


def save_front_file(path: Path, front: Front, study: Study) -> str:
    """Write a front to ``path``; its path relative to the run directory."""
    return str(front.save(path).relative_to(study.store.root))


def load_front_file(path: Path) -> Front:
    """A stored front (:meth:`optimise.front.Front.load`)."""
    return Front.load(path)


def status(run_dir: str | Path) -> dict:
    """Where a run stands (read-only; works while another process writes)."""
    store = RunStore(run_dir, writer=False, create=False)
    try:
        cycles = [
            {
                "cycle": c["cycle"],
                "criterion_pct": c["criterion_pct"],
                "hypervolume": c["hypervolume"],
                "n_front": c["n_front"],
                "n_train": c["n_train"],
                "stage": c["stage"],
            }
            for c in store.cycles()
        ]
        chosen = store.get_meta("chosen")
        loop = store.get_meta("loop")
        return {
            "experiment": store.get_meta("experiment"),
            "simulations": sum(store.counts().values()),
            "by_status": store.counts(),
            "cycles": cycles,
            "accounting": {
                **store.accounting(),
                "sample_wall_s": json.loads(store.get_meta("sample_wall_s") or "null"),
                "loop_wall_s": json.loads(loop).get("wall_time_s") if loop else None,
                "cases": json.loads(store.get_meta("cases") or "null"),
                "halving": json.loads(store.get_meta("halving") or "null"),
            },
            "converged": bool(json.loads(loop)["converged"]) if loop else False,
            "chosen": _status_chosen(Decision.from_dict(json.loads(chosen))) if chosen else None,
        }
    finally:
        store.close()


def _status_chosen(chosen: Decision) -> dict:
    out = {"design": chosen.design, "predicted": chosen.predicted, "simulated": chosen.simulated}
    ver = chosen.verification
    if ver:
        out["verification"] = {
            k: {f: m[f] for f in ("mean_diff_pct", "ci_low_pct", "ci_high_pct", "n", "verdict")}
            for k, m in ver.metrics.items()
            if m
        }
        out["verification_verdict"] = ver.verdict
    return out
