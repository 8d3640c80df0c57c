"""Safe running speed and characteristic wind curves by parallel bracketing on simulations.

The threshold search is :func:`optimise.bracket.bracket_search`; the criteria (one metric, or
several judged together) are in :mod:`optimise.limits`; the answer read between the evaluated
points and its bootstrap band over the seeds in :mod:`optimise.bands`; the scenario transforms are in
:mod:`sim.transforms`; every round's simulations run as one batch (:class:`sampling.evaluator.Evaluator`).

A simulation the model ends early because the vehicle left the rails (flange climb, wheel
lift) or diverged counts as failing the criterion; an infrastructure failure (crash,
timeout) is retried by :func:`sampling.runner.run_batch` and then also counts as failing,
with its reason kept in the evaluation record, so the answer errs to the safe side.

With ``robust`` (a :class:`sampling.realisations.RobustSpec`) every point is simulated on each of
its track seeds and judged on the metric's aggregate over them (``max``: every realisation must
hold); a point any realisation of which failed fails, whatever the aggregate.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass, field

import numpy as np

from sampling.evaluator import Evaluator, MemoryStore
from sampling.plan import EvaluationPlan, PlanError
from sampling.realisations import RobustSpec
from sim.params import Scenario
from sim.result import SimResult
from sim.transforms import full_unloading_stop, with_radius, with_speed, with_wind, without_early_stop
from sim.units import kmh

from .bands import bootstrap_band, crossing
from .bracket import Bracket, SearchError, bracket_search
from .limits import AllOf, Criterion


@dataclass(frozen=True)
class SearchRequest:
    """What a speed search judges and how, the same for a safe speed and a characteristic wind curve.

    ``criterion`` the rule a point must hold; ``tolerance`` the bracket width to stop at [m/s, of train
    speed or of wind]; ``radius`` the curve [m] (None: the track as configured); ``design_si`` the design
    variables in SI (empty: the scenario's own); ``points`` per bracket and round; ``retries`` of a crashed
    run; ``robust`` the realisations every point is judged over (None: the track as configured);
    ``split`` the band also for each random source alone (:func:`_source_robusts`); ``floor_first``
    the range's low end alone first (:func:`optimise.bracket.bracket_search`)."""

    criterion: Criterion | AllOf
    tolerance: float
    radius: float | None = None
    design_si: dict = field(default_factory=dict)
    points: int = 2
    retries: int = 1
    robust: RobustSpec | None = None
    split: bool = False
    floor_first: bool = False


@dataclass(frozen=True)
class SafeSpeed:
    """A safe-speed search's answer: the highest train speed that held [km/h] (None: none in the
    range), the speed where the limit is crossed (linear between the bracket's ends), its bootstrap
    band over the realisations (and per random source when split), the lowest speed that failed
    (None: the range's top held), what was judged, at which wind [m/s] and curve [m], every
    evaluated point, and the realisations judged on (None: the track as configured)."""

    safe_speed_kmh: float | None
    crossing_speed_kmh: float | None
    band_kmh: list[float] | None
    band_parts: dict | None
    unsafe_speed_kmh: float | None
    criterion: str
    metric: str
    limit: float
    wind_speed_ms: float
    radius_m: float | None
    evaluations: list[dict]
    realisations: dict | None

    def to_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True)
class WindCurvePoint:
    """One train speed [km/h] of a characteristic wind curve: the highest wind that held [m/s] (None:
    none in the range), the crossing, its band (and per random source), the lowest wind that failed
    (None: the range's top held), the simulations it took and each evaluated point."""

    speed_kmh: float
    critical_wind_ms: float | None
    crossing_wind_ms: float | None
    band_ms: list[float] | None
    band_parts_ms: dict | None
    first_failing_wind_ms: float | None
    evaluations: int
    runs: list[dict]


@dataclass(frozen=True)
class WindCurve:
    """A characteristic wind curve (EN 14067-6): what was judged, on which curve [m], one point per
    train speed, the evaluations in all and the realisations judged on."""

    criterion: str
    radius_m: float | None
    points: list[WindCurvePoint]
    evaluations: int
    realisations: dict | None

    def to_dict(self) -> dict:
        return asdict(self)


def stopping_early(sc: Scenario, criterion: Criterion | AllOf) -> Scenario:
    """For criteria that a complete unloading fails, end each run once the unloading has lasted
    the metrics' post-processing window (sim.metrics.full_unloading_window)."""
    if not criterion.fails_when_unloaded:
        return sc
    return full_unloading_stop(sc, True)


def check_wind_model(sc: Scenario) -> None:
    """Speed searches need the relative wind: a load table holds for one train speed only."""
    for name, wind in sc.cars():
        if wind.aero is None:
            car = f" of the {name} car" if sc.train is not None else ""
            raise SearchError(
                f"wind {wind.name!r}{car} is a load table, valid only at the train speed it was computed for; a "
                "speed search needs aerodynamic coefficients against yaw angle (wind.aero, e.g. "
                "scenario.wind=loads/crh380a_aero_assumed.yaml)"
            )


def _evaluator(
    make: Callable[[int, float], Scenario],
    design_si: dict,
    executor,
    retries: int,
    criterion: Criterion | AllOf,
    robust: RobustSpec | None = None,
):
    """Simulate every asked point (on each of ``robust``'s track seeds) in one batch. A run the
    model ended as ``unloaded`` counts as failing only if its metric, read over the part simulated,
    already breaks the criterion; otherwise (the early stop and the metric disagree) that run is
    simulated again in full."""

    def evaluate(asks: list[tuple[int, float]]) -> dict[int, list[tuple[float, SimResult]]]:
        ev = Evaluator(MemoryStore(), executor, lambda d: d, retries=retries)
        plans = [EvaluationPlan((("scenario", make(i, x)),), robust) for i, x in asks]
        got = ev.evaluate_pairs([(design_si, plan) for plan in plans], "search")  # one batch, every point
        results = [[criterion.annotate(got.per_seed[k][s]) for s in plan.seeds] for k, plan in enumerate(plans)]
        redo = [(k, j, run.scenario) for k, plan in enumerate(plans) for j, run in enumerate(plan.runs())
                if _stop_undecided(results[k][j], criterion)]  # fmt: skip
        if redo:  # those runs again in full, each as it is (its realisation already drawn)
            again = ev.evaluate_pairs([(design_si, EvaluationPlan((("scenario", without_early_stop(sc)),)))
                                       for _, _, sc in redo], "search")  # fmt: skip
            for (k, j, _), r in zip(redo, again.judged, strict=True):
                results[k][j] = criterion.annotate(r)
        out: dict[int, list[tuple[float, SimResult]]] = {}
        for k, ((i, x), plan) in enumerate(zip(asks, plans, strict=True)):
            out.setdefault(i, []).append((x, plan.judge(results[k])))
        return out

    return evaluate


def check_realisations(sc: Scenario, robust: RobustSpec | None) -> None:
    """Track seeds need a random (spectral) irregularity to draw realisations from (the plan's check)."""
    try:
        EvaluationPlan((("scenario", sc),), robust)
    except PlanError as exc:
        raise SearchError(str(exc)) from None


def _realisations(robust: RobustSpec | None) -> dict | None:
    """What a search's answer says about the track realisations it was judged on."""
    if robust is None:
        return None
    return {
        "track_seeds": list(robust.track_seeds),
        "aggregate": robust.aggregate,
        **({"level": robust.level} if robust.aggregate in ("quantile", "cvar") else {}),
        **({"k": robust.k} if robust.aggregate == "mean_plus_k_sigma" else {}),
        "sources": list(robust.sources),
    }


def _source_robusts(sc: Scenario, robust: RobustSpec | None, split: bool) -> dict[str, RobustSpec]:
    """For a band split into its parts: the realisations with one random source drawn at a time
    (the track irregularity, the turbulent gusts, the stated aerodynamic uncertainty), the others
    held as configured; empty unless ``split`` and more than one of the sources is random. A
    one-at-a-time split: the parts show which input to buy down (a measured track, more wind seeds, a
    wind-tunnel test); they do not add up to the whole band."""
    from dataclasses import replace

    from sampling.realisations import random_sources

    if not split or robust is None:
        return {}
    have = [x for x in robust.sources if x in random_sources(sc)]
    return {x: replace(robust, sources=(x,)) for x in have} if len(have) > 1 else {}


def _stop_undecided(result: SimResult, criterion: Criterion | AllOf) -> bool:
    """An ``unloaded`` early stop whose metric does not (yet) break the criterion."""
    if result.status != "unloaded":
        return False
    value = (result.metrics or {}).get(criterion.metric)
    if value is None or not np.isfinite(value):
        return True
    return not criterion.broken_by(float(value))


def safe_speed(
    sc: Scenario, req: SearchRequest, *, wind_speed: float, speed_range: tuple[float, float], executor
) -> SafeSpeed:
    """Highest train speed [m/s] in ``speed_range`` meeting ``req.criterion`` at natural wind
    ``wind_speed`` [m/s], on the track as configured or judged over ``req.robust``'s realisations."""
    criterion, robust = req.criterion, req.robust
    check_wind_model(sc)
    check_realisations(sc, robust)
    lo, hi = speed_range
    if not 0 < lo < hi:
        raise SearchError(f"speed range must satisfy 0 < min < max, got {kmh(lo):g}…{kmh(hi):g} km/h")
    base = with_wind(with_radius(stopping_early(sc, criterion), req.radius), wind_speed)

    def search(rs: RobustSpec | None) -> tuple[Bracket, tuple[float, float] | None]:
        """The bracketing search judged over ``rs``'s realisations, and its band."""
        ev = _evaluator(lambda i, v: with_speed(base, v), req.design_si, executor, req.retries, criterion, rs)
        (b,) = bracket_search(
            [Bracket(lo, hi)], ev, criterion, tolerance=req.tolerance, points=req.points, floor_first=req.floor_first
        )
        return b, bootstrap_band(b, criterion, rs)

    def kmh_or_none(x):
        return None if x is None else kmh(x)

    b, band = search(robust)
    parts = {}
    for source, part in _source_robusts(base, robust, req.split).items():
        bs, pb = search(part)
        parts[source] = {
            "safe_speed_kmh": kmh_or_none(bs.safe),
            "crossing_speed_kmh": kmh_or_none(crossing(bs, criterion, part)),
            "band_kmh": None if pb is None else [kmh(x) for x in pb],
        }
    return SafeSpeed(
        safe_speed_kmh=kmh_or_none(b.safe),
        crossing_speed_kmh=kmh_or_none(crossing(b, criterion, robust)),
        band_kmh=None if band is None else [kmh(x) for x in band],
        band_parts=parts or None,
        unsafe_speed_kmh=kmh_or_none(b.unsafe),
        criterion=str(criterion),
        metric=criterion.metric,
        limit=criterion.limit,
        wind_speed_ms=wind_speed,
        radius_m=None if base.track.layout is None else base.track.layout.radius,
        evaluations=b.records("speed_kmh", kmh(1.0)),
        realisations=_realisations(robust),
    )


def characteristic_wind_curve(
    sc: Scenario, req: SearchRequest, *, train_speeds: list[float], wind_range: tuple[float, float], executor
) -> WindCurve:
    """Critical natural wind speed [m/s] at each train speed [m/s] (EN 14067-6 characteristic
    wind curve): the highest wind in ``wind_range`` meeting ``req.criterion``."""
    criterion, robust = req.criterion, req.robust
    check_wind_model(sc)
    check_realisations(sc, robust)
    lo, hi = wind_range
    if not 0 < lo < hi:
        raise SearchError(f"wind range must satisfy 0 < min < max, got {lo:g}…{hi:g} m/s")
    if not train_speeds:
        raise SearchError("give at least one train speed")
    base = with_radius(stopping_early(sc, criterion), req.radius)
    scen = [with_speed(base, v) for v in train_speeds]

    def search(rs: RobustSpec | None) -> tuple[list[Bracket], list]:
        """One bracketing search per train speed judged over ``rs``'s realisations, and their bands."""
        ev = _evaluator(lambda i, w: with_wind(scen[i], w), req.design_si, executor, req.retries, criterion, rs)
        bs = bracket_search(
            [Bracket(lo, hi) for _ in train_speeds], ev, criterion, tolerance=req.tolerance, points=req.points,
            floor_first=req.floor_first,
        )  # fmt: skip
        return bs, [bootstrap_band(x, criterion, rs) for x in bs]

    brackets, bands = search(robust)
    parts = {source: search(part)[1] for source, part in _source_robusts(base, robust, req.split).items()}
    crossings = [crossing(b, criterion, robust) for b in brackets]
    return WindCurve(
        criterion=str(criterion),
        radius_m=None if base.track.layout is None else base.track.layout.radius,
        points=[
            WindCurvePoint(
                speed_kmh=kmh(v),
                critical_wind_ms=b.safe,
                crossing_wind_ms=crossings[j],
                band_ms=None if bands[j] is None else list(bands[j]),
                band_parts_ms={x: None if p[j] is None else list(p[j]) for x, p in parts.items()} or None,
                first_failing_wind_ms=b.unsafe,
                evaluations=len(b.evaluations),
                runs=b.records("wind_ms"),
            )
            for j, (v, b) in enumerate(zip(train_speeds, brackets, strict=True))
        ],
        evaluations=sum(len(b.evaluations) for b in brackets),
        realisations=_realisations(robust),
    )
