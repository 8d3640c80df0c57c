"""Safety criteria a speed search judges a run by: one metric against its limit, or several at once.

:class:`Criterion` is one metric ≤ its limit (≥ for a metric where lower is worse, the Nadal
margin). :class:`AllOf` holds when every one of its criteria does, judged on the worst utilisation
u = max over them of value / limit (limit / value where lower is worse) ≤ 1, taken per run before
any aggregate over realisations, so a quantile of it over the seeds bounds the probability that
*any* criterion breaks (Jia et al. 2023 judge a speed limit on the unloading factor and the
derailment coefficient together).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from sim.metrics import EXTRA_KEYS, LOWER_IS_WORSE, METRIC_KEYS
from sim.result import SimResult

from .bracket import SearchError

# criteria that a complete unloading of one bogie side fails by definition: with both wheels
# of the side carrying nothing, D = 1 and ΔQ/Q0 = 1 exactly (Q/P does not: a lifted wheel has
# no lateral force either, and the Nadal margin grows)
FAILS_WHEN_UNLOADED = {"overturning_coefficient", "en14067_unloading"}


@dataclass(frozen=True)
class Criterion:
    """``metric`` ≤ ``limit`` (≥ for nadal_margin)."""

    metric: str
    limit: float

    def __post_init__(self):
        if self.metric not in METRIC_KEYS + EXTRA_KEYS:
            raise SearchError(f"criterion metric {self.metric!r} is not one of {sorted(METRIC_KEYS + EXTRA_KEYS)}")

    @property
    def fails_when_unloaded(self) -> bool:
        """Whether a complete unloading of a bogie side fails the criterion by definition."""
        return self.metric in FAILS_WHEN_UNLOADED and self.limit < 1.0

    def annotate(self, result: SimResult) -> SimResult:
        """A run's result with what the criterion reads added (nothing: it reads its metric)."""
        return result

    def holds(self, result: SimResult) -> tuple[bool, float | None]:
        """Whether a simulation result meets the criterion, and the metric's value."""
        return _judge(self, result, (result.metrics or {}).get(self.metric))

    def broken_by(self, value: float) -> bool:
        """Whether a metric value breaks the criterion."""
        return value < self.limit if self.lower_is_worse else value > self.limit

    @property
    def lower_is_worse(self) -> bool:
        return self.metric in LOWER_IS_WORSE

    def utilisation(self, value: float) -> float:
        """value / limit (limit / value where lower is worse): > 1 breaks the criterion."""
        if self.lower_is_worse:
            return self.limit / value if value > 0 else np.inf
        return value / self.limit

    def __str__(self) -> str:
        return f"{self.metric} {'>=' if self.lower_is_worse else '<='} {self.limit:g}"


@dataclass(frozen=True)
class AllOf:
    """Every one of ``criteria`` holds: the run's worst utilisation (metric ``utilisation``) ≤ 1."""

    criteria: tuple[Criterion, ...]
    metric: ClassVar[str] = "utilisation"
    limit: ClassVar[float] = 1.0
    lower_is_worse: ClassVar[bool] = False

    def __post_init__(self):
        names = [c.metric for c in self.criteria]
        if len(names) < 2 or len(set(names)) != len(names):
            raise SearchError(f"criteria {names}: give two or more different metrics (one: a plain criterion)")

    @property
    def fails_when_unloaded(self) -> bool:
        return any(c.fails_when_unloaded for c in self.criteria)

    def binding(self, metrics: dict) -> tuple[Criterion | None, float | None]:
        """The criterion with the highest utilisation in ``metrics`` and that utilisation (None
        when a metric is missing or not finite)."""
        worst, u = None, -np.inf
        for c in self.criteria:
            v = (metrics or {}).get(c.metric)
            if v is None or not np.isfinite(v):
                return None, None
            uc = c.utilisation(float(v))
            if uc > u:
                worst, u = c, uc
        return worst, float(u)

    def annotate(self, result: SimResult) -> SimResult:
        """One run's result with its worst utilisation as metric ``utilisation``, located where the
        binding criterion's metric peaked (named in ``where``)."""
        c, u = self.binding(result.metrics)
        if c is None:
            return result
        loc = dict((result.max_location or {}).get(c.metric) or {})
        loc["where"] = f"{c.metric}: {loc.get('where', '?')}"
        loc["binding"] = c.metric
        return result.replace(
            metrics={**result.metrics, self.metric: u}, max_location={**(result.max_location or {}), self.metric: loc}
        )

    def holds(self, result: SimResult) -> tuple[bool, float | None]:
        value = (result.metrics or {}).get(self.metric)
        if value is None and result.ok:
            value = self.binding(result.metrics)[1]
        return _judge(self, result, value)

    def broken_by(self, value: float) -> bool:
        return value > 1.0

    def __str__(self) -> str:
        return " and ".join(str(c) for c in self.criteria)


def _judge(criterion, result: SimResult, value) -> tuple[bool, float | None]:
    """(holds, value): a run that did not end ``ok`` or has no finite value fails."""
    if not result.ok or value is None or not np.isfinite(value):
        return False, value
    return not criterion.broken_by(float(value)), float(value)


def criteria_from(metrics: str, limits: str) -> Criterion | AllOf:
    """Criteria from the CLI: ``metrics`` "a" or "a,b" and ``limits`` one value for all or one per
    metric, comma separated."""
    names = [m.strip() for m in metrics.split(",") if m.strip()]
    try:
        values = [float(x) for x in limits.split(",") if x.strip()]
    except ValueError:
        raise SearchError(f"--limit {limits!r}: give a number, or one per --criterion, comma separated") from None
    if len(values) == 1:
        values *= len(names)
    if not names or len(values) != len(names):
        raise SearchError(f"--limit {limits!r}: give one value, or one per --criterion ({len(names)}: {names})")
    parts = tuple(Criterion(m, v) for m, v in zip(names, values, strict=True))
    return parts[0] if len(parts) == 1 else AllOf(parts)
