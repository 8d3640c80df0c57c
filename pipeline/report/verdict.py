"""The report's headline: the verdict on unseen track, whether the design is recommended, the other
disciplines read in the same runs."""

from __future__ import annotations

import numpy as np

from optimise.decision import Decision
from pipeline.report import figures
from sim.metrics import METRIC_KEYS, REGISTRY


def verification(doc, chosen: Decision | None, rob) -> None:
    """The headline: the chosen design against the benchmark on track seeds never used to train or choose."""
    doc.heading("Verdict on unseen track")
    ver = chosen.verification if chosen else None
    if ver is None:
        doc.para(
            "Not verified yet: the chosen design and the benchmark are simulated on the verification seeds "
            f"{list(rob.verify_seeds)} after the decision."
            if rob.verify_seeds
            else "WARNING: robust.verify_seeds is empty, so no improvement is verified on unseen track."
        )
        return
    n = len(ver.paired_seeds)
    recommendation(doc, chosen)
    text = (
        f"On {n} track realisations never used for training or choosing (seeds {list(ver.paired_seeds)}): "
        f"{ver.verdict}. Differences are paired (same track for both designs), (chosen − benchmark) / "
        "benchmark, with a 95 % Student-t confidence interval over the seeds; 'shown' means the whole interval "
        "is below zero. The scatter column is the benchmark's own standard deviation over these seeds."
    )
    worse = any(m and m["verdict"] == "worse" for m in ver.metrics.values())
    held = ver.constraints_held
    broken = held is not None and held["met"] < held["n"]
    (doc.warning if worse or broken or n < 2 else doc.para)(text)
    rows = []
    for k in METRIC_KEYS:
        m = ver.metrics.get(k)
        b = np.array([ver.benchmark[s][k] for s in map(str, ver.paired_seeds)])
        c = np.array([ver.chosen[s][k] for s in map(str, ver.paired_seeds)])
        if m is None or not len(b):
            rows.append([figures.UNITS[k], "—", "—", "—", "—", "—"])
            continue
        scatter = 100 * b.std(ddof=1) / abs(b.mean()) if len(b) > 1 else float("nan")
        rows.append(
            [
                figures.UNITS[k],
                f"{b.mean():.4g}",
                f"{c.mean():.4g}",
                f"{m['mean_diff_pct']:+.2f} % [{m['ci_low_pct']:+.2f}, {m['ci_high_pct']:+.2f}]",
                f"{scatter:.1f} %",
                m["verdict"],
            ]
        )
    doc.table(
        ["metric", "benchmark mean", "chosen mean", "paired difference [95 % CI]", "benchmark scatter (CV)",
         "improvement"],
        rows,
        name="verification",
    )  # fmt: skip
    if ver.failed:
        doc.warning("Verification runs that failed: " + "; ".join(f"{k}: {v}" for k, v in ver.failed.items()))


def recommendation(doc, chosen: Decision) -> None:
    """Whether the study recommends its design: only one that met every constraint on every unseen
    realisation; the designs verified before it and why each was dropped."""
    if chosen.recommended is None:
        return
    tried = chosen.tried
    gains = chosen.verification.shown() if chosen.verification else []
    if chosen.recommended and not gains:
        doc.warning(
            "This design meets every constraint on every unseen realisation, but no improvement over the benchmark "
            "is shown there: verification confirms nothing to gain by adopting it."
        )
    elif chosen.recommended:
        doc.para(
            "Recommended: this design met every constraint on every unseen realisation"
            + (f": design {len(tried) + 1} verified in the decision's order ({len(tried)} dropped, below)."
               if tried else ": the first design verified.")
        )  # fmt: skip
    else:
        doc.warning(
            f"NO DESIGN IS RECOMMENDED: none of the {len(tried)} designs verified in the decision's order "
            "(optimiser.decision.verify_budget) met every constraint on every unseen realisation. The design "
            "shown below is the decision's first choice, for review only, not for adoption."
        )
    if tried:
        doc.table(
            ["verified", "origin", "constraints met on", "why dropped", "verdict on unseen track"],
            [[str(i + 1), t["origin"], f"{t['constraints_met_on']} of {t['n']} seeds", t["dropped"], t["verdict"]]
             for i, t in enumerate(tried)],
            name="decision_verified",
        )  # fmt: skip


# the measures of the other disciplines every run reports (not optimised), with the reference the
# report holds them against (the registry's)
DISCIPLINES = {
    k: (REGISTRY[k].titled, REGISTRY[k].reference)
    for k in ("stability_sum_y_rms_ratio", "bogie_acc_rms_ratio", "bogie_acc_peak_ratio", "sperling_lateral",
              "sperling_vertical", "wear_number_N", "gauge_roll_deg", "gauge_lateral_mm")
}  # fmt: skip


def other_disciplines(doc, chosen: Decision | None) -> None:
    """What the chosen design does to the disciplines the study did not optimise, on the same unseen
    realisations of the study's own load case (not the disciplines' own cases)."""
    ver = chosen.verification if chosen else None
    if not ver or not ver.paired_seeds:
        return
    seeds = list(map(str, ver.paired_seeds))
    keys = [k for k in DISCIPLINES if all(k in side[s] for side in (ver.chosen, ver.benchmark) for s in seeds)]
    if not keys:
        return
    from sampling.realisations import paired_difference

    doc.heading("Other disciplines, read in the crosswind runs")
    doc.para(
        "The same unseen realisations of the study's safety load case, read for running stability, ride, wear and "
        "gauge: what the crosswind-optimised design costs or gains elsewhere. These are the crosswind runs (its "
        "speed and track), not the disciplines' own cases (stability at 1.1 × the design speed without wind, ride "
        "without wind, curving in a small curve), so they indicate, they do not certify"
        + ("; the disciplines' own cases and their constraints are in 'Disciplines: constraints across the load "
           "cases' below." if ver.constraints else ".")
    )  # fmt: skip
    rows = []
    for k in keys:
        b = np.array([ver.benchmark[s][k] for s in seeds])
        c = np.array([ver.chosen[s][k] for s in seeds])
        m = paired_difference(c, b)
        label, ref = DISCIPLINES[k]
        diff = f"{m['mean_diff_pct']:+.1f} % [{m['ci_low_pct']:+.1f}, {m['ci_high_pct']:+.1f}]"
        rows.append([label, ref, f"{b.mean():.4g}", f"{c.mean():.4g}", diff, m["verdict"]])
    doc.table(
        ["measure", "reference", "benchmark mean", "chosen mean", "paired difference [95 % CI]", "lower shown"],
        rows,
        name="other_disciplines",
    )
