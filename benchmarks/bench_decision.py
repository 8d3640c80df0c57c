"""How good is the chosen design: the decision on the surrogate's predictions against the
decision on simulations of a shortlist (optimiser.decision.confirm), on shifted DTLZ2.

The uncertainty loop of bench_polish_guards.py (9 variables, 5 objectives, 200 LHS + 20 per
cycle, ensemble of 5, NSGA-III 210 x 100) is run once per seed and stored at 300 and 670
evaluations (the same store; loops stored by it are reused). On each stored front the design is
chosen by the smallest worst objective/limit ratio (limits 3.0, as in the loop), with the
``confirm`` best predicted designs evaluated on the true problem and the best of those chosen
(optimise.decision.decide, confirm 1 = the paper: choose on prediction). Printed per confirm: the
chosen design's true worst ratio minus the best on the true Pareto front, (1 + 1/sqrt(5)) / 3 for
shifted DTLZ2 (a sphere octant + 1, all objectives equal at the optimum), and the evaluations the
shortlist costs beyond the loop's. "best evaluated" is the best design among the loop's own
evaluations (no new ones), for reference.

Usage: python benchmarks/bench_decision.py [--seeds 20] [--first-seed 0]
       [--store /tmp/crosswind_polish_guards]
"""

from __future__ import annotations

import argparse
import dataclasses
import pickle
import statistics
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from bench_polish_guards import LIMITS, MARKS, stored_loops  # noqa: E402

from optimise.decision import decide  # noqa: E402
from tests.testproblems import ShiftedProblem  # noqa: E402

CONFIRMS = (1, 2, 3, 5, 10, 20)
BEST = (1.0 + 1.0 / np.sqrt(5.0)) / LIMITS[0]  # smallest worst ratio on the true shifted-DTLZ2 front


def decisions(path: Path) -> dict[str, tuple[float, int]]:
    """(regret of the chosen design's true worst ratio, new evaluations) per confirm."""
    prob = ShiftedProblem("dtlz2", 9, 5)
    b = pickle.loads(path.read_bytes())
    front = b["front"]
    out = {}
    evaluated = float((b["Y"] / LIMITS).max(axis=1).min() - BEST)
    for n in CONFIRMS:
        d = decide(front, LIMITS, dataclasses.replace(b["ls"], decision_confirm=n), prob)
        Xs = front.X[d.shortlist]
        new = int(sum(not np.any(np.all(np.isclose(b["X"], x, rtol=0, atol=1e-12), axis=1)) for x in Xs))
        out[f"confirm {n}"] = (float(d.score_simulated[d.pick] - BEST), new)
        out[f"confirm {n} + evaluated"] = (min(out[f"confirm {n}"][0], evaluated), new)
    out["best evaluated"] = (evaluated, 0)
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--first-seed", type=int, default=0)
    ap.add_argument("--store", default="/tmp/crosswind_polish_guards")
    args = ap.parse_args()
    seeds = range(args.first_seed, args.first_seed + args.seeds)
    print(f"shifted DTLZ2, uncertainty infill, ensemble of 5, seeds {list(seeds)}; min worst ratio, optimum {BEST:.4f}")
    table: dict[int, dict[str, list]] = {mark: {} for mark in MARKS}
    for seed, mark, path in stored_loops(Path(args.store), seeds, 5):
        res = decisions(path)
        for k, v in res.items():
            table[mark].setdefault(k, []).append(v)
        print(f"seed {seed} @{mark}: " + "  ".join(f"{k} {r:.4f} (+{n})" for k, (r, n) in res.items()), flush=True)
    for mark in MARKS:
        ref = [r for r, _ in table[mark]["confirm 1"]]
        for k, vals in table[mark].items():
            regret = [r for r, _ in vals]
            better = sum(r < r1 - 1e-12 for r, r1 in zip(regret, ref, strict=True))
            print(
                f"@{mark} {k:26s} regret median {statistics.median(regret):.4f}  max {max(regret):.4f}  "
                f"better than confirm 1 in {better} of {len(vals)}  new evaluations median "
                f"{statistics.median(n for _, n in vals):g}"
            )


if __name__ == "__main__":
    main()
