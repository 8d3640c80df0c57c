"""Quality of a surrogate: k-fold cross-validated R² and mean relative error per metric."""

from __future__ import annotations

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


def cross_validate(make, X: np.ndarray, Y: np.ndarray, folds: int, seed: int, weights=None) -> dict:
    """k-fold CV of ``make() -> Surrogate`` (fitted with the training folds' ``weights`` when given):
    per-metric R² and mean relative error (%), each over the samples the metric was measured on."""
    n = len(X)
    folds = max(2, min(folds, n))
    idx = np.random.default_rng(seed).permutation(n)
    pred = np.zeros_like(Y, dtype=float)
    for k in range(folds):
        test = idx[k::folds]
        train = np.setdiff1d(idx, test)
        w = None if weights is None else np.asarray(weights, float)[train]
        model: Surrogate = make().fit(X[train], Y[train], weights=w)
        pred[test] = model.predict(X[test])[0]
    names = make().names_out
    rel = relative_errors(pred, Y)
    every = np.all(np.isfinite(Y), axis=1)  # the criterion sums every metric: samples with all measured
    mean_rel = np.nanmean(rel, axis=0) if not every.all() else rel.mean(axis=0)
    out = {
        "folds": int(folds),
        "criterion_pct_held_out": criterion_pct(pred[every], Y[every]) if every.any() else float("nan"),
        "r2": dict(zip(names, r2(pred, Y).tolist(), strict=True)),
        "mean_relative_error_pct": dict(zip(names, (100 * mean_rel).tolist(), strict=True)),
        "predictions": pred.tolist(),
    }
    if not every.all():  # how many samples each metric's figures stand on
        out["n_measured"] = dict(zip(names, np.isfinite(Y).sum(axis=0).tolist(), strict=True))
    return out
