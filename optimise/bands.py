"""A speed search's answer read between its evaluated points, and its bootstrap band over the seeds.

The bracketing search (:mod:`optimise.bracket`) answers with the highest evaluated point that
held: safe, but only as fine as its last bracket. Here the answer is also read as the *crossing*:
where the judged value (the metric, or its aggregate over the realisations) reaches the limit,
linear between the highest holding point and the lowest failing one above it. The band
resamples the seeds with replacement and takes each resample's crossing, so it is not tied to
the evaluated points. Where a resample holds no evaluated point the crossing is the range's
floor, where it holds every one the range's ceiling (a search that stopped at a failing floor
evaluated nothing above it), and where the failing point failed as a run or was stopped early (no value read to its end:
a complete unloading's ΔQ/Q0 saturates at 1, which would place the crossing too late) it is the
holding point: a band the seeds cannot support is reported as wide as it is, never narrowed.
"""

from __future__ import annotations

import numpy as np

from sampling.realisations import RobustSpec, aggregate_values

from .bracket import Bracket


def _judged(row, criterion, robust: RobustSpec | None) -> float:
    """One point's judged value from its per-seed values (nan: a run failed)."""
    row = np.asarray(row, dtype=float)
    if not np.all(np.isfinite(row)):
        return np.nan
    if robust is None:
        return float(row[0])
    return aggregate_values(row, robust, lower_is_worse=criterion.lower_is_worse)


def _crossing(xs, judged, criterion, floor: float, ceiling: float) -> float:
    """Where ``judged`` (one value per point ``xs``, nan: failed) reaches the criterion's limit,
    by the search's rule: below the lowest failing point, from the highest holding one; the
    range's ceiling where every point holds (the crossing is not known below it)."""
    holds = np.array([np.isfinite(v) and not criterion.broken_by(v) for v in judged])
    if not holds.any():
        return floor
    unsafe = xs[~holds].min() if (~holds).any() else np.inf
    below = np.flatnonzero(holds & (xs < unsafe))
    if below.size == 0:
        return floor
    i = below[np.argmax(xs[below])]
    if not np.isfinite(unsafe):
        return float(ceiling)
    j = int(np.flatnonzero(xs == unsafe)[0])
    vs, vu = judged[i], judged[j]
    if not np.isfinite(vu) or vu == vs:
        return float(xs[i])
    t = (criterion.limit - vs) / (vu - vs)
    return float(xs[i] + min(max(t, 0.0), 1.0) * (xs[j] - xs[i]))


def _values(b: Bracket, robust: RobustSpec | None) -> tuple[np.ndarray, np.ndarray]:
    """The evaluated points and their per-seed values (points × seeds; one column without seeds)."""
    xs = np.array([e["x"] for e in b.evaluations], dtype=float)
    if robust is None:
        vals = [[e["value"] if e["status"] == "ok" and e["value"] is not None else np.nan] for e in b.evaluations]
        return xs, np.array(vals, dtype=float).reshape(len(xs), 1)
    seeds = [str(s) for s in robust.track_seeds]
    vals = np.full((len(xs), len(seeds)), np.nan)
    for i, e in enumerate(b.evaluations):
        per = e.get("realisations") or {}
        for j, s in enumerate(seeds):
            p = per.get(s) or per.get(int(s)) or {}
            if p.get("status") == "ok" and p.get("value") is not None:
                vals[i, j] = p["value"]
    return xs, vals


def crossing(b: Bracket, criterion, robust: RobustSpec | None) -> float | None:
    """The search's answer [SI] read between its points (see the module); None where no point held."""
    if not b.evaluations or b.safe is None:
        return None
    xs, vals = _values(b, robust)
    return _crossing(xs, np.array([_judged(r, criterion, robust) for r in vals]), criterion, b.lo, b.hi)


def bootstrap_band(
    b: Bracket, criterion, robust: RobustSpec | None, *, n: int = 2000, level: float = 0.9, seed: int = 0
) -> tuple[float, float] | None:
    """A ``level`` band [SI] of the search's crossing over the realisations: the seeds resampled
    with replacement ``n`` times (seeded), each resample's aggregate judged at every evaluated
    point and its crossing taken. None without several realisations; a failed run fails in every
    resample that draws it."""
    if robust is None or len(robust.track_seeds) < 2 or not b.evaluations:
        return None
    xs, vals = _values(b, robust)
    rng = np.random.default_rng(seed)
    answers = []
    for _ in range(n):
        v = vals[:, rng.integers(0, vals.shape[1], vals.shape[1])]
        answers.append(_crossing(xs, np.array([_judged(r, criterion, robust) for r in v]), criterion, b.lo, b.hi))
    q = (1.0 - level) / 2.0
    return float(np.quantile(answers, q)), float(np.quantile(answers, 1.0 - q))
