"""The aerodynamic loads on every car body (sim/wind.py gives their values in time)."""

from __future__ import annotations

from exudyn.itemInterface import LoadForceVector, LoadTorqueVector, MarkerBodyRigid

from ..wind import loads_at


class WindLoads:
    """A force and a torque at each car body's centre, set every step from that car's wind;
    a ramp-and-hold wind's loads are set once after the ramp unless they follow the relative wind
    (coefficients) of a varying speed or heading."""

    def __init__(self, mbs, cars, winds, gust_starts, turbulence=None):
        self.loads = []
        for car in cars:
            mcb = mbs.AddMarker(MarkerBodyRigid(bodyNumber=car.carbody[0], localPosition=[0.0, 0.0, 0.0]))
            self.loads.append(
                (
                    mbs.AddLoad(LoadForceVector(markerNumber=mcb, loadVector=[0.0, 0.0, 0.0])),
                    mbs.AddLoad(LoadTorqueVector(markerNumber=mcb, loadVector=[0.0, 0.0, 0.0])),
                )
            )
        self.winds, self.gust_starts = list(winds), list(gust_starts)
        self.turbulence = list(turbulence) if turbulence is not None else [None] * len(self.winds)
        self.cg_heights = [car.vehicle.carbody.cg_height for car in cars]  # each car's own
        self.steady = [False] * len(self.winds)
        self.settled = [w.scale == 0.0 for w in self.winds]  # a wind scaled to nothing: its loads stay at zero

    def hold_when_steady(self, constant_speed: bool, straight: bool) -> None:
        """Set a ramp-and-hold wind once after its ramp where its loads cannot change any more."""
        fixed = constant_speed and straight  # the relative wind cannot change either
        self.steady = [w.history.kind == "ramp" and (w.aero is None or fixed) for w in self.winds]

    def step(self, mbs, t: float, speed: float, headings) -> None:
        for i, ((load_f, load_m), w, heading, g0, hc, u) in enumerate(
            zip(self.loads, self.winds, headings, self.gust_starts, self.cg_heights, self.turbulence, strict=True)
        ):
            if self.settled[i]:
                continue
            f, m = loads_at(w, t, train_speed=speed, heading=heading, cg_height=hc, gust_start=g0, turbulence=u)
            mbs.SetLoadParameter(load_f, "loadVector", f.tolist())
            mbs.SetLoadParameter(load_m, "loadVector", m.tolist())
            self.settled[i] = self.steady[i] and t > w.ramp_time  # held from here on: no need to set it again
