"""The driveline: each wheelset's free spin, the tread torques of traction or braking with the bogie
frames' reactions, the frame's d'Alembert force on every body, and without a drive the speed hold.

Traction and braking follow ``scenario.drive`` (sim/motion.py: the reference motion and the tread
forces). With free spins and no drive, the motored wheelsets' traction holds the train's speed: a
critically damped control at ``solver.speed_hold_frequency`` on the wheelsets' mean position and
velocity in the moving frame (an ASSUMPTION standing for the driver's or cruise control's hold).
"""

from __future__ import annotations

import numpy as np
from exudyn.itemInterface import LoadTorqueVector, MarkerBodyRigid

from ..motion import Motion, effective_mass, tread_forces
from ..params import Scenario
from ..units import GRAVITY
from .contact import add_spin


class Driveline:
    """Spin nodes and their loads for ``cars`` (free spins unless ``solver.wheelset_spin: fixed``
    without a drive, or the benchmark ``floor``); :meth:`step` sets the loads for the step ending at t."""

    def __init__(self, mbs, sc: Scenario, cars, n_wheelsets: int, motion: Motion, *, floor: bool = False):
        v = sc.vehicle
        self.drive = sc.drive is not None
        if self.drive and floor:
            raise ValueError("the benchmark floor has no drive: build it without scenario.drive")
        self.spin_free = not floor and (self.drive or sc.solver.wheelset_spin == "free")  # the floor: no user functions
        self.hold = self.spin_free and not self.drive  # free spins at constant speed: the traction holds the speed
        self.nodes, self.spin_loads, self.bogie_torques = [], [], []
        if self.spin_free:  # each wheelset on its own spin DOF, driven/braked at the treads; the bogie frames react
            self.nodes, self.spin_loads = add_spin(mbs, v.wheelset.inertia_yy, n_wheelsets)
            for car in cars:
                for b, _ in car.bogies:
                    mb = mbs.AddMarker(MarkerBodyRigid(bodyNumber=b, localPosition=[0.0, 0.0, 0.0]))
                    self.bogie_torques.append(mbs.AddLoad(LoadTorqueVector(markerNumber=mb, loadVector=[0.0] * 3)))
        self.motion = motion
        self.r0, self.inertia_spin = v.geometry.wheel_radius, v.wheelset.inertia_yy
        self.f_tread = tread_forces(sc)  # [N] per wheelset, times the drive factor
        self.mass_loads = [f.gravity_load for car in cars for f in car.frames]
        self.last_accel = 0.0
        self.n_ws = n_wheelsets
        self.m_eff = effective_mass(sc)
        self.w_hold = 2.0 * np.pi * sc.solver.speed_hold_frequency
        motored = np.repeat(sc.motored(), 4).astype(float)
        self.share = motored / motored.sum() if motored.any() else np.full(motored.size, 1.0 / motored.size)
        self._share = [float(x) for x in self.share]  # the per-step arithmetic on floats: no small-array overhead

    def step(self, mbs, t: float, qs: np.ndarray, x_rate) -> None:
        """Loads for the step ending at ``t``: the drive's tread forces, or the hold's from the
        wheelsets' coordinates ``qs`` (n, 6) and ``x_rate()`` -> their longitudinal velocities (n,)."""
        if self.drive:
            self.apply(mbs, t, self.f_tread * float(self.motion.factor(t)))
        elif self.hold:  # critically damped on the wheelsets' mean position and velocity in the frame
            # sum / n: np.mean's arithmetic without its per-call overhead
            xd = float(x_rate().sum()) / self.n_ws
            w = self.w_hold
            force = -self.m_eff * (2.0 * w * xd + w**2 * (float(qs[:, 0].sum()) / self.n_ws))
            self.apply(mbs, t, [force * s for s in self._share])

    def apply(self, mbs, t: float, tread) -> None:
        """Tread torques (``tread`` [N] per wheelset) on the spins, less their share of the frame's
        acceleration; the reaction on each bogie frame; the frame's d'Alembert force on every body."""
        a = float(self.motion.acceleration(t)) if self.motion.frame_acceleration else 0.0
        r0 = self.r0
        torque = [float(f) * r0 for f in tread]
        spin_inertia = self.inertia_spin * a / r0
        for load, tq in zip(self.spin_loads, torque, strict=True):
            mbs.SetLoadParameter(load, "load", tq - spin_inertia)
        for j, load in enumerate(self.bogie_torques):
            mbs.SetLoadParameter(load, "loadVector", [0.0, -(torque[2 * j] + torque[2 * j + 1]), 0.0])
        if a != self.last_accel:
            for load in self.mass_loads:
                mbs.SetLoadParameter(load, "loadVector", [-a, 0.0, -GRAVITY])
            self.last_accel = a
