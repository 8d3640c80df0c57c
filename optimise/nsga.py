"""NSGA-III with Das–Dennis reference directions (pymoo), seeded."""

from __future__ import annotations

import numpy as np
from pymoo.algorithms.moo.nsga3 import NSGA3
from pymoo.optimize import minimize
from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting
from pymoo.util.ref_dirs import get_reference_directions

from .front import Front


def reference_directions(n_obj: int, partitions: int) -> np.ndarray:
    """Das–Dennis directions: C(n_obj + p − 1, p) points (210 for 5 objectives, p = 6)."""
    return get_reference_directions("das-dennis", n_obj, n_partitions=partitions)


def run_nsga3(problem, *, population: int, generations: int, partitions: int, seed: int) -> Front:
    """Optimise ``problem``; returns the non-dominated X (n, d) and F (n, m)."""
    ref = reference_directions(problem.n_obj, partitions)
    algo = NSGA3(ref_dirs=ref, pop_size=max(population, len(ref)))
    res = minimize(problem, algo, ("n_gen", generations), seed=seed, verbose=False)
    X = np.atleast_2d(res.X) if res.X is not None else np.zeros((0, problem.n_var))
    F = np.atleast_2d(res.F) if res.F is not None else np.zeros((0, problem.n_obj))
    if len(F):
        nd = NonDominatedSorting().do(F, only_non_dominated_front=True)
        X, F = X[nd], F[nd]
        # unique designs only
        _, keep = np.unique(np.round(X, 12), axis=0, return_index=True)
        keep = np.sort(keep)
        X, F = X[keep], F[keep]
    return Front(X=X, F=F, n_ref_dirs=len(ref))
