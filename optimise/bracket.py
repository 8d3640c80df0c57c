"""A parallel threshold search: k-section bracketing of where a criterion stops holding.

A search looks for the threshold x* of a quantity x below which a criterion holds, assuming it
holds below x* and fails above. Each round evaluates ``points`` interior points of every open
bracket at once (a k-section search: k = 1 is bisection), so a round keeps all workers busy;
several independent searches run in lock-step. The answer errs to the safe side: the lowest
failing value bounds it, and a holding value above a failing one is ignored.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from sim.errors import InputError


class SearchError(InputError):
    """A search that cannot be run as asked (the message names the setting and what is allowed)."""


@dataclass
class Bracket:
    """One threshold search over [lo, hi] (SI): ``safe`` the highest value seen to hold,
    ``unsafe`` the lowest seen to fail."""

    lo: float
    hi: float
    safe: float | None = None
    unsafe: float | None = None
    evaluations: list[dict] = field(default_factory=list)

    def records(self, name: str, scale: float = 1.0) -> list[dict]:
        """The evaluations in increasing x, x reported as ``name`` (times ``scale``: SI to the edge unit)."""
        return [
            {name: e["x"] * scale, **{k: v for k, v in e.items() if k != "x"}}
            for e in sorted(self.evaluations, key=lambda e: e["x"])
        ]

    def width(self) -> float:
        a = self.lo if self.safe is None else self.safe
        b = self.hi if self.unsafe is None else self.unsafe
        return b - a


def _round_points(b: Bracket, points: int, floor_first: bool) -> list[float]:
    if not b.evaluations:  # the ends and `points` interior points, or the floor alone
        return [b.lo] if floor_first else list(np.linspace(b.lo, b.hi, points + 2))
    if floor_first and len(b.evaluations) == 1 and b.safe == b.lo:  # the floor held: the rest of that round
        return list(np.linspace(b.lo, b.hi, points + 2)[1:])
    if b.safe is None or b.unsafe is None:
        return []  # the answer is an end of the range
    return list(np.linspace(b.safe, b.unsafe, points + 2)[1:-1])


def _per_realisation(res, metric: str) -> dict:
    """A result judged over track realisations: each seed's status and value of ``metric``."""
    if getattr(res, "realisations", None) is None:
        return {}
    return {
        "realisations": {
            seed: {"status": p["status"], "value": (p.get("metrics") or {}).get(metric)}
            for seed, p in res.realisations.items()
        }
    }


def bracket_search(
    brackets: list[Bracket],
    evaluate: Callable[[list[tuple[int, float]]], dict[int, list[tuple[float, dict]]]],
    criterion,
    *,
    tolerance: float,
    points: int = 2,
    max_rounds: int = 12,
    floor_first: bool = False,
) -> list[Bracket]:
    """Narrow every bracket until its width is ≤ ``tolerance`` (same unit as the brackets).

    ``floor_first``: the range's low end alone first, the rest of the first round only where it
    holds, so a search whose answer lies below the range costs one point instead of ``points + 2``
    (one round more where it holds, the same points).

    ``evaluate`` takes [(bracket index, x)] and returns, per bracket index, [(x, result)];
    ``criterion.holds(result)`` says whether a result meets the criterion, and its value.
    """
    if tolerance <= 0:
        raise SearchError(f"tolerance must be > 0, got {tolerance}")
    if points < 1:
        raise SearchError(f"points per round must be >= 1, got {points}")
    for r in range(max_rounds):
        asks = []
        for i, b in enumerate(brackets):
            if r > 0 and b.width() <= tolerance:
                continue
            asks += [(i, float(x)) for x in _round_points(b, points, floor_first)]
        if not asks:
            break
        for i, results in evaluate(asks).items():
            b = brackets[i]
            for x, res in sorted(results, key=lambda p: p[0]):
                ok, value = criterion.holds(res)
                b.evaluations.append(
                    {
                        "x": x,
                        "value": value,
                        "holds": ok,
                        "status": res.status,
                        "reason": res.reason,
                        "where": ((res.max_location or {}).get(criterion.metric) or {}).get("where"),
                        "wall_time_s": res.wall_time_s,
                        **_per_realisation(res, criterion.metric),
                    }
                )
            # the lowest failing value bounds the answer; a holding value above it (a non-monotonic
            # response) is ignored, so the answer stays on the safe side
            b.unsafe = min((e["x"] for e in b.evaluations if not e["holds"]), default=None)
            below = [e["x"] for e in b.evaluations if e["holds"] and (b.unsafe is None or e["x"] < b.unsafe)]
            b.safe = max(below, default=None)
    return brackets
