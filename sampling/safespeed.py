"""Safe running speed and characteristic wind curves by parallel bracketing on simulations.

A search looks for the threshold x* of a quantity x (train speed, or natural wind speed) below
which a criterion holds (e.g. EN 14067-6 unloading ΔQ/Q0 ≤ 0.9), assuming it holds below x*
and fails above. Each round simulates ``points`` interior points of every open bracket at
once (a k-section search: k = 1 is bisection), so a round keeps all workers busy; several
independent searches (one per train speed on a characteristic wind curve) run in lock-step.

A simulation the model ends early because the vehicle left the rails (flange climb, wheel
lift) or diverged counts as failing the criterion; an infrastructure failure (crash,
timeout) is retried by :func:`sampling.runner.run_batch` and then also counts as failing,
with its reason kept in the evaluation record, so the answer errs to the safe side.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from sim.metrics import EXTRA_KEYS, LOWER_IS_WORSE, METRIC_KEYS
from sim.params import Scenario

from .runner import run_batch

# criteria that a complete unloading of one bogie side fails by definition: with both wheels
# of the side carrying nothing, D = 1 and ΔQ/Q0 = 1 exactly (Q/P does not: a lifted wheel has
# no lateral force either, and the Nadal margin grows)
FAILS_WHEN_UNLOADED = {"overturning_coefficient", "en14067_unloading"}


class SearchError(ValueError):
    """A search that cannot be run as asked (the message names the setting and what is allowed)."""


@dataclass(frozen=True)
class Criterion:
    """``metric`` ≤ ``limit`` (≥ for nadal_margin)."""

    metric: str
    limit: float

    def __post_init__(self):
        if self.metric not in METRIC_KEYS + EXTRA_KEYS:
            raise SearchError(f"criterion metric {self.metric!r} is not one of {sorted(METRIC_KEYS + EXTRA_KEYS)}")

    def holds(self, result: dict) -> tuple[bool, float | None]:
        """Whether a simulation result meets the criterion, and the metric's value."""
        value = (result.get("metrics") or {}).get(self.metric)
        if result.get("status") != "ok" or value is None or not np.isfinite(value):
            return False, value
        return not self.broken_by(float(value)), float(value)

    def broken_by(self, value: float) -> bool:
        """Whether a metric value breaks the criterion."""
        return value < self.limit if self.metric in LOWER_IS_WORSE else value > self.limit

    def __str__(self) -> str:
        return f"{self.metric} {'>=' if self.metric in LOWER_IS_WORSE else '<='} {self.limit:g}"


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


def _round_points(b: Bracket, points: int, first: bool) -> list[float]:
    if first:
        return list(np.linspace(b.lo, b.hi, points + 2))  # the ends and `points` interior points
    if b.safe is None or b.unsafe is None:
        return []  # the answer is an end of the range
    return list(np.linspace(b.safe, b.unsafe, points + 2)[1:-1])


def bracket_search(
    brackets: list[Bracket],
    evaluate: Callable[[list[tuple[int, float]]], dict[int, list[tuple[float, dict]]]],
    criterion: Criterion,
    *,
    tolerance: float,
    points: int = 2,
    max_rounds: int = 12,
) -> list[Bracket]:
    """Narrow every bracket until its width is ≤ ``tolerance`` (same unit as the brackets).

    ``evaluate`` takes [(bracket index, x)] and returns, per bracket index, [(x, result)].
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
            asks += [(i, float(x)) for x in _round_points(b, points, r == 0)]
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
                        "status": res.get("status"),
                        "reason": res.get("reason"),
                        "wall_time_s": res.get("wall_time_s"),
                    }
                )
            # the lowest failing value bounds the answer; a holding value above it (a non-monotonic
            # response) is ignored, so the answer stays on the safe side
            b.unsafe = min((e["x"] for e in b.evaluations if not e["holds"]), default=None)
            below = [e["x"] for e in b.evaluations if e["holds"] and (b.unsafe is None or e["x"] < b.unsafe)]
            b.safe = max(below, default=None)
    return brackets


def stopping_early(sc: Scenario, criterion: Criterion) -> Scenario:
    """For criteria that a complete unloading fails, end each run once the unloading has lasted
    the metrics' post-processing window (sim.metrics.full_unloading_window)."""
    if criterion.metric not in FAILS_WHEN_UNLOADED or criterion.limit >= 1.0:
        return sc
    return _full_unloading_stop(sc, True)


def without_early_stop(sc: Scenario) -> Scenario:
    """The scenario run to its end even through a complete unloading."""
    return _full_unloading_stop(sc, False)


def _full_unloading_stop(sc: Scenario, on: bool) -> Scenario:
    return sc.model_copy(update={"solver": sc.solver.model_copy(update={"stop_at_full_unloading": on})})


def with_speed(sc: Scenario, speed: float) -> Scenario:
    """The scenario at train speed [m/s]; on a curve the simulated time is set so the whole
    vehicle runs from the start through the circle and half the exit transition."""
    out = sc.model_copy(update={"speed": speed})
    lay = sc.track.layout
    if lay is not None:
        g = sc.vehicle.geometry
        length = 2 * (g.semi_bogie_distance + g.semi_wheelbase)  # leading to trailing wheelset [m]
        route = lay.approach + lay.transition_in + lay.circle + 0.5 * lay.transition_out + length
        out = out.model_copy(update={"solver": sc.solver.model_copy(update={"end_time": route / speed})})
    return out


def with_wind(sc: Scenario, wind_speed: float) -> Scenario:
    """The scenario with natural (mean) wind speed [m/s]."""
    hist = sc.wind.history.model_copy(update={"mean_speed": wind_speed})
    return sc.model_copy(update={"wind": sc.wind.model_copy(update={"history": hist})})


def with_radius(sc: Scenario, radius: float | None) -> Scenario:
    """The scenario with curve radius [m] (None: as configured)."""
    if radius is None:
        return sc
    if sc.track.layout is None:
        raise SearchError(
            f"radius {radius:g} m given but track {sc.track.name!r} has no curve layout; "
            "use a curved track file (e.g. configs/tracks/curve_r7000_tbt3352.yaml) or omit the radius"
        )
    lay = sc.track.layout.model_copy(update={"radius": radius})
    return sc.model_copy(update={"track": sc.track.model_copy(update={"layout": lay})})


def check_wind_model(sc: Scenario) -> None:
    """Speed searches need the relative wind: a load table holds for one train speed only."""
    if sc.wind.aero is None:
        raise SearchError(
            f"wind {sc.wind.name!r} is a load table, valid only at the train speed it was computed for; a speed "
            "search needs aerodynamic coefficients against yaw angle (wind.aero, e.g. "
            "scenario.wind=loads/crh380a_aero_assumed.yaml)"
        )


def _evaluator(make: Callable[[int, float], Scenario], design_si: dict, executor, retries: int, criterion: Criterion):
    """Simulate every asked point in one batch. A run the model ended as ``unloaded`` counts as
    failing only if its metric, read over the part simulated, already breaks the criterion;
    otherwise (the early stop and the metric disagree) that point is simulated again in full."""

    def evaluate(asks: list[tuple[int, float]]) -> dict[int, list[tuple[float, dict]]]:
        scen = {k: make(i, x) for k, (i, x) in enumerate(asks)}
        done: dict[int, dict] = {}

        def on_result(k, result):
            done[k] = result

        # one batch, every task with its own scenario
        run_batch([(k, design_si) for k in scen], scen, executor, retries=retries, on_result=on_result)
        redo = {k: without_early_stop(scen[k]) for k, r in done.items() if _stop_undecided(r, criterion)}
        if redo:
            run_batch([(k, design_si) for k in redo], redo, executor, retries=retries, on_result=on_result)
        out: dict[int, list[tuple[float, dict]]] = {}
        for k in sorted(done):
            i, x = asks[k]
            out.setdefault(i, []).append((x, done[k]))
        return out

    return evaluate


def _stop_undecided(result: dict, criterion: Criterion) -> bool:
    """An ``unloaded`` early stop whose metric does not (yet) break the criterion."""
    if result.get("status") != "unloaded":
        return False
    value = (result.get("metrics") or {}).get(criterion.metric)
    if value is None or not np.isfinite(value):
        return True
    return not criterion.broken_by(float(value))


def safe_speed(
    sc: Scenario,
    criterion: Criterion,
    *,
    wind_speed: float,
    radius: float | None,
    speed_range: tuple[float, float],
    tolerance: float,
    executor,
    design_si: dict | None = None,
    points: int = 2,
    retries: int = 1,
) -> dict:
    """Highest train speed [m/s] in ``speed_range`` meeting ``criterion`` at natural wind
    ``wind_speed`` [m/s] on curve ``radius`` [m] (None: the track as configured)."""
    check_wind_model(sc)
    lo, hi = speed_range
    if not 0 < lo < hi:
        raise SearchError(f"speed range must satisfy 0 < min < max, got {lo * 3.6:g}…{hi * 3.6:g} km/h")
    base = with_wind(with_radius(stopping_early(sc, criterion), radius), wind_speed)
    evaluate = _evaluator(lambda i, v: with_speed(base, v), design_si or {}, executor, retries, criterion)
    (b,) = bracket_search([Bracket(lo, hi)], evaluate, criterion, tolerance=tolerance, points=points)
    return {
        "safe_speed_kmh": None if b.safe is None else b.safe * 3.6,
        "unsafe_speed_kmh": None if b.unsafe is None else b.unsafe * 3.6,
        "criterion": str(criterion),
        "metric": criterion.metric,
        "limit": criterion.limit,
        "wind_speed_ms": wind_speed,
        "radius_m": None if base.track.layout is None else base.track.layout.radius,
        "evaluations": b.records("speed_kmh", 3.6),
    }


def characteristic_wind_curve(
    sc: Scenario,
    criterion: Criterion,
    *,
    train_speeds: list[float],
    radius: float | None,
    wind_range: tuple[float, float],
    tolerance: float,
    executor,
    design_si: dict | None = None,
    points: int = 1,
    retries: int = 1,
) -> dict:
    """Critical natural wind speed [m/s] at each train speed [m/s] (EN 14067-6 characteristic
    wind curve): the highest wind in ``wind_range`` meeting ``criterion``."""
    check_wind_model(sc)
    lo, hi = wind_range
    if not 0 < lo < hi:
        raise SearchError(f"wind range must satisfy 0 < min < max, got {lo:g}…{hi:g} m/s")
    if not train_speeds:
        raise SearchError("give at least one train speed")
    base = with_radius(stopping_early(sc, criterion), radius)
    scen = [with_speed(base, v) for v in train_speeds]
    evaluate = _evaluator(lambda i, w: with_wind(scen[i], w), design_si or {}, executor, retries, criterion)
    brackets = bracket_search(
        [Bracket(lo, hi) for _ in train_speeds], evaluate, criterion, tolerance=tolerance, points=points
    )
    return {
        "criterion": str(criterion),
        "radius_m": None if base.track.layout is None else base.track.layout.radius,
        "points": [
            {
                "train_speed_kmh": v * 3.6,
                "critical_wind_ms": b.safe,
                "first_failing_wind_ms": b.unsafe,
                "evaluations": len(b.evaluations),
                "runs": b.records("wind_ms"),
            }
            for v, b in zip(train_speeds, brackets, strict=True)
        ],
        "evaluations": sum(len(b.evaluations) for b in brackets),
    }
