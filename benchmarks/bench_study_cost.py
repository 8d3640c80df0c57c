"""What studies cost and what they chose, side by side, from their run directories.

For each run directory: the designs and runs simulated (training and verification), the simulated
seconds, the summed simulation CPU time (every run's worker CPU seconds: its cost whatever else
shares the machine) and wall time (every run's own wall time, comparable only where the studies
shared the machine alike throughout), the study's elapsed wall time (first planned to last
finished row), the realisations per design, and the verdict of its chosen design on the unseen
realisations with the worst metric/limit ratio there (mean and standard deviation over the seeds).

    python benchmarks/bench_study_cost.py CONFIG:RUN_DIR [CONFIG:RUN_DIR ...] [--baseline 0]

The first pair (or ``--baseline`` index) is the reference of the ratios.
"""

from __future__ import annotations

import argparse
import sqlite3
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from pipeline.study.config import load  # noqa: E402
from pipeline.study.records import status  # noqa: E402
from pipeline.study.study import Study  # noqa: E402
from sim.metrics import METRIC_KEYS  # noqa: E402


def measure(config: str, run_dir: str) -> dict:
    st = status(run_dir)
    acc = st["accounting"]
    db = sqlite3.connect(f"file:{Path(run_dir) / 'store.sqlite'}?mode=ro", uri=True)
    t0, t1 = db.execute(
        "SELECT MIN(created_at), MAX(finished_at) FROM (SELECT created_at, finished_at FROM simulations "
        "UNION ALL SELECT created_at, finished_at FROM realisations)"
    ).fetchone()
    runs = acc.get("realisation_runs", {})
    train = [v for k, v in runs.items() if k.startswith(("train", "screen"))]  # a race's cheaper fidelity too
    verify = [v for k, v in runs.items() if k.startswith("verify")]
    out = {
        "designs": sum(v["runs"] for v in acc["designs"].values()),
        "train_runs": sum(v["runs"] for v in train),
        "screen_runs": sum(v["runs"] for k, v in runs.items() if k.startswith("screen")),
        "verify_runs": sum(v["runs"] for v in verify),
        "simulated_s": sum(v["simulated_s"] for v in train + verify),
        "simulation_wall_s": sum(v["wall_s"] for v in train + verify),
        "simulation_cpu_s": sum(v.get("cpu_s", 0.0) for v in train + verify),
        "elapsed_s": (t1 - t0) if t0 and t1 else float("nan"),
        "realisations_per_design": acc.get("realisations_per_design"),
    }
    ch = st.get("chosen")
    if ch and ch.get("verification"):
        loaded = load(config)  # the limits only: a run made with --set (e.g. another sampling seed) has the same
        limits = dict(zip(METRIC_KEYS, Study(loaded, None, loaded.experiment.design_space_obj()).limits, strict=True))
        import json

        from optimise.decision import Decision

        dec = Decision.from_dict(json.loads(db.execute("SELECT value FROM meta WHERE key = 'chosen'").fetchone()[0]))
        worst = [max(m[k] / limits[k] for k in METRIC_KEYS) for m in dec.verification.chosen.values()]
        out.update(
            verdict=dec.verification.verdict,
            shown=sum(v["verdict"] == "shown" for v in ch["verification"].values()),
            worse=sum(v["verdict"] == "worse" for v in ch["verification"].values()),
            worst_ratio_mean=float(np.mean(worst)),
            worst_ratio_sd=float(np.std(worst, ddof=1)) if len(worst) > 1 else float("nan"),
            design=ch["design"],
        )
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("pairs", nargs="+", help="CONFIG:RUN_DIR")
    ap.add_argument("--baseline", type=int, default=0)
    args = ap.parse_args()
    rows = [(p, measure(*p.split(":", 1))) for p in args.pairs]
    base = rows[args.baseline][1]
    print(
        "| study | designs | training runs (screening) | verification runs | simulation CPU [s] (ratio) "
        "| simulation wall [s] (ratio) | elapsed [min] (ratio) "
        "| improvement shown / worse | worst ratio on unseen seeds (mean ± sd) |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for p, m in rows:
        print(
            f"| {p.split(':', 1)[1]} | {m['designs']} | {m['train_runs']} ({m['screen_runs']}) | {m['verify_runs']} | "
            + (
                f"{m['simulation_cpu_s']:.0f} ({m['simulation_cpu_s'] / base['simulation_cpu_s']:.2f}) | "
                if base["simulation_cpu_s"]
                else "— | "
            )
            + f"{m['simulation_wall_s']:.0f} ({m['simulation_wall_s'] / base['simulation_wall_s']:.2f}) | "
            f"{m['elapsed_s'] / 60:.1f} ({m['elapsed_s'] / base['elapsed_s']:.2f}) | "
            f"{m.get('shown', '—')} / {m.get('worse', '—')} | "
            + (f"{m['worst_ratio_mean']:.3f} ± {m['worst_ratio_sd']:.3f}" if "worst_ratio_mean" in m else "—")
            + " |"
        )
    for p, m in rows:
        if "design" in m:
            print(f"{p.split(':', 1)[1]}: chosen " + ", ".join(f"{k} {v:.4g}" for k, v in m["design"].items()))


if __name__ == "__main__":
    main()
