"""Run one design through the vehicle model: the function sampling calls.

:func:`simulate` never raises for a failed run: divergence, flange climb, solver failure
or any exception becomes a result with ``status`` and ``reason`` so a batch carries on.
"""

from __future__ import annotations

import hashlib
import json
import time
import traceback
from pathlib import Path

import exudyn as exu
import numpy as np

from .bogieframe import bogie_frame_stability, frame_accelerations
from .gauge import gauge_inputs
from .metrics import compute_metrics, wheel_forces, worst_index
from .params import Scenario, apply_scenario_design
from .resample import uniform
from .result import STOPS_WITH_METRICS, SimResult
from .ride import ride_indices
from .stability import stability
from .wear import wear_number

# Bump when the model's physics change, or when a parameter's default changes: both invalidate
# stored results. A new parameter whose default keeps the old behaviour needs no bump: hashes
# are taken over the non-default values only, so adding it leaves existing hashes unchanged.
# tests/test_store.py fails when a recorded default (tests/model_defaults.json) changes while
# this stays the same.
MODEL_VERSION = "7"  # 7: contact geometry over the wheelset roll (solver.contact_roll); 6: free wheel spin


def _file_digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()[:16] if path.is_file() else "missing"


def model_hash(scenario: Scenario, design_si: dict[str, float] | None = None) -> str:
    """Hash of everything that determines a simulation result (scenario, design, profiles,
    model and exudyn versions)."""
    v, tr = scenario.vehicle, scenario.track
    payload = {
        "scenario": json.loads(scenario.model_dump_json(exclude_defaults=True)),
        "design": {k: float(design_si[k]) for k in sorted(design_si or {})},
        "wheel_profile": _file_digest((v.base_dir / v.wheel.profile).resolve()),
        "rail_profile": _file_digest((tr.base_dir / tr.rail_profile).resolve()),
        "model_version": MODEL_VERSION,
        "exudyn": exu.__version__,
    }
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()[:24]


def _stored(mbs, ids) -> np.ndarray:
    return np.stack([mbs.GetSensorStoredData(i) for i in ids])  # (k, nt, 1 + ncol)


def _locate(locations: dict, built, car: int = 0) -> None:
    """Add where on the track each maximum happened: ``track_position_m``, the position of the
    named wheelset (or bogie centre) of car ``car`` counted like the layout's positions, and its
    ``segment``."""
    x0 = built.route_x0[4 * car : 4 * car + 4]
    lead = float(built.route_x0.max())
    for loc in locations.values():
        if loc.get("distance_m") is None:
            continue
        where = loc.get("where") or ""
        if where.startswith("wheelset"):
            x = x0[int(where.split()[1]) - 1]
        elif where == "front bogie":
            x = x0[:2].mean()
        elif where == "rear bogie":
            x = x0[2:].mean()
        else:
            x = lead
        pos = float(x - lead + loc["distance_m"])
        loc["track_position_m"] = pos
        loc["segment"] = built.layout.segment(pos + lead)


def _mean_speed(built, t: np.ndarray) -> float:
    """Mean reference speed over the run [m/s] (the metrics' windows in metres use it)."""
    mo = built.motion
    return mo.v0 if mo.constant or t[-1] <= 0.0 else float(mo.distance(t[-1]) / t[-1])


def train_speed(built, t: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """The train's speed [m/s] at ``t``: the reference motion's plus the wheelsets' mean
    longitudinal velocity in its frame (``qd`` (n, nt, 6))."""
    return built.motion.speed(t) + qd[:, :, 0].mean(axis=0)


def _car_disciplines(sc: Scenario, v, t, cb_a, cb_q, bg_a, sum_y, T, load: float, skip: float) -> dict:
    """One car's measures of the other disciplines (``v`` its vehicle; its car body's coordinates'
    second derivatives ``cb_a`` and coordinates ``cb_q`` (nt, 6), its bogie frames' second
    derivatives ``bg_a`` (2, nt, 6), its wheelsets' ΣY (4, nu) on the output grid, its wheels' Tγ
    (8, nt), its static wheel load [N]): Sperling's ride indices at the floor above the bogie centres
    and mid-car, EN 14363's ΣY margin and the bogie-frame acceleration criteria, the wear number,
    gauge inputs."""
    g, rate = v.geometry, sc.solver.output_rate
    dz = (g.floor_height or v.carbody.cg_height) - v.carbody.cg_height
    points = (g.semi_bogie_distance, 0.0, -g.semi_bogie_distance)
    out = ride_indices(t, cb_a, points_x=points, dz=dz, rate=rate, skip_s=skip)
    out.update(stability(sum_y, rate, sc.speed, load))
    frames = np.stack([uniform(t, b.T, rate, skip).T for b in bg_a])  # (2, nu, 6)
    out.update(bogie_frame_stability(frame_accelerations(frames, g.semi_wheelbase), rate, sc.speed, v.bogie.mass))
    out.update(wear_number(T, t, speed=sc.speed, rate=rate, skip_s=skip))
    out.update(gauge_inputs(t, cb_q, semi_bogie_distance=g.semi_bogie_distance, rate=rate, skip_s=skip))
    return out


def _disciplines(built, sc: Scenario, t: np.ndarray, forces: dict) -> tuple[dict, dict, dict]:
    """The other disciplines' measures of a run, read after the track's irregularity fade-in, per car
    and the worst over the cars: (metrics, max_location naming the car, per car); one car: no cars."""
    skip = max(sc.postprocess.skip_time_s, sc.track.fade_in_length / max(sc.speed, 1.0))
    if t.size < 2 or t[-1] - skip < 1.0:
        return {}, {}, {}
    cb_a, cb_q = _stored(built.mbs, built.sensors["cb_a"]), _stored(built.mbs, built.sensors["cb_q"])
    bg_a = _stored(built.mbs, built.sensors["bg_a"])[:, :, 1:]  # (2 per car, nt, 6)
    Q = forces["Q"]
    sum_y = uniform(t, Q[0::2] + Q[1::2], sc.solver.output_rate, skip)
    per = [
        _car_disciplines(sc, v, t, cb_a[i][:, 1:], cb_q[i][:, 1:], bg_a[2 * i : 2 * i + 2], sum_y[4 * i : 4 * i + 4],
                         forces["T"][8 * i : 8 * i + 8], built.static_wheel_loads[i], skip)
        for i, v in enumerate(sc.vehicles())
    ]  # fmt: skip
    if len(per) == 1:
        return per[0], {}, {}
    whole = [dict.fromkeys(p, {"where": "its car body and running gear"}) for p in per]
    metrics, where = _worst_over_cars(per, whole, built.car_names)
    return metrics, where, dict(zip(built.car_names, per, strict=True))


def _worst_over_cars(metrics: list[dict], locations: list[dict], names: list[str]) -> tuple[dict, dict]:
    """Every metric the worst over the cars' ``metrics`` ({metric: value} each), with the worst
    car's ``locations`` entry naming the car."""
    worst, where = {}, {}
    for key in metrics[0]:
        values = [m[key] for m in metrics]
        i = worst_index(key, values)
        worst[key] = values[i]
        loc = dict(locations[i][key])
        loc["car"] = names[i]
        if loc.get("where"):
            loc["where"] = f"{names[i]} car, {loc['where']}"
        where[key] = loc
    return worst, where


def _metrics(built, sc: Scenario, forces: dict, t: np.ndarray, q: np.ndarray) -> dict:
    """The metrics of every car (wheels 8i..8i+7, wheelsets 4i..4i+3) and, for a train, the worst
    over its cars with ``max_location`` naming the car, and ``per_car``: {name: {metric: value}}."""
    per = []
    for i in range(len(built.car_names)):
        res = compute_metrics(
            forces["P"][8 * i : 8 * i + 8],
            forces["Q"][8 * i : 8 * i + 8],
            t,
            static_wheel_load=built.static_wheel_loads[i],
            pp=sc.postprocess,
            output_rate=sc.solver.output_rate,
            speed=_mean_speed(built, t),
            yaw=q[4 * i : 4 * i + 4, :, 6],
            flange_angle=float(built.table.contact_angle.max()),
            friction=sc.track.friction,
        )
        _locate(res["max_location"], built, i)
        per.append(res)
    if len(per) == 1:
        return per[0]
    out = dict(per[0])
    out["metrics"], out["max_location"] = _worst_over_cars(
        [r["metrics"] for r in per], [r["max_location"] for r in per], built.car_names
    )
    lifts = [r["wheel_lift_time_s"] for r in per if r["wheel_lift_time_s"] is not None]
    out["wheel_lift_time_s"] = min(lifts) if lifts else None
    out["per_car"] = {name: r["metrics"] for name, r in zip(built.car_names, per, strict=True)}
    return out


def _stop(built, sc: Scenario, ok: bool, simulated: float, forces: dict) -> tuple[str, str] | None:
    """Why a run ended early (status, reason), or None: a stop rule, the solver, or forces that diverged."""
    stop = built.status["stop"]
    if stop is None and not ok:
        stop = ("solver_failed", "exudyn SolveDynamic reported failure")
    if stop is None and simulated < sc.solver.end_time - 2 * sc.solver.step:
        stop = ("solver_failed", f"stopped at t = {simulated:.3f} s")
    if stop is None and not np.all(np.isfinite(forces["P"])):
        stop = ("diverged", "non-finite wheel forces")
    if stop is None and np.nanmax(np.abs(forces["P"])) > 50 * built.static_wheel_load:
        stop = ("diverged", f"vertical wheel force {np.nanmax(forces['P']) / 1e3:.0f} kN exceeds 50 static wheel loads")
    return stop


def _history(built, sc: Scenario, t: np.ndarray, q: np.ndarray, forces: dict, v_train: np.ndarray) -> dict:
    """The run's time histories at the output rate (SI): the train's speed, every wheel's P, Q, X,
    the car bodies' and bogie frames' motions and accelerations, and P, Q at the solver's steps."""
    mbs = built.mbs
    cb_qs = _stored(mbs, built.sensors["cb_q"])
    cb_as = _stored(mbs, built.sensors["cb_a"])
    cb_q, cb_a = cb_qs[0], cb_as[0]
    bg_q = _stored(mbs, built.sensors["bg_q"])
    bg_a = _stored(mbs, built.sensors["bg_a"])
    t_out = np.arange(0.0, t[-1] + 1e-12, 1.0 / sc.solver.output_rate)
    idx = np.clip(np.searchsorted(t, t_out), 0, t.size - 1)
    return {
        "t": t[idx],
        "train_speed": np.broadcast_to(v_train, t.shape)[idx],
        "P": forces["P"][:, idx],
        "Q": forces["Q"][:, idx],
        "X": forces["X"][:, idx],
        "carbody_lateral_acceleration": cb_a[idx, 2],
        "carbody_roll": cb_q[idx, 4],
        "carbody_lateral": cb_q[idx, 2],
        "wheelset_lateral": q[:, idx, 2],
        "wheelset_vertical": q[:, idx, 3],
        "wheelset_roll": q[:, idx, 4],
        "wheelset_yaw": q[:, idx, 6],
        "bogie_lateral": bg_q[:, idx, 2],
        "bogie_yaw": bg_q[:, idx, 6],
        "bogie_lateral_acceleration": bg_a[:, idx, 2],
        "carbody_per_car": {
            name: {
                "lateral_acceleration": cb_as[i][idx, 2],
                "roll": cb_qs[i][idx, 4],
                "pitch": cb_qs[i][idx, 5],
                "yaw": cb_qs[i][idx, 6],
                "longitudinal": cb_qs[i][idx, 1],
            }
            for i, name in enumerate(built.car_names)
        },
        "t_solver": t,
        "P_solver": forces["P"],
        "Q_solver": forces["Q"],
    }


def simulate(scenario: Scenario, design_si: dict[str, float] | None = None, *, history: bool = False) -> SimResult:
    """Simulate ``scenario`` with the design variables ``design_si`` (SI units).

    Returns a :class:`sim.result.SimResult`: status, reason, metrics, max_location,
    simulated_time_s, wall_time_s, model_hash, for a train ``per_car``, with a drive
    ``train_speed_kmh`` (start, end); with ``history`` also ``history`` (arrays at the output rate:
    t [s], the train's speed [m/s], P and Q of every wheel [N], carbody lateral acceleration [m/s²]
    and roll [rad]).
    """
    from .model import build, release, solver_settings  # exudyn-heavy import kept local

    t0, c0 = time.perf_counter(), time.process_time()
    sc = scenario
    if design_si:
        sc = apply_scenario_design(scenario, design_si)
    out: dict = {
        "status": "ok",
        "reason": None,
        "metrics": None,
        "max_location": None,
        "simulated_time_s": 0.0,
        "wall_time_s": None,
        "model_hash": model_hash(scenario, design_si),
    }
    built = None
    try:
        exu.config.printToConsole = False  # exudyn's warnings (user-function allocation, inertia) would mix into --json
        try:
            built = build(sc)
            settings = solver_settings(sc)
            try:
                ok = built.mbs.SolveDynamic(settings)
            except Exception as exc:  # exudyn raises on Newton failure
                ok = False
                built.status.setdefault("stop", None)
                if built.status["stop"] is None:
                    built.status["stop"] = ("solver_failed", f"{type(exc).__name__}: {exc}".strip()[:500])
        finally:
            exu.config.printToConsole = True
        mbs = built.mbs
        q = _stored(mbs, built.sensors["ws_q"])
        qd = _stored(mbs, built.sensors["ws_v"])
        t = q[0, :, 0]
        out["simulated_time_s"] = float(t[-1]) if t.size else 0.0
        spind = _stored(mbs, built.sensors["spin_v"])[:, :, 1] if built.spin_nodes else None
        forces = wheel_forces(built, t, q[:, :, 1:], qd[:, :, 1:], spind)
        stop = _stop(built, sc, ok, out["simulated_time_s"], forces)
        if stop is not None:
            out["status"], out["reason"] = stop
        if stop is None or stop[0] in STOPS_WITH_METRICS:
            if t.size > 10:
                out.update(_metrics(built, sc, forces, t, q))
                extra, where, per_car = _disciplines(built, sc, t, forces)
                out["metrics"].update(extra)
                out["max_location"].update(where)
                for car, m in per_car.items():
                    out["per_car"][car].update(m)
        out["static_wheel_load_kN"] = built.static_wheel_load / 1e3
        v_train = train_speed(built, t, qd[:, :, 1:]) if t.size else np.array([sc.speed])
        if sc.drive is not None and t.size > 1:
            out["train_speed_kmh"] = {"start": float(v_train[0] * 3.6), "end": float(v_train[-1] * 3.6)}
        if history:
            out["history"] = _history(built, sc, t, q, forces, v_train)
    except Exception as exc:  # never kill a batch
        out["status"] = "error"
        out["reason"] = f"{type(exc).__name__}: {exc}\n{traceback.format_exc(limit=3)}"[:2000]
    finally:
        if built is not None:
            release(built)
    out["wall_time_s"] = time.perf_counter() - t0
    out["cpu_time_s"] = time.process_time() - c0
    return SimResult(**out)
