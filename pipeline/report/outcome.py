"""Benchmark against the chosen design on the training realisations, against the limits."""

from __future__ import annotations

from pipeline.report import figures
from pipeline.report.context import Context
from pipeline.report.verdict import other_disciplines, verification
from sim.metrics import METRIC_KEYS


def outcome(r: Context) -> None:
    """The verdict on unseen track (robust studies) and the benchmark against the chosen design."""
    doc, limits, sims, bench, chosen = r.doc, r.limits, r.sims, r.bench, r.chosen
    bvec, cvec, rob = r.bvec, r.cvec, r.rob
    if rob is not None:
        verification(doc, chosen, rob)
        other_disciplines(doc, chosen)
    doc.heading(
        "Outcome: benchmark vs chosen design"
        + (f" on the {len(rob.track_seeds)} training realisations ({rob.aggregate})" if rob is not None else "")
    )
    rows = []

    def cell(vec, j):
        if vec is None:
            return "—", "—"
        return f"{vec[j]:.4g}", "pass" if vec[j] <= limits[j] else "FAIL"

    for j, k in enumerate(METRIC_KEYS):
        imp = "—"
        if bvec is not None and cvec is not None and bvec[j]:
            imp = f"{100 * (bvec[j] - cvec[j]) / bvec[j]:+.1f} %"
        rows.append([figures.UNITS[k], f"{limits[j]:g}", *cell(bvec, j), *cell(cvec, j), imp])
    doc.table(["metric", "limit", "benchmark", "", "chosen", "", "improvement"], rows, name="outcome")
    if bench is None:
        failed = next((r for r in sims if r["origin"] == "benchmark"), None)
        if failed is not None and failed["status"] != "pending":
            doc.warning(
                f"WARNING: the benchmark design itself did not complete ({failed['status']}: "
                f"{(failed['reason'] or '').strip()[:300]}). There is nothing safe to compare against: the "
                "scenario may be beyond what this vehicle survives."
            )
    if chosen:
        _chosen_remarks(r)
    else:
        doc.para("No design has been chosen yet: run 'crosswind optimise'.")


def _chosen_remarks(r: Context) -> None:
    """Where the chosen design came from, and where it is worse than the benchmark or over a limit on
    the training realisations (said against the verdict on unseen track where there is one)."""
    doc, limits, bvec, cvec, chosen = r.doc, r.limits, r.bvec, r.cvec, r.chosen
    if chosen.from_front:
        where = f"from the front of cycle {chosen.cycle} and re-simulated"
    else:
        where = (
            f"among the designs this run had already simulated (optimiser.decision.include_simulated; "
            f"this one: {chosen.origin}, simulation {chosen.simulation_id}), "
            f"where it scored better on simulation than every shortlisted design of the front of cycle "
            f"{chosen.cycle}"
        )
    doc.para(
        f"Chosen by '{chosen.method}' {where} (status {chosen.status}). "
        "Improvement = (benchmark − chosen)/benchmark; negative means worse."
    )
    if bvec is not None and cvec is not None:
        worse = [f"{figures.UNITS[k]} {100 * (cvec[j] - bvec[j]) / abs(bvec[j]):+.1f} %"
                 for j, k in enumerate(METRIC_KEYS) if cvec[j] > bvec[j]]  # fmt: skip
        ver = chosen.verification
        if worse and ver and ver.paired_seeds:
            doc.para(
                f"On the training realisations the chosen design is worse than the benchmark in {len(worse)} "
                f"of {len(METRIC_KEYS)} metrics ({', '.join(worse)}). The verdict on unseen track above "
                f"decides: it pairs the two designs on {len(ver.paired_seeds)} realisations neither was "
                "chosen on, with the scatter between realisations in its confidence intervals, where this "
                "table is one aggregate over the training realisations the choice was made on."
            )
        elif worse:
            doc.warning(
                f"WARNING: the chosen design is worse than the benchmark in {len(worse)} of "
                f"{len(METRIC_KEYS)} metrics ({', '.join(worse)}) when simulated. Do not adopt it without "
                "review: check the surrogate quality and the time histories below."
            )
    if cvec is not None:
        over = [figures.UNITS[k] for j, k in enumerate(METRIC_KEYS) if cvec[j] > limits[j]]
        if over:
            doc.warning(
                f"WARNING: the chosen design exceeds the limit in {len(over)} of {len(METRIC_KEYS)} metrics "
                f"({', '.join(over)}) when simulated."
            )
