"""Which candidates to re-simulate: the paper's random pick, spread, uncertainty or optimistic."""

from __future__ import annotations

import numpy as np

STRATEGIES = ("random", "spread", "uncertainty", "optimistic")


def candidates(front) -> tuple[np.ndarray, np.ndarray]:
    """The rows the infill indices refer to (:meth:`optimise.front.Front.candidates`)."""
    return front.candidates()


def _farthest(Z: np.ndarray, cand: np.ndarray, chosen: list[int], k: int) -> list[int]:
    """Greedy farthest-point additions to ``chosen`` among rows ``cand`` of Z until k are chosen."""
    while len(chosen) < k:
        d = np.min(np.linalg.norm(Z[cand][:, None, :] - Z[chosen][None, :, :], axis=2), axis=1)
        d[np.isin(cand, chosen)] = -1
        chosen.append(int(cand[np.argmax(d)]))
    return chosen


def _normalised(F: np.ndarray) -> np.ndarray:
    span = np.ptp(F, axis=0)
    return (F - F.min(axis=0)) / np.where(span > 0, span, 1.0)


def _spread(F: np.ndarray, k: int) -> np.ndarray:
    """k rows of F by farthest-point in its normalised space, from the smallest summed metric."""
    if k <= 0 or len(F) == 0:
        return np.zeros(0, int)
    Z = _normalised(F)
    cand = np.arange(len(F))
    return np.sort(np.array(_farthest(Z, cand, [int(np.argmin(Z.sum(axis=1)))], min(k, len(F)))))


def select(
    F: np.ndarray,
    k: int,
    strategy: str,
    *,
    seed: int,
    std: np.ndarray | None = None,
    exclude: np.ndarray | None = None,
    pool_lcb: np.ndarray | None = None,
) -> np.ndarray:
    """Indices of ``k`` rows of the front ``F`` (n, m).

    random: uniform without replacement (paper); spread: greedy farthest-point in the
    front's normalised objective space; uncertainty: largest summed normalised ensemble std
    first, then farthest-point among the rest. ``exclude`` (n,) bool marks rows not allowed.
    optimistic: ⌊k/2⌋ rows spread over the optimistic pool (its lower-confidence-bound metrics
    ``pool_lcb`` (p, m), from NSGA-III on mean − β·std), the rest spread over the front; the
    indices then refer to ``candidates(front)``: pool rows 0..p−1, front rows p.. .
    """
    if strategy == "optimistic":
        if pool_lcb is None:
            raise ValueError("optimistic infill needs the optimistic pool (a surrogate with a std: ensemble or gp)")
        i_pool = _spread(np.asarray(pool_lcb), k // 2)
        i_front = _spread(np.asarray(F), k - len(i_pool))
        return np.concatenate([i_pool, len(pool_lcb) + i_front])
    n = len(F)
    allowed = np.ones(n, bool) if exclude is None else ~exclude
    cand = np.nonzero(allowed)[0]
    k = min(k, len(cand))
    if k == 0:
        return np.zeros(0, int)
    rng = np.random.default_rng(seed)
    if strategy == "random":
        return np.sort(rng.choice(cand, size=k, replace=False))
    Z = _normalised(F)
    chosen: list[int] = []
    if strategy == "uncertainty":
        if std is None:
            raise ValueError("uncertainty infill needs a surrogate with a predictive std (ensemble or gp)")
        score = (std / np.maximum(np.abs(F), 1e-12)).sum(axis=1)
        chosen.append(int(cand[np.argmax(score[cand])]))
        n_unc = max(1, k // 2)
        order = cand[np.argsort(-score[cand])]
        for i in order:
            if len(chosen) >= n_unc:
                break
            if i not in chosen:
                chosen.append(int(i))
    elif strategy == "spread":
        chosen.append(int(cand[np.argmin(Z[cand].sum(axis=1))]))
    else:
        raise ValueError(f"unknown infill strategy {strategy!r}; use one of {', '.join(STRATEGIES)}")
    return np.sort(np.array(_farthest(Z, cand, chosen, k)))
