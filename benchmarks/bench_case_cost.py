"""What one run of each load case costs, and where its time goes.

The benchmark design of ``--config`` (default the steady disciplines study) run once per load case
on the case's first training realisation, at the case's own step and length, as a study runs it
(no history). Prints per case the CPU seconds of the whole run (build, solve, metrics), the time
steps and Newton iterations, and exudyn's own timers: the residual (ODE2RHS, which holds the
contact's Python user function), the pre-step function in Python (the rails, the driveline, the
curve's frames, the wind loads, the stop rules), the Jacobians and the factorisations.

``--root DIR`` imports the model from another checkout (a git worktree of an older revision), so
two revisions can be timed side by side with the same script, e.g. under farm-bench:

    farm-bench -n 3 --timeout 900 -- python benchmarks/bench_case_cost.py \\
        --vs 'python benchmarks/bench_case_cost.py --root /tmp/old'

Usage: python benchmarks/bench_case_cost.py [--config configs/paper_severe_disciplines.yaml]
       [--cases crosswind,curve400] [--root DIR]
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TIMERS = ("ODE2RHS", "python", "jacobianODE2", "factorization", "total")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", default="configs/paper_severe_disciplines.yaml")
    ap.add_argument("--cases", help="comma-separated load cases (default: every case)")
    ap.add_argument("--root", default=str(ROOT), help="the checkout whose model is timed")
    a = ap.parse_args()
    root = Path(a.root).resolve()
    sys.path.insert(0, str(root))
    import exudyn as exu

    from pipeline.study.config import load
    from sampling.realisations import random_sources, with_track_seed
    from sim.model import build, release, solver_settings
    from sim.simulate import simulate

    loaded = load(root / a.config if not Path(a.config).is_absolute() else a.config)
    seeds = loaded.experiment.robust.track_seeds if loaded.experiment.robust else None
    wanted = a.cases.split(",") if a.cases else [name for name, _ in loaded.cases]
    cases = dict(loaded.cases)
    unknown = [c for c in wanted if c not in cases]
    if unknown:
        raise SystemExit(f"--cases: {', '.join(unknown)} not among the config's load cases ({', '.join(cases)})")
    print(f"config {a.config} at {root}; the benchmark design, one run per case (first training realisation)")
    head = ("case", "step_ms", "end_s", "cpu_s", "solve_cpu_s", "steps", "newton") + tuple(f"t_{k}" for k in TIMERS)
    print("  ".join(f"{h:>13}" for h in head))
    warnings.simplefilter("ignore", DeprecationWarning)
    for name in wanted:  # warm up: every case's compiled kernels loaded before any run is timed
        sc = cases[name]
        simulate(sc.model_copy(update={"solver": sc.solver.model_copy(update={"end_time": 0.05})}))
    total = 0.0
    for name in wanted:
        sc = cases[name]  # on the first training realisation (a case without random inputs has none)
        sc = with_track_seed(sc, seeds[0]) if seeds and random_sources(sc) else sc
        c0 = time.process_time()
        simulate(sc)  # the run as a study makes it
        cpu = time.process_time() - c0
        built = build(sc)  # the same run once more with the solver's statistics
        settings = solver_settings(sc)
        settings.displayComputationTime = True
        solver = exu.MainSolverImplicitSecondOrder()
        exu.config.printToConsole = False
        c1 = time.process_time()
        try:
            solver.SolveSystem(built.mbs, settings)
        finally:
            exu.config.printToConsole = True
        solve = time.process_time() - c1
        it, tm = solver.it, solver.timer
        release(built)
        total += cpu
        timers = tuple(f"{float(getattr(tm, k)):.2f}" for k in TIMERS)
        cells = (name, f"{sc.solver.step * 1e3:g}", f"{sc.solver.end_time:g}", f"{cpu:.2f}", f"{solve:.2f}",
                 it.currentStepIndex, it.newtonStepsCount, *timers)  # fmt: skip
        print("  ".join(f"{c!s:>13}" for c in cells), flush=True)
    print(f"total {total:.2f} CPU s over {len(wanted)} cases")


if __name__ == "__main__":
    main()
