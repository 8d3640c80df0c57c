"""A design judged over several load cases: each simulated, the worst value of every metric kept.

The cases (e.g. straight track at 350 km/h and a curve at 250 km/h with a gust) run one after
the other inside one worker, so a design remains one task and one stored result. Every metric
is the worst over the cases (largest; smallest for the Nadal margin), with the case that set it
in ``max_location``; the result is ``ok`` only when every case is, and has metrics only when
every case produced some (a diverged case has none, so no worst value is known). ``cases``
keeps each case's own status and metrics.
"""

from __future__ import annotations

import hashlib

from sim.metrics import worst_index
from sim.params import Scenario
from sim.result import SimResult


def cases_hash(
    cases: tuple[tuple[str, Scenario], ...], design_si: dict[str, float], own: frozenset[str] = frozenset()
) -> str:
    """Model hash of a design over a list of cases (names and each case's model hash, and which
    cases keep their metrics to themselves); for one case, that case's own model hash."""
    from sim.simulate import model_hash

    if len(cases) == 1:
        return model_hash(cases[0][1], design_si)
    parts = [f"{name}:{model_hash(sc, design_si)}" for name, sc in cases]
    if own:
        parts.append("own:" + ",".join(sorted(own)))
    return hashlib.sha256("|".join(parts).encode()).hexdigest()[:24]


def _part(r: SimResult) -> dict:
    """What a combined result keeps of each run: status, reason, metrics, and where set, the
    train's metrics per car and the speed under a drive."""
    keep = {"status": r.status, "reason": r.reason, "metrics": r.metrics}
    if r.per_car is not None:
        keep["per_car"] = r.per_car
    if r.train_speed_kmh is not None:
        keep["train_speed_kmh"] = r.train_speed_kmh
    return keep


def combined_skeleton(results: list[tuple[object, SimResult]], key: str, what) -> dict:
    """The fields of the result several runs [(label, result)] make together, before its metrics:
    the first failure's status, with its reason naming the run (``what(label)``), else ok; the summed
    simulated, wall and CPU times; and each run's :func:`_part` under ``key``."""
    bad = [(n, r) for n, r in results if not r.ok]
    return {
        "status": bad[0][1].status if bad else "ok",
        "reason": f"{what(bad[0][0])}: {bad[0][1].reason}" if bad else None,
        "metrics": None,
        "max_location": None,
        "simulated_time_s": sum(r.simulated_time_s or 0.0 for _, r in results),
        "wall_time_s": sum(r.wall_time_s or 0.0 for _, r in results),
        "cpu_time_s": sum(r.cpu_time_s or 0.0 for _, r in results),
        key: {str(name): _part(r) for name, r in results},
    }


def worst_per_car(results: list[tuple[object, SimResult]]) -> dict | None:
    """A train's metrics per car, each the worst over the runs (None unless every run has them)."""
    per = [r.per_car for _, r in results]
    if not per or any(p is None for p in per):
        return None
    out: dict = {}
    for car in per[0]:
        out[car] = {}
        for key in per[0][car]:
            vals = [p[car][key] for p in per if key in p.get(car, {})]
            out[car][key] = vals[worst_index(key, vals)]
    return out


def case_metric(case: str, key: str) -> str:
    """The name a case's own value of a metric is kept under: '<case>.<metric>'."""
    return f"{case}.{key}"


def metric_of(name: str) -> str:
    """The metric a (possibly case-named) metric name refers to: 'ride.sperling_lateral' → 'sperling_lateral'."""
    return name.rsplit(".", 1)[-1]


def combine(results: list[tuple[str, SimResult]], own: frozenset[str] = frozenset()) -> SimResult:
    """One result from per-case results [(name, result)]: every metric the worst over the cases not
    in ``own``, and every case's metrics under :func:`case_metric`; the first failure."""
    out = combined_skeleton(results, "cases", lambda name: f"load case {name!r}")
    have = [(n, r) for n, r in results if r.metrics]
    if len(have) == len(results):  # a case without metrics (diverged, error) leaves no worst value
        metrics, where = {}, {}
        safety = [(n, r) for n, r in have if n not in own]
        keys = dict.fromkeys(k for _, r in safety for k in r.metrics)  # a metric some cases produce: theirs
        for key in keys:
            vals = [(r.metrics[key], n, r) for n, r in safety if key in r.metrics]
            pick = vals[worst_index(key, [v[0] for v in vals])]
            metrics[key] = pick[0]
            loc = dict((pick[2].max_location or {}).get(key) or {})
            loc["case"] = pick[1]
            where[key] = loc
        for n, r in have:
            for key, value in r.metrics.items():
                metrics[case_metric(n, key)] = value
                where[case_metric(n, key)] = {**((r.max_location or {}).get(key) or {}), "case": n}
        out["metrics"], out["max_location"] = metrics, where
        out["per_car"] = worst_per_car(safety)
    return SimResult(**out)
