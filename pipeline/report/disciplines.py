"""The constraints across the load cases, their verification, and the crosswind objective against each
constrained metric."""

from __future__ import annotations

import numpy as np

from pipeline.errors import StageError
from pipeline.report import figures
from pipeline.report.context import Context
from sim.metrics import REGISTRY, shown


def label(name: str) -> str:
    """A metric's report label with the case it is measured in: 'Sperling W lateral [-] (ride)'."""
    case, _, key = name.rpartition(".")
    text = figures.UNITS.get(key) or (REGISTRY[key].titled if key in REGISTRY else key)
    return f"{text} ({case})" if case else text


def disciplines(r: Context) -> None:
    """The constraints on the other disciplines: per constraint the bound, benchmark and chosen
    design on the training realisations, pass or fail, and the verification on unseen track; then
    the two-metric fronts of the safety objective H against each constrained metric."""
    study, doc, bench, chosen = r.study, r.doc, r.bench, r.chosen
    if not study.constraints:
        return
    doc.heading("Disciplines: constraints across the load cases")
    try:
        bounded = study.bounded()
    except StageError as exc:
        doc.warning(f"WARNING: the constraints cannot be resolved yet: {exc}")
        return
    ver = chosen.verification.constraints if chosen and chosen.verification else None
    doc.para(
        "Each constraint holds a metric of one load case to a bound (a standard's limit, or a factor on the "
        "benchmark's own value). NSGA-III met them on the surrogate's predictions (pymoo's constraint handling); "
        "the decision met them on the simulations. 'verified' is the chosen design against the benchmark on the "
        "unseen realisations, every case on every one of them."
    )
    rows = []
    chosen_row = next((x for x in r.sims if chosen and x["id"] == chosen.simulation_id), None)
    for j, (text, col) in enumerate(zip(bounded.names, bounded.columns, strict=True)):
        metric = study.outputs[col]
        b = (bench or {}).get("metrics", {}).get(metric) if bench else None
        c = (chosen.simulated or {}).get(metric) if chosen else None
        b_loc = ((bench or {}).get("max_location") or {}).get(metric)
        c_loc = ((chosen_row or {}).get("max_location") or {}).get(metric)
        one = bounded.one(j)
        verdict = "pass" if c is not None and one.met(np.array([[c]]))[0] else ("FAIL" if c is not None else "—")
        v = (ver or {}).get(text)
        if v and v["paired"]:
            m = v["paired"]
            checked = (
                f"{m['mean_diff_pct']:+.1f} % [{m['ci_low_pct']:+.1f}, {m['ci_high_pct']:+.1f}]; "
                f"meets on {v['chosen_met']}/{v['n']} (benchmark {v['benchmark_met']}/{v['n']})"
            )
        else:
            checked = "—"
        rows.append([label(metric), f"{bounded.senses[j]} {bounded.bounds[j]:.4g}", text.split(" ", 1)[1],
                     shown(metric, b, b_loc), shown(metric, c, c_loc), verdict, checked])  # fmt: skip
    doc.table(
        [
            "measure (case)",
            "bound",
            "as configured",
            "benchmark",
            "chosen",
            "",
            "verified: chosen − benchmark [95 % CI]",
        ],  # fmt: skip
        rows,
        name="disciplines",
    )
    _fronts(r, bounded)


def _fronts(r: Context, bounded) -> None:
    """The safety objective H against each constrained metric over every simulated design, with the
    benchmark and the chosen design marked."""
    study, doc, bench, chosen = r.study, r.doc, r.bench, r.chosen
    ok = [s for s in r.designs if s["metrics"]]
    H = "wheelset_lateral_force_kN"
    panels, bp, cp = [], [], []
    safety = ", ".join(n for n, _ in study.cases if n not in study.loaded.own)
    for j, col in enumerate(bounded.columns):
        metric = study.outputs[col]
        x = np.array([s["metrics"].get(H, np.nan) for s in ok], float)
        y = np.array([s["metrics"].get(metric, np.nan) for s in ok], float)
        panels.append((f"{figures.UNITS[H]} ({safety})", label(metric), x, y, bounded.bounds[j], bounded.senses[j]))
        bp.append((bench["metrics"][H], bench["metrics"][metric]) if bench and metric in bench["metrics"] else None)
        sim = chosen.simulated if chosen else None
        cp.append((sim[H], sim[metric]) if sim and metric in sim else None)
    doc.figure(
        figures.discipline_fronts(panels, bp, cp),
        "discipline_fronts",
        "The crosswind objective H against each constrained metric over every simulated design (training "
        "realisations): which disciplines trade against crosswind safety. The line is the pair's non-dominated set.",
    )
