"""The solver's step: a built model integrated in time, returned as a typed :class:`Solution`.

:func:`solve` runs exudyn's solver on a :class:`sim.model.Built` with the scenario's solver
settings and reads everything post-processing needs before the system is released: the solver's
time steps, the sensors' stored states (car bodies, bogie frames, wheelsets, free spins), the
wheel–rail forces along them, how the run ended, and the few facts of the model the metrics
read (cars, static wheel loads, where each wheelset runs on the route). Post-processing
(:mod:`sim.simulate`) turns a Solution into metrics and histories and never touches exudyn.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .metrics import wheel_forces
from .params import Scenario
from .track import Layout


@dataclass(frozen=True)
class Solution:
    """One solved run in SI. Arrays over the solver's steps ``t`` (nt,) [s]; coordinates
    (x, y, z, rx, ry, rz) in the track-following frame [m, rad], their first (``_v``) and second
    (``_a``) time derivatives; wheelsets 4i..4i+3 and bogies 2i, 2i+1 belong to car i."""

    t: np.ndarray
    wheelset_q: np.ndarray  # (n, nt, 6)
    wheelset_v: np.ndarray  # (n, nt, 6)
    spin: np.ndarray | None  # (n, nt) wheelset spin rates beyond V/r0 [rad/s] (free spins), None: fixed
    carbody_q: np.ndarray  # (cars, nt, 6)
    carbody_a: np.ndarray  # (cars, nt, 6)
    bogie_q: np.ndarray  # (2 cars, nt, 6)
    bogie_a: np.ndarray  # (2 cars, nt, 6)
    forces: dict[str, np.ndarray]  # per wheel (2n, nt): P, Q, X vertical, lateral, longitudinal [N]; T Tγ [N]
    solver_ok: bool  # exudyn reported success
    stop: tuple[str, str] | None  # (status, reason) of what ended the run early, None: nothing did
    car_names: list[str]
    static_wheel_load: float  # [N], the scenario vehicle's
    static_wheel_loads: list[float]  # [N], each car's
    route_x0: np.ndarray  # route position of each wheelset at t = 0 [m]
    layout: Layout
    motion: object  # the train's reference motion (sim.motion.Motion)
    flange_angle: float  # the contact table's largest contact angle [rad]

    @property
    def simulated_time_s(self) -> float:
        return float(self.t[-1]) if self.t.size else 0.0

    def mean_speed(self) -> float:
        """Mean reference speed over the run [m/s] (the metrics' windows in metres use it)."""
        mo, t = self.motion, self.t
        return mo.v0 if mo.constant or t[-1] <= 0.0 else float(mo.distance(t[-1]) / t[-1])

    def train_speed(self) -> np.ndarray:
        """The train's speed [m/s] at ``t``: the reference motion's plus the wheelsets' mean
        longitudinal velocity in its frame."""
        return self.motion.speed(self.t) + self.wheelset_v[:, :, 0].mean(axis=0)


def _stored(mbs, ids) -> np.ndarray:
    """The sensors' stored data (k, nt, ncol), without exudyn's time column."""
    return np.stack([mbs.GetSensorStoredData(i) for i in ids])[:, :, 1:]


def solve(built, sc: Scenario) -> Solution:
    """Integrate ``built`` (a sim.model.Built of ``sc``) over ``sc.solver``'s settings; a solver
    exception becomes ``stop`` = ("solver_failed", its message) unless a stop rule ended the run."""
    from .model import solver_settings

    try:
        ok = built.mbs.SolveDynamic(solver_settings(sc))
    except Exception as exc:  # exudyn raises on Newton failure
        ok = False
        built.status.setdefault("stop", None)
        if built.status["stop"] is None:
            built.status["stop"] = ("solver_failed", f"{type(exc).__name__}: {exc}".strip()[:500])
    mbs = built.mbs
    raw = np.stack([mbs.GetSensorStoredData(i) for i in built.sensors["ws_q"]])
    t = raw[0, :, 0]
    q, v = raw[:, :, 1:], _stored(mbs, built.sensors["ws_v"])
    spin = _stored(mbs, built.sensors["spin_v"])[:, :, 0] if built.spin_nodes else None
    return Solution(
        t=t,
        wheelset_q=q,
        wheelset_v=v,
        spin=spin,
        carbody_q=_stored(mbs, built.sensors["cb_q"]),
        carbody_a=_stored(mbs, built.sensors["cb_a"]),
        bogie_q=_stored(mbs, built.sensors["bg_q"]),
        bogie_a=_stored(mbs, built.sensors["bg_a"]),
        forces=wheel_forces(built, t, q, v, spin),
        solver_ok=bool(ok),
        stop=built.status["stop"],
        car_names=list(built.car_names),
        static_wheel_load=built.static_wheel_load,
        static_wheel_loads=list(built.static_wheel_loads),
        route_x0=built.route_x0,
        layout=built.layout,
        motion=built.motion,
        flange_angle=float(built.table.contact_angle.max()),
    )
