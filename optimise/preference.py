"""Choose one design from the front by a stated preference, and the front's hypervolume."""

from __future__ import annotations

import numpy as np


def scores(
    F: np.ndarray,
    limits: np.ndarray,
    method: str,
    weights: np.ndarray | None = None,
    reference: np.ndarray | None = None,
) -> np.ndarray:
    """Preference score (n,) of each row of ``F`` (n, m), lower preferred, each metric divided by its limit.

    min_worst_ratio: the worst metric/limit ratio (the most balanced safety margin);
    asf: achievement scalarisation towards the ideal point with ``weights`` (pymoo's ASF);
    pseudo_weights: L1 distance of the row's pseudo-weights to ``weights`` (pymoo's PseudoWeights).
    asf and pseudo_weights normalise by the ideal and nadir of ``reference`` (default ``F``), so that
    rows not in it (a front's designs re-simulated) are scored on the front's scale.
    """
    R = np.atleast_2d(F) / limits
    if method == "min_worst_ratio":
        return R.max(axis=1)
    w = np.full(R.shape[1], 1.0 / R.shape[1]) if weights is None else np.asarray(weights, float)
    Rref = R if reference is None else np.atleast_2d(reference) / limits
    ideal, nadir = Rref.min(axis=0), Rref.max(axis=0)
    span = np.where(nadir > ideal, nadir - ideal, 1.0)
    if method == "asf":
        from pymoo.decomposition.asf import ASF

        return ASF().do((R - ideal) / span, 1.0 / np.maximum(w, 1e-12))
    if method == "pseudo_weights":
        pw = (nadir - R) / span
        total = pw.sum(axis=1, keepdims=True)
        pw = pw / np.where(total != 0, total, 1.0)
        return np.abs(pw - w).sum(axis=1)
    raise ValueError(f"unknown decision method {method!r}")


def shortlist(F: np.ndarray, limits: np.ndarray, method: str, weights: np.ndarray | None, n: int) -> np.ndarray:
    """Indices of the ``n`` best-scored rows of ``F``, best first (ties in row order)."""
    return np.argsort(scores(F, limits, method, weights), kind="stable")[: max(1, n)]


def best_finite(s: np.ndarray) -> int | None:
    """Index of the smallest finite score (a failed simulation's NaN metrics score NaN), None if none is."""
    s = np.asarray(s, dtype=float)
    ok = np.isfinite(s)
    return int(np.argmin(np.where(ok, s, np.inf))) if ok.any() else None


def hypervolume(F: np.ndarray, limits: np.ndarray) -> float:
    """Hypervolume of the front with every metric divided by its limit, reference point at
    the limits (1, …, 1): the share of the 'within limits' box the front dominates."""
    from pymoo.indicators.hv import HV

    R = np.atleast_2d(F) / limits
    R = R[(R < 1.0).all(axis=1)]
    if len(R) == 0:
        return 0.0
    return float(HV(ref_point=np.ones(R.shape[1]))(R))


def scores_met(Y, limits, method: str, weights, reference, constraints) -> np.ndarray:
    """Scores of simulated outputs Y (n, m) on their objectives (the first ``len(limits)`` columns),
    NaN where one of ``constraints`` (optimise.goals.Bounded) is broken or not measured."""
    Y = np.atleast_2d(np.asarray(Y, float))
    out = scores(Y[:, : len(limits)], limits, method, weights, reference)
    return out if not len(constraints) else np.where(constraints.met(Y), out, np.nan)
