"""The decision that recommends only what verification confirms.

The decision ranks its simulated candidates (optimise.decision.decide's ``ranking``); verification
judges a design against the benchmark on realisations no design was chosen on. The first design in
that order to meet every constraint on every unseen realisation is recommended; the ones before it
are kept with the reason they were dropped; when none within the budget does, nothing is
recommended and the decision's own first choice is kept for review.
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .decision import Decision


@dataclass(frozen=True)
class Verification:
    """A design against the benchmark on realisations no design was chosen on.

    ``seeds`` verified on, ``paired_seeds`` those both designs completed, ``failed`` {"<design> seed
    s": reason}; ``metrics`` per safety metric the paired difference chosen − benchmark [%] with its
    95 % interval and verdict (None: no paired seed); ``constraints`` per constraint its bound, paired
    difference and on how many seeds each design met it; ``constraints_held`` {"met", "n", "broken":
    {seed: [names]}} every constraint at once; ``verdict`` one sentence; ``chosen`` / ``benchmark``
    {seed: metrics}; ``cost`` the CPU seconds of the runs it simulated."""

    seeds: tuple[int, ...]
    paired_seeds: tuple[int, ...]
    failed: dict[str, str]
    metrics: dict[str, dict | None]
    constraints: dict[str, dict]
    constraints_held: dict | None
    verdict: str
    chosen: dict[str, dict]
    benchmark: dict[str, dict]
    cost: dict | None = None

    @property
    def passes(self) -> bool:
        """Every constraint met on every unseen seed, every run finished."""
        held = self.constraints_held or {"met": 0, "n": 0}
        return held["met"] == held["n"] and not self.failed

    def dropped_because(self) -> str:
        """Which constraints the design broke, on how many of the unseen seeds."""
        held = self.constraints_held or {"n": 0, "broken": {}}
        broken: dict[str, int] = {}
        for names in held["broken"].values():
            for name in names:
                broken[name] = broken.get(name, 0) + 1
        return "; ".join(f"{name} broken on {k} of {held['n']} unseen seeds" for name, k in broken.items()) or (
            "a verification run failed: " + "; ".join(f"{k}: {v}" for k, v in self.failed.items())
        )

    def shown(self) -> list[str]:
        """The metrics whose improvement the verification shows."""
        return [k for k, m in self.metrics.items() if m and m["verdict"] == "shown"]

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, d: dict) -> Verification:
        """A stored verification (a record stored before constraints were verified has none)."""
        return cls(
            seeds=tuple(d["seeds"]),
            paired_seeds=tuple(d["paired_seeds"]),
            failed=dict(d.get("failed") or {}),
            metrics=dict(d["metrics"]),
            constraints=dict(d.get("constraints") or {}),
            constraints_held=d.get("constraints_held"),
            verdict=d["verdict"],
            chosen=dict(d.get("chosen") or {}),
            benchmark=dict(d.get("benchmark") or {}),
            cost=d.get("cost"),
        )


def first_verified(
    candidates: list[Decision], verify: Callable[[dict], Verification], budget: int, log=print
) -> Decision:
    """The first of ``candidates`` (best first; a design listed twice is tried once) whose
    ``verify(design)`` :attr:`Verification.passes`, at most ``budget`` verified: recommended, with the designs
    dropped before it in ``tried``; when none passes, the first candidate, not recommended."""
    tried, seen, head = [], set(), None
    for cand in candidates:
        key = json.dumps(cand.design, sort_keys=True)
        if key in seen:
            continue
        if len(tried) == budget:
            break
        seen.add(key)
        log(f"verifying design {len(tried) + 1} (of at most {budget}) against the benchmark")
        ver = verify(cand.design)
        cand = dataclasses.replace(cand, verification=ver)
        log(f"verification: {ver.verdict}")
        if ver.passes:
            return dataclasses.replace(cand, recommended=True, tried=tuple(tried))
        head = head or cand
        held = ver.constraints_held or {"met": 0, "n": 0}
        tried.append(
            {
                "design": cand.design,
                "origin": cand.origin,
                "simulation_id": cand.simulation_id,
                "verdict": ver.verdict,
                "constraints_met_on": held["met"],
                "n": held["n"],
                "dropped": ver.dropped_because(),
            }
        )
    return dataclasses.replace(head, recommended=False, tried=tuple(tried))
