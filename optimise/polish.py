"""Local refinement of a front on the surrogate: each point moved along its own direction.

With five objectives almost every point of a population is non-dominated, so NSGA-III's
survival keeps points that a small surrogate error makes look non-dominated even where the
same trade-off can be had with every metric smaller (on DTLZ2: distance variables left off
their optimum). Each front point x0 with predicted F0 is moved to minimise the achievement
scalarising function along its own ray from a reference point z below the front,
``max_i (f_i(x) − z_i)/(F0_i − z_i)`` (smoothed, augmented), by L-BFGS-B on all points at
once with finite-difference gradients. A value below 1 means every predicted metric is
smaller than at x0: a point replaces x0 only if it dominates it in prediction.

Given the simulated designs, a point also moves only as far as it stays as near to them as it
started (nearest-neighbour distance in the unit cube): the move is cut back to ½, ¼ or ⅛ of
the way until it does, or dropped. Where no design was simulated the surrogate's errors are
what the refinement would find (measured on shifted DTLZ2 with 300 evaluations); near the data
it moves points to the front (docs/benchmarks.md).
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import minimize

from .problem import nearest_distance


def descend(
    predict,
    X: np.ndarray,
    F: np.ndarray,
    space,
    *,
    tau: float = 0.02,
    rho: float = 1e-3,
    max_iter: int = 1000,
    step: float = 1e-4,
) -> np.ndarray:
    """Where each front point (X (n, d), predicted F (n, m)) ends when moved along its own ray:
    L-BFGS-B on the smoothed augmented achievement function, all points at once, no checks.

    ``predict(X) -> (mean, std)``; ``tau``: smoothing of the max (in ASF units, 1 = the
    point's own distance to z); ``rho``: augmentation weight; ``step``: finite-difference
    step in ``space``'s unit cube (a fraction of each variable's range, of its log range if log-scaled).
    """
    n, d = X.shape
    z = F.min(axis=0) - 0.05 * np.where(np.ptp(F, axis=0) > 0, np.ptp(F, axis=0), 1.0)
    w = F - z

    def fun(v: np.ndarray) -> tuple[float, np.ndarray]:
        u = v.reshape(n, d)  # unit-cube coordinates
        h = np.where(u + step <= 1.0, step, -step)  # forward difference, backward at the upper bound
        stack = np.vstack([u] + [u + h[:, j : j + 1] * np.eye(d)[j] for j in range(d)])
        Fa = predict(space.from_unit(stack))[0].reshape(d + 1, n, -1)
        R = (Fa - z) / w
        top = R.max(axis=2, keepdims=True)
        a = top[..., 0] + tau * np.log(np.exp((R - top) / tau).sum(axis=2)) + rho * R.sum(axis=2)
        grad = (a[1:] - a[0]).T / h
        return float(a[0].sum()), grad.ravel()

    u0 = space.to_unit(X)
    res = minimize(
        fun, u0.ravel(), jac=True, method="L-BFGS-B", bounds=[(0.0, 1.0)] * (n * d), options={"maxiter": max_iter}
    )
    return space.from_unit(res.x.reshape(n, d))


def polish_front(
    predict,
    X: np.ndarray,
    F: np.ndarray,
    space,
    *,
    feasible=None,
    data: np.ndarray | None = None,
    cuts: tuple[float, ...] = (1.0, 0.5, 0.25, 0.125),
    **descent,
) -> tuple[np.ndarray, np.ndarray, int]:
    """Refined (X, F) of the front (n, d), (n, m) and how many points moved.

    ``predict(X) -> (mean, std)``; ``feasible(X) -> (n,) bool``: the problem's constraints
    (limits, trust region, output floor); a refined point must meet them too. ``data`` (N, d):
    the simulated designs; given, a moved point must lie no farther from its nearest one than its
    start did. ``cuts``: the fractions of the move tried, the largest that passes every check is
    kept. ``descent``: options of ``descend`` (tau, rho, max_iter, step).
    """
    X, F = np.asarray(X, dtype=float), np.asarray(F, dtype=float)
    n = len(X)
    if n == 0:
        return X, F, 0
    Xn = descend(predict, X, F, space, **descent)
    guard = data is not None and len(data) > 0
    d0 = nearest_distance(X, data, space) if guard else None
    X_out, F_out = X.copy(), F.copy()
    done = np.zeros(n, dtype=bool)
    for t in sorted(cuts, reverse=True):
        Xt = X + t * (Xn - X)
        Ft = predict(Xt)[0]
        ok = ~done & np.all(Ft <= F, axis=1) & np.any(Ft < F, axis=1)
        if feasible is not None:
            ok &= feasible(Xt)
        if guard:
            ok &= nearest_distance(Xt, data, space) <= d0 + 1e-12
        X_out[ok], F_out[ok] = Xt[ok], Ft[ok]
        done |= ok
    return X_out, F_out, int(done.sum())
