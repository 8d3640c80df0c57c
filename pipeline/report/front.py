"""The Pareto front and the interactive view of every design."""

from __future__ import annotations

import numpy as np

from optimise.front import Front
from pipeline.report import figures
from pipeline.report.context import Context, metric_vector
from pipeline.study.records import load_front_file, realisations_of
from pipeline.study.train import load_surrogate
from sim.metrics import METRIC_KEYS
from surrogate.model import ModelMismatchError


def pareto_front(r: Context) -> tuple[object, Front | None]:
    """The front the design was chosen from; returns the final surrogate (None if unreadable) and
    that front (None before any cycle)."""
    study, store, sp, out, doc, limits, chosen = r.study, r.store, r.sp, r.out, r.doc, r.limits, r.chosen
    cycles, bvec, cvec = r.cycles, r.bvec, r.cvec
    model, front = None, None
    if cycles:
        last = cycles[-1]
        # the front the design was chosen from (the polished one with optimiser.polish: final)
        front = load_front_file(store.root / ((chosen.front_path if chosen else None) or last["front_path"]))
        try:
            model = load_surrogate(study, store.root / last["surrogate_path"])
        except ModelMismatchError as exc:
            doc.para(f"The final surrogate cannot be read ({exc}): the designs are shown without predictions.")
        doc.heading("Pareto front")
        if chosen and chosen.n_polished is not None:
            doc.para(
                f"The final front was polished on the surrogate (optimiser.polish: final): "
                f"{chosen.n_polished} of {len(front)} NSGA-III points moved along their own "
                "directions, each only where every predicted metric improved and no farther from the simulated "
                "designs than it started; the design was chosen from it."
            )
        doc.figure(
            figures.pareto_metrics(front.F, limits, bvec, cvec),
            "pareto_front",
            "Pareto front in parallel coordinates, each metric divided by its limit",
        )
        xb = sp.benchmark()
        xc = sp.vector(chosen.design, check_bounds=False) if chosen else None
        doc.figure(
            figures.pareto_variables(front.X, sp.names, [v.unit for v in sp.variables], sp.lower, sp.upper, xb, xc),
            "pareto_variables",
            "Design variables of the front against their bounds",
        )
        np.savetxt(
            out / "pareto_front.csv",
            np.hstack([front.X, front.F]),
            delimiter=",",
            header=",".join(sp.names + list(METRIC_KEYS)),
            comments="",
        )
    return model, front


def predicted_text(model, X: np.ndarray, labels: list[str]) -> list[str]:
    """Hover lines of the final surrogate's prediction of the five metrics at designs X (n, d); empty
    strings without a surrogate."""
    if model is None or not len(X):
        return [""] * len(X)
    P = model.predict(X)[0][:, : len(METRIC_KEYS)]
    return ["<b>predicted (final surrogate)</b><br>" + "<br>".join(f"{lab} = {v:.4g}" for lab, v in
            zip(labels, p, strict=True)) for p in P]  # fmt: skip


def explore(r: Context, front: Front | None, model=None) -> None:
    """Every simulated design, the final front as predicted, the benchmark and the chosen design in
    interactive parallel coordinates and a scatter matrix (pipeline/report/interactive.py); a simulated
    design's hover shows the final surrogate's prediction beside its simulation."""
    from pipeline.report.interactive import Designs, design_text, figures_html

    sp, units, doc, chosen = r.sp, [v.unit for v in r.sp.variables], r.doc, r.chosen
    labels = [figures.UNITS[k] for k in METRIC_KEYS]
    X, Y, group, text = [], [], [], []

    def add(x, y, g, kind, extra=""):
        X.append(np.asarray(x, dtype=float))
        Y.append(np.asarray(y, dtype=float))
        group.append(g)
        text.append(design_text(sp.names, units, x, labels, y, kind, extra))

    n_all = r.study.n_training_realisations
    rows = [row for row in r.designs if row["metrics"]]
    Xs = np.array([sp.vector(row["design"], check_bounds=False) for row in rows]).reshape(-1, sp.dim)
    predicted = predicted_text(model, Xs, labels)
    for row, x, extra in zip(rows, Xs, predicted, strict=True):
        g = 2 if row["origin"] == "benchmark" else 0
        n, fid = realisations_of(r.study, row), row.get("fidelity")
        on = "" if n == n_all and not fid else f", {n} of {n_all} realisations" + (f" at {fid}" if fid else "")
        add(x, metric_vector(row["metrics"]), g, f"simulated ({row['origin']}{on})", extra)
    if front is not None:
        for x, y in zip(front.X, front.F, strict=True):
            add(x, y, 1, "predicted (final front)")
    if chosen and chosen.simulated:
        ver = chosen.verification
        extra = ""
        if ver:
            extra = "<b>verified on unseen track</b> (chosen − benchmark, 95 % CI):<br>" + "<br>".join(
                f"{figures.UNITS[k]}: {m['mean_diff_pct']:+.1f} % [{m['ci_low_pct']:+.1f}, {m['ci_high_pct']:+.1f}]"
                for k, m in ver.metrics.items()
                if m
            )
        xc = sp.vector(chosen.design, check_bounds=False)
        extra = "<br>".join(t for t in (predicted_text(model, xc[None, :], labels)[0], extra) if t)
        add(xc, metric_vector(chosen.simulated), 3, "simulated (chosen)", extra)
    if not X:
        return
    doc.heading("Explore the designs")
    designs = Designs(np.array(X), np.array(Y), np.array(group), text)
    ratios = [figures.RATIO_LABELS[k] for k in METRIC_KEYS]
    doc.interactive(figures_html(designs, sp.names, sp.lower, sp.upper, ratios, r.limits), "parallel coordinates")
