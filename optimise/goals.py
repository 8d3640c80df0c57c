"""Constraints on metrics of other disciplines: '<case>.<metric>' held to a bound.

A constraint reads ``"<= 1"``, ``">= 0.2"``, ``">= 1.1 * 350 km/h"`` (a bound with a unit, converted
to the metric's own: the registry's, sim.metrics; a factor may multiply it), ``"<= 1.1 * benchmark"``
(a factor on the benchmark design's simulated value of the same metric) or ``"<= limit"`` /
``"<= 0.9 * limit"`` (a factor on the metric's configured safety limit). In the optimiser each becomes
a pymoo inequality constraint g ≤ 0 on the surrogate's prediction of that metric
(optimise/problem.py), scaled by the bound: g = (o − b)/|b| for ``<=``, (b − o)/|b| for ``>=``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

SENSES = ("<=", ">=")
REFERENCES = ("benchmark", "limit")
_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_FORM = re.compile(rf"^\s*(<=|>=)\s*(?:({_NUMBER})\s*\*\s*)?({_NUMBER}|benchmark|limit)(?:\s+(\S+))?\s*$")
FORMS = "'<= 1', '>= 0.2', '>= 1.1 * 350 km/h', '<= 1.1 * benchmark', '<= limit', '<= 0.9 * limit'"


class GoalError(ValueError):
    """A constraint expression that cannot be read (names the metric, the text and the forms allowed)."""


@dataclass(frozen=True)
class Constraint:
    """``metric`` (its name in the results) ``sense`` (``<=`` | ``>=``) ``factor`` × ``reference``
    (None: ``factor`` is the bound itself, in the metric's units)."""

    metric: str
    sense: str
    factor: float
    reference: str | None = None

    @property
    def text(self) -> str:
        ref = "" if self.reference is None else f" * {self.reference}"
        return f"{self.metric} {self.sense} {self.factor:g}{ref}"

    def bound(self, benchmark: float | None = None, limit: float | None = None) -> float:
        """The bound in the metric's units, given the benchmark's value or the limit it refers to."""
        if self.reference is None:
            return self.factor
        ref = benchmark if self.reference == "benchmark" else limit
        if ref is None or not np.isfinite(ref):
            raise GoalError(f"constraint {self.text}: the {self.reference}'s value of {self.metric} is not known")
        return self.factor * float(ref)


def parse_constraint(metric: str, text: object) -> Constraint:
    """A :class:`Constraint` from its config text, e.g. ``parse_constraint("ride.sperling_lateral", "<= 2.5")``."""
    m = _FORM.match(str(text)) if isinstance(text, str | int | float) else None
    if m is None:
        raise GoalError(f"constraint {metric}: {text!r} is not a constraint expression; allowed forms: {FORMS}")
    sense, factor, last, unit = m.groups()
    if last in REFERENCES:
        if unit is not None:
            raise GoalError(f"constraint {metric}: {text!r}: 'benchmark' and 'limit' carry the metric's own unit")
        return Constraint(metric, sense, float(factor) if factor is not None else 1.0, last)
    if factor is not None and unit is None:
        raise GoalError(
            f"constraint {metric}: {text!r}: a factor multiplies 'benchmark', 'limit' or a bound with its unit "
            f"('>= 1.1 * 350 km/h'); allowed forms: {FORMS}"
        )
    value = float(last) if unit is None else _in_metric_unit(metric, float(last), unit, text)
    return Constraint(metric, sense, value * (float(factor) if factor is not None else 1.0))


def _in_metric_unit(metric_name: str, value: float, unit: str, text: object) -> float:
    """``value`` [``unit``] in the metric's own unit (the registry's)."""
    from sim.metrics import UnknownMetric, metric
    from sim.units import UnitError, dimension, factor, parse

    try:
        own = metric(metric_name).unit
    except UnknownMetric as exc:
        raise GoalError(f"constraint {metric_name}: {exc.args[0]}") from None
    if own == "-":
        raise GoalError(
            f"constraint {metric_name}: {text!r}: the metric is dimensionless; give the bound without a unit"
        )
    try:
        return parse(f"{value!r} {unit}", dimension(own)) / factor(own)
    except UnitError as exc:
        raise GoalError(f"constraint {metric_name}: {text!r}: {exc}") from None


@dataclass(frozen=True)
class Bounded:
    """Constraints resolved to bounds, on the columns ``columns`` of the outputs a surrogate predicts."""

    columns: tuple[int, ...] = ()
    senses: tuple[str, ...] = ()
    bounds: tuple[float, ...] = ()
    names: tuple[str, ...] = ()

    def __len__(self) -> int:
        return len(self.columns)

    def g(self, Y: np.ndarray) -> np.ndarray:
        """g (n, c) ≤ 0 where met, for outputs Y (n, m) (NaN rows stay NaN)."""
        Y = np.atleast_2d(np.asarray(Y, float))
        if not self.columns:
            return np.zeros((len(Y), 0))
        b = np.asarray(self.bounds, float)
        sign = np.array([1.0 if s == "<=" else -1.0 for s in self.senses])
        scale = np.where(np.abs(b) > 0, np.abs(b), 1.0)
        return sign * (Y[:, list(self.columns)] - b) / scale

    def met(self, Y: np.ndarray) -> np.ndarray:
        """(n,) bool: every constraint met (False for a NaN row)."""
        G = self.g(Y)
        return np.all(G <= 0, axis=1) & np.all(np.isfinite(G), axis=1)

    def broken(self, Y: np.ndarray) -> np.ndarray:
        """(n,) bool: some measured constraint broken (a NaN value, not measured, breaks none)."""
        G = self.g(Y)
        return np.any(np.where(np.isfinite(G), G, 0.0) > 0, axis=1)

    def one(self, j: int) -> Bounded:
        """The j-th constraint alone, on column 0 (a single metric's values as (n, 1))."""
        return Bounded((0,), (self.senses[j],), (self.bounds[j],), (self.names[j],))

    def scales(self) -> np.ndarray:
        """|bound| of each constraint (1 where the bound is 0): the scale of its output."""
        b = np.abs(np.asarray(self.bounds, float))
        return np.where(b > 0, b, 1.0)
