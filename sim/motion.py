"""The train's reference motion along the track, and the forces of traction and braking.

Without a drive the train runs at the constant ``scenario.speed``. With one (``scenario.drive``,
Jia et al. 2023: constant tread forces) the model's frame moves along the track with the
reference motion of the whole train, V̇ = F(t)/M_eff, where F is the sum of the tread forces and
M_eff the train's mass plus the wheelsets' rotary inertia I_yy/r0² (their spin accelerates with
the train). Every body then carries the frame's d'Alembert force −m·V̇ along x and every
wheelset's spin −I_yy·V̇/r0; the bodies' own coordinates hold what differs from the reference:
the cars' motion against each other through the couplings, the creep of the treads. No running
resistance is modelled (the wind loads have no drag component; rolling resistance apart from the
creep forces is neglected).

The tread force rises linearly from ``start_time`` over ``ramp_time``: f(t) = clip((t − t0)/tr, 0, 1).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np


@dataclass(frozen=True)
class Motion:
    """Reference motion: speed ``v0`` [m/s] at t = 0, acceleration ``a`` [m/s²] once the drive is
    on, from ``t0`` [s], reached over ``tr`` [s]; ``inertial`` False: a prescribed speed (a run-down)
    whose acceleration puts no inertia force on the bodies."""

    v0: float
    a: float = 0.0
    t0: float = 0.0
    tr: float = 0.0
    inertial: bool = True

    @cached_property
    def frame_acceleration(self) -> bool:
        """Whether the bodies carry the d'Alembert force of a changing speed (asked every step)."""
        return self.a != 0.0 and self.inertial

    @property
    def constant(self) -> bool:
        return self.a == 0.0

    def factor(self, t):
        """Drive factor f(t) in [0, 1]."""
        tau = np.asarray(t, dtype=float) - self.t0
        if self.tr > 0.0:
            return np.clip(tau / self.tr, 0.0, 1.0)
        return (tau >= 0.0).astype(float)

    def acceleration(self, t):
        """[m/s²]"""
        return self.a * self.factor(t)

    def speed(self, t):
        """[m/s]"""
        if type(t) is float and self.tr == 0.0:  # the per-step call: the same arithmetic on floats
            return self.v0 if self.constant else self.v0 + self.a * max(t - self.t0, 0.0)
        if self.constant:
            return np.full(np.shape(t), self.v0) if np.ndim(t) else self.v0
        return self.v0 + self.a * self._f1(np.asarray(t, dtype=float) - self.t0)

    def distance(self, t):
        """Distance run since t = 0 [m]."""
        if type(t) is float and self.tr == 0.0:  # the per-step call: the same arithmetic on floats
            if self.constant:
                return self.v0 * t
            tau = max(t - self.t0, 0.0)
            return self.v0 * t + self.a * (tau * tau / 2.0)
        if self.constant:
            return self.v0 * (t if np.ndim(t) == 0 else np.asarray(t, dtype=float))
        t = np.asarray(t, dtype=float)
        return self.v0 * t + self.a * self._f2(t - self.t0)

    def time_at(self, distance: float, t_max: float) -> float:
        """When the train has run ``distance`` [m] (searched up to ``t_max`` [s], the speed > 0)."""
        if self.constant:
            return distance / self.v0
        grid = np.linspace(0.0, 2.0 * t_max + 1.0, 20001)
        return float(np.interp(distance, self.distance(grid), grid))

    def _f1(self, tau):  # ∫ f over the drive's time
        tau = np.maximum(tau, 0.0)
        if self.tr > 0.0:
            return np.where(tau <= self.tr, tau * tau / (2.0 * self.tr), tau - self.tr / 2.0)
        return tau

    def _f2(self, tau):  # ∫∫ f
        tau = np.maximum(tau, 0.0)
        tr = self.tr
        if tr > 0.0:
            return np.where(tau <= tr, tau**3 / (6.0 * tr), tr * tr / 6.0 + tau * tau / 2.0 - tr * tau / 2.0)
        return tau * tau / 2.0


def car_mass(v) -> float:
    """One car's mass [kg]: car body, two bogie frames, four wheelsets."""
    return v.carbody.mass + 2 * v.bogie.mass + 4 * v.wheelset.mass


def _over_cars(sc, per_car) -> float:
    """Σ ``per_car(vehicle)`` over the train's cars; n × it when every car has the same vehicle
    (the arithmetic of a train of one vehicle, kept as it was)."""
    vs = sc.vehicles()
    if all(v is vs[0] for v in vs):
        return len(vs) * per_car(vs[0])
    return float(sum(per_car(v) for v in vs))


def effective_mass(sc) -> float:
    """Train mass plus the wheelsets' rotary inertia I_yy/r0² [kg] (every car its own vehicle)."""
    return _over_cars(sc, lambda v: car_mass(v) + 4 * v.wheelset.inertia_yy / v.geometry.wheel_radius**2)


def tread_forces(sc) -> np.ndarray:
    """Full tread force of every wheelset from the front [N] (positive forward; times
    :meth:`Motion.factor`): traction on the motored cars' wheelsets, braking spread evenly."""
    motored = np.repeat(sc.motored(), 4)
    if sc.drive is None:
        return np.zeros(motored.size)
    if sc.drive.mode == "traction":
        return np.where(motored, sc.drive.force, 0.0)
    return np.full(motored.size, -sc.drive.force / motored.size)


def reference_motion(sc) -> Motion:
    """The train's reference motion for ``sc`` (constant speed without a drive or a run-down)."""
    r = getattr(sc, "run_down", None)
    if r is not None:
        a = (float(r.end_speed) - float(sc.speed)) / (float(sc.solver.end_time) - float(r.start_time))
        return Motion(float(sc.speed), a, float(r.start_time), 0.0, inertial=False)
    if sc.drive is None:
        return Motion(float(sc.speed))
    a = float(tread_forces(sc).sum()) / effective_mass(sc)
    return Motion(float(sc.speed), a, float(sc.drive.start_time), float(sc.drive.ramp_time))
