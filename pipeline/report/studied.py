"""The report's first section: what was studied, its load cases with their conicity, the limits, what
the wind rests on."""

from __future__ import annotations

from pathlib import Path

from pipeline.report.context import Context
from pipeline.study.study import Study
from sim.metrics import METRIC_KEYS
from sim.track import describe as describe_track
from sim.units import kmh
from sim.wind import describe as describe_wind


def wind_basis_text(study) -> str:
    """The wind file(s) the absolute results rest on, with their basis (CFD, ASSUMED, …)."""
    w = study.loaded.wind_basis()
    parts = "; ".join(f"{p['car']}: {Path(p['file']).name} ({p['basis']})" for p in w["winds"])
    warn = " — no measurement or CFD fixes these loads" if w["basis"] == "ASSUMED" else ""
    return parts + warn


def limits_text(exp, study, vehicle) -> str:
    from pipeline.study.study import axle_load_kN, h_limit

    lim = dict(zip(METRIC_KEYS, study.limits, strict=True))
    h_cfg = exp.limits.wheelset_lateral_force_kN
    by_car = study.car_h_limits
    if len(set(by_car.values())) > 1:
        lowest = min(by_car, key=by_car.get)
        cars = ", ".join(f"{name} {v:.1f}" for name, v in by_car.items())
        own = (f"15 + P0/3 with each car's own static axle load P0: {cars} kN; the train's worst H is judged "
               f"against the lowest, the {lowest} car's (conservative for the others)")  # fmt: skip
    else:
        p0 = axle_load_kN(vehicle)
        own = f"15 + P0/3 = {h_limit(vehicle):.1f} kN with this vehicle's static axle load P0 = {p0:.1f} kN"
    h = f"H ≤ {lim['wheelset_lateral_force_kN']:.1f} kN " + (f"({own})" if h_cfg == "auto" else f"(config; {own})")
    return (f"Q/P ≤ {lim['derailment_coefficient']:g}, P ≤ {lim['vertical_force_kN']:g} kN, "
            f"ΔP/P̄ ≤ {lim['wheel_load_reduction']:g}, {h}, D ≤ {lim['overturning_coefficient']:g}")  # fmt: skip


def what_was_studied(r: Context) -> None:
    """The title, what was studied and the load cases."""
    study, exp, sp, doc, sc, scen = r.study, r.exp, r.sp, r.doc, r.sc, r.scen
    doc.heading(f"Crosswind suspension study: {exp.name}", 1)
    doc.para(exp.description.strip())
    doc.heading("What was studied")
    w = scen.wind
    doc.table(
        ["item", "value"],
        [
            ["vehicle", sc.vehicle.name],
            *(
                [["speed, wind, track", f"per load case ({len(study.cases)}), below"]]
                if len(study.cases) > 1
                else [
                    ["speed", f"{kmh(scen.speed):.0f} km/h"],
                    ["wind", describe_wind(w, scen.speed)],
                    ["track", describe_track(sc.track, sc.speed)],
                    ["simulated time per design", f"{scen.solver.end_time:g} s"],
                ]
            ),
            ["solver step", f"{scen.solver.step * 1e3:g} ms"],
            ["metric post-processing", scen.postprocess.method],
            ["limits", limits_text(exp, study, scen.vehicle)],
            ["wind loads rest on", wind_basis_text(study)],
            ["design space", "; ".join(f"{v.name} {v.lower:g}…{v.upper:g} {v.unit}" for v in sp.variables)],
        ],
        name="study",
    )
    if len(study.cases) > 1:
        own = study.loaded.own
        safety = [n for n, _ in study.cases if n not in own]
        doc.para(
            "Every design was simulated in each load case below; each safety metric is its worst value over "
            f"the safety cases ({', '.join(safety)}; the case that set it is stored with its location)"
            + (f", and the cases of other disciplines ({', '.join(own)}) keep their metrics under their own "
               "names ('<case>.<metric>')" if own else "")
            + f". The time histories further down show the first case, {study.cases[0][0]!r}."
        )  # fmt: skip
        doc.table(
            ["load case", "role", "speed", "track", "tan γe at 3 mm", "wind", "simulated", "step", "realisations"],
            [case_row(study, name, c) for name, c in study.cases],
            name="load_cases",
        )
        doc.para(
            "tan γe: the equivalent conicity of the vehicle's wheels on the case's track at a 3 mm amplitude, by "
            "EN 15302's integration procedure (the kinematic wavelength over the whole Δr function, Klingel's "
            "relation) on the contact table the simulation uses. A run-down's speed falls linearly after its "
            "start; its critical speed is where the limit cycle ends."
        )


def case_row(study: Study, name: str, c) -> list[str]:
    """A load case's row of the report's table: role, speed, track, conicity, wind, time, realisations."""
    from sim.model import equivalent_conicity_of

    own = study.loaded.own
    n_train = study.n_training_realisations if study.robust is not None else None
    plan = study.plan
    speed = f"{kmh(c.speed):.0f} km/h"
    if c.run_down is not None:
        speed = f"run-down {kmh(c.speed):.0f} → {kmh(c.run_down.end_speed):.0f} km/h"
    how = dict(plan.case_aggregates).get(name)
    if n_train is None:
        runs = "—"
    elif plan.fixed(name):
        runs = "one (no random input), on every realisation"
    else:
        n = dict(study.loaded.case_seeds).get(name, n_train)
        agg = how.text if how is not None else study.robust.aggregate
        runs = f"{n} training ({'worst' if agg == 'max' else agg}), all unseen"
    if name in study.loaded.promoted:
        runs += "; raced: the designs promoted past the first rung only"
    return [
        name,
        "other discipline" if name in own else "safety",
        speed,
        describe_track(c.track, c.speed),
        f"{equivalent_conicity_of(c):.3f}",
        describe_wind(c.wind, c.speed),
        f"{c.solver.end_time:g} s",
        f"{c.solver.step * 1e3:g} ms",
        runs,
    ]
