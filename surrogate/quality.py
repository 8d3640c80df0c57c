"""Quality of a surrogate: k-fold cross-validated R² and mean relative error per metric."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .model import Surrogate


def relative_errors(pred: np.ndarray, true: np.ndarray, floor: np.ndarray | float = 1e-9) -> np.ndarray:
    """|o − y| / |y| element-wise, with |y| floored at ``floor`` (guards y ≈ 0)."""
    return np.abs(pred - true) / np.maximum(np.abs(true), floor)


def criterion_pct(pred: np.ndarray, true: np.ndarray, floor: np.ndarray | float = 1e-9) -> float:
    """The paper's accuracy criterion [%]: mean over points of the summed relative errors of
    all metrics, (1/k) Σ_j Σ_i |o_ij − y_ij| / y_ij × 100."""
    return float(100.0 * relative_errors(pred, true, floor).sum(axis=1).mean())


def r2(pred: np.ndarray, true: np.ndarray) -> np.ndarray:
    """R² of every column (m,), over the samples where the truth was measured (finite)."""
    if np.isnan(true).any():
        have = np.isfinite(true)
        out = np.full(true.shape[1], np.nan)
        for j in np.flatnonzero(have.sum(axis=0) > 1):
            out[j] = r2(pred[have[:, j], j : j + 1], true[have[:, j], j : j + 1])[0]
        return out
    ss_res = ((true - pred) ** 2).sum(axis=0)
    ss_tot = ((true - true.mean(axis=0)) ** 2).sum(axis=0)
    return 1.0 - ss_res / np.maximum(ss_tot, 1e-300)


Jobs = list[tuple[Callable, tuple]]


def serially(jobs: Jobs) -> list:
    """Run ``[(fn, args), …]`` one after another here; their results in order."""
    return [fn(*args) for fn, args in jobs]


def fitted(make, X: np.ndarray, Y: np.ndarray, weights=None) -> Surrogate:
    """``make()`` fitted to (X, Y)."""
    return make().fit(X, Y, weights=weights)


def fold_prediction(make, X: np.ndarray, Y: np.ndarray, weights, X_test: np.ndarray) -> np.ndarray:
    """The mean prediction at X_test of ``make()`` fitted to (X, Y)."""
    return fitted(make, X, Y, weights).predict(X_test)[0]


def _fold_jobs(make, X, Y, folds: int, seed: int, weights) -> tuple[list[np.ndarray], Jobs]:
    """The k-fold split of (X, Y) (seeded) and one independent fit per fold: (test rows per fold, jobs)."""
    n = len(X)
    folds = max(2, min(folds, n))
    idx = np.random.default_rng(seed).permutation(n)
    tests, jobs = [], []
    for k in range(folds):
        test = idx[k::folds]
        train = np.setdiff1d(idx, test)
        w = None if weights is None else np.asarray(weights, float)[train]
        tests.append(test)
        jobs.append((fold_prediction, (make, X[train], Y[train], w, X[test])))
    return tests, jobs


def _quality(make, Y: np.ndarray, tests: list[np.ndarray], preds: list[np.ndarray]) -> dict:
    pred = np.zeros_like(Y, dtype=float)
    for test, p in zip(tests, preds, strict=True):
        pred[test] = p
    names = make().names_out
    rel = relative_errors(pred, Y)
    every = np.all(np.isfinite(Y), axis=1)  # the criterion sums every metric: samples with all measured
    mean_rel = np.nanmean(rel, axis=0) if not every.all() else rel.mean(axis=0)
    out = {
        "folds": len(tests),
        "criterion_pct_held_out": criterion_pct(pred[every], Y[every]) if every.any() else float("nan"),
        "r2": dict(zip(names, r2(pred, Y).tolist(), strict=True)),
        "mean_relative_error_pct": dict(zip(names, (100 * mean_rel).tolist(), strict=True)),
        "predictions": pred.tolist(),
    }
    if not every.all():  # how many samples each metric's figures stand on
        out["n_measured"] = dict(zip(names, np.isfinite(Y).sum(axis=0).tolist(), strict=True))
    return out


def cross_validate(make, X: np.ndarray, Y: np.ndarray, folds: int, seed: int, weights=None) -> dict:
    """k-fold CV of ``make() -> Surrogate`` (fitted with the training folds' ``weights`` when given):
    per-metric R² and mean relative error (%), each over the samples the metric was measured on."""
    tests, jobs = _fold_jobs(make, X, Y, folds, seed, weights)
    return _quality(make, Y, tests, serially(jobs))


def validated_fit(make, X: np.ndarray, Y: np.ndarray, folds: int, seed: int, weights=None, run=serially):
    """``make()`` fitted to all of (X, Y) and its k-fold CV quality (:func:`cross_validate`): the
    k + 1 fits are independent jobs, run together by ``run`` (one after another here by default; a
    process pool's ``run`` needs a picklable ``make``). Returns (surrogate, quality)."""
    tests, jobs = _fold_jobs(make, X, Y, folds, seed, weights)
    model, *preds = run([(fitted, (make, X, Y, weights)), *jobs])
    return model, _quality(make, Y, tests, preds)
